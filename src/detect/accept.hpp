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
    const cv::Mat& refit;                // the channel searched: the corner refit reads it
    const PixelChannel* b_star;          // chroma mode's code A quads: b*, where code B is read; else nullptr
};

// A detection of code A (steps 1-4). In chroma mode (`b_star` given) code B
// is read, its turn checked, and the corners refitted.
std::optional<Detection> accept_code_a(const apriltag_detection_t* det, const ChromaFamily& family, const DetectorOptions& o,
                                       const AcceptChannels& channels, DetectStats& stats);

// A detection of code B (steps 5-6): code A is read inside it, within each
// group of cells code B's bit makes, on `green` (the inverted green), turned
// from code B as the family says. The detection is moved onto code A's
// frame (corners in libapriltag's order for code A), refitted on `refit`.
std::optional<Detection> accept_code_b(const apriltag_detection_t* det, const ChromaFamily& family, const DetectorOptions& o,
                                       const PixelChannel& green, const cv::Mat& refit, DetectStats& stats);

// libapriltag's pose of a detection, from its corners and homography.
Pose tag_pose(const Detection& d, const CameraIntrinsics& camera, double size_m);

}  // namespace chromatag::detect
