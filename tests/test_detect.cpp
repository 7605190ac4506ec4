#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <limits>
#include <set>
#include <string_view>

#include <opencv2/imgproc.hpp>

#include "chromatag/detect.hpp"
#include "chromatag/simulate.hpp"
#include "colour/surface.hpp"
#include "detect/passes.hpp"
#include "tag_image.hpp"
#include "throws.hpp"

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
    // The border square spans pixels 60..219 (cells 1..9 at 20 px, 40 px
    // margin): its edges at 59.5 and 219.5 in OpenCV's convention.
    for (const auto& c : found[0].corners) {
        EXPECT_NEAR(std::min(std::abs(c.x - 59.5), std::abs(c.x - 219.5)), 0, 0.05) << c;
        EXPECT_NEAR(std::min(std::abs(c.y - 59.5), std::abs(c.y - 219.5)), 0, 0.05) << c;
    }
    EXPECT_NEAR(found[0].centre.x, 139.5, 0.05);
    EXPECT_NEAR(found[0].centre.y, 139.5, 0.05);
}

// Refitted corners land on the cell edges, small tag or large: on a large
// one a profile must still be sampled finely (a coarse one was once 1 px off).
TEST(Detect, CornersOnTheBorderEdgeAtAnySize) {
    const ChromaFamily& f = ChromaFamily::get("tag36h11");
    for (int px : {6, 20, 90}) {
        const int margin = 2 * px;
        const auto found = Detector(f).detect(draw_grid(compose(f, {12, 40}), palette(), px, margin));
        ASSERT_EQ(found.size(), 1u) << px;
        // OpenCV's convention: the edge between pixels i - 1 and i is at i - 0.5.
        const double lo = margin + px * f.border_offset() - 0.5, hi = lo + px * f.width_at_border();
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
    // Corners in the frame's own pixels (OpenCV's convention): the border square spans 10.75..20.75.
    for (const auto& c : found[0].corners) {
        EXPECT_NEAR(std::min(std::abs(c.x - 10.75), std::abs(c.x - 20.75)), 0, 0.5) << c;
        EXPECT_NEAR(std::min(std::abs(c.y - 10.75), std::abs(c.y - 20.75)), 0, 0.5) << c;
    }
    far.upsample = 3;
    EXPECT_TRUE(throws<std::invalid_argument>([&] { Detector(f, far); }, "detector option upsample "));
}

// A knob that is not a number in range is refused, NaN included (a range
// check of two comparisons lets NaN through).
TEST(Detect, RefusesKnobsOutOfRange) {
    const ChromaFamily& f = ChromaFamily::get("tag36h11");
    const float nanf = std::numeric_limits<float>::quiet_NaN();
    const auto message = [&](const DetectorOptions& o) {
        try {
            Detector d(f, o);
        } catch (const std::invalid_argument& e) {
            return std::string(e.what());
        }
        return std::string("no error");
    };
    for (float d : {nanf, 0.5f, 9.0f, std::numeric_limits<float>::infinity()}) {
        DetectorOptions o;
        o.quad_decimate = d;
        EXPECT_EQ(message(o).rfind("detector option quad_decimate must be a number from 1 to 8 (got ", 0), 0u) << message(o);
    }
    const double nan = std::numeric_limits<double>::quiet_NaN();
    const std::pair<std::function<void(DetectorOptions&)>, const char*> cases[] = {
        {[&](DetectorOptions& o) { o.quad_sigma = nanf; }, "quad_sigma must be a number from 0 to 10 (got nan)"},
        {[&](DetectorOptions& o) { o.decode_sharpening = nan; }, "decode_sharpening must be a number from 0 to 10 (got nan)"},
        {[](DetectorOptions& o) { o.max_hamming = 4; }, "max_hamming must be a whole number from 0 to 3 (got 4)"},
        {[](DetectorOptions& o) { o.threads = 0; }, "threads must be a whole number from 1 to 64 (got 0)"},
        {[](DetectorOptions& o) { o.min_white_black_diff = 256; }, "min_white_black_diff must be a whole number from 0 to 255 (got 256)"},
        {[](DetectorOptions& o) { o.upsample = 3; }, "upsample must be a whole number from 1 to 2 (got 3)"},
    };
    for (const auto& [set, expected] : cases) {
        DetectorOptions o;
        set(o);
        EXPECT_EQ(message(o), std::string("detector option ") + expected);
    }
    EXPECT_EQ(message(DetectorOptions{}), "no error");
}

// The options table is the one description of the knobs: each row reads and
// writes its own field, says the default DetectorOptions has, and its flag
// and name are its own.
TEST(DetectorOptionsTable, EveryRowReadsAndWritesItsOwnField) {
    const DetectorOptions defaults;
    std::set<std::string_view> names, flags;
    for (const DetectorOption& row : detector_options()) {
        EXPECT_TRUE(names.insert(row.name).second) << row.name;
        EXPECT_TRUE(flags.insert(row.flag).second) << row.flag;
        EXPECT_EQ(find_detector_option(row.name), &row);
        EXPECT_FALSE(row.help.empty()) << row.name;
        const OptionValue value = row.get(defaults);
        EXPECT_EQ(check_option(row, value), "") << row.name;
        // The default text is the default value where there is one.
        if (!std::holds_alternative<std::monostate>(value)) {
            const std::string text = option_text(value);
            EXPECT_EQ(row.type == OptionType::word ? "'" + std::string(row.default_text) + "'" : std::string(row.default_text), text)
                << row.name;
        } else {
            EXPECT_TRUE(row.may_be_unset) << row.name;
        }
        // A value other than the default, written and read back, changes
        // that row alone (shorthands: their own fields).
        OptionValue other;
        switch (row.type) {
        case OptionType::flag: other = !std::get<bool>(value); break;
        case OptionType::whole: other = static_cast<long long>(row.max); break;
        case OptionType::number: other = row.max; break;
        case OptionType::word: other = std::string(row.words[row.words.size() - 1]); break;
        }
        ASSERT_EQ(check_option(row, other), "") << row.name;
        DetectorOptions o;
        row.set(o, other);
        EXPECT_EQ(row.get(o), other) << row.name;
        for (const DetectorOption& r : detector_options()) {
            if (&r == &row || r.shorthand || row.shorthand) continue;
            EXPECT_EQ(r.get(o), r.get(defaults)) << row.name << " changed " << r.name;
        }
    }
    EXPECT_EQ(find_detector_option("no_such_option"), nullptr);
    // The shorthand sets the passes that search undecoded regions again, and
    // only those.
    DetectorOptions o;
    find_detector_option("retry_undecoded")->set(o, false);
    EXPECT_FALSE(o.retry_lightness || o.retry_full_resolution || o.retry_grown || o.code_b_full_resolution);
    EXPECT_TRUE(o.search_code_b && o.average_noisy && o.refine_corners);
}

TEST(DetectorOptionsTable, ChecksTypesRangesAndWords) {
    const DetectorOption& hamming = *find_detector_option("max_hamming");
    EXPECT_EQ(check_option(hamming, OptionValue(3LL)), "");
    EXPECT_EQ(check_option(hamming, OptionValue(-1LL)), "must be a whole number from 0 to 3");
    EXPECT_EQ(check_option(hamming, OptionValue(2.0)), "must be a whole number from 0 to 3");
    EXPECT_EQ(check_option(hamming, OptionValue()), "must be set");
    const DetectorOption& decimate = *find_detector_option("quad_decimate");
    EXPECT_EQ(check_option(decimate, OptionValue(8.0)), "");
    EXPECT_EQ(check_option(decimate, OptionValue(std::nan(""))), "must be a number from 1 to 8");
    const DetectorOption& floor = *find_detector_option("min_white_black_diff");
    EXPECT_EQ(check_option(floor, OptionValue()), "");  // unset: the mode's floor
    const DetectorOption& channel = *find_detector_option("channel");
    EXPECT_EQ(check_option(channel, OptionValue(std::string("lab_a"))), "");
    EXPECT_EQ(check_option(channel, OptionValue(std::string("b_star"))), "must be one of opponent, lab_a, opponent+lightness");
    EXPECT_EQ(check_option(*find_detector_option("pairs_only"), OptionValue(1LL)), "must be on or off");
    for (const std::string& w : chroma_channel_names()) EXPECT_EQ(to_string(*parse_chroma_channel(w)), w);
    EXPECT_FALSE(parse_chroma_channel("opponent "));
    EXPECT_EQ(to_string(ChromaChannel::opponent_and_lightness), std::string("opponent+lightness"));
}

// Which passes run, on which regions, from what the primary pass left
// undecoded: each switch turns its own pass off and nothing else.
TEST(DetectPasses, EachSwitchPlansItsOwnPass) {
    using detect::Channel;
    using detect::PassKind;
    const cv::Rect whole(0, 0, 1280, 720), small(100, 100, 96, 96), large(300, 100, 400, 300), wide(800, 400, 129, 40);
    const std::vector<cv::Rect> regions{small, large, wide}, undecoded{small, large};
    const auto kinds = [](const std::vector<detect::Pass>& passes) {
        std::vector<std::pair<PassKind, Channel>> k;
        for (const detect::Pass& p : passes) k.emplace_back(p.kind, p.channel);
        return k;
    };
    int retried = -1;
    DetectorOptions chroma;
    auto passes = detect::plan_retries(chroma, regions, undecoded, whole, 2, retried);
    ASSERT_EQ(kinds(passes), (std::vector<std::pair<PassKind, Channel>>{{PassKind::lightness, Channel::lightness},
                                                                        {PassKind::full_resolution, Channel::search},
                                                                        {PassKind::full_resolution, Channel::lightness}}));
    EXPECT_EQ(passes[0].regions, undecoded);
    EXPECT_FALSE(passes[0].full_resolution);
    // At most 64 decimated pixels a side, at full resolution.
    EXPECT_EQ(passes[1].regions, std::vector<cv::Rect>{small});
    EXPECT_TRUE(passes[1].full_resolution && passes[2].full_resolution);
    EXPECT_EQ(retried, 2);

    DetectorOptions no_lightness = chroma;
    no_lightness.retry_lightness = false;
    passes = detect::plan_retries(no_lightness, regions, undecoded, whole, 2, retried);
    ASSERT_EQ(kinds(passes), (std::vector<std::pair<PassKind, Channel>>{{PassKind::full_resolution, Channel::search}}));
    EXPECT_EQ(retried, 1);  // the large region is searched again by nothing

    DetectorOptions no_full = chroma;
    no_full.retry_full_resolution = false;
    passes = detect::plan_retries(no_full, regions, undecoded, whole, 2, retried);
    ASSERT_EQ(kinds(passes), (std::vector<std::pair<PassKind, Channel>>{{PassKind::lightness, Channel::lightness}}));
    // Not decimated to begin with: no full-resolution pass either.
    EXPECT_EQ(kinds(detect::plan_retries(chroma, regions, undecoded, whole, 1, retried)).size(), 1u);

    // Every region on the lightness channel, with or without undecoded ones.
    DetectorOptions both = chroma;
    both.channel = ChromaChannel::opponent_and_lightness;
    both.retry_lightness = false;  // the channel's own search, not a retry
    passes = detect::plan_retries(both, regions, {}, whole, 2, retried);
    ASSERT_EQ(kinds(passes), (std::vector<std::pair<PassKind, Channel>>{{PassKind::lightness, Channel::lightness}}));
    EXPECT_EQ(passes[0].regions, regions);
    EXPECT_EQ(retried, 0);

    DetectorOptions april;
    april.mode = TagMode::april;
    passes = detect::plan_retries(april, regions, undecoded, whole, 2, retried);
    ASSERT_EQ(kinds(passes), (std::vector<std::pair<PassKind, Channel>>{{PassKind::full_resolution, Channel::search},
                                                                        {PassKind::grown, Channel::search}}));
    ASSERT_EQ(passes[1].regions.size(), 2u);
    for (std::size_t i = 0; i < 2; ++i) EXPECT_TRUE((passes[1].regions[i] & undecoded[i]) == undecoded[i] && passes[1].regions[i] != undecoded[i]);
    april.retry_grown = false;
    EXPECT_EQ(kinds(detect::plan_retries(april, regions, undecoded, whole, 2, retried)).size(), 1u);
    find_detector_option("retry_undecoded")->set(april, false);
    EXPECT_TRUE(detect::plan_retries(april, regions, undecoded, whole, 2, retried).empty());
    EXPECT_EQ(retried, 0);
    find_detector_option("retry_undecoded")->set(chroma, false);
    EXPECT_TRUE(detect::plan_retries(chroma, regions, undecoded, whole, 2, retried).empty());

    // Code B's regions: 20 to 64 decimated pixels a side, holding no tag.
    Detection in_small;
    in_small.centre = {140, 140};
    const cv::Rect narrow(900, 100, 38, 38), fit(900, 300, 40, 128);
    EXPECT_EQ(detect::plan_code_b({small, large, narrow, fit}, {}, 2), (std::vector<cv::Rect>{small, fit}));
    EXPECT_EQ(detect::plan_code_b({small, large, narrow, fit}, {in_small}, 2), std::vector<cv::Rect>{fit});
    EXPECT_EQ(detect::plan_code_b_full_resolution(DetectorOptions{}, {fit}, 2).regions, std::vector<cv::Rect>{fit});
    DetectorOptions no_b_full;
    no_b_full.code_b_full_resolution = false;
    EXPECT_TRUE(detect::plan_code_b_full_resolution(no_b_full, {fit}, 2).regions.empty());
    EXPECT_TRUE(detect::plan_code_b_full_resolution(DetectorOptions{}, {fit}, 1).regions.empty());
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
        const double a = margin + f.border_offset() * px - 0.5, b = a + f.width_at_border() * px;  // OpenCV pixel convention
        const SimFrame frame = simulate_capture(print, {cv::Point2d(a, a), {b, a}, {b, b}, {a, b}}, c, id);
        DetectStats stats;
        const auto found_by = [&](const DetectorOptions& o) {
            for (const Detection& d : Detector(f, o).detect(frame.bgr, &stats))
                if (d.a.id == static_cast<int>(id * 50)) return 1;
            return 0;
        };
        const int by_opponent = found_by(once);
        if (by_opponent) {
            EXPECT_EQ(stats.passes.size(), 1u) << id;  // the primary pass alone
        }
        opponent += by_opponent;
        lightness += found_by(both);
        retried += found_by(retry);
        retried_regions += stats.retried;
        // Every pass that ran is reported, the primary first, and the tags
        // are counted where they came from.
        ASSERT_FALSE(stats.passes.empty());
        EXPECT_STREQ(stats.passes[0].pass, "primary");
        EXPECT_EQ(stats.passes[0].regions, stats.regions);
        int from_passes = 0;
        for (const PassStats& p : stats.passes) from_passes += p.found;
        EXPECT_EQ(from_passes, 1) << id;
        if (!by_opponent) {
            EXPECT_GT(stats.passes[0].undecoded, 0) << id;
            EXPECT_TRUE(std::any_of(stats.passes.begin(), stats.passes.end(), [](const PassStats& p) {
                return std::string_view(p.pass) == "lightness" && p.found == 1;
            })) << id;
        }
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
        const double a = margin + f.border_offset() * px - 0.5, b = a + f.width_at_border() * px;  // OpenCV pixel convention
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
        const double a = margin + f.border_offset() * px - 0.5, b = a + f.width_at_border() * px;  // OpenCV pixel convention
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
        const double a = margin + f.border_offset() * px - 0.5, b = a + f.width_at_border() * px;  // OpenCV pixel convention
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
    EXPECT_TRUE(throws<std::invalid_argument>([&] { det.detect(cv::Mat()); }, "empty frame"));
    EXPECT_TRUE(throws<std::invalid_argument>([&] { det.detect(cv::Mat(10, 10, CV_8UC1, cv::Scalar(0))); },
                                              "ChromaTag detection needs a colour frame"));
    EXPECT_TRUE(throws<std::invalid_argument>([&] { det.detect(cv::Mat(10, 10, CV_32FC3, cv::Scalar(0))); },
                                              "frame must be 8 bits a channel"));
    // A few pixels hold no tag; libapriltag must not be asked.
    EXPECT_TRUE(det.detect(cv::Mat(4, 4, CV_8UC3, cv::Scalar(0))).empty());
    EXPECT_TRUE(det.detect(cv::Mat(3, 100, CV_8UC3, cv::Scalar(0))).empty());
    DetectorOptions bad;
    bad.threads = 0;
    EXPECT_TRUE(throws<std::invalid_argument>([&] { Detector(ChromaFamily::get("tag36h11"), bad); }, "detector option threads "));
}

// Two families in one detector, as libapriltag's add_family: one search,
// each tag reported with its own family; either alone finds only its own.
TEST(Detect, SeveralFamiliesInOneDetector) {
    const ChromaFamily& f36 = ChromaFamily::get("tag36h11");
    const ChromaFamily& f25 = ChromaFamily::get("tag25h9");
    const cv::Mat a = draw_grid(compose(f36, {12, 40}), palette(), 16, 32);
    const cv::Mat b = draw_grid(compose(f25, {7, 9}), palette(), 16, 32);
    cv::Mat frame(std::max(a.rows, b.rows), a.cols + b.cols, CV_8UC3, cv::Scalar(255, 255, 255));
    a.copyTo(frame(cv::Rect(0, 0, a.cols, a.rows)));
    b.copyTo(frame(cv::Rect(a.cols, 0, b.cols, b.rows)));
    const auto names = [](const std::vector<Detection>& found) {
        std::vector<std::string> v;
        for (const Detection& d : found) v.push_back(d.family + " " + std::to_string(d.a.id) + ":" + (d.b ? std::to_string(d.b->id) : "?"));
        std::sort(v.begin(), v.end());
        return v;
    };
    Detector both(std::vector<const ChromaFamily*>{&f36, &f25});
    EXPECT_EQ(names(both.detect(frame)), (std::vector<std::string>{"tag25h9 7:9", "tag36h11 12:40"}));
    EXPECT_EQ(both.families().size(), 2u);
    EXPECT_EQ(&both.family(), &f36);
    EXPECT_EQ(names(Detector(f36).detect(frame)), (std::vector<std::string>{"tag36h11 12:40"}));
    EXPECT_EQ(names(Detector(f25).detect(frame)), (std::vector<std::string>{"tag25h9 7:9"}));
    EXPECT_TRUE(throws<std::invalid_argument>([&] { Detector(std::vector<const ChromaFamily*>{&f36, &f36}); },
                                              "family tag36h11 is given twice"));
    EXPECT_TRUE(throws<std::invalid_argument>([&] { Detector(std::vector<const ChromaFamily*>{}); }, "a detector needs a family"));
}
