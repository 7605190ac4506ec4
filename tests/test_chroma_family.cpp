// ChromaTag family definitions: data files read at run time, each checked
// against libapriltag.
#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>

#include "chromatag/detect.hpp"
#include "chromatag/palette.hpp"
#include "chromatag/simulate.hpp"
#include "chromatag/tag.hpp"
#include "tag_image.hpp"
#include "temp_dir.hpp"
#include "throws.hpp"

using namespace chromatag;

namespace {

std::filesystem::path write_def(const TempDir& dir, const std::string& name, const std::string& a, const std::string& b,
                                int degrees, int quiet) {
    const auto path = dir / (name + ".json");
    std::ofstream(path) << "{\"name\": \"" << name << "\", \"a_family\": \"" << a << "\", \"b_family\": \"" << b
                        << "\", \"b_rotation_deg\": " << degrees << ", \"quiet_zone_cells\": " << quiet << "}";
    return path;
}

std::string error_of(const std::filesystem::path& file) {
    try {
        ChromaFamily::load(file);
    } catch (const std::invalid_argument& e) {
        return e.what();
    }
    return "";
}

}  // namespace

TEST(ChromaFamily, OneDefinitionPerLibapriltagFamily) {
    EXPECT_EQ(ChromaFamily::names(), Family::names());
    for (const std::string& name : ChromaFamily::names()) {
        SCOPED_TRACE(name);
        const ChromaFamily& f = ChromaFamily::get(name);
        EXPECT_EQ(f.a().name(), name);
        EXPECT_EQ(f.b().name(), name);
        EXPECT_EQ(f.b_quarter_turns(), 2);
        // The quiet zone, checked here from the renderings of several codes:
        // the outer rings are white in every one, the next ring is not.
        const Family& af = f.a();
        const int w = af.total_width();
        for (std::uint32_t id : {0u, af.size() / 2, af.size() - 1}) {
            const CellGrid g = af.render(id);
            for (int r = 0; r < f.quiet_zone_cells(); ++r)
                for (int i = r; i < w - r; ++i) {
                    EXPECT_TRUE(g.at(i, r) && g.at(r, i) && g.at(i, w - 1 - r) && g.at(w - 1 - r, i)) << id;
                }
        }
        const CellGrid g0 = af.render(0);
        const int r = f.quiet_zone_cells();
        bool all_white = true;
        for (int i = r; i < w - r; ++i) all_white = all_white && g0.at(i, r) && g0.at(r, i);
        EXPECT_FALSE(all_white) << "ring " << r << " is white too";
    }
}

TEST(ChromaFamily, UnknownNameListsTheKnownOnes) {
    try {
        ChromaFamily::get("tag99h99");
        FAIL();
    } catch (const std::invalid_argument& e) {
        EXPECT_NE(std::string(e.what()).find("tag99h99"), std::string::npos);
        EXPECT_NE(std::string(e.what()).find("tagStandard41h12"), std::string::npos);
    }
    EXPECT_TRUE(throws<std::invalid_argument>([&] { ChromaFamily::get("../families/tag36h11"); }, "unknown family '../families/tag36h11'"));
    // Too long for a file name: unknown, not a file system error (which a
    // manifest naming such a family once let escape).
    EXPECT_TRUE(throws<std::invalid_argument>([&] { ChromaFamily::get(std::string(300, 'x')); },
                                              "unknown family '" + std::string(300, 'x') + "'"));
}

TEST(ChromaFamily, BadDefinitionsSayWhatIsWrong) {
    TempDir dir;
    EXPECT_NE(error_of(write_def(dir, "x1", "tag36h11", "tag16h5", 180, 1)).find("do not share one cell layout"),
              std::string::npos);
    EXPECT_NE(error_of(write_def(dir, "x2", "tag36h11", "tag36h11", 180, 2)).find("white ring"), std::string::npos);
    EXPECT_NE(error_of(write_def(dir, "x3", "tag36h11", "tag36h11", 0, 1)).find("b_rotation_deg"), std::string::npos);
    EXPECT_NE(error_of(write_def(dir, "x4", "tag36h11", "nope", 180, 1)).find("unknown family 'nope'"), std::string::npos);
    std::ofstream(dir / "x5.json") << "{not json";
    EXPECT_NE(error_of(dir / "x5.json").find("not valid JSON"), std::string::npos);
    std::filesystem::rename(write_def(dir, "x6", "tag36h11", "tag36h11", 180, 1), dir / "renamed.json");
    EXPECT_NE(error_of(dir / "renamed.json").find("differs from the file name"), std::string::npos);
    std::ofstream(dir / "x7.json") << "{\"name\": \"x7\"}";
    EXPECT_NE(error_of(dir / "x7.json").find("x7.json"), std::string::npos);
}

TEST(ChromaFamily, TwoFamiliesWithOneLayoutAndAQuarterTurn) {
    // tag36h11 on a*, tag36h10 on b* turned 90 degrees: same 10x10 grid.
    TempDir dir;
    const ChromaFamily f = ChromaFamily::load(write_def(dir, "mixed", "tag36h11", "tag36h10", 90, 1));
    const Palette p = choose_palette(Profile::srgb());
    const cv::Mat img = draw_grid(compose(f, {12, 2000}), p, 16, 32);
    Detector det(f);
    DetectStats stats;
    const auto found = det.detect(img, &stats);
    ASSERT_EQ(found.size(), 1u) << stats.rejected_b << " " << stats.rejected_rotation;
    EXPECT_EQ(found[0].a.id, 12);
    EXPECT_EQ(found[0].b->id, 2000);
    // The same tag read as a 180-degree family: the turn check refuses it.
    const ChromaFamily half = ChromaFamily::load(write_def(dir, "half", "tag36h11", "tag36h10", 180, 1));
    Detector wrong(half);
    EXPECT_TRUE(wrong.detect(img, &stats).empty());
    EXPECT_EQ(stats.rejected_rotation, 1);
}

// Code B's search on a family whose code B is another family, turned a
// quarter: code A is read at the family's turn from code B, and the
// detection comes out in code A's frame (its corners where the opponent
// channel puts them on the same tag captured clean).
TEST(ChromaFamily, CodeBSearchFollowsTheFamilysTurn) {
    TempDir dir;
    const ChromaFamily f = ChromaFamily::load(write_def(dir, "mixed", "tag36h11", "tag36h10", 90, 1));
    const Palette swop = choose_palette(Profile::load("swop"));
    const int px = 24, margin = 48;
    DetectorOptions without;
    without.search_code_b = false;
    Detector plain(f, without), full(f);
    int by_b = 0;
    for (int i = 0; i < 20; ++i) {
        const std::uint32_t a = static_cast<std::uint32_t>(i * 29), b = static_cast<std::uint32_t>(i * 101 + 7);
        const cv::Mat print = swatch_print(compose(f, {a, b}), swop, px, margin);
        const double lo = margin + f.border_offset() * px - 0.5, hi = lo + f.width_at_border() * px;  // OpenCV pixel convention
        const std::array<cv::Point2d, 4> corners{cv::Point2d(lo, lo), {hi, lo}, {hi, hi}, {lo, hi}};
        Capture c;
        c.edge_px = 26;
        cv::RNG rng(static_cast<std::uint64_t>(i) + 7);
        c.roll_deg = rng.uniform(-180.0, 180.0);
        c.shift_px = {rng.uniform(-0.5, 0.5), rng.uniform(-0.5, 0.5)};
        const std::vector<Detection> clean = plain.detect(simulate_capture(print, corners, c, a).bgr);
        ASSERT_EQ(clean.size(), 1u) << i;
        c.blur_sigma_px = 1, c.jpeg_quality = 70;
        DetectStats stats;
        for (const Detection& d : full.detect(simulate_capture(print, corners, c, a).bgr, &stats)) {
            EXPECT_EQ(d.a.id, static_cast<int>(a)) << i;
            if (d.b) {
                EXPECT_EQ(d.b->id, static_cast<int>(b)) << i;
            }
            for (std::size_t k = 0; k < 4; ++k) EXPECT_LT(cv::norm(d.corners[k] - clean[0].corners[k]), 2.0) << "corner " << k << ", tag " << i;
        }
        by_b += stats.found_by_code_b;
    }
    std::printf("tag36h11 with tag36h10 a quarter turn on b*, 26 px, blur 1, JPEG 70: %d of 20 found by code B's search\n", by_b);
    EXPECT_GE(by_b, 3);
}
