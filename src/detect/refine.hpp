#pragma once
// Sub-pixel corners from the tag's outer border edges, placed in linear light.
#include <array>
#include <optional>

#include <opencv2/core.hpp>

#include "chromatag/camera.hpp"
#include "chromatag/detector_options.hpp"

namespace chromatag::detect {

// Linear light (0..1) of each 8-bit level under `curve`.
const std::array<float, 256>& linear_table(ToneCurve curve);

// Refits each edge of the quad given by H (tag coordinates -1..1 across the
// border, as libapriltag's homographies map them) to the step in `frame`
// (8-bit, 1 or 3 channels) from the border inside to the ring outside. Each
// profile is taken in linear light (`linear`: linear_table's), where a lens
// blurs, and projected on the colour difference between the two, then
// placed by its area; each edge is the line through up to 24 such steps
// (taken off a known camera's distortion first, which bends it), and the
// corners are where adjacent edges meet (put back through the distortion). Corners in libapriltag's order (H at (-1,1), (1,1),
// (1,-1), (-1,-1)) and pixel convention (pixel i spans [i, i+1)). Nothing
// when the tag is under 2 px a cell, an edge has too few steps, or a corner
// would move by more than 0.4 of a cell (and 2 px): the quad is then best
// left as it was.
std::optional<std::array<cv::Point2d, 4>> refine_corners(const cv::Mat& frame, const std::array<float, 256>& linear,
                                                         const cv::Matx33d& H, int width_at_border,
                                                         const Camera* camera = nullptr);

}  // namespace chromatag::detect
