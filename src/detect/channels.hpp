#pragma once
// The colour channels the detector looks at, in OpenCV's 8-bit Lab encoding
// (a* + 128, b* + 128).
#include <opencv2/core.hpp>

namespace chromatag::detect {

// On `threads` threads (the detector's own count, so comparisons are fair).
cv::Mat a_channel(const cv::Mat& bgr, int threads = 1);
// b* of the pixels inside `roi` only.
cv::Mat b_channel(const cv::Mat& bgr, const cv::Rect& roi);
cv::Mat grey(const cv::Mat& frame);

}  // namespace chromatag::detect
