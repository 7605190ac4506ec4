#include <gtest/gtest.h>

#include <limits>

#include <opencv2/imgproc.hpp>

#include "chromatag/detect.hpp"
#include "chromatag/simulate.hpp"
#include "colour/surface.hpp"
#include "tag_image.hpp"

using namespace chromatag;

namespace {
const Palette& palette() {
    static const Palette p = choose_palette(Profile::srgb(), 256);
    return p;
}
}  // namespace

TEST(Detect, FindsBothCodesAndTheCorners) {
    const ChromaFamily& f = ChromaFamily::get("tag36h11");
    const cv::Mat img = draw_grid(compose(f, {12, 40}), palette(), 20, 40);
    Detector det(f);
    DetectStats stats;
    const auto found = det.detect(img, &stats);
    ASSERT_EQ(found.size(), 1u);
    EXPECT_EQ(found[0].a.id, 12);
    ASSERT_TRUE(found[0].b.has_value());
    EXPECT_EQ(found[0].b->id, 40);
    EXPECT_EQ(found[0].a.hamming, 0);
    EXPECT_EQ(found[0].b->hamming, 0);
    EXPECT_GT(found[0].b->margin, 20);
    // The border square spans pixels 60..220 (cells 1..9 at 20 px, 40 px margin).
    for (const auto& c : found[0].corners) {
        EXPECT_NEAR(std::min(std::abs(c.x - 60), std::abs(c.x - 220)), 0, 1.0) << c;
        EXPECT_NEAR(std::min(std::abs(c.y - 60), std::abs(c.y - 220)), 0, 1.0) << c;
    }
    EXPECT_NEAR(found[0].centre.x, 140, 1.0);
    EXPECT_NEAR(found[0].centre.y, 140, 1.0);
}

// Refitted corners land on the cell edges, small tag or large: on a large
// one a profile must still be sampled finely (a coarse one was once 1 px off).
TEST(Detect, CornersOnTheBorderEdgeAtAnySize) {
    const ChromaFamily& f = ChromaFamily::get("tag36h11");
    for (int px : {6, 20, 90}) {
        const int margin = 2 * px;
        const auto found = Detector(f).detect(draw_grid(compose(f, {12, 40}), palette(), px, margin));
        ASSERT_EQ(found.size(), 1u) << px;
        const double lo = margin + px * f.border_offset(), hi = lo + px * f.width_at_border();
        for (const auto& c : found[0].corners) {
            EXPECT_NEAR(std::min(std::abs(c.x - lo), std::abs(c.x - hi)), 0, 0.02) << px << " px a cell: " << c;
            EXPECT_NEAR(std::min(std::abs(c.y - lo), std::abs(c.y - hi)), 0, 0.02) << px << " px a cell: " << c;
        }
    }
}

TEST(Detect, AnyOrientationOfTheWholeTag) {
    const ChromaFamily& f = ChromaFamily::get("tag36h11");
    cv::Mat img = draw_grid(compose(f, {7, 300}), palette(), 16, 32);
    Detector det(f);
    for (int turn = 0; turn < 4; ++turn) {
        const auto found = det.detect(img);
        ASSERT_EQ(found.size(), 1u) << turn;
        EXPECT_EQ(found[0].a.id, 7);
        EXPECT_EQ(found[0].b->id, 300);
        cv::rotate(img, img, cv::ROTATE_90_CLOCKWISE);
    }
}

TEST(Detect, BCodeMustBeTurnedHalfWay) {
    // Code B drawn the same way up as code A: a* decodes, the b* rotation
    // check rejects it.
    const ChromaFamily& f = ChromaFamily::get("tag36h11");
    CellGrid g = compose(f, {12, 40});
    const CellGrid b = f.b().render(40);
    for (int y = 0; y < g.width; ++y)
        for (int x = 0; x < g.width; ++x)
            g.at(x, y) = static_cast<std::uint8_t>((g.at(x, y) & kBitA) | (b.at(x, y) ? kBitB : 0));
    Detector det(f);
    DetectStats stats;
    EXPECT_TRUE(det.detect(draw_grid(g, palette(), 16, 32), &stats).empty());
    EXPECT_EQ(stats.quads_a, 1);
    EXPECT_EQ(stats.rejected_rotation, 1);
}

TEST(Detect, NoBCodeNoDetection) {
    // Only the a* code: b* flat at the (a-bit, 0) colours.
    const ChromaFamily& f = ChromaFamily::get("tag36h11");
    CellGrid g = compose(f, {12, 40});
    for (auto& c : g.cells) c &= kBitA;
    Detector det(f);
    DetectStats stats;
    EXPECT_TRUE(det.detect(draw_grid(g, palette(), 16, 32), &stats).empty());
    EXPECT_EQ(stats.quads_a, 1);
    EXPECT_EQ(stats.rejected_b, 1);
}

// Code B's data cells scrambled past correction, its fixed cells (the
// rings) intact: code A is still reported, without b, as when JPEG leaves
// too few chroma samples a cell; with pairs_only it is dropped.
TEST(Detect, CodeAAloneWhenCodeBCannotBeRead) {
    const ChromaFamily& f = ChromaFamily::get("tag36h11");
    CellGrid g = compose(f, {12, 40});
    const CellGrid& fixed = f.b().layout();
    cv::RNG rng(3);
    for (int y = 0; y < g.width; ++y)
        for (int x = 0; x < g.width; ++x)
            if (fixed.at(x, y) == Family::kDataCell && rng.uniform(0, 2))
                g.at(x, y) = static_cast<std::uint8_t>(g.at(x, y) ^ kBitB);
    const cv::Mat img = draw_grid(g, palette(), 16, 32);
    DetectStats stats;
    const auto found = Detector(f).detect(img, &stats);
    ASSERT_EQ(found.size(), 1u);
    EXPECT_EQ(found[0].a.id, 12);
    EXPECT_FALSE(found[0].b.has_value());
    EXPECT_EQ(stats.a_only, 1);
    EXPECT_EQ(stats.rejected_b, 0);
    DetectorOptions pairs;
    pairs.pairs_only = true;
    EXPECT_TRUE(Detector(f, pairs).detect(img, &stats).empty());
    EXPECT_EQ(stats.rejected_b, 1);
    EXPECT_EQ(stats.a_only, 0);
}

// A tag of 1.25 px a cell: below what libapriltag's quad search finds at
// quad_decimate 2; searched at full resolution and twice its size, found.
TEST(Detect, UpsampledSearchFindsTinyTags) {
    const ChromaFamily& f = ChromaFamily::get("tag36h11");
    cv::Mat big = draw_grid(compose(f, {12, 40}), palette(), 12, 96), img;
    cv::resize(big, img, {}, 1.25 / 12, 1.25 / 12, cv::INTER_AREA);
    DetectorOptions far;
    far.quad_decimate = 1;
    far.upsample = 2;
    const auto found = Detector(f, far).detect(img);
    ASSERT_EQ(found.size(), 1u);
    EXPECT_EQ(found[0].a.id, 12);
    EXPECT_TRUE(Detector(f).detect(img).empty());
    // Corners in the frame's own pixels: the border square spans 11.25..21.25.
    for (const auto& c : found[0].corners) {
        EXPECT_NEAR(std::min(std::abs(c.x - 11.25), std::abs(c.x - 21.25)), 0, 0.5) << c;
        EXPECT_NEAR(std::min(std::abs(c.y - 11.25), std::abs(c.y - 21.25)), 0, 0.5) << c;
    }
    far.upsample = 3;
    EXPECT_THROW(Detector(f, far), std::invalid_argument);
}

// A knob that is not a number in range is refused, NaN included (a range
// check of two comparisons lets NaN through).
TEST(Detect, RefusesKnobsOutOfRange) {
    const ChromaFamily& f = ChromaFamily::get("tag36h11");
    const float nanf = std::numeric_limits<float>::quiet_NaN();
    for (float d : {nanf, 0.5f, 9.0f, std::numeric_limits<float>::infinity()}) {
        DetectorOptions o;
        o.quad_decimate = d;
        EXPECT_THROW(Detector(f, o), std::invalid_argument) << d;
    }
    DetectorOptions sigma;
    sigma.quad_sigma = nanf;
    EXPECT_THROW(Detector(f, sigma), std::invalid_argument);
    DetectorOptions sharp;
    sharp.decode_sharpening = std::numeric_limits<double>::quiet_NaN();
    EXPECT_THROW(Detector(f, sharp), std::invalid_argument);
    EXPECT_NO_THROW(Detector(f, DetectorOptions{}));
}

// Overexposed, the SWOP palette's light inks clip and the opponent
// channel's gap between (a 1, b 1) and (a 0, b 1) closes; code A is still
// on L*, which the second search of opponent_and_lightness reads, and so
// do steps 2 and 3 (retry_lightness, retry_full_resolution) where the opponent channel formed the quad but
// could not decode it.
TEST(Detect, LightnessSearchFindsOverexposedTags) {
    const ChromaFamily& f = ChromaFamily::get("tag36h11");
    const Palette swop = choose_palette(Profile::load("swop"));
    const int px = 24, margin = 2 * px;
    Capture c;
    c.edge_px = 120;
    c.exposure_ev = 2;
    DetectorOptions once, both, retry;  // retry: the default
    once.retry_lightness = once.retry_full_resolution = once.code_b_full_resolution = false;
    both.channel = ChromaChannel::opponent_and_lightness;
    int opponent = 0, lightness = 0, retried = 0, retried_regions = 0;
    for (std::uint32_t id = 0; id < 6; ++id) {
        // As a white-balanced camera sees the print: the swatches' sRGB, not their CMYK.
        const CellGrid g = compose(f, {id * 50, id * 50 + 7});
        const cv::Mat print = swatch_print(g, swop, px, margin);
        const double a = margin + f.border_offset() * px, b = a + f.width_at_border() * px;
        const SimFrame frame = simulate_capture(print, {cv::Point2d(a, a), {b, a}, {b, b}, {a, b}}, c, id);
        DetectStats stats;
        const auto found_by = [&](const DetectorOptions& o) {
            for (const Detection& d : Detector(f, o).detect(frame.bgr, &stats))
                if (d.a.id == static_cast<int>(id * 50)) return 1;
            return 0;
        };
        const int by_opponent = found_by(once);
        opponent += by_opponent;
        lightness += found_by(both);
        retried += found_by(retry);
        retried_regions += stats.retried;
        // Searched again only where the opponent channel decoded nothing.
        if (by_opponent) {
            EXPECT_EQ(stats.retried, 0) << id;
        }
    }
    std::printf("overexposed SWOP tags found: opponent %d of 6, opponent+lightness %d of 6, retry_undecoded %d of 6\n", opponent,
                lightness, retried);
    EXPECT_LT(opponent, 6);
    EXPECT_EQ(lightness, 6);
    EXPECT_EQ(retried, 6);
    EXPECT_GE(retried_regions, 6 - opponent);
}

// Small tags through blur and JPEG: at 24 px a tag (3 px a cell) the
// decimated image holds 1.5 px a cell, quads form and do not decode, and
// under 4:2:0 the chroma channel has half the frame's resolution. The
// second look (retry_lightness, retry_full_resolution) searches such regions again without
// decimation, on both channels; in april mode on grey, as the benchmarks
// give the AprilTag baseline.
TEST(Detect, UndecodedRegionsSearchedAgainAtFullResolution) {
    const ChromaFamily& f = ChromaFamily::get("tag36h11");
    const Palette colour = choose_palette(Profile::srgb()), bw = black_and_white_palette(Profile::srgb());
    const int px = 24, margin = 2 * px;
    DetectorOptions once, second, april_once, april;
    once.search_code_b = second.search_code_b = false;  // the second look alone (code B's search: below)
    once.retry_lightness = once.retry_full_resolution = april_once.retry_full_resolution = false;
    april_once.mode = april.mode = TagMode::april;
    // Chroma searched once, chroma with the second look, april once, april.
    Detector detectors[4] = {Detector(f, once), Detector(f, second), Detector(f, april_once), Detector(f, april)};
    int found[4] = {0, 0, 0, 0}, retried = 0;
    const int n = 20;
    for (int i = 0; i < n; ++i) {
        const std::uint32_t id = static_cast<std::uint32_t>(i * 29);
        Capture c;
        c.edge_px = 24, c.blur_sigma_px = 1, c.jpeg_quality = 70;
        cv::RNG rng(static_cast<std::uint64_t>(i) + 1);
        c.roll_deg = rng.uniform(-180.0, 180.0);
        c.shift_px = {rng.uniform(-0.5, 0.5), rng.uniform(-0.5, 0.5)};
        const double a = margin + f.border_offset() * px, b = a + f.width_at_border() * px;
        const std::array<cv::Point2d, 4> corners{cv::Point2d(a, a), {b, a}, {b, b}, {a, b}};
        const SimFrame chroma = simulate_capture(swatch_print(compose(f, {id, id + 3}), colour, px, margin), corners, c, id);
        const SimFrame twin = simulate_capture(swatch_print(compose(f, {id, id}), bw, px, margin), corners, c, id);
        cv::Mat grey;
        cv::cvtColor(twin.bgr, grey, cv::COLOR_BGR2GRAY);
        for (int k = 0; k < 4; ++k) {
            DetectStats stats;
            for (const Detection& d : detectors[k].detect(k < 2 ? chroma.bgr : grey, &stats)) {
                EXPECT_EQ(d.a.id, static_cast<int>(id)) << "a wrong code, tag " << i << " system " << k;
                found[k] += d.a.id == static_cast<int>(id);
            }
            if (k == 1) retried += stats.retried;
        }
    }
    std::printf("24 px tags, blur 1, JPEG 70, of %d: ChromaTag %d searched once, %d with the second look; AprilTag %d and %d\n", n,
                found[0], found[1], found[2], found[3]);
    EXPECT_GT(retried, 0);
    EXPECT_GE(found[1], found[0] + 3);
    EXPECT_GE(found[3], found[2] + 3);
}

// Smaller or more blurred, JPEG's 4:2:0 chroma loses the one-cell ring
// round the border on the opponent channel and no quad forms at all. Code
// B's search (search_code_b) finds the quad and code B on a channel whose
// paper is as light as the ring, and reads code A inside: more tags, both
// codes right, and the corners in code A's order, near where the opponent
// channel puts them on the same tag captured clean.
TEST(Detect, CodeBSearchedWhereNoTagWasFound) {
    const ChromaFamily& f = ChromaFamily::get("tag36h11");
    const Palette swop = choose_palette(Profile::load("swop"));
    const int px = 24, margin = 2 * px;
    DetectorOptions without;
    without.search_code_b = false;
    Detector plain(f, without), full(f);
    int found_without = 0, found_with = 0, by_b = 0;
    const int n = 20;
    for (int i = 0; i < n; ++i) {
        const std::uint32_t id = static_cast<std::uint32_t>(i * 29);
        Capture c;
        c.edge_px = 26;
        cv::RNG rng(static_cast<std::uint64_t>(i) + 7);
        c.roll_deg = rng.uniform(-180.0, 180.0);
        c.shift_px = {rng.uniform(-0.5, 0.5), rng.uniform(-0.5, 0.5)};
        const double a = margin + f.border_offset() * px, b = a + f.width_at_border() * px;
        const std::array<cv::Point2d, 4> corners{cv::Point2d(a, a), {b, a}, {b, b}, {a, b}};
        const cv::Mat print = swatch_print(compose(f, {id, id + 3}), swop, px, margin);
        const std::vector<Detection> clean = plain.detect(simulate_capture(print, corners, c, id).bgr);
        ASSERT_EQ(clean.size(), 1u) << i;
        c.blur_sigma_px = 1, c.jpeg_quality = 70;
        const SimFrame frame = simulate_capture(print, corners, c, id);
        for (const Detection& d : plain.detect(frame.bgr)) found_without += d.a.id == static_cast<int>(id);
        DetectStats stats;
        for (const Detection& d : full.detect(frame.bgr, &stats)) {
            EXPECT_EQ(d.a.id, static_cast<int>(id)) << "a wrong code A, tag " << i;
            if (d.b) {
                EXPECT_EQ(d.b->id, static_cast<int>(id + 3)) << "a wrong code B, tag " << i;
            }
            found_with += d.a.id == static_cast<int>(id);
            // Blur and JPEG move either search's corners by up to about 1.6 px
            // here; code A's order turned wrong would move them by an edge.
            for (std::size_t k = 0; k < 4; ++k)
                EXPECT_LT(cv::norm(d.corners[k] - clean[0].corners[k]), 2.0) << "corner " << k << ", tag " << i;
        }
        if (stats.found_by_code_b > 0) {
            EXPECT_GT(stats.code_b_regions, 0);
        }
        by_b += stats.found_by_code_b;
    }
    std::printf("SWOP tags at 26 px, blur 1, JPEG 70, of %d: %d without code B's search, %d with (%d found by it)\n", n,
                found_without, found_with, by_b);
    EXPECT_GE(found_with, found_without + 3);
    EXPECT_EQ(found_with, found_without + by_b);
}

// Tungsten light the camera does not balance shrinks the SWOP palette's
// contrast on the opponent channel, and sensor noise (which the channel's
// weights add up) then breaks the one-cell ring round the border at about
// 4 px a cell: no quad forms. Decimating with block means instead of single
// pixels (average_noisy, the default) keeps it; a clean capture of the same
// tags is handed to libapriltag as it is.
TEST(Detect, NoisyCapturesSearchedOnBlockMeans) {
    const ChromaFamily& f = ChromaFamily::get("tag36h11");
    const Palette swop = choose_palette(Profile::load("swop"));
    const int px = 24, margin = 2 * px;
    DetectorOptions base;  // the means alone: code B's search would find some tags either way
    base.search_code_b = false;
    DetectorOptions point = base;
    point.average_noisy = false;
    int averaged = 0, pointwise = 0;
    for (std::uint32_t id = 0; id < 10; ++id) {
        const CellGrid g = compose(f, {id * 37, id * 37 + 5});
        const cv::Mat print = swatch_print(g, swop, px, margin);
        const double a = margin + f.border_offset() * px, b = a + f.width_at_border() * px;
        const std::array<cv::Point2d, 4> corners{cv::Point2d(a, a), {b, a}, {b, b}, {a, b}};
        Capture c;
        c.illuminant = Illuminant::a;
        c.white_balance = false;
        c.edge_px = 30;
        const auto found_by = [&](const DetectorOptions& o, const SimFrame& frame, DetectStats& stats) {
            for (const Detection& d : Detector(f, o).detect(frame.bgr, &stats))
                if (d.a.id == static_cast<int>(id * 37)) return 1;
            return 0;
        };
        DetectStats stats;
        EXPECT_EQ(found_by(base, simulate_capture(print, corners, c, id), stats), 1) << id;
        EXPECT_EQ(stats.averaged, 0) << id;  // clean: nothing to average
        c.noise = 0.03;
        const SimFrame noisy = simulate_capture(print, corners, c, id);
        averaged += found_by(base, noisy, stats);
        EXPECT_GT(stats.averaged, 0) << id;
        pointwise += found_by(point, noisy, stats);
        EXPECT_EQ(stats.averaged, 0) << id;
    }
    std::printf("SWOP tags at 30 px under A without white balance, noise 0.03: block means %d of 10, single pixels %d of 10\n",
                averaged, pointwise);
    EXPECT_GE(averaged, 9);
    EXPECT_LT(pointwise, averaged);
}

// A cast can move the colours of one a-bit along b* more than the other's:
// here (a 1, b 0) is a pink whose b* lies above the midpoint between the
// border's and the ring's, so one threshold would read those cells as b 1.
// Thresholded within each of code A's two groups of cells, code B reads.
TEST(Detect, BThresholdedWithinEachGroupOfCodeA) {
    const ChromaFamily& f = ChromaFamily::get("tag36h11");
    Palette p = palette();
    p.swatches[kBitA].device = {1.0, 0.0, 0.3};
    const auto b_star = [&](int bits) {
        cv::Mat px(1, 1, CV_32FC3), lab;
        const cv::Vec3b c = bgr_of(p, bits);
        px.at<cv::Vec3f>(0, 0) = cv::Vec3f(c[0], c[1], c[2]) / 255.0f;
        cv::cvtColor(px, lab, cv::COLOR_BGR2Lab);
        return lab.at<cv::Vec3f>(0, 0)[2];
    };
    ASSERT_GT(b_star(kBitA), (b_star(0) + b_star(kBitA | kBitB)) / 2) << "the premise: one threshold misreads";
    ASSERT_LT(b_star(kBitA) + 20, b_star(kBitA | kBitB));
    const auto found = Detector(f).detect(draw_grid(compose(f, {12, 40}), p, 16, 32));
    ASSERT_EQ(found.size(), 1u);
    EXPECT_EQ(found[0].a.id, 12);
    ASSERT_TRUE(found[0].b);
    EXPECT_EQ(found[0].b->id, 40);
    EXPECT_EQ(found[0].b->hamming, 0);
}

TEST(Detect, AprilModeReadsBlackAndWhiteTags) {
    const ChromaFamily& f = ChromaFamily::get("tag36h11");
    const CellGrid code = f.a().render(99);
    cv::Mat grey(10 * 16 + 64, 10 * 16 + 64, CV_8UC1, cv::Scalar(255));
    for (int y = 0; y < 10; ++y)
        for (int x = 0; x < 10; ++x) grey(cv::Rect(32 + x * 16, 32 + y * 16, 16, 16)).setTo(code.at(x, y) ? 255 : 0);
    DetectorOptions o;
    o.mode = TagMode::april;
    Detector april(f, o);
    const auto found = april.detect(grey);
    ASSERT_EQ(found.size(), 1u);
    EXPECT_EQ(found[0].a.id, 99);
    EXPECT_FALSE(found[0].b.has_value());
    // A black-and-white tag carries nothing on a*: the ChromaTag detector sees nothing.
    cv::Mat bgr;
    cv::cvtColor(grey, bgr, cv::COLOR_GRAY2BGR);
    EXPECT_TRUE(Detector(f).detect(bgr).empty());
}

// Cells much larger than libapriltag's threshold tiles: the region around
// the border's edges leaves out the white ring its decoder samples, so the
// region is searched again grown (found by a clean 600 dpi print, whose
// tags the region search missed and the whole frame found).
TEST(Detect, AprilModeFindsTagsWithLargeCells) {
    const ChromaFamily& f = ChromaFamily::get("tag36h11");
    for (int px : {16, 40, 80}) {
        const CellGrid code = f.a().render(99);
        const int margin = 3 * px;
        cv::Mat grey(10 * px + 2 * margin, 10 * px + 2 * margin, CV_8UC1, cv::Scalar(255));
        for (int y = 0; y < 10; ++y)
            for (int x = 0; x < 10; ++x) grey(cv::Rect(margin + x * px, margin + y * px, px, px)).setTo(code.at(x, y) ? 255 : 0);
        DetectorOptions regions, whole;
        regions.mode = whole.mode = TagMode::april;
        whole.search_regions = false;
        const auto by_regions = Detector(f, regions).detect(grey), by_whole = Detector(f, whole).detect(grey);
        ASSERT_EQ(by_whole.size(), 1u) << px;
        ASSERT_EQ(by_regions.size(), 1u) << px;
        EXPECT_EQ(by_regions[0].a.id, 99) << px;
        // The same place to a fraction of a pixel (libapriltag refines edges within what it was given).
        for (int k = 0; k < 4; ++k) EXPECT_LT(cv::norm(by_regions[0].corners[k] - by_whole[0].corners[k]), 0.25) << px;
    }
}

TEST(Detect, RejectsFramesItCannotUse) {
    Detector det(ChromaFamily::get("tag36h11"));
    EXPECT_THROW(det.detect(cv::Mat()), std::invalid_argument);
    EXPECT_THROW(det.detect(cv::Mat(10, 10, CV_8UC1, cv::Scalar(0))), std::invalid_argument);
    EXPECT_THROW(det.detect(cv::Mat(10, 10, CV_32FC3, cv::Scalar(0))), std::invalid_argument);
    // A few pixels hold no tag; libapriltag must not be asked.
    EXPECT_TRUE(det.detect(cv::Mat(4, 4, CV_8UC3, cv::Scalar(0))).empty());
    EXPECT_TRUE(det.detect(cv::Mat(3, 100, CV_8UC3, cv::Scalar(0))).empty());
    DetectorOptions bad;
    bad.threads = 0;
    EXPECT_THROW(Detector(ChromaFamily::get("tag36h11"), bad), std::invalid_argument);
}
