#pragma once
// Sub-pixel corners from the tag's outer border edges.
#include <array>
#include <optional>

#include <opencv2/core.hpp>

namespace chromatag::detect {

// Refits each edge of the quad given by H (tag coordinates -1..1 across the
// border, as libapriltag's homographies map them) to where `channel` crosses
// halfway between the dark border inside and the light ring outside, along
// normals every pixel or so, and intersects the four lines. Corners come in
// libapriltag's order (H at (-1,1), (1,1), (1,-1), (-1,-1)), in its pixel
// convention (pixel i spans [i, i+1)). Nothing when an edge has too few
// crossings, and the quad is best left as it was.
std::optional<std::array<cv::Point2d, 4>> refine_corners(const cv::Mat& channel, const cv::Matx33d& H,
                                                         int width_at_border);

}  // namespace chromatag::detect
