#include <gtest/gtest.h>

#include "chromatag/sheet.hpp"
#include "chromatag/units.hpp"
#include "throws.hpp"

using namespace chromatag;

TEST(Units, LengthsInEveryUnit) {
    EXPECT_DOUBLE_EQ(parse_length_mm("3cm"), 30);
    EXPECT_DOUBLE_EQ(parse_length_mm("30mm"), 30);
    EXPECT_DOUBLE_EQ(parse_length_mm(" 30 mm "), 30);
    EXPECT_DOUBLE_EQ(parse_length_mm("1in"), 25.4);
    EXPECT_DOUBLE_EQ(parse_length_mm("72pt"), 25.4);
    EXPECT_DOUBLE_EQ(parse_length_mm("1.5cm"), 15);
}

TEST(Units, BadLengthsSayWhatIsWrong) {
    const std::pair<const char*, const char*> cases[] = {
        {"0cm", "positive"}, {"-3cm", "positive"}, {"3", "no unit"}, {"3furlongs", "unknown unit"},
        {"abc", "unparsable"}, {"", "unparsable"}, {"nanmm", "unparsable"}, {"infcm", "unparsable"}};
    for (const auto& [text, why] : cases) {
        try {
            parse_length_mm(text);
            ADD_FAILURE() << "accepted '" << text << "'";
        } catch (const UnitError& e) {
            EXPECT_NE(std::string(e.what()).find(why), std::string::npos) << e.what();
            EXPECT_NE(std::string(e.what()).find("'" + std::string(text)), std::string::npos) << e.what();
        }
    }
}

TEST(Paper, NamedAndCustom) {
    EXPECT_DOUBLE_EQ(paper_by_name("A4").width_mm, 210);
    EXPECT_DOUBLE_EQ(paper_by_name("a4").height_mm, 297);
    EXPECT_DOUBLE_EQ(paper_by_name("Letter").width_mm, 215.9);
    const Paper p = paper_by_name("100x150mm");
    EXPECT_DOUBLE_EQ(p.width_mm, 100);
    EXPECT_DOUBLE_EQ(p.height_mm, 150);
    EXPECT_DOUBLE_EQ(paper_by_name("4inx6in").height_mm, 6 * 25.4);
    EXPECT_TRUE(throws<std::invalid_argument>([&] { paper_by_name("A7"); }, "unknown paper 'A7'"));
    EXPECT_TRUE(throws<std::invalid_argument>([&] { paper_by_name("100x"); }, "bad paper size '100x'"));
}
