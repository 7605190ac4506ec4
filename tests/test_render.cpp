// The three writers: same model, exact geometry, self-describing, deterministic.
#include <gtest/gtest.h>

#include <lcms2.h>
#include <png.h>

#include <fstream>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>

#include "chromatag/io.hpp"
#include "chromatag/tool_support.hpp"
#include "chromatag/manifest.hpp"
#include "chromatag/render.hpp"
#include "chromatag/verify.hpp"
#include "colour/surface.hpp"
#include "temp_dir.hpp"
#include "throws.hpp"
#include "verify/png_manifest.hpp"

using namespace chromatag;

namespace {

const Palette& palette() {
    static const Palette p = choose_palette(Profile::srgb(), 256);  // 8-bit exact values
    return p;
}

Sheet sheet_of(const char* ids, double size_mm = 30) {
    const ChromaFamily& f = ChromaFamily::get("tag36h11");
    SheetOptions o;
    o.tag_size_mm = size_mm;
    return layout_sheet(f, parse_tag_specs(ids, f), palette(), o);
}

std::string text(const std::vector<std::uint8_t>& b) { return {b.begin(), b.end()}; }

}  // namespace

TEST(Render, SameInputSameBytes) {
    const Sheet s = sheet_of("12,40");
    EXPECT_EQ(render_pdf(s), render_pdf(s));
    EXPECT_EQ(render_svg(s, 0), render_svg(s, 0));
    EXPECT_EQ(render_png(s, 0, 150), render_png(s, 0, 150));
}

TEST(Render, PngRecordsResolutionProfileAndManifest) {
    TempDir dir;
    const Sheet s = sheet_of("12,5:9");
    const auto bytes = render_png(s, 0, 300);
    const auto path = dir / "s.png";
    std::ofstream(path, std::ios::binary).write(reinterpret_cast<const char*>(bytes.data()), static_cast<std::streamsize>(bytes.size()));

    std::FILE* f = std::fopen(path.c_str(), "rb");
    png_structp png = png_create_read_struct(PNG_LIBPNG_VER_STRING, nullptr, nullptr, nullptr);
    png_infop info = png_create_info_struct(png);
    png_init_io(png, f);
    png_read_info(png, info);
    png_uint_32 xres = 0, yres = 0;
    int unit = 0;
    ASSERT_TRUE(png_get_pHYs(png, info, &xres, &yres, &unit));
    EXPECT_EQ(unit, PNG_RESOLUTION_METER);
    EXPECT_EQ(xres, 11811u);  // 300 dpi
    EXPECT_EQ(yres, 11811u);
    png_charp name = nullptr;
    int compression = 0;
    png_bytep profile = nullptr;
    png_uint_32 profile_len = 0;
    EXPECT_TRUE(png_get_iCCP(png, info, &name, &compression, &profile, &profile_len));
    // The profile's own bytes, which Little CMS reads as an RGB display profile.
    const std::vector<std::uint8_t> want = s.palette.profile.icc();
    EXPECT_EQ(std::vector<std::uint8_t>(profile, profile + profile_len), want);
    cmsHPROFILE read = cmsOpenProfileFromMem(profile, profile_len);
    ASSERT_NE(read, nullptr);
    EXPECT_EQ(cmsGetColorSpace(read), cmsSigRgbData);
    EXPECT_EQ(cmsGetDeviceClass(read), cmsSigDisplayClass);
    cmsCloseProfile(read);
    EXPECT_EQ(png_get_image_width(png, info), 2480u);  // 210 mm at 300 dpi
    EXPECT_EQ(png_get_image_height(png, info), 3508u);
    png_destroy_read_struct(&png, &info, nullptr);
    std::fclose(f);

    const verify::PageManifest m = verify::read_png_manifest(path);
    EXPECT_EQ(m.family, "tag36h11");
    EXPECT_DOUBLE_EQ(m.tag_size_mm, 30);
    EXPECT_EQ(m.tags, (std::vector<TagSpec>{{12, 12}, {5, 9}}));
}

TEST(Render, PngCellsAreWholePixelsAtTheirPlace) {
    const Sheet s = sheet_of("12");
    const auto bytes = render_png(s, 0, 254);  // 10 px a mm; a 3.75 mm cell is 37.5 -> 38 px
    const cv::Mat img = cv::imdecode(bytes, cv::IMREAD_COLOR);
    const PlacedTag& t = s.pages[0].tags[0];
    const int cell = 38;
    // The grid stays centred where the layout put it, on whole pixels.
    const int x0 = static_cast<int>(std::lround(t.centre_x_mm() * 10 - cell * 5));
    const int y0 = static_cast<int>(std::lround(t.centre_y_mm() * 10 - cell * 5));
    // Every pixel of every cell has its swatch's colour: crisp, no blending.
    for (int cy = 0; cy < 10; ++cy)
        for (int cx = 0; cx < 10; ++cx) {
            const auto& d = s.palette.swatches[t.cells.at(cx, cy)].device;
            const cv::Vec3b want(cv::saturate_cast<uchar>(d[2] * 255), cv::saturate_cast<uchar>(d[1] * 255),
                                 cv::saturate_cast<uchar>(d[0] * 255));
            for (int y = 0; y < cell; y += 7)
                for (int x = 0; x < cell; x += 7)
                    ASSERT_EQ(img.at<cv::Vec3b>(y0 + cy * cell + y, x0 + cx * cell + x), want) << cx << "," << cy;
        }
    // And the paper just outside the grid is white.
    EXPECT_EQ(img.at<cv::Vec3b>(y0 - 1, x0 - 1), cv::Vec3b(255, 255, 255));
    EXPECT_EQ(img.at<cv::Vec3b>(y0 + 10 * cell, x0 + 10 * cell), cv::Vec3b(255, 255, 255));
}

TEST(Render, SvgInMillimetresWithMergedPathsAndManifest) {
    const std::string svg = text(render_svg(sheet_of("12,40"), 0));
    EXPECT_NE(svg.find("width=\"210mm\""), std::string::npos) << svg.substr(0, 400);
    EXPECT_NE(svg.find("height=\"297mm\""), std::string::npos);
    const std::string open = std::string("<metadata id=\"") + kManifestKey + "\">";
    const auto meta = svg.find(open);
    ASSERT_NE(meta, std::string::npos);
    const auto end = svg.find("</metadata>", meta);
    std::string json = svg.substr(meta + open.size(), end - meta - open.size());
    for (std::size_t p; (p = json.find("&amp;")) != std::string::npos;) json.replace(p, 5, "&");
    const auto m = nlohmann::json::parse(json);
    EXPECT_EQ(m["pages"][0]["tags"].size(), 2u);
    // Cells of one colour merged: a handful of paths per tag, not one per cell.
    std::size_t paths = 0;
    for (std::size_t p = svg.find("<path"); p != std::string::npos; p = svg.find("<path", p + 1)) ++paths;
    EXPECT_LT(paths, 2u * 4 + 100);  // 4 fills a tag, plus label glyphs
}

TEST(WriteSheet, WritesEveryFormatAndRefusesToClobber) {
    TempDir dir;
    OutputOptions o;
    o.dir = dir / "out";
    o.dpi = 100;
    const Sheet s = sheet_of("12,40");
    const auto written = write_sheet(s, o);
    ASSERT_EQ(written.size(), 3u);
    for (const char* name : {"sheet.pdf", "sheet.svg", "sheet.png"}) EXPECT_TRUE(std::filesystem::exists(o.dir / name));
    const auto before = std::filesystem::file_size(o.dir / "sheet.png");
    o.dpi = 150;  // would differ if it were written
    EXPECT_TRUE(throws<OutputError>([&] { write_sheet(s, o); }, (o.dir / "sheet.pdf").string() + " already exists"));
    EXPECT_EQ(std::filesystem::file_size(o.dir / "sheet.png"), before);
    // No temporary files left behind.
    EXPECT_EQ(std::distance(std::filesystem::directory_iterator(o.dir), std::filesystem::directory_iterator()), 3);
    o.force = true;
    write_sheet(s, o);
    EXPECT_NE(std::filesystem::file_size(o.dir / "sheet.png"), before);
}

TEST(WriteSheet, MultiPageSheetsNumberTheirPages) {
    TempDir dir;
    OutputOptions o;
    o.dir = dir.path();
    o.dpi = 50;
    o.formats = {Format::svg, Format::png};
    const Sheet s = sheet_of("0-40");
    ASSERT_GT(s.pages.size(), 1u);
    const auto written = write_sheet(s, o);
    EXPECT_EQ(written.size(), 2 * s.pages.size());
    EXPECT_TRUE(std::filesystem::exists(dir / ("sheet-p" + std::to_string(s.pages.size()) + ".png")));
    EXPECT_FALSE(std::filesystem::exists(dir / "sheet.png"));
    EXPECT_EQ(verify::read_png_manifest(dir / "sheet-p2.png").tags.size(), s.pages[1].tags.size());
}

TEST(AtomicFileSet, NothingAppearsUnlessCommitted) {
    TempDir dir;
    {
        AtomicFileSet files(false);
        files.add(dir / "a.txt", std::string("one"));
        files.add(dir / "b.txt", std::string("two"));
        EXPECT_FALSE(std::filesystem::exists(dir / "a.txt"));
    }  // abandoned: e.g. a later render threw
    EXPECT_TRUE(std::filesystem::is_empty(dir.path()));
    AtomicFileSet files(false);
    files.add(dir / "a.txt", std::string("one"));
    EXPECT_TRUE(throws<OutputError>([&] { files.add(dir / "a.txt", std::string("again")); },
                                    "two outputs would be written to " + (dir / "a.txt").string()));
    EXPECT_EQ(files.commit().size(), 1u);
    EXPECT_TRUE(std::filesystem::exists(dir / "a.txt"));
}

TEST(AtomicFileSet, UnwritableFolderIsAnOutputError) {
    EXPECT_TRUE(throws<OutputError>([&] { ensure_directory("/proc/chromatag-no-such-dir"); },
                                    "cannot create output folder /proc/chromatag-no-such-dir"));
}

TEST(OutputName, APlainFileNameOnly) {
    EXPECT_NO_THROW(check_output_name("sheet"));
    EXPECT_NO_THROW(check_output_name("example-12-40.v2"));
    for (const char* bad : {"", "a/b", "/abs", ".hidden", "../x", "x/"}) {
        try {
            check_output_name(bad);
            ADD_FAILURE() << "accepted '" << bad << "'";
        } catch (const std::invalid_argument& e) {
            EXPECT_NE(std::string(e.what()).find("'" + std::string(bad) + "'"), std::string::npos) << e.what();
        }
    }
}

// Longer than page numbers and extensions leave room for in a file name:
// refused with the limit, not left to the file system's own error.
TEST(OutputName, ShortEnoughForItsFiles) {
    EXPECT_NO_THROW(check_output_name(std::string(kMaxOutputName, 'n')));
    try {
        check_output_name(std::string(300, 'n'));
        ADD_FAILURE() << "accepted a 300-byte name";
    } catch (const std::invalid_argument& e) {
        EXPECT_NE(std::string(e.what()).find("300 bytes"), std::string::npos) << e.what();
    }
}

TEST(WriteSheet, RefusesAnEmptyFolder) {
    OutputOptions o;
    o.dir = "";
    EXPECT_TRUE(throws<std::invalid_argument>([&] { check_output_folder(o.dir); }, "no output folder given"));
    EXPECT_TRUE(throws<std::invalid_argument>([&] { write_sheet(sheet_of("12"), o); }, "no output folder given"));
}

TEST(WriteSheet, RefusesABadNameBeforeWritingAnything) {
    TempDir dir;
    OutputOptions o;
    o.dir = dir / "out";
    o.basename = "a/b";
    EXPECT_TRUE(throws<std::invalid_argument>([&] { write_sheet(sheet_of("12"), o); }, "bad output name 'a/b'"));
    EXPECT_FALSE(std::filesystem::exists(o.dir));
}

TEST(WriteSheet, AnExistingFileIsReportedWithItsReason) {
    TempDir dir;
    OutputOptions o;
    o.dir = dir.path();
    o.formats = {Format::svg};
    const Sheet s = sheet_of("12");
    write_sheet(s, o);
    try {
        write_sheet(s, o);
        FAIL();
    } catch (const OutputError& e) {
        EXPECT_EQ(e.reason(), OutputError::Reason::exists);
        const std::string m = e.what();
        EXPECT_NE(m.find("sheet.svg already exists"), std::string::npos) << m;
        EXPECT_EQ(m.find("--"), std::string::npos) << "names a flag: " << m;
    }
}

TEST(WriteSheet, CellsUnderTwoDotsAreALayoutError) {
    TempDir dir;
    OutputOptions o;
    o.dir = dir.path();
    o.dpi = 100;  // 0.5 mm cells: 1.97 dots
    try {
        write_sheet(sheet_of("12", 4), o);
        FAIL();
    } catch (const LayoutError& e) {
        EXPECT_EQ(e.reason(), LayoutError::Reason::cells_too_small);
        EXPECT_EQ(std::string(e.what()).find("--"), std::string::npos) << "names a flag: " << e.what();
    }
    EXPECT_TRUE(std::filesystem::is_empty(dir.path()));
}

TEST(Render, APageOfTooManyPixelsIsALayoutError) {
    const ChromaFamily& f = ChromaFamily::get("tag36h11");
    SheetOptions so;
    so.paper = paper_by_name("2000x2000mm");  // 47244 px a side at 600 dpi: over 2e9 in all
    const Sheet s = layout_sheet(f, parse_tag_specs("12", f), palette(), so);
    try {
        render_png(s, 0, 600);
        FAIL();
    } catch (const LayoutError& e) {
        EXPECT_EQ(e.reason(), LayoutError::Reason::page_too_large);
        EXPECT_EQ(std::string(e.what()).find("--"), std::string::npos) << "names a flag: " << e.what();
    }
}
