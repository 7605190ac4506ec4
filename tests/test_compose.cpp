// Composed grids against libapriltag's own rendering, cell by cell, and
// against the code bits read straight from the family's data.
#include <gtest/gtest.h>

#include <apriltag/apriltag.h>

#include <cstdlib>

#include "chromatag/tag.hpp"
#include "tags/family_data.hpp"

using namespace chromatag;

namespace {

// libapriltag's rendering, taken directly (not through Family::render).
std::vector<std::uint8_t> libapriltag_image(const Family& f, std::uint32_t id, int* width) {
    image_u8_t* im = apriltag_to_image(FamilyData::raw(f), static_cast<int>(id));
    *width = im->width;
    std::vector<std::uint8_t> px;
    for (int y = 0; y < im->height; ++y)
        for (int x = 0; x < im->width; ++x) px.push_back(im->buf[y * im->stride + x] ? 1 : 0);
    std::free(im->buf);
    std::free(im);
    return px;
}

void expect_matches_libapriltag(const char* family_name, TagSpec spec) {
    SCOPED_TRACE(std::string(family_name) + " " + to_string(spec));
    const ChromaFamily& cf = ChromaFamily::get(family_name);
    ASSERT_EQ(cf.b_quarter_turns(), 2);
    const Family& f = cf.a();
    const CellGrid g = compose(cf, spec);
    int w = 0;
    const auto a = libapriltag_image(f, spec.a, &w);
    const auto b = libapriltag_image(f, spec.b, &w);
    ASSERT_EQ(g.width, w);
    ASSERT_EQ(g.width, f.total_width());
    for (int y = 0; y < w; ++y)
        for (int x = 0; x < w; ++x) {
            EXPECT_EQ((g.at(x, y) & kBitA) != 0, a[static_cast<std::size_t>(y * w + x)] != 0) << "a* cell " << x << "," << y;
            // Code B is turned 180 degrees.
            EXPECT_EQ((g.at(x, y) & kBitB) != 0, b[static_cast<std::size_t>((w - 1 - y) * w + (w - 1 - x))] != 0)
                << "b* cell " << x << "," << y;
        }
    // The same, from the code words: bit i of a code is (code >> (nbits-1-i)) & 1
    // at (bit_x[i], bit_y[i]) from the corner of the border square.
    const int off = (f.total_width() - f.width_at_border()) / 2;
    const int n = static_cast<int>(FamilyData::raw(f)->nbits);
    for (int i = 0; i < n; ++i) {
        const int x = static_cast<std::int32_t>(FamilyData::raw(f)->bit_x[i]) + off;
        const int y = static_cast<std::int32_t>(FamilyData::raw(f)->bit_y[i]) + off;
        const bool abit = (FamilyData::raw(f)->codes[spec.a] >> (n - 1 - i)) & 1;
        const bool bbit = (FamilyData::raw(f)->codes[spec.b] >> (n - 1 - i)) & 1;
        EXPECT_EQ((g.at(x, y) & kBitA) != 0, abit) << "a* data bit " << i;
        EXPECT_EQ((g.at(w - 1 - x, w - 1 - y) & kBitB) != 0, bbit) << "b* data bit " << i;
    }
}

}  // namespace

TEST(Compose, Tag36h11SameCodeAndPaired) {
    expect_matches_libapriltag("tag36h11", {12, 12});
    expect_matches_libapriltag("tag36h11", {12, 40});
    expect_matches_libapriltag("tag36h11", {586, 0});
}

TEST(Compose, Tag16h5) { expect_matches_libapriltag("tag16h5", {3, 29}); }

TEST(Compose, ReversedBorderStandard41h12) {
    ASSERT_TRUE(Family::get("tagStandard41h12").reversed_border());
    expect_matches_libapriltag("tagStandard41h12", {0, 2114});
    expect_matches_libapriltag("tagStandard41h12", {77, 77});
}

TEST(Compose, CircleFamily) { expect_matches_libapriltag("tagCircle21h7", {5, 11}); }

TEST(Compose, Tag36h11QuietZoneAndBorderColours) {
    const CellGrid g = compose(ChromaFamily::get("tag36h11"), {12, 40});
    for (int i = 0; i < 10; ++i) {
        // White quiet zone on both codes: high a* and high b*.
        EXPECT_EQ(g.at(i, 0), kBitA | kBitB);
        EXPECT_EQ(g.at(0, i), kBitA | kBitB);
        EXPECT_EQ(g.at(i, 9), kBitA | kBitB);
        EXPECT_EQ(g.at(9, i), kBitA | kBitB);
    }
    for (int i = 1; i < 9; ++i) {
        // Black border on both: low a*, low b*.
        EXPECT_EQ(g.at(i, 1), 0);
        EXPECT_EQ(g.at(1, i), 0);
        EXPECT_EQ(g.at(i, 8), 0);
        EXPECT_EQ(g.at(8, i), 0);
    }
}

TEST(Compose, SameCodeIsNotSymmetricUnderHalfTurn) {
    // If it were, the b* rotation check could not tell the axes apart.
    const CellGrid g = compose(ChromaFamily::get("tag36h11"), {12, 12});
    int differ = 0;
    for (std::uint8_t c : g.cells) differ += ((c & kBitA) != 0) != ((c & kBitB) != 0);
    EXPECT_GT(differ, 0);
}
