#pragma once
// Reading a code from one channel inside a quad already found.
#include <functional>
#include <optional>

#include <opencv2/core.hpp>

#include "common/geometry.hpp"

#include "chromatag/detect.hpp"
#include "chromatag/family.hpp"

namespace chromatag::detect {

// Tag coordinates (-1..1 across the width_at_border square, as
// libapriltag's homographies map them) to image pixels.
using geometry::project;

// Tag coordinates of the centre of cell (x, y) of the total_width grid.
cv::Point2d cell_centre(const Family& family, int x, int y);

struct ChannelDecode {
    CodeRead read;
    int rotation = 0;  // quarter turns of the code relative to the a* frame
};

// A channel read only where decoding looks: its value at pixel (x, y) of a
// frame of the given size.
struct PixelChannel {
    cv::Size size;
    std::function<int(int x, int y)> at;
};

// Samples `channel` at every cell of the quad given by H, thresholds each
// cell against the family's fixed border cells, and returns the nearest code
// over the four rotations, or nothing when no code is within `max_hamming`
// or the channel shows no contrast between the border's light and dark cells.
// The family's fixed cells are looked for where `quarter_turns` puts them.
// `other`, when given: the other code's cells, in H's frame (for code B,
// code A as decoded); each of its two groups of cells is then thresholded
// on its own. `contrast`, when given, receives the light fixed cells'
// level less the dark ones' at the tag centre (NaN off the frame), whether
// or not a code is read.
std::optional<ChannelDecode> decode_channel(const Family& family, const PixelChannel& channel, const cv::Matx33d& H,
                                            int max_hamming, int quarter_turns, const CellGrid* other = nullptr,
                                            double* contrast = nullptr);

}  // namespace chromatag::detect
