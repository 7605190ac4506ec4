#include <gtest/gtest.h>

#include <apriltag/apriltag.h>

#include <map>

#include "chromatag/family.hpp"
#include "tags/family_data.hpp"
#include "throws.hpp"

using chromatag::Family;

TEST(Family, EveryLibapriltagFamilyByName) {
    const std::vector<std::string> expected = {"tag16h5",       "tag25h9",        "tag36h10",
                                               "tag36h11",      "tagCircle21h7",  "tagCircle49h12",
                                               "tagCustom48h12", "tagStandard41h12", "tagStandard52h13"};
    EXPECT_EQ(Family::names(), expected);
    // Codes in each family, as libapriltag's tagXXX.c lists them.
    const std::map<std::string, std::size_t> codes = {
        {"tag16h5", 30},          {"tag25h9", 35},           {"tag36h10", 2320},          {"tag36h11", 587},
        {"tagCircle21h7", 38},    {"tagCircle49h12", 65535}, {"tagCustom48h12", 42211},   {"tagStandard41h12", 2115},
        {"tagStandard52h13", 48714}};
    for (const std::string& name : expected) {
        const Family& f = Family::get(name);
        EXPECT_EQ(f.name(), name);
        EXPECT_EQ(std::string(chromatag::FamilyData::raw(f)->name), name);  // libapriltag's own struct
        EXPECT_EQ(f.size(), codes.at(name)) << name;
        EXPECT_EQ(f.render(0).width, f.total_width());
    }
}

TEST(Family, Tag36h11Layout) {
    const Family& f = Family::get("tag36h11");
    EXPECT_EQ(f.size(), 587u);
    EXPECT_EQ(f.bits(), 36);
    EXPECT_EQ(f.hamming(), 11);
    EXPECT_EQ(f.total_width(), 10);
    EXPECT_EQ(f.width_at_border(), 8);
    EXPECT_FALSE(f.reversed_border());
    EXPECT_EQ(f.border_offset(), 1);
}

TEST(Family, ReversedBorderHasBitsOutsideTheBorder) {
    const Family& f = Family::get("tagStandard41h12");
    EXPECT_TRUE(f.reversed_border());
    int outside = 0;
    for (int i = 0; i < f.bits(); ++i)
        if (f.bit_x(i) < 0 || f.bit_y(i) < 0 || f.bit_x(i) >= f.width_at_border()) ++outside;
    EXPECT_GT(outside, 0);
}

TEST(Family, UnknownNameListsKnownFamilies) {
    try {
        Family::get("tag99h99");
        FAIL() << "unknown family accepted";
    } catch (const std::invalid_argument& e) {
        EXPECT_NE(std::string(e.what()).find("tag99h99"), std::string::npos);
        EXPECT_NE(std::string(e.what()).find("tag36h11"), std::string::npos);
    }
}

TEST(Family, CodeAndRenderRejectOutOfRangeIds) {
    const Family& f = Family::get("tag16h5");
    const std::string why = "id " + std::to_string(f.size()) + " not in tag16h5";
    EXPECT_TRUE(throws<std::out_of_range>([&] { f.code(f.size()); }, why));
    EXPECT_TRUE(throws<std::out_of_range>([&] { f.render(f.size()); }, why));
}
