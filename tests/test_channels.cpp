// The detector's own a* and b* against OpenCV's full Lab conversion.
#include <gtest/gtest.h>

#include <opencv2/imgproc.hpp>

#include "chromatag/palette.hpp"
#include "detect/channels.hpp"

using namespace chromatag;

TEST(Channels, MatchOpenCvLabWithinOneLevel) {
    cv::Mat bgr(256, 256, CV_8UC3);
    cv::RNG rng(3);
    rng.fill(bgr, cv::RNG::UNIFORM, 0, 256);
    // And every colour of a coarse cube, extremes included.
    for (int i = 0; i < 16 * 16 * 16; ++i)
        bgr.at<cv::Vec3b>(i / 256, i % 256) = cv::Vec3b(static_cast<uchar>((i % 16) * 17), static_cast<uchar>((i / 16 % 16) * 17),
                                                        static_cast<uchar>((i / 256) * 17));
    // OpenCV's float path is the exact formula; its 8-bit path approximates
    // it by a few levels. Ours must round it, give or take a level.
    cv::Mat f, lab;
    bgr.convertTo(f, CV_32F, 1.0 / 255);
    cv::cvtColor(f, lab, cv::COLOR_BGR2Lab);
    const cv::Mat a = detect::a_channel(bgr), b = detect::b_channel(bgr, {0, 0, 256, 256});
    double worst_a = 0, worst_b = 0;
    for (int y = 0; y < 256; ++y)
        for (int x = 0; x < 256; ++x) {
            const cv::Vec3f v = lab.at<cv::Vec3f>(y, x);
            worst_a = std::max(worst_a, std::abs(a.at<std::uint8_t>(y, x) - std::clamp(v[1] + 128.0, 0.0, 255.0)));
            worst_b = std::max(worst_b, std::abs(b.at<std::uint8_t>(y, x) - std::clamp(v[2] + 128.0, 0.0, 255.0)));
        }
    EXPECT_LE(worst_a, 1.0);
    EXPECT_LE(worst_b, 1.0);
}

TEST(Channels, BOnlyInsideTheRegion) {
    cv::Mat bgr(40, 60, CV_8UC3, cv::Scalar(0, 255, 255));  // yellow: high b*
    const cv::Mat b = detect::b_channel(bgr, {10, 5, 20, 30});
    EXPECT_EQ(b.size(), cv::Size(20, 30));
    EXPECT_GT(b.at<std::uint8_t>(0, 0), 128 + 80);
}
