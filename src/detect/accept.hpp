#pragma once
// What libapriltag's detections become: Detections, or nothing (counted).
#include <optional>

#include <apriltag/apriltag.h>
#include <opencv2/core.hpp>

#include "chromatag/detect.hpp"
#include "detect/decode.hpp"

namespace chromatag::detect {

// The channels a detection is checked on.
struct AcceptChannels {
    const cv::Mat& frame;                // 8-bit, as given: the corner refit reads it in linear light
    const PixelChannel* b_star;          // chroma mode's code A quads: b*, where code B is read; else nullptr
};

// A detection of code A (steps 1-4). In chroma mode (`b_star` given) code B
// is read and its turn checked. The corners are refitted in both modes.
std::optional<Detection> accept_code_a(const apriltag_detection_t* det, const ChromaFamily& family, const DetectorOptions& o,
                                       const AcceptChannels& channels, DetectStats& stats);

// A tag expected at H (libapriltag's convention; the frame before's, moved
// on) confirmed without a search: its corners refitted from H, code A read
// on them on `code_a` (the search channel) as `id`, in H's turn, then code
// B as accept_code_a reads it. Nothing when the refit or a read fails (or
// corners are not refitted at all).
std::optional<Detection> confirm_code_a(const cv::Matx33d& H, int id, const ChromaFamily& family, const DetectorOptions& o,
                                        const PixelChannel& code_a, const AcceptChannels& channels);

// A detection of code B (steps 5-6): code A is read inside it, within each
// group of cells code B's bit makes, on `green` (the inverted green), turned
// from code B as the family says. The detection is moved onto code A's
// frame (corners in libapriltag's order for code A), refitted on `frame`.
std::optional<Detection> accept_code_b(const apriltag_detection_t* det, const ChromaFamily& family, const DetectorOptions& o,
                                       const PixelChannel& green, const cv::Mat& frame, DetectStats& stats);

// A detection as the library reports it: moved into OpenCV's pixel
// convention (the detector works in libapriltag's, pixel i spanning
// [i, i+1)), with its pose when the options give the camera and its size
// (tag_sizes_m for its code A, else tag_size_m).
void report(Detection& d, const DetectorOptions& o);

}  // namespace chromatag::detect
