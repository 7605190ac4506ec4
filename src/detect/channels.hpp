#pragma once
// The colour channels the detector looks at, as 8-bit levels centred on
// 128: a* and b* in OpenCV's Lab encoding (a* + 128, b* + 128), the
// opponent channel and its lightness variant scaled likewise.
#include <cstdint>

#include <opencv2/core.hpp>

namespace chromatag::detect {

// The channel quads are found on by default: a* linearised at neutral grey
// and refit to the palettes, 0.60 R - G + 0.40 B of the 8-bit sRGB values,
// halved and centred on 128. One multiply-add a channel against a*'s table
// lookups and cube roots; docs/method.md gives the fit and the measurements.
cv::Mat opponent_channel(const cv::Mat& bgr, int threads = 1);
// CIELab a* of the frame (a* + 128), the seed paper's channel. Both on
// `threads` threads (the detector's own count, so comparisons are fair).
cv::Mat a_channel(const cv::Mat& bgr, int threads = 1);
// One row of a channel: n BGR pixels in, n levels out.
using ChannelRow = void (*)(const std::uint8_t* bgr, std::uint8_t* out, int n);
ChannelRow opponent_row_fn();
// The opponent channel less the luma: the second search of
// ChromaChannel::opponent_and_lightness.
ChannelRow lightness_row_fn();
// Code B's search channel: its border dark, its ring and white paper light
// (detector.cpp's search for code B).
ChannelRow code_b_row_fn();
ChannelRow a_row_fn();
cv::Mat whole_channel(const cv::Mat& bgr, ChannelRow row, int threads = 1);
// The channel inside `rect` only, into `out` (the frame's size): the
// full-resolution pixels libapriltag, the corner refit and decoding read.
// Rows whose index `filled_every` divides are left as they are (already
// computed by the same row function), when it is not 0.
void fill_channel(const cv::Mat& bgr, const cv::Rect& rect, ChannelRow row, cv::Mat& out, int filled_every = 0);
// b* of one pixel: the detector reads b* only where it decodes, a few
// thousand pixels a tag.
int b_at(const cv::Mat& bgr, int x, int y);
cv::Mat grey(const cv::Mat& frame);

}  // namespace chromatag::detect
