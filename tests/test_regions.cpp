// The search regions: where libapriltag need look, and that looking only
// there finds what the whole frame does.
#include <gtest/gtest.h>

#include <opencv2/imgproc.hpp>

#include "chromatag/detect.hpp"
#include "colour/surface.hpp"
#include "detect/channels.hpp"
#include "detect/regions.hpp"
#include "tag_image.hpp"

using namespace chromatag;

namespace {

// The same tags, in the same order, their corners within `tolerance` px.
void expect_same(const std::vector<Detection>& a, const std::vector<Detection>& b, double tolerance) {
    ASSERT_EQ(b.size(), a.size());
    for (std::size_t i = 0; i < a.size(); ++i) {
        EXPECT_EQ(a[i].a.id, b[i].a.id);
        EXPECT_EQ(a[i].b.has_value(), b[i].b.has_value());
        if (a[i].b && b[i].b) {
            EXPECT_EQ(a[i].b->id, b[i].b->id);
        }
        for (std::size_t k = 0; k < 4; ++k) {
            EXPECT_NEAR(a[i].corners[k].x, b[i].corners[k].x, tolerance) << i << " corner " << k;
            EXPECT_NEAR(a[i].corners[k].y, b[i].corners[k].y, tolerance) << i << " corner " << k;
        }
    }
}

detect::RegionOptions options(int min_contrast) {
    detect::RegionOptions o;
    o.min_contrast = min_contrast;
    return o;
}

}  // namespace

TEST(Regions, NoneInAFlatFrame) {
    const cv::Mat flat(120, 200, CV_8UC1, cv::Scalar(128));
    EXPECT_TRUE(detect::search_regions(flat, options(5)).empty());
}

TEST(Regions, AlignedToTilesAndHoldingTheContrast) {
    cv::Mat ch(300, 400, CV_8UC1, cv::Scalar(128));
    const cv::Rect patch(203, 117, 30, 22);
    ch(patch).setTo(200);
    ch(cv::Rect(patch.x, patch.y, 15, 22)).setTo(60);
    const auto r = detect::search_regions(ch, options(30));
    ASSERT_EQ(r.size(), 1u);
    EXPECT_EQ(r[0].x % 8, 0);
    EXPECT_EQ(r[0].y % 8, 0);
    EXPECT_EQ(r[0].width % 8, 0);
    EXPECT_EQ(r[0].height % 8, 0);
    // The patch, its tiles' neighbours and two tiles more, no more than that.
    EXPECT_EQ(r[0] & patch, patch);
    EXPECT_GE(patch.x - r[0].x, 16);
    EXPECT_GE(r[0].br().x - patch.br().x, 16);
    EXPECT_LT(r[0].area(), 100 * 100);
    // Below the floor, nothing.
    EXPECT_TRUE(detect::search_regions(ch, options(141)).empty());
}

TEST(Regions, WholeFrameWhenMostOfItHasContrast) {
    cv::Mat noise(240, 320, CV_8UC1);
    cv::RNG(4).fill(noise, cv::RNG::UNIFORM, 0, 256);
    const auto r = detect::search_regions(noise, options(30));
    ASSERT_EQ(r.size(), 1u);
    EXPECT_EQ(r[0], cv::Rect(0, 0, 320, 240));
}

// Tags at several sizes and turns on a colourful background: searched by
// regions, the detector must report what the whole-frame search does:
// the same tags, corners within a hundredth of a pixel (libapriltag works in
// single precision, from the region's corner rather than the frame's).
TEST(Regions, DetectionsMatchTheWholeFrameSearch) {
    const ChromaFamily& f = ChromaFamily::get("tag36h11");
    const Palette p = choose_palette(Profile::srgb(), 256);
    cv::Mat scene(480, 640, CV_8UC3);
    cv::RNG rng(9);
    rng.fill(scene, cv::RNG::UNIFORM, 60, 200);
    cv::GaussianBlur(scene, scene, {0, 0}, 12);  // soft colour, as a scene's
    for (int i = 0; i < 12; ++i)  // and some sharp colourful clutter
        cv::circle(scene, {rng.uniform(0, 640), rng.uniform(0, 480)}, rng.uniform(3, 12),
                   cv::Scalar(rng.uniform(0, 256), rng.uniform(0, 256), rng.uniform(0, 256)), cv::FILLED);
    const struct { TagSpec spec; int px; cv::Point at; double turn; } tags[] = {
        {{3, 90}, 4, {40, 40}, 0}, {{120, 7}, 7, {300, 60}, 30}, {{500, 444}, 10, {120, 250}, -65}};
    for (const auto& t : tags) {
        const cv::Mat print = draw_grid(compose(f, t.spec), p, t.px, 2 * t.px);
        const cv::Mat M = cv::getRotationMatrix2D(cv::Point2f(static_cast<float>(print.cols) / 2, static_cast<float>(print.rows) / 2), t.turn, 1.0);
        cv::Mat turned, mask;
        cv::warpAffine(print, turned, M, print.size(), cv::INTER_LINEAR, cv::BORDER_CONSTANT, cv::Scalar(255, 255, 255));
        cv::warpAffine(cv::Mat(print.size(), CV_8UC1, cv::Scalar(255)), mask, M, print.size());
        turned.copyTo(scene(cv::Rect(t.at, print.size())), mask);
    }
    DetectorOptions whole_frame;
    whole_frame.search_regions = false;
    DetectStats by_region, by_frame;
    DetectorOptions two_threads;
    two_threads.threads = 2;  // regions searched side by side
    const auto a = Detector(f).detect(scene, &by_region);
    const auto b = Detector(f, whole_frame).detect(scene, &by_frame);
    const auto c = Detector(f, two_threads).detect(scene);
    ASSERT_EQ(c.size(), a.size());
    for (std::size_t i = 0; i < a.size(); ++i) {
        EXPECT_EQ(c[i].a.id, a[i].a.id);
        EXPECT_EQ(c[i].b->id, a[i].b->id);
        for (std::size_t k = 0; k < 4; ++k) EXPECT_EQ(c[i].corners[k], a[i].corners[k]) << "two threads, " << i << " corner " << k;
    }
    EXPECT_LT(by_region.searched, 0.5);
    EXPECT_EQ(by_frame.searched, 1.0);
    ASSERT_EQ(a.size(), 3u);
    for (const Detection& d : a) EXPECT_TRUE(d.b.has_value());
    expect_same(a, b, 0.01);
}

// April mode takes the same region step on grey, so that AprilTag can be
// tuned alike: at a raised floor on a mostly flat frame it searches a part
// of it and finds what the whole-frame search does. Its corners are
// libapriltag's own, not refitted, and libapriltag's quad fit moves them
// with the image it is handed (0.11 px here, on a tag of 6 px a cell, with
// the one-tile ring regions get; its corners are good to about a tenth of a
// pixel either way: docs/benchmarks.md, corners and pose).
TEST(Regions, AprilModeMatchesTheWholeFrameSearch) {
    const ChromaFamily& f = ChromaFamily::get("tag36h11");
    const Palette bw = black_and_white_palette(Profile::srgb());
    cv::Mat scene(480, 640, CV_8UC3, cv::Scalar(120, 120, 120));
    cv::RNG rng(11);
    for (int i = 0; i < 20; ++i)  // low-contrast clutter, below the floor
        cv::circle(scene, {rng.uniform(0, 640), rng.uniform(0, 480)}, rng.uniform(3, 20),
                   cv::Scalar::all(rng.uniform(100, 140)), cv::FILLED);
    const struct { std::uint32_t id; int px; cv::Point at; } tags[] = {{5, 6, {30, 40}}, {77, 9, {360, 200}}};
    for (const auto& t : tags) draw_grid(compose(f, {t.id, t.id}), bw, t.px, 2 * t.px).copyTo(scene(cv::Rect(t.at, cv::Size((f.total_width() + 4) * t.px, (f.total_width() + 4) * t.px))));
    cv::Mat grey;
    cv::cvtColor(scene, grey, cv::COLOR_BGR2GRAY);
    DetectorOptions by_region, by_frame;
    by_region.mode = by_frame.mode = TagMode::april;
    by_region.min_white_black_diff = by_frame.min_white_black_diff = 60;
    by_frame.search_regions = false;
    DetectStats sr, sf;
    const auto a = Detector(f, by_region).detect(grey, &sr);
    const auto b = Detector(f, by_frame).detect(grey, &sf);
    EXPECT_LT(sr.searched, 0.5);
    EXPECT_EQ(sf.searched, 1.0);
    ASSERT_EQ(a.size(), 2u);
    expect_same(a, b, 0.15);
}

// The noise estimate reads the flat areas, not a tag's edges: 0 on a clean
// pattern of cells, the noise's sigma on the same pattern with Gaussian
// noise, within a step and a half of the estimate (it moves in steps of
// 1.05 levels, and edges push the median up, not down).
TEST(Regions, NoiseEstimateIgnoresEdgesAndReadsTheNoise) {
    cv::Mat cells(240, 320, CV_8UC1);
    for (int y = 0; y < cells.rows; ++y)
        for (int x = 0; x < cells.cols; ++x) cells.at<std::uint8_t>(y, x) = ((x / 6 + y / 6) % 3 == 0) ? 90 : 170;
    EXPECT_EQ(detect::channel_noise(cells, 2), 0);
    for (double sigma : {3.0, 6.0}) {
        cv::Mat noise(cells.size(), CV_16SC1), noisy;
        cv::RNG rng(7);
        rng.fill(noise, cv::RNG::NORMAL, 0, sigma);
        cells.convertTo(noisy, CV_16SC1);
        noisy += noise;
        noisy.convertTo(noisy, CV_8UC1);
        EXPECT_NEAR(detect::channel_noise(noisy, 2), sigma, 1.6) << sigma;
    }
}

// Only the pixels libapriltag's decimation keeps change, each to the tent
// mean (1 2 1 each way) of its neighbourhood; the rest stay for its decoder.
TEST(Regions, AverageDecimatedChangesOnlyTheKeptPixels) {
    cv::Mat img(16, 16, CV_8UC1);
    cv::RNG rng(3);
    rng.fill(img, cv::RNG::UNIFORM, 0, 256);
    cv::Mat out = img.clone();
    detect::average_decimated(out, 2);
    for (int y = 0; y < img.rows; ++y)
        for (int x = 0; x < img.cols; ++x) {
            if (y % 2 || x % 2) {
                EXPECT_EQ(out.at<std::uint8_t>(y, x), img.at<std::uint8_t>(y, x)) << x << "," << y;
                continue;
            }
            int sum = 0;
            for (int dy = -1; dy <= 1; ++dy)
                for (int dx = -1; dx <= 1; ++dx)
                    sum += (2 - std::abs(dx)) * (2 - std::abs(dy)) *
                           img.at<std::uint8_t>(std::clamp(y + dy, 0, img.rows - 1), std::clamp(x + dx, 0, img.cols - 1));
            EXPECT_EQ(out.at<std::uint8_t>(y, x), (sum + 8) / 16) << x << "," << y;
        }
    cv::Mat same = img.clone();
    detect::average_decimated(same, 1);
    EXPECT_EQ(cv::norm(same, img, cv::NORM_INF), 0);
}
