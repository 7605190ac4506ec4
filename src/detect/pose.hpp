#pragma once
// A tag's pose from its corners (detect/pose.cpp).
#include <array>
#include <optional>
#include <string>

#include <opencv2/core.hpp>

#include "chromatag/camera.hpp"
#include "chromatag/detect.hpp"

namespace chromatag::detect {

struct PoseResult {
    std::optional<Pose> pose;
    std::string why_not;  // when there is none
};

// `corners` in OpenCV's pixel convention and libapriltag's order, the
// camera checked (check_camera), `size_m` > 0.
PoseResult tag_pose(const std::array<cv::Point2d, 4>& corners, const Camera& camera, double size_m);

}  // namespace chromatag::detect
