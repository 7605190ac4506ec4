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

namespace {
// The message of the SpecError that parsing `ids` throws for a duplicate.
std::string duplicate_message(const char* ids) {
    try {
        parse_tag_specs(ids, f36());
    } catch (const SpecError& e) {
        EXPECT_EQ(e.reason(), SpecError::Reason::duplicate) << e.what();
        return e.what();
    }
    ADD_FAILURE() << "accepted '" << ids << "'";
    return {};
}
}  // namespace

TEST(TagSpecs, ADuplicateIsRefusedNamingItAndItsItems) {
    EXPECT_EQ(duplicate_message("12,12"), "id 12 is listed twice");
    EXPECT_EQ(duplicate_message("0-5,3"), "id 3 is listed twice (in '0-5' and in '3')");
    EXPECT_EQ(duplicate_message("all,all"), "id 0 is listed twice (in 'all' and in 'all')");
    EXPECT_EQ(duplicate_message("1, 5:9 ,2,5:9"), "tag 5:9 is listed twice");
    // An id alone is the same code on both axes: N is N:N.
    EXPECT_EQ(duplicate_message("12:12,12"), "id 12 is listed twice (in '12:12' and in '12')");
    EXPECT_EQ(duplicate_message("7,3-9"), "id 7 is listed twice (in '7' and in '3-9')");
}

TEST(TagSpecs, PairsWithTheirCodesSwappedAreDifferentTags) {
    EXPECT_EQ(parse_tag_specs("5:9,9:5,5,9", f36()), (std::vector<TagSpec>{{5, 9}, {9, 5}, {5, 5}, {9, 9}}));
}

TEST(TagSpecs, CopiesWhenAllowedAreKeptAsListed) {
    EXPECT_EQ(parse_tag_specs("12,5:9,12:12,5:9", f36(), Copies::allow),
              (std::vector<TagSpec>{{12, 12}, {5, 9}, {12, 12}, {5, 9}}));
    EXPECT_EQ(parse_tag_specs("0-5,3", f36(), Copies::allow).size(), 7u);
    EXPECT_EQ(parse_tag_specs("all,all", f36(), Copies::allow).size(), 2 * 587u);
}

TEST(TagSpecs, CheckUniqueNamesTheFirstTagListedTwice) {
    EXPECT_NO_THROW(check_unique({{1, 1}, {1, 2}, {2, 1}}));
    EXPECT_NO_THROW(check_unique({}));
    try {
        check_unique({{4, 4}, {1, 2}, {3, 3}, {1, 2}, {4, 4}});
        FAIL();
    } catch (const SpecError& e) {
        EXPECT_EQ(e.reason(), SpecError::Reason::duplicate);
        EXPECT_EQ(std::string(e.what()), "tag 1:2 is listed twice");
    }
}

TEST(TagSpecs, BadItemsAreNotDuplicates) {
    try {
        parse_tag_specs("12,abc", f36());
        FAIL();
    } catch (const SpecError& e) {
        EXPECT_EQ(e.reason(), SpecError::Reason::other);
    }
}
