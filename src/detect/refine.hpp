#pragma once
// Sub-pixel corners from the tag's outer border edges.
#include <array>
#include <optional>

#include <opencv2/core.hpp>

namespace chromatag::detect {

// Refits each edge of the quad given by H (tag coordinates -1..1 across the
// border, as libapriltag's homographies map them) to the step in `channel`
// from the dark border inside to the light ring outside, placed by the
// area of its profile along up to 24 normals an edge, and intersects the
// four lines. Corners come in libapriltag's order (H at (-1,1), (1,1),
// (1,-1), (-1,-1)), in its pixel convention (pixel i spans [i, i+1)).
// Nothing when the tag is under 2 px a cell, an edge has too few steps, or a
// corner would move by more than a quarter cell (and 1.5 px): the quad is then best left
// as it was.
std::optional<std::array<cv::Point2d, 4>> refine_corners(const cv::Mat& channel, const cv::Matx33d& H,
                                                         int width_at_border);

}  // namespace chromatag::detect
