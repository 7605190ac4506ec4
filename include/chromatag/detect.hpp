#pragma once
// Detection, the seed paper's method: the a* channel of the frame (by
// default an opponent channel that is a* to first order, searched only where
// it has contrast) goes to libapriltag; inside each quad found there the b*
// code is decoded, and it must be turned from the a* code as the family
// says (180 degrees in every shipped family).
// A tag whose b* code cannot be read is reported on code A alone unless
// complete pairs are asked for. docs/method.md describes each stage.
#include <array>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "chromatag/chroma_family.hpp"
#include "chromatag/detector_options.hpp"
#include "chromatag/export.hpp"

namespace chromatag {

// A tag's pose in the camera frame (x_camera = R x_tag + t): the tag's x
// right, y down (as its code is drawn), z into the tag; t its centre, in
// metres. From the corners through the camera's distortion, by OpenCV's
// IPPE for a square.
struct PoseSolution {
    cv::Matx33d R;
    cv::Vec3d t;
    double error = 0;  // object-space error (libapriltag's measure, m^2 over the corners), lower is better
};
// A square seen small or face on has two poses that fit it almost equally
// (its tilt towards or away from the camera): the better one, and the
// other.
struct Pose : PoseSolution {
    std::optional<PoseSolution> alternative;
};

// One channel's decode.
struct CodeRead {
    int id = -1;
    int hamming = 0;
    double margin = 0;  // libapriltag's decision margin (a*), or the same measure on b*
};

struct Detection {
    std::string family;
    CodeRead a;                 // in april mode: the grey code
    std::optional<CodeRead> b;  // absent in april mode, and where code B could not be read (pairs_only off)
    // Pixels are in OpenCV's convention, as cv::projectPoints and
    // cv::solvePnP have them: pixel (i, j)'s centre is at (i, j).
    std::array<cv::Point2d, 4> corners;  // libapriltag's order, for code A
    cv::Point2d centre;
    // Tag coordinates (-1..1 across the border, code A's frame, as
    // libapriltag's) to pixels: the quad the corners and the pose are from.
    cv::Matx33d homography;
    std::optional<Pose> pose;  // when the options give a camera and this tag's size
    std::string no_pose;       // why there is none though they do: "the corners do not undistort", ...
};

// One pass of the search (docs/method.md's table): its regions, and what
// came of them.
struct PassStats {
    const char* pass = "";     // "primary", "lightness", "full_resolution", "grown", "code_b", "code_b_full_resolution"
    const char* channel = "";  // the channel searched: "opponent", "lab_a", "grey", "lightness", "code_b"
    int regions = 0;       // regions handed to libapriltag
    double searched = 0;   // their share of the frame
    int averaged = 0;      // of them, searched on block means (average_noisy)
    int undecoded = 0;     // of them, where quads formed and none decoded
    int found = 0;         // detections reported from this pass
};

// What the detector saw besides its detections, for diagnostics.
struct DetectStats {
    int quads_a = 0;            // codes libapriltag decoded on the search channel(s)
    int rejected_b = 0;         // of those, how many had no valid b* code and were dropped
    int a_only = 0;             // or were reported with code A alone
    int rejected_rotation = 0;  // or a b* code not turned as the family says
    int regions = 0;            // regions the primary pass searched
    double searched = 0;        // their share of the frame
    int averaged = 0;           // of them, searched with block means (average_noisy)
    int retried = 0;            // of them, undecoded ones that lightness, full_resolution or grown searched again
    int code_b_regions = 0;     // regions searched for code B (pass code_b)
    int found_by_code_b = 0;    // tags found there
    std::vector<PassStats> passes;  // every pass run, in order
};

class CHROMATAG_EXPORT Detector {
public:
    // Chroma mode finds family.a() codes on the chosen a* channel and reads
    // family.b() codes on b*; april mode finds family.a() codes on grey.
    explicit Detector(const ChromaFamily& family, DetectorOptions options = {});
    // Several families at once, as libapriltag's add_family: one search of
    // the quads, each decoded against every family (Detection::family says
    // whose). Throws std::invalid_argument for none, or one given twice.
    explicit Detector(const std::vector<const ChromaFamily*>& families, DetectorOptions options = {});
    ~Detector();
    Detector(const Detector&) = delete;
    Detector& operator=(const Detector&) = delete;

    // `frame` is 8-bit BGR (or grey, in april mode).
    std::vector<Detection> detect(const cv::Mat& frame, DetectStats* stats = nullptr);
    // The same, searching only inside `within` (frame pixels, clipped to the
    // frame; align them to 4 * quad_decimate pixels, libapriltag's threshold
    // tiles, for the same thresholds as the whole frame's): what Tracker
    // does around the tags of the frame before. None: nothing is searched.
    std::vector<Detection> detect(const cv::Mat& frame, const std::vector<cv::Rect>& within, DetectStats* stats = nullptr);

    const ChromaFamily& family() const { return family_; }  // the first
    const std::vector<const ChromaFamily*>& families() const { return families_; }
    const DetectorOptions& options() const { return options_; }

    // Tags expected where `expected` says (each its family, code A's id and
    // homography, in Detection's pixel convention: the frame before's,
    // moved on), each confirmed on `frame` rather than searched for: its
    // corners refitted from there and its codes read again, code A as
    // expected. One result an expected tag, empty where it was not
    // confirmed (the refit or a read failed): what Tracker does first.
    std::vector<std::optional<Detection>> confirm(const cv::Mat& frame, const std::vector<Detection>& expected);

private:
    std::vector<Detection> run(const cv::Mat& frame, const std::vector<cv::Rect>* within, DetectStats* stats);

    const ChromaFamily& family_;
    std::vector<const ChromaFamily*> families_;
    DetectorOptions options_;
    struct Impl;
    std::unique_ptr<Impl> impl_;
};

}  // namespace chromatag
