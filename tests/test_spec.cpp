#include <gtest/gtest.h>

#include "chromatag/tag.hpp"

using namespace chromatag;

namespace {
const ChromaFamily& f36() { return ChromaFamily::get("tag36h11"); }
}

TEST(TagSpecs, SingleIdsPutOneCodeOnBothAxes) {
    EXPECT_EQ(parse_tag_specs("12,40", f36()), (std::vector<TagSpec>{{12, 12}, {40, 40}}));
}

TEST(TagSpecs, PairsRangesAndSpaces) {
    EXPECT_EQ(parse_tag_specs(" 5:9 , 100-102,0", f36()),
              (std::vector<TagSpec>{{5, 9}, {100, 100}, {101, 101}, {102, 102}, {0, 0}}));
    EXPECT_EQ(parse_tag_specs("7-7", f36()), (std::vector<TagSpec>{{7, 7}}));
}

TEST(TagSpecs, AllIsTheWholeFamily) {
    const auto specs = parse_tag_specs("all", f36());
    ASSERT_EQ(specs.size(), 587u);
    EXPECT_EQ(specs.front(), (TagSpec{0, 0}));
    EXPECT_EQ(specs.back(), (TagSpec{586, 586}));
    EXPECT_EQ(parse_tag_specs("all", ChromaFamily::get("tag16h5")).size(), 30u);
}

TEST(TagSpecs, ToStringRoundTrips) {
    EXPECT_EQ(to_string({12, 12}), "12");
    EXPECT_EQ(to_string({12, 40}), "12:40");
}

TEST(TagSpecs, BadItemsNameTheItemAndTheRange) {
    for (const char* bad : {"12,abc", "587", "5-3", "1:", ":4", "", ",", "1,,2", "-1", "1.5", "3:600", "99999999999999999999",
                            "1-2-3", "12x"}) {
        try {
            parse_tag_specs(bad, f36());
            ADD_FAILURE() << "accepted '" << bad << "'";
        } catch (const SpecError& e) {
            const std::string what = e.what();
            EXPECT_NE(what.find("N, A:B, N-M or all"), std::string::npos) << what;
            if (std::string(bad).find_first_not_of(", ") != std::string::npos) {
                EXPECT_NE(what.find("0-586"), std::string::npos) << what;
            }
        }
    }
}

TEST(TagSpecs, OutOfRangeMessageQuotesTheItem) {
    try {
        parse_tag_specs("1,2:600", f36());
        FAIL();
    } catch (const SpecError& e) {
        EXPECT_NE(std::string(e.what()).find("'2:600'"), std::string::npos) << e.what();
    }
}
