// Where the data is found: the environment first, then the install, then
// the source tree (the install itself: tests/consumer_test.sh).
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <optional>
#include <string>

#include "chromatag/chroma_family.hpp"
#include "io/data_dir.hpp"
#include "throws.hpp"

namespace fs = std::filesystem;
using namespace chromatag;

namespace {

// The three variables unset for a test, and restored after.
class DataDirTest : public ::testing::Test {
protected:
    static constexpr const char* kVars[] = {"CHROMATAG_FAMILIES", "CHROMATAG_PROFILES", "CHROMATAG_DATA"};
    void SetUp() override {
        for (std::size_t i = 0; i < 3; ++i) {
            if (const char* v = std::getenv(kVars[i])) saved_[i] = v;
            unsetenv(kVars[i]);
        }
        tmp_ = fs::temp_directory_path() / ("chromatag-data-" + std::to_string(getpid()) + "-" +
                                            ::testing::UnitTest::GetInstance()->current_test_info()->name());
        fs::remove_all(tmp_);
        fs::create_directories(tmp_);
    }
    void TearDown() override {
        for (std::size_t i = 0; i < 3; ++i) {
            if (saved_[i]) setenv(kVars[i], saved_[i]->c_str(), 1);
            else unsetenv(kVars[i]);
        }
        std::error_code ec;
        fs::remove_all(tmp_, ec);
    }
    fs::path tmp_;
    std::optional<std::string> saved_[3];
};

TEST_F(DataDirTest, BuildTreeRunUsesTheSourceTree) {
    // The test program is not installed: no share/chromatag beside it.
    const DataDir d = data_dir("families");
    EXPECT_TRUE(fs::exists(d.dir / "tag36h11.json")) << d.dir;
    EXPECT_EQ(d.dir.filename(), "families");
    EXPECT_GE(d.searched.size(), 2u);  // the install's place first, then the source tree
    EXPECT_NE(describe_search(d).find(d.dir.string()), std::string::npos) << describe_search(d);
}

TEST_F(DataDirTest, OwnVariableWinsEvenWhenMissing) {
    setenv("CHROMATAG_DATA", tmp_.c_str(), 1);
    setenv("CHROMATAG_PROFILES", (tmp_ / "nowhere").c_str(), 1);
    const DataDir d = data_dir("profiles");
    EXPECT_EQ(d.dir, tmp_ / "nowhere");
    ASSERT_EQ(d.searched.size(), 1u);
    EXPECT_NE(d.searched[0].find("$CHROMATAG_PROFILES"), std::string::npos);
}

TEST_F(DataDirTest, DataVariableUsedWhenItHoldsTheKind) {
    fs::create_directories(tmp_ / "families");
    setenv("CHROMATAG_DATA", tmp_.c_str(), 1);
    EXPECT_EQ(data_dir("families").dir, tmp_ / "families");
    // No profiles/ there: the search goes on to the source tree's.
    const DataDir p = data_dir("profiles");
    EXPECT_NE(p.dir, tmp_ / "profiles");
    EXPECT_TRUE(fs::exists(p.dir / "srgb.json")) << p.dir;
    EXPECT_NE(p.searched.front().find(tmp_.string()), std::string::npos);
}

TEST_F(DataDirTest, UnknownFamilyNamesWhereItLooked) {
    fs::create_directories(tmp_ / "families");
    setenv("CHROMATAG_DATA", tmp_.c_str(), 1);
    try {
        ChromaFamily::get("tag36h11-not-here");
        FAIL() << "an unknown family was accepted";
    } catch (const std::invalid_argument& e) {
        const std::string msg = e.what();
        EXPECT_NE(msg.find("unknown family 'tag36h11-not-here'"), std::string::npos) << msg;
        EXPECT_NE(msg.find("$CHROMATAG_DATA/families (" + (tmp_ / "families").string() + ")"), std::string::npos) << msg;
    }
}

TEST_F(DataDirTest, UnknownKindIsAnError) {
    EXPECT_TRUE(throws<std::invalid_argument>([] { data_dir("fonts"); }, "unknown kind of data 'fonts'"));
}

}  // namespace
