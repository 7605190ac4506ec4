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

#include "chromatag/camera.hpp"
#include "chromatag/chroma_family.hpp"

namespace chromatag {

// Chroma mode's tile contrast floor, in channel levels. The palettes' gap on
// the opponent channel is about 120 levels (sRGB) and 70 (SWOP); on sRGB
// every simulated capture finds the same tags from 5 to 40 but for one tag
// in two rows (docs/benchmarks.md), and a higher floor leaves more of a
// natural scene out of the quad search.
inline constexpr int kChromaMinWhiteBlackDiff = 30;

enum class DetectMode {
    chroma,  // ChromaTags: a* to libapriltag, b* decoded in each quad
    april,   // plain black-and-white AprilTags on the grey image, for comparison
};

// libapriltag's pose of a tag in the camera frame: the tag's x right, y down
// (as its code is drawn), z into the tag; t its centre, in metres.
struct Pose {
    cv::Matx33d R;
    cv::Vec3d t;
    double error = 0;  // libapriltag's object-space error of the fit
};

// The channel chroma mode hands libapriltag.
enum class ChromaChannel {
    opponent,  // 0.60 R - G + 0.40 B: a* to first order, a multiply-add a pixel (the default)
    lab_a,     // CIELab a* itself, as the seed paper has it
    // The opponent channel, then the same regions again on it less the luma:
    // the palettes put code A on L* too (its colours are the darker), and
    // luma keeps its resolution under JPEG 4:2:0 and its contrast when the
    // light inks clip. About twice the search's time (docs/benchmarks.md).
    opponent_and_lightness,
};

// The knobs, named as libapriltag names them.
struct DetectorOptions {
    DetectMode mode = DetectMode::chroma;
    ChromaChannel channel = ChromaChannel::opponent;
    // libapriltag's qtp.min_white_black_diff: a tile whose levels span less
    // is left out of the quad search. Unset: 5 (libapriltag's own) in april
    // mode; in chroma mode kChromaMinWhiteBlackDiff, since the palette's
    // contrast on the channel is known (docs/method.md).
    std::optional<int> min_white_black_diff;
    // The contrast a region must have to be searched at all (search_regions):
    // unset, min_white_black_diff. Above it, libapriltag sees less of a
    // natural scene while still thresholding a tag's own tiles at its floor.
    std::optional<int> region_min_diff;
    int threads = 1;
    float quad_decimate = 2.0f;
    float quad_sigma = 0.0f;
    bool refine_edges = true;
    // Chroma mode: refit libapriltag's corners to the border's edges on the
    // full-resolution channel (detect/refine.hpp); libapriltag's own are
    // about a tenth of a pixel off, a degree or two of pose face on.
    bool refine_corners = true;
    // Hand libapriltag only the parts of the frame where its threshold would
    // find contrast, as rectangles aligned to its tiles (detect/regions.hpp):
    // the same detections, for less of the frame. Both modes (on grey in
    // april mode, where a natural scene has contrast almost everywhere).
    // Off when quad_decimate is not a whole number (the tiles would not align).
    bool search_regions = true;
    double decode_sharpening = 0.25;
    int max_hamming = 2;  // bits corrected, per channel
    // Chroma mode: a tag whose code A decodes but whose code B cannot be read
    // (JPEG's 4:2:0 chroma leaves too few samples a cell below about 32 px
    // for tag36h11) is still reported, without `b`, provided its b* rings
    // show a ChromaTag's (the quiet zone above the border). True: complete
    // pairs only.
    bool pairs_only = false;
    // A region where libapriltag formed quads but decoded none is searched
    // again: at full resolution (quad_decimate 2 or more: a tag too small or
    // blurred for the decimated image; under JPEG's 4:2:0 a chroma channel
    // has half the frame's resolution to begin with), and in chroma mode on
    // the opponent channel less the luma too (a cast or clipped light inks
    // can move one of code A's colours across the threshold while the quad
    // holds; the luma keeps it apart). Costs time only in such regions (a
    // few a natural scene; docs/benchmarks.md), so on by default.
    bool retry_undecoded = true;
    // Chroma mode: a small region (at most 64 decimated pixels a side) where
    // no tag was found is searched once more, for code B, on a channel made
    // for it (its border dark, its ring and the white paper round it light),
    // and code A is then read inside each code B found, within each group of
    // cells code B's bit makes, on the inverted green. Under JPEG's 4:2:0
    // and blur the one-cell ring between the border and the paper, which the
    // opponent channel needs, is lost first; code B's channel does not need
    // it, and within a group of code B code A's colours differ most in
    // green, which keeps the luma's full resolution. Both codes are read, so
    // these are complete pairs. Costs time only in such regions
    // (docs/method.md).
    bool search_code_b = true;
    // quad_decimate a whole number of 2 or more: in a region whose channel
    // (or grey image, in april mode) is noisy (sensor noise; not JPEG or blur), each pixel
    // libapriltag's decimation keeps is the mean of the block it stands for,
    // not one pixel of it. The opponent channel adds the three channels'
    // noise, and one pixel of it can break a tag's one-cell ring; clean
    // regions are handed over as they are (docs/method.md).
    bool average_noisy = true;
    // libapriltag searches each region at this many times its size (1 or 2):
    // 2, with quad_decimate 1, finds tags down to about a pixel a cell,
    // at four times the search's cost (the "far" setting: docs/method.md).
    int upsample = 1;
    // Both set: every detection gets its pose (estimate_tag_pose). The size
    // is the edge where the black and white borders meet, in metres.
    std::optional<CameraIntrinsics> camera;
    double tag_size_m = 0;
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
    std::array<cv::Point2d, 4> corners;  // libapriltag's order, for code A
    cv::Point2d centre;
    std::optional<Pose> pose;            // when the options give a camera and a size
};

// What the detector saw besides its detections, for diagnostics.
struct DetectStats {
    int quads_a = 0;          // codes libapriltag decoded on the search channel(s)
    int rejected_b = 0;       // of those, how many had no valid b* code and were dropped
    int a_only = 0;           // or were reported with code A alone
    int rejected_rotation = 0;  // or a b* code not turned as the family says
    double searched = 0;        // share of the frame handed to libapriltag
    int retried = 0;            // regions searched again by retry_undecoded
    int averaged = 0;           // regions searched with block means (average_noisy)
    int code_b_regions = 0;     // regions searched for code B (search_code_b)
    int found_by_code_b = 0;    // tags found there
};

class Detector {
public:
    // Chroma mode finds family.a() codes on the chosen a* channel and reads
    // family.b() codes on b*; april mode finds family.a() codes on grey.
    explicit Detector(const ChromaFamily& family, DetectorOptions options = {});
    ~Detector();
    Detector(const Detector&) = delete;
    Detector& operator=(const Detector&) = delete;

    // `frame` is 8-bit BGR (or grey, in april mode).
    std::vector<Detection> detect(const cv::Mat& frame, DetectStats* stats = nullptr);

    const ChromaFamily& family() const { return family_; }
    const DetectorOptions& options() const { return options_; }

private:
    const ChromaFamily& family_;
    DetectorOptions options_;
    struct Impl;
    std::unique_ptr<Impl> impl_;
};

}  // namespace chromatag
