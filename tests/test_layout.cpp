#include <gtest/gtest.h>

#include "chromatag/palette.hpp"
#include "chromatag/sheet.hpp"
#include "chromatag/units.hpp"
#include "render/scene.hpp"
#include "throws.hpp"

using namespace chromatag;

namespace {
Sheet make(const char* family, const char* ids, double size_mm, const char* paper = "A4") {
    const ChromaFamily& f = ChromaFamily::get(family);
    SheetOptions o;
    o.paper = paper_by_name(paper);
    o.tag_size_mm = size_mm;
    return layout_sheet(f, parse_tag_specs(ids, f), seed_palette(), o);
}
}  // namespace

TEST(Layout, SizeIsTheBorderSquare) {
    const Sheet s = make("tag36h11", "12,40", 30);
    ASSERT_EQ(s.pages.size(), 1u);
    ASSERT_EQ(s.pages[0].tags.size(), 2u);
    const PlacedTag& t = s.pages[0].tags[0];
    EXPECT_DOUBLE_EQ(t.size_mm, 30);
    EXPECT_DOUBLE_EQ(t.cell_mm * 8, 30);   // 8 cells across the black border
    EXPECT_EQ(t.cells.width, 10);          // quiet zone drawn outside it
    EXPECT_EQ(t.spec, (TagSpec{12, 12}));
    EXPECT_NE(t.label.find("tag36h11"), std::string::npos);
    EXPECT_NE(t.label.find("12"), std::string::npos);
    EXPECT_NE(t.label.find("30 mm"), std::string::npos);
}

TEST(Layout, TagsInsideMarginsApartAndInOrder) {
    const Sheet s = make("tag36h11", "0-40", 30);
    std::size_t n = 0;
    for (const Page& p : s.pages) {
        for (std::size_t i = 0; i < p.tags.size(); ++i) {
            const PlacedTag& a = p.tags[i];
            const double e = a.cell_mm * a.cells.width;
            EXPECT_EQ(a.spec.a, n++);
            EXPECT_GE(a.x_mm, 10 - 1e-9);
            EXPECT_GE(a.y_mm, 10 - 1e-9);
            EXPECT_LE(a.x_mm + e, 200 + 1e-9);
            EXPECT_LE(a.y_mm + e, 287 + 1e-9);
            for (std::size_t j = i + 1; j < p.tags.size(); ++j) {
                const PlacedTag& b = p.tags[j];
                // Paper between any two tags: at least one quiet zone (one cell).
                const double gap_x = std::max(b.x_mm - (a.x_mm + e), a.x_mm - (b.x_mm + e));
                const double gap_y = std::max(b.y_mm - (a.y_mm + e), a.y_mm - (b.y_mm + e));
                EXPECT_GE(std::max(gap_x, gap_y), a.cell_mm - 1e-9);
            }
        }
    }
    EXPECT_EQ(n, 41u);
    EXPECT_GT(s.pages.size(), 1u);  // 41 tags of 37.5 mm do not fit on one A4
}

TEST(Layout, TooLargeForThePage) {
    try {
        make("tag36h11", "1", 200, "A5");
        FAIL();
    } catch (const LayoutError& e) {
        EXPECT_NE(std::string(e.what()).find("A5"), std::string::npos) << e.what();
    }
}

TEST(Layout, DoesNotFitSaysSoInItsOwnWords) {
    try {
        make("tag36h11", "1", 200, "A5");
        FAIL();
    } catch (const LayoutError& e) {
        EXPECT_EQ(e.reason(), LayoutError::Reason::does_not_fit);
        EXPECT_EQ(std::string(e.what()).find("--"), std::string::npos) << "names a flag: " << e.what();
    }
}

TEST(AprilMode, EachTagCarriesOneCode) {
    const ChromaFamily& f = ChromaFamily::get("tag36h11");
    EXPECT_NO_THROW(check_codes_for_mode(parse_tag_specs("1:2", f), TagMode::chroma));
    EXPECT_NO_THROW(check_codes_for_mode(parse_tag_specs("3,4-6", f), TagMode::april));
    try {
        check_codes_for_mode(parse_tag_specs("3,1:2,5:9", f), TagMode::april);
        FAIL();
    } catch (const LayoutError& e) {
        EXPECT_EQ(e.reason(), LayoutError::Reason::two_codes_in_april);
        const std::string m = e.what();
        EXPECT_NE(m.find("'1:2'"), std::string::npos) << m;  // the first offender
        EXPECT_EQ(m.find("--"), std::string::npos) << "names a flag: " << m;
    }
}

TEST(AprilMode, LayoutRefusesATagWithTwoCodes) {
    const ChromaFamily& f = ChromaFamily::get("tag36h11");
    SheetOptions o;
    o.mode = TagMode::april;
    EXPECT_TRUE(throws<LayoutError>([&] { layout_sheet(f, parse_tag_specs("12,1:2", f), black_and_white_palette(Profile::srgb()), o); },
                                    "'1:2'"));
    EXPECT_EQ(layout_sheet(f, parse_tag_specs("12,40", f), black_and_white_palette(Profile::srgb()), o).pages.size(),
              1u);
}

// Where a sheet puts its tags, from what the options say: the first row's
// grid at the top margin, whatever the margin; and every tag's label (its
// text from the baseline up by its font size, and down by a fifth of it)
// clear of every tag's grid, with a quiet zone (a cell) of paper between
// it and the row below: the label is part of what the gap keeps apart.
TEST(Layout, RowsStartAtTheMarginAndLeaveRoomForLabels) {
    const ChromaFamily& f = ChromaFamily::get("tag36h11");
    for (const double margin : {10.0, 25.0}) {
        SheetOptions o;
        o.margin_mm = margin;
        o.tag_size_mm = 30;
        const Sheet s = layout_sheet(f, parse_tag_specs("0-19", f), choose_palette(Profile::srgb()), o);
        ASSERT_GE(s.pages.front().tags.size(), 8u);
        EXPECT_NEAR(s.pages.front().tags.front().y_mm, margin, 1e-9) << margin;
        const render::Scene scene = render::page_scene(s, 0);
        ASSERT_FALSE(scene.texts.empty());
        for (const render::TextRun& label : scene.texts) {
            if (label.text.find(':') == std::string::npos && label.text.find("tag36h11") == std::string::npos) continue;
            const double size_mm = label.size_pt / kPtPerMm, top = label.y - size_mm, bottom = label.y + size_mm / 5;
            for (const PlacedTag& t : s.pages.front().tags) {
                const double x1 = t.x_mm + t.cells.width * t.cell_mm, y1 = t.y_mm + t.cells.width * t.cell_mm;
                const bool across = label.x < x1 && label.x + 5 > t.x_mm;
                EXPECT_FALSE(across && top < y1 && bottom > t.y_mm) << "label '" << label.text << "' over tag " << to_string(t.spec);
                if (across && t.y_mm > label.y) {
                    EXPECT_GE(t.y_mm - bottom, t.cell_mm - 1e-9) << "label '" << label.text << "' too near tag " << to_string(t.spec);
                }
            }
        }
    }
}
