#include "detect/channels.hpp"

#include <opencv2/imgproc.hpp>

namespace chromatag::detect {

cv::Mat a_channel(const cv::Mat& bgr) {
    cv::Mat lab, a;
    cv::cvtColor(bgr, lab, cv::COLOR_BGR2Lab);
    cv::extractChannel(lab, a, 1);
    return a;
}

cv::Mat b_channel(const cv::Mat& bgr, const cv::Rect& roi) {
    cv::Mat lab, b;
    cv::cvtColor(bgr(roi), lab, cv::COLOR_BGR2Lab);
    cv::extractChannel(lab, b, 2);
    return b;
}

cv::Mat grey(const cv::Mat& frame) {
    if (frame.channels() == 1) return frame;
    cv::Mat g;
    cv::cvtColor(frame, g, frame.channels() == 4 ? cv::COLOR_BGRA2GRAY : cv::COLOR_BGR2GRAY);
    return g;
}

}  // namespace chromatag::detect
