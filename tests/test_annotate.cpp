// The annotated pictures: written whole into their folder, and a folder or
// picture that cannot be written is an error of the run, never a verdict
// on the sheet's tags.
#include <gtest/gtest.h>

#include <sys/stat.h>

#include <cmath>
#include <fstream>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "chromatag/io.hpp"
#include "chromatag/render.hpp"
#include "chromatag/units.hpp"
#include "chromatag/verify.hpp"
#include "temp_dir.hpp"

using namespace chromatag;

namespace {

// A one-page PNG sheet of tags 12 and 40 in `dir`.
std::filesystem::path png_sheet(const TempDir& dir) {
    const ChromaFamily& f = ChromaFamily::get("tag36h11");
    OutputOptions o;
    o.dir = dir / "sheet";
    o.formats = {Format::png};
    o.dpi = 150;
    return write_sheet(layout_sheet(f, parse_tag_specs("12,40", f), choose_palette(Profile::srgb()), {}), o).front();
}

// The picture annotate writes for page 1 of `file`: its whole path as one name.
std::filesystem::path picture_of(const std::filesystem::path& folder, const std::filesystem::path& file) {
    std::string name = std::filesystem::absolute(file).lexically_normal().relative_path().string();
    for (char& c : name)
        if (c == '/') c = '_';
    return folder / (name + "-p1.png");
}

VerifyOptions annotating(const std::filesystem::path& folder) {
    VerifyOptions o;
    o.annotate = folder;
    return o;
}

}  // namespace

TEST(Annotate, WritesEachPageIntoTheFolder) {
    TempDir dir;
    const auto sheet = png_sheet(dir);
    const auto results = verify_files({sheet}, annotating(dir / "ann" / "new"));
    ASSERT_EQ(results.size(), 1u);
    EXPECT_TRUE(results[0].ok());
    // The page at the resolution it was checked at, each tag outlined in
    // green through its four corners (where the manifest puts them), the
    // first of them marked by a blue dot.
    const cv::Mat picture = cv::imread(picture_of(dir / "ann" / "new", sheet).string(), cv::IMREAD_COLOR);
    ASSERT_FALSE(picture.empty());
    const double ppm = results[0].dpi / kMmPerInch;
    EXPECT_EQ(picture.cols, static_cast<int>(std::lround(210 * ppm)));
    EXPECT_EQ(picture.rows, static_cast<int>(std::lround(297 * ppm)));
    ASSERT_EQ(results[0].tags.size(), 2u);
    for (const TagResult& t : results[0].tags) {
        const double half = t.expected.size_mm / 2;
        for (const auto& [sx, sy] : {std::pair{-1, -1}, {1, -1}, {1, 1}, {-1, 1}}) {
            const cv::Point corner(static_cast<int>(std::lround((t.expected.centre_x_mm + sx * half) * ppm)),
                                   static_cast<int>(std::lround((t.expected.centre_y_mm + sy * half) * ppm)));
            const cv::Mat around = picture(cv::Rect(corner - cv::Point(3, 3), cv::Size(7, 7)));
            cv::Mat green, blue;
            cv::inRange(around, cv::Scalar(0, 130, 0), cv::Scalar(60, 190, 60), green);
            cv::inRange(around, cv::Scalar(200, 0, 0), cv::Scalar(255, 60, 60), blue);
            EXPECT_GT(cv::countNonZero(green) + cv::countNonZero(blue), 0) << "no outline at tag " << to_string(t.expected.spec) << "'s corner " << corner;
        }
    }
    // And nowhere else far from a tag: the outline is the detections'.
    cv::Mat green;
    cv::inRange(picture, cv::Scalar(0, 130, 0), cv::Scalar(60, 190, 60), green);
    for (const TagResult& t : results[0].tags) {
        const double reach = (t.expected.size_mm / 2 + 2) * ppm;
        green(cv::Rect(cv::Point(static_cast<int>(t.expected.centre_x_mm * ppm - reach), static_cast<int>(t.expected.centre_y_mm * ppm - reach)),
                       cv::Size(static_cast<int>(2 * reach), static_cast<int>(2 * reach)))).setTo(0);
    }
    EXPECT_EQ(cv::countNonZero(green), 0);
    // A picture of an earlier run is replaced, without a temporary left.
    verify_files({sheet}, annotating(dir / "ann" / "new"));
    std::size_t entries = 0;
    for ([[maybe_unused]] const auto& e : std::filesystem::directory_iterator(dir / "ann" / "new")) ++entries;
    EXPECT_EQ(entries, 1u);
}

// Under a regular file no folder can be made, for root too.
TEST(Annotate, AFolderThatCannotBeMadeIsRefusedBeforeAnyWork) {
    TempDir dir;
    const auto sheet = png_sheet(dir);
    std::ofstream(dir / "plain") << "a file";
    std::size_t reported = 0;
    try {
        verify_files({sheet}, annotating(dir / "plain" / "sub"), [&](std::size_t, const FileResult&) { ++reported; });
        FAIL() << "no OutputError";
    } catch (const OutputError& e) {
        EXPECT_NE(std::string(e.what()).find((dir / "plain" / "sub").string()), std::string::npos) << e.what();
    }
    EXPECT_EQ(reported, 0u) << "a file was verified before the folder was checked";
}

// A picture that cannot be written mid-run (here a FIFO stands at its
// path) throws, rather than failing the file.
TEST(Annotate, APictureThatCannotBeWrittenIsAnOutputError) {
    TempDir dir;
    const auto sheet = png_sheet(dir);
    std::filesystem::create_directory(dir / "ann");
    const auto picture = picture_of(dir / "ann", sheet);
    ASSERT_EQ(::mkfifo(picture.c_str(), 0600), 0);
    try {
        verify_file(sheet, annotating(dir / "ann"));
        FAIL() << "no OutputError";
    } catch (const OutputError& e) {
        EXPECT_EQ(e.reason(), OutputError::Reason::not_regular);
        EXPECT_NE(std::string(e.what()).find(picture.string()), std::string::npos) << e.what();
    }
    EXPECT_TRUE(std::filesystem::is_fifo(picture));
}
