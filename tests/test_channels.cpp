// The detector's own channels: a* and b* against OpenCV's full Lab
// conversion; the opponent channel against its formula and the palettes.
#include <gtest/gtest.h>

#include <opencv2/imgproc.hpp>

#include "chromatag/palette.hpp"
#include "chromatag/tag.hpp"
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
    const cv::Mat a = detect::a_channel(bgr);
    double worst_a = 0, worst_b = 0;
    for (int y = 0; y < 256; ++y)
        for (int x = 0; x < 256; ++x) {
            const cv::Vec3f v = lab.at<cv::Vec3f>(y, x);
            worst_a = std::max(worst_a, std::abs(a.at<std::uint8_t>(y, x) - std::clamp(v[1] + 128.0, 0.0, 255.0)));
            worst_b = std::max(worst_b, std::abs(detect::b_at(bgr, x, y) - std::clamp(v[2] + 128.0, 0.0, 255.0)));
        }
    EXPECT_LE(worst_a, 1.0);
    EXPECT_LE(worst_b, 1.0);
}

TEST(Channels, OpponentIsItsFormulaAtEveryPixel) {
    // 67 columns: the vector body and the scalar tail both run; a view with
    // a row step wider than its width, and two threads.
    cv::Mat big(40, 80, CV_8UC3);
    cv::RNG rng(11);
    rng.fill(big, cv::RNG::UNIFORM, 0, 256);
    big.at<cv::Vec3b>(0, 0) = {255, 0, 255};  // the channel's extremes
    big.at<cv::Vec3b>(0, 1) = {0, 255, 0};
    const cv::Mat bgr = big(cv::Rect(0, 0, 67, 40));
    for (int threads : {1, 2}) {
        const cv::Mat o = detect::opponent_channel(bgr, threads);
        ASSERT_EQ(o.size(), bgr.size());
        int mismatches = 0;
        for (int y = 0; y < bgr.rows; ++y)
            for (int x = 0; x < bgr.cols; ++x) {
                const cv::Vec3b p = bgr.at<cv::Vec3b>(y, x);
                const double exact = std::min(255.0, 128 + (0.6 * p[2] - p[1] + 0.4 * p[0]) / 2);
                mismatches += std::abs(o.at<std::uint8_t>(y, x) - exact) > 1.0;
            }
        EXPECT_EQ(mismatches, 0) << threads << " threads";
        EXPECT_EQ(o.at<std::uint8_t>(0, 0), 255);
        EXPECT_EQ(o.at<std::uint8_t>(0, 1), 0);
    }
}

TEST(Channels, OpponentIgnoresBrightness) {
    cv::Mat greys(1, 256, CV_8UC3);
    for (int i = 0; i < 256; ++i) greys.at<cv::Vec3b>(0, i) = cv::Vec3b::all(static_cast<uchar>(i));
    const cv::Mat o = detect::opponent_channel(greys);
    for (int i = 0; i < 256; ++i) EXPECT_EQ(o.at<std::uint8_t>(0, i), 128) << "grey " << i;
}

// Each palette's colours, as the camera records them, must split by their
// a-bit on the opponent channel, the b-bit moving it far less.
TEST(Channels, OpponentSeparatesThePalettes) {
    for (const char* name : {"srgb", "swop"}) {
        const Palette p = choose_palette(Profile::load(name));
        cv::Mat px(1, 4, CV_8UC3);
        for (int i = 0; i < 4; ++i) {
            const auto& c = p.swatches[static_cast<std::size_t>(i)].srgb;
            px.at<cv::Vec3b>(0, i) = cv::Vec3b(static_cast<uchar>(std::lround(c[2] * 255)), static_cast<uchar>(std::lround(c[1] * 255)),
                                               static_cast<uchar>(std::lround(c[0] * 255)));
        }
        const cv::Mat o = detect::opponent_channel(px);
        const auto v = [&](int bits) { return static_cast<int>(o.at<std::uint8_t>(0, bits)); };
        const int gap = std::min(v(kBitA), v(kBitA | kBitB)) - std::max(v(0), v(kBitB));
        const int leak = std::max(std::abs(v(0) - v(kBitB)), std::abs(v(kBitA) - v(kBitA | kBitB)));
        EXPECT_GE(gap, std::string(name) == "srgb" ? 110 : 65) << name;
        EXPECT_LE(leak * 4, gap) << name;
    }
}

// Code B's search channel: its formula at every pixel (vector body and
// scalar tail), and on each palette's colours its border (00) dark and its
// ring (11) and white paper light, the paper no darker than the ring:
// there is no thin light ring between two darks for the quad to need.
TEST(Channels, CodeBChannelPutsPaperWithTheRing) {
    cv::Mat big(8, 80, CV_8UC3);
    cv::RNG rng(12);
    rng.fill(big, cv::RNG::UNIFORM, 0, 256);
    big.at<cv::Vec3b>(0, 0) = {255, 0, 0};  // pure blue: the channel's floor
    big.at<cv::Vec3b>(0, 1) = {0, 255, 255};  // yellow: its top
    const cv::Mat bgr = big(cv::Rect(0, 0, 67, 8));
    cv::Mat out(bgr.size(), CV_8UC1, cv::Scalar(0));
    detect::fill_channel(bgr, cv::Rect(0, 0, bgr.cols, bgr.rows), detect::code_b_row_fn(), out);
    int mismatches = 0;
    for (int y = 0; y < bgr.rows; ++y)
        for (int x = 0; x < bgr.cols; ++x) {
            const cv::Vec3b p = bgr.at<cv::Vec3b>(y, x);
            const double exact = (159.0 * p[2] + 48.0 * p[1] - 49.0 * p[0] + 12623) / 256;
            mismatches += std::abs(out.at<std::uint8_t>(y, x) - exact) > 1.0;
        }
    EXPECT_EQ(mismatches, 0);
    EXPECT_EQ(out.at<std::uint8_t>(0, 0), 0);
    EXPECT_EQ(out.at<std::uint8_t>(0, 1), 255);
    for (const char* name : {"srgb", "swop"}) {
        const Palette p = choose_palette(Profile::load(name));
        cv::Mat px(1, 5, CV_8UC3, cv::Scalar(255, 255, 255));  // the last: white paper
        for (int i = 0; i < 4; ++i) {
            const auto& c = p.swatches[static_cast<std::size_t>(i)].srgb;
            px.at<cv::Vec3b>(0, i) = cv::Vec3b(static_cast<uchar>(std::lround(c[2] * 255)), static_cast<uchar>(std::lround(c[1] * 255)),
                                               static_cast<uchar>(std::lround(c[0] * 255)));
        }
        cv::Mat q(1, 5, CV_8UC1);
        detect::fill_channel(px, cv::Rect(0, 0, 5, 1), detect::code_b_row_fn(), q);
        const auto v = [&](int i) { return static_cast<int>(q.at<std::uint8_t>(0, i)); };
        const int border = v(0), ring = v(kBitA | kBitB), paper = v(4);
        EXPECT_GE(ring - border, 150) << name;
        EXPECT_GE(paper, ring - 2) << name;
        // Code B's bit on this channel: b-bit 1 colours light, b-bit 0 dark.
        EXPECT_GT(std::min(v(kBitB), ring), std::max(border, v(kBitA))) << name;
    }
}
