// The annotated pictures: written whole into their folder, and a folder or
// picture that cannot be written is an error of the run, never a verdict
// on the sheet's tags.
#include <gtest/gtest.h>

#include <sys/stat.h>

#include <fstream>

#include "chromatag/io.hpp"
#include "chromatag/render.hpp"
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
    EXPECT_GT(std::filesystem::file_size(picture_of(dir / "ann" / "new", sheet)), 1000u);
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
