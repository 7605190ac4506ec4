// Detection in a sequence: the tags of one frame seed the next's search,
// which must find what a whole-frame search finds, and a new tag within
// the schedule.
#include <gtest/gtest.h>

#include <cstdint>
#include <limits>
#include <map>
#include <stdexcept>
#include <string>
#include <utility>

#include "chromatag/track.hpp"
#include "colour/surface.hpp"
#include "tag_image.hpp"

using namespace chromatag;

namespace {

const ChromaFamily& family() { return ChromaFamily::get("tag36h11"); }

const Palette& palette() {
    static const Palette p = choose_palette(Profile::srgb(), 256);
    return p;
}

// A tag at 6 px a cell, with a cell of paper round it.
cv::Mat tag(std::uint32_t a, std::uint32_t b) { return draw_grid(compose(family(), {a, b}), palette(), 6, 6); }

struct Placed {
    cv::Mat image;
    cv::Point at;  // its top-left corner in the frame
};

// A 640x480 frame of light grey with a gradient (some contrast everywhere
// but no quad), the tags pasted in.
cv::Mat frame_of(const std::vector<Placed>& tags) {
    cv::Mat f(480, 640, CV_8UC3);
    for (int y = 0; y < f.rows; ++y)
        for (int x = 0; x < f.cols; ++x) f.at<cv::Vec3b>(y, x) = cv::Vec3b::all(static_cast<uchar>(150 + (x + y) / 20));
    for (const Placed& t : tags) t.image.copyTo(f(cv::Rect(t.at, t.image.size())));
    return f;
}

// Id pair to centre, for comparing two searches of one frame.
std::map<std::pair<int, int>, cv::Point2d> by_ids(const std::vector<Detection>& found) {
    std::map<std::pair<int, int>, cv::Point2d> m;
    for (const Detection& d : found) m[{d.a.id, d.b ? d.b->id : -1}] = d.centre;
    return m;
}

std::string error_of(const TrackOptions& o) {
    try {
        check_track_options(o);
    } catch (const std::invalid_argument& e) {
        return e.what();
    }
    return "";
}

}  // namespace

// Three tags moving 5 px right and 3 down a frame: every frame the tracker
// finds what the whole-frame search finds, at the same places, confirming
// them between the whole searches, which come every whole_every frames.
TEST(Track, TrackedFramesFindWhatTheWholeFrameHolds) {
    Detector whole(family()), seeded(family());
    TrackOptions o;
    o.whole_every = 8;
    Tracker tracker(seeded, o);
    const cv::Mat t1 = tag(3, 30), t2 = tag(17, 5), t3 = tag(40, 41);
    for (int i = 0; i < 20; ++i) {
        const cv::Point move(5 * i, 3 * i);
        const cv::Mat f = frame_of({{t1, cv::Point(20, 30) + move}, {t2, cv::Point(300, 60) + move}, {t3, cv::Point(120, 300) + move}});
        Searched how{};
        DetectStats stats;
        const auto expected = by_ids(whole.detect(f));
        const auto got = by_ids(tracker.detect(f, &stats, &how));
        ASSERT_EQ(expected.size(), 3u) << "frame " << i;
        ASSERT_EQ(got.size(), expected.size()) << "frame " << i;
        for (const auto& [ids, centre] : expected) {
            ASSERT_EQ(got.count(ids), 1u) << "frame " << i;
            EXPECT_LT(cv::norm(got.at(ids) - centre), 0.01) << "frame " << i;
        }
        EXPECT_EQ(how, i % 8 == 0 ? Searched::whole : Searched::tracked) << "frame " << i;
        // Between them every tag is confirmed where its motion took it:
        // nothing searched (but in frame 1, before any motion is known: its
        // tags, 6 px from where they were, are searched for round them).
        if (how == Searched::tracked && i > 1) {
            EXPECT_EQ(stats.passes.size(), 0u) << "frame " << i;
        }
    }
}

// A tag that comes into view away from the tracked ones is found at the
// next whole search, whole_every - 1 frames late at most.
TEST(Track, ANewTagIsFoundAtTheNextWholeSearch) {
    Detector det(family());
    TrackOptions o;
    o.whole_every = 5;
    Tracker tracker(det, o);
    const cv::Mat t1 = tag(3, 30), t2 = tag(17, 5);
    for (int i = 0; i < 11; ++i) {
        std::vector<Placed> tags{{t1, {40, 40}}};
        if (i >= 1) tags.push_back({t2, {500, 380}});  // in view from frame 1
        Searched how{};
        const auto got = by_ids(tracker.detect(frame_of(tags), nullptr, &how));
        // Frame 0 is whole (nothing tracked); then 5 and 10.
        const bool whole = i % 5 == 0;
        EXPECT_EQ(how, whole ? Searched::whole : Searched::tracked) << "frame " << i;
        EXPECT_EQ(got.count({17, 5}), i >= 5 ? 1u : 0u) << "frame " << i;
        EXPECT_EQ(got.count({3, 30}), 1u) << "frame " << i;
    }
}

// A tag that moves off its prediction is searched for round it; one that
// jumps beyond that is found at the next whole search, unless a quarter
// of the tags are gone at once: another scene, searched whole at once.
TEST(Track, ATagOffItsPredictionIsSearchedForRoundIt) {
    Detector det(family());
    TrackOptions o;
    o.whole_every = 4;
    Tracker tracker(det, o);
    const cv::Mat t1 = tag(3, 30), t2 = tag(17, 5);
    // Three more that stay put: t2 alone is then a fifth of the tags.
    const std::vector<Placed> still{{tag(40, 41), {40, 300}}, {tag(50, 51), {150, 300}}, {tag(60, 61), {260, 300}}};
    const auto with = [&](cv::Point p1, cv::Point p2) {
        std::vector<Placed> tags = still;
        tags.push_back({t1, p1});
        tags.push_back({t2, p2});
        return frame_of(tags);
    };
    Searched how{};
    tracker.detect(with({40, 40}, {300, 200}), nullptr, &how);
    EXPECT_EQ(how, Searched::whole);
    tracker.detect(with({44, 40}, {304, 200}), nullptr, &how);
    EXPECT_EQ(how, Searched::tracked);
    // t2 expected at 308 now, 14 px off: too far for the refit, within its window.
    DetectStats stats;
    auto got = by_ids(tracker.detect(with({48, 40}, {322, 200}), &stats, &how));
    EXPECT_EQ(how, Searched::tracked);
    EXPECT_EQ(got.size(), 5u);
    ASSERT_EQ(got.count({17, 5}), 1u);
    EXPECT_NEAR(got.at({17, 5}).x, 322 + 35.5, 0.1);  // the centre of the 72 px image
    EXPECT_EQ(stats.regions, 1) << "only t2's window searched";
    // Then 200 px away: lost until the whole search (frame 4).
    got = by_ids(tracker.detect(with({52, 40}, {520, 380}), nullptr, &how));
    EXPECT_EQ(how, Searched::tracked);
    EXPECT_EQ(got.size(), 4u);
    EXPECT_EQ(got.count({17, 5}), 0u);
    got = by_ids(tracker.detect(with({56, 40}, {520, 380}), nullptr, &how));
    EXPECT_EQ(how, Searched::whole);
    EXPECT_EQ(got.size(), 5u);
    // t1 and t2 both far: two of five gone, so the frame is searched whole.
    tracker.detect(with({60, 40}, {520, 380}), nullptr, &how);
    got = by_ids(tracker.detect(with({400, 40}, {100, 150}), nullptr, &how));
    EXPECT_EQ(how, Searched::whole);
    EXPECT_EQ(got.size(), 5u);
    // A frame of another size starts again.
    tracker.detect(cv::Mat(240, 320, CV_8UC3, cv::Scalar::all(200)), nullptr, &how);
    EXPECT_EQ(how, Searched::whole);
}

// Confirming reads the codes again: a tag expected as another id, or
// where there is none, is not confirmed; one where it is gives the whole
// search's corners, to the hundredth of a pixel the refit's start moves
// them (the whole search starts it from libapriltag's quad).
TEST(Track, ConfirmReadsTheCodesAgain) {
    Detector det(family());
    const cv::Mat f = frame_of({{tag(3, 30), {40, 40}}});
    const std::vector<Detection> found = det.detect(f);
    ASSERT_EQ(found.size(), 1u);
    Detection shifted = found[0], wrong = found[0], elsewhere = found[0];
    shifted.homography = cv::Matx33d(1, 0, 1.2, 0, 1, -0.8, 0, 0, 1) * shifted.homography;  // off by 1.4 px
    wrong.a.id = 4;
    elsewhere.homography = cv::Matx33d(1, 0, 300, 0, 1, 200, 0, 0, 1) * elsewhere.homography;
    const auto c = det.confirm(f, {found[0], shifted, wrong, elsewhere});
    ASSERT_EQ(c.size(), 4u);
    for (int i = 0; i < 2; ++i) {
        ASSERT_TRUE(c[static_cast<std::size_t>(i)].has_value()) << i;
        const Detection& d = *c[static_cast<std::size_t>(i)];
        EXPECT_EQ(d.a.id, 3);
        ASSERT_TRUE(d.b.has_value());
        EXPECT_EQ(d.b->id, 30);
        for (std::size_t k = 0; k < 4; ++k) EXPECT_LT(cv::norm(d.corners[k] - found[0].corners[k]), 0.01) << i << " corner " << k;
    }
    EXPECT_FALSE(c[2].has_value()) << "confirmed as another id";
    EXPECT_FALSE(c[3].has_value()) << "confirmed where no tag is";
    EXPECT_TRUE(det.confirm(f, {}).empty());
}

// The windows: each tag's quad moved on by its motion, grown by the margin,
// on libapriltag's threshold tiles (8 px at quad_decimate 2); two that
// overlap are one.
TEST(Track, WindowsFollowTheMotionOnThresholdTiles) {
    Detector det(family());
    TrackOptions o;
    o.margin = 0.5;
    Tracker tracker(det, o);
    const cv::Mat t1 = tag(3, 30), t2 = tag(17, 5), t3 = tag(40, 41);
    tracker.detect(frame_of({{t1, {100, 100}}, {t2, {180, 100}}, {t3, {400, 300}}}));
    tracker.detect(frame_of({{t1, {110, 104}}, {t2, {190, 104}}, {t3, {410, 304}}}));
    const std::vector<cv::Rect> w = tracker.windows();
    ASSERT_EQ(w.size(), 2u) << "t1's and t2's windows overlap";
    for (const cv::Rect& r : w) {
        EXPECT_EQ(r.x % 8, 0) << r;
        EXPECT_EQ(r.y % 8, 0) << r;
        EXPECT_EQ(r.width % 8, 0) << r;
        EXPECT_EQ(r.height % 8, 0) << r;
    }
    // t3's border (48 px, cells 1 to 9 of 10) at 421.5..469.5 now,
    // expected 10 px on next, grown by 24: 407.5..503.5 at least.
    const cv::Rect& r3 = w[1];
    EXPECT_LE(r3.x, 407);
    EXPECT_GE(r3.x + r3.width, 504);
    EXPECT_GT(r3.x, 392) << "grown by more than the margin";
    EXPECT_LT(r3.x + r3.width, 520) << "grown by more than the margin";
    tracker.reset();
    Searched how{};
    tracker.detect(frame_of({{t1, {110, 104}}}), nullptr, &how);
    EXPECT_EQ(how, Searched::whole);
}

// Detector::detect within rectangles searches only them.
TEST(Track, DetectWithinSearchesOnlyTheRectangles) {
    Detector det(family());
    const cv::Mat f = frame_of({{tag(3, 30), {40, 40}}, {tag(17, 5), {400, 300}}});
    DetectStats stats;
    auto found = det.detect(f, {cv::Rect(384, 288, 104, 104)}, &stats);
    ASSERT_EQ(found.size(), 1u);
    EXPECT_EQ(found[0].a.id, 17);
    EXPECT_EQ(stats.regions, 1);
    EXPECT_TRUE(det.detect(f, std::vector<cv::Rect>{}).empty());
    EXPECT_TRUE(det.detect(f, {cv::Rect(700, 500, 50, 50)}).empty()) << "outside the frame";
    EXPECT_EQ(det.detect(f, {cv::Rect(-100, -100, 2000, 2000)}).size(), 2u) << "clipped to the frame";
}

TEST(Track, OptionsOutOfRangeAreNamed) {
    TrackOptions o;
    EXPECT_EQ(error_of(o), "");
    o.whole_every = 0;
    EXPECT_EQ(error_of(o), "track option whole_every must be 1 to 1000 (got 0)");
    o = {};
    o.margin = 0.05;
    EXPECT_EQ(error_of(o), "track option margin must be 0.1 to 10 (got 0.05)");
    o.margin = std::numeric_limits<double>::quiet_NaN();
    EXPECT_EQ(error_of(o), "track option margin must be 0.1 to 10 (got nan)");
    Detector det(family());
    o = {};
    o.whole_every = 1001;
    EXPECT_THROW(Tracker(det, o), std::invalid_argument);
    EXPECT_STREQ(to_string(Searched::tracked), "tracked");
}
