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

// A palette's four colours as the camera records them (8-bit BGR, by cell
// bits), and white paper after them if asked.
cv::Mat recorded(const Palette& p, bool with_paper = false) {
    cv::Mat px(1, with_paper ? 5 : 4, CV_8UC3, cv::Scalar::all(255));
    for (int i = 0; i < 4; ++i) {
        const auto& c = p.swatches[static_cast<std::size_t>(i)].srgb;
        for (int k = 0; k < 3; ++k) px.at<cv::Vec3b>(0, i)[2 - k] = static_cast<uchar>(std::lround(c[static_cast<std::size_t>(k)] * 255));
    }
    return px;
}

// Each palette's colours, as the camera records them, must split by their
// a-bit on the opponent channel, the b-bit moving it far less.
TEST(Channels, OpponentSeparatesThePalettes) {
    for (const char* name : {"srgb", "swop"}) {
        const cv::Mat px = recorded(choose_palette(Profile::load(name)));
        const cv::Mat o = detect::opponent_channel(px);
        const auto v = [&](int bits) { return static_cast<int>(o.at<std::uint8_t>(0, bits)); };
        const int gap = std::min(v(kBitA), v(kBitA | kBitB)) - std::max(v(0), v(kBitB));
        const int leak = std::max(std::abs(v(0) - v(kBitB)), std::abs(v(kBitA) - v(kBitA | kBitB)));
        EXPECT_GE(gap, std::string(name) == "srgb" ? 110 : 65) << name;
        EXPECT_LE(leak * 4, gap) << name;
    }
}

// JPEG's YCbCr (ITU-R BT.601, full range), from its definition.
double luma(double r, double g, double b) { return 0.299 * r + 0.587 * g + 0.114 * b; }
double cb(double r, double g, double b) { return -0.168736 * r - 0.331264 * g + 0.5 * b; }
double cr(double r, double g, double b) { return 0.5 * r - 0.418688 * g - 0.081312 * b; }

// Pixels of `out` more than a level from `f` (linear in R, G, B) scaled as
// the detector's channels are: the RGB cube's lowest corner to 0, its
// highest to 255.
template <typename F>
int mismatches(const cv::Mat& bgr, const cv::Mat& out, F f) {
    double lo = 1e9, hi = -1e9;
    for (int corner = 0; corner < 8; ++corner) {
        const double v = f(corner & 1 ? 255 : 0, corner & 2 ? 255 : 0, corner & 4 ? 255 : 0);
        lo = std::min(lo, v), hi = std::max(hi, v);
    }
    int n = 0;
    for (int y = 0; y < bgr.rows; ++y)
        for (int x = 0; x < bgr.cols; ++x) {
            const cv::Vec3b p = bgr.at<cv::Vec3b>(y, x);
            n += std::abs(out.at<std::uint8_t>(y, x) - (f(p[2], p[1], p[0]) - lo) / (hi - lo) * 255) > 1.0;
        }
    return n;
}

// The lightness retry's channel: the opponent channel less the luma.
TEST(Channels, LightnessIsOpponentLessLuma) {
    cv::Mat big(8, 80, CV_8UC3);
    cv::RNG rng(13);
    rng.fill(big, cv::RNG::UNIFORM, 0, 256);
    big.at<cv::Vec3b>(0, 0) = {0, 255, 0};  // green: the channel's floor
    big.at<cv::Vec3b>(0, 1) = {255, 0, 255};  // magenta: its top
    const cv::Mat bgr = big(cv::Rect(0, 0, 67, 8));
    for (int threads : {1, 2}) {
        const cv::Mat out = detect::whole_channel(bgr, detect::lightness_row_fn(), threads);
        const auto lightness = [](double r, double g, double b) { return 0.6 * r - g + 0.4 * b - luma(r, g, b); };
        EXPECT_EQ(mismatches(bgr, out, lightness), 0) << threads << " threads";
        EXPECT_EQ(out.at<std::uint8_t>(0, 0), 0);
        EXPECT_EQ(out.at<std::uint8_t>(0, 1), 255);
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
    const auto code_b = [](double r, double g, double b) { return 0.84 * luma(r, g, b) + cr(r, g, b) - 0.55 * cb(r, g, b); };
    EXPECT_EQ(mismatches(bgr, out, code_b), 0);
    EXPECT_EQ(out.at<std::uint8_t>(0, 0), 0);
    EXPECT_EQ(out.at<std::uint8_t>(0, 1), 255);
    for (const char* name : {"srgb", "swop"}) {
        const cv::Mat px = recorded(choose_palette(Profile::load(name)), true);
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
