// The verifier as a proof: what decoding alone lets through must fail. A
// repainted cell that libapriltag reads through, one tag in wrong colours,
// a page of another size, a manifest claiming a page too large to render,
// a page with nothing on it, and a run with a page missing or doubled.
#include <gtest/gtest.h>

#include "file_edits.hpp"  // first: it sets up qpdf's headers

#include <nlohmann/json.hpp>
#include <qpdf/QPDFPageDocumentHelper.hh>
#include <qpdf/QPDFPageObjectHelper.hh>

#include "chromatag/units.hpp"
#include "verify/png_manifest.hpp"

using namespace chromatag;
using namespace chromatag::test;

namespace {

Sheet sheet_at(const char* ids, double size_mm) {
    const ChromaFamily& f = ChromaFamily::get("tag36h11");
    SheetOptions o;
    o.tag_size_mm = size_mm;
    return layout_sheet(f, parse_tag_specs(ids, f), palette(), o);
}

// The pixel box of cell (x, y) of a tag in a PNG of `ppm` pixels a mm.
cv::Rect cell_box(const ManifestTag& t, int x, int y, double ppm) {
    const ChromaFamily& f = ChromaFamily::get("tag36h11");
    const double cell = t.size_mm / f.width_at_border();
    const double x0 = t.centre_x_mm - cell * f.total_width() / 2, y0 = t.centre_y_mm - cell * f.total_width() / 2;
    const cv::Point a(static_cast<int>(std::lround((x0 + x * cell) * ppm)), static_cast<int>(std::lround((y0 + y * cell) * ppm)));
    const cv::Point b(static_cast<int>(std::lround((x0 + (x + 1) * cell) * ppm)), static_cast<int>(std::lround((y0 + (y + 1) * cell) * ppm)));
    return {a, b};
}

// Tags 0-3 at 2 cm as a 300 dpi PNG, read back as a third party would:
// its pixels, its manifest and its first tag.
struct FourTagPng {
    explicit FourTagPng(const TempDir& dir) {
        save(dir / "s.png", render_png(sheet_at("0-3", 20), 0, 300));
        stated = verify::png_manifest(dir / "s.png");
        first = parse_manifest(stated, "s.png").pages[0][0];
        pixels = cv::imread((dir / "s.png").string(), cv::IMREAD_COLOR);
    }
    std::string stated;
    ManifestTag first;
    cv::Mat pixels;
    double ppm = 300 / kMmPerInch;
};

std::size_t count(const std::string& text, const std::string& what) {
    std::size_t n = 0;
    for (auto at = text.find(what); at != std::string::npos; at = text.find(what, at + 1)) ++n;
    return n;
}

}  // namespace

// Row 7, column 2 of tag 0's border square, turned on both axes: grid cell
// (3, 8) past the quiet zone. libapriltag still decodes the tag.
TEST(Soundness, RepaintedBorderCellFailsInEveryFormat) {
    TempDir dir;
    Sheet s = sheet_at("0-3", 20);
    s.pages[0].tags[0].cells.at(3, 8) ^= kBitA | kBitB;
    for (const auto& path : write_all(s, dir, "cell")) {
        const FileResult r = verify_file(path, options());
        EXPECT_FALSE(r.ok()) << path;
        ASSERT_EQ(r.tags.size(), 4u);
        EXPECT_EQ(r.tags[0].found, 1) << path << ": the damage is one a decoder reads through";
        EXPECT_EQ(r.tags[0].wrong_cells, 1) << path << "\n" << problems(r);
        EXPECT_NE(problems(r).find("tag 0: 1 cell differs from its code (column 3, row 8"), std::string::npos) << problems(r);
        for (std::size_t i = 1; i < 4; ++i) EXPECT_TRUE(r.tags[i].ok()) << path << "\n" << problems(r);
    }
}

// The same in a PNG as a third party rewrites one, keeping its manifest,
// profile and resolution: the cell painted in the colour of the opposite bits.
TEST(Soundness, RepaintedCellInARewrittenPngFails) {
    TempDir dir;
    const FourTagPng png(dir);
    const CellGrid grid = compose(ChromaFamily::get("tag36h11"), png.first.spec);
    cv::Mat img = png.pixels.clone();
    // A cell of the opposite bits to copy the colour from.
    const std::uint8_t want = grid.at(3, 8) ^ (kBitA | kBitB);
    cv::Vec3b colour;
    for (int y = 0; y < grid.width; ++y)
        for (int x = 0; x < grid.width; ++x)
            if (grid.at(x, y) == want) colour = img.at<cv::Vec3b>(cell_box(png.first, x, y, png.ppm).tl() + cv::Point(3, 3));
    img(cell_box(png.first, 3, 8, png.ppm)).setTo(colour);
    write_png(dir / "r.png", img, png.stated, Profile::srgb().icc(), 300);
    const FileResult r = verify_file(dir / "r.png", options());
    EXPECT_FALSE(r.ok());
    EXPECT_EQ(r.tags[0].wrong_cells, 1) << problems(r);
    EXPECT_EQ(count(problems(r), "page 1 tag 0: 1 cell differs from its code (column 3, row 8 is a"), 1u) << problems(r);
    // Unrepainted, the same rewrite passes: the failure is the cell's.
    write_png(dir / "u.png", png.pixels, png.stated, Profile::srgb().icc(), 300);
    EXPECT_TRUE(verify_file(dir / "u.png", options()).ok());
}

// Tag 0 printed washed out (30% grey mixed in): it decodes, its cells are
// the right ones, but its colours are not the palette's. An average over
// the four tags would hide it.
TEST(Soundness, OneTagInWrongColoursFails) {
    TempDir dir;
    const FourTagPng png(dir);
    cv::Mat img = png.pixels.clone();
    cv::Mat tag = img(cell_box(png.first, 0, 0, png.ppm) | cell_box(png.first, 9, 9, png.ppm));
    cv::addWeighted(tag, 0.7, cv::Mat(tag.size(), tag.type(), cv::Scalar(128, 128, 128)), 0.3, 0, tag);
    write_png(dir / "w.png", img, png.stated, Profile::srgb().icc(), 300);
    const FileResult r = verify_file(dir / "w.png", options());
    EXPECT_FALSE(r.ok());
    EXPECT_EQ(r.tags[0].found, 1);
    EXPECT_EQ(r.tags[0].wrong_cells, 0) << problems(r);
    EXPECT_GT(count(problems(r), "page 1 tag 0: cells"), 0u) << problems(r);
    EXPECT_EQ(count(problems(r), "manifest's palette"), count(problems(r), "page 1 tag 0: cells")) << problems(r);
    for (std::size_t i = 1; i < 4; ++i) EXPECT_TRUE(r.tags[i].ok()) << problems(r);
}

// Page 2 of a three-page A4 PDF turned into US Letter: rendered at its own
// size, as a viewer shows it, some of its tags are off the page.
TEST(Soundness, PdfPageOfAnotherSizeFails) {
    TempDir dir;
    const Sheet s = sheet_at("0-59", 30);
    ASSERT_EQ(s.pages.size(), 3u);
    save(dir / "s.pdf", render_pdf(s));
    EXPECT_TRUE(verify_file(dir / "s.pdf", options()).ok());
    edit_pdf(dir / "s.pdf", [](QPDF& pdf) {
        QPDFPageObjectHelper page = QPDFPageDocumentHelper(pdf).getAllPages().at(1);
        page.getObjectHandle().replaceKey("/MediaBox", QPDFObjectHandle::newArray(QPDFObjectHandle::Rectangle(0, 0, 612, 792)));
    });
    const FileResult r = verify_file(dir / "s.pdf", options());
    EXPECT_FALSE(r.ok());
    EXPECT_NE(problems(r).find("page 2 is 215.90 x 279.40 mm but its manifest says 210.00 x 297.00 mm"), std::string::npos) << problems(r);
    int lost = 0;
    for (const TagResult& t : r.tags) {
        if (t.page != 1) {
            EXPECT_TRUE(t.ok()) << problems(r);
        }
        lost += t.page == 1 && !t.found;
    }
    EXPECT_GT(lost, 0) << problems(r);
}

// A manifest may claim any paper; the page is rendered at the size the
// file itself has, and one with no size of its own is not rendered beyond
// kMaxCheckPixels.
TEST(Soundness, ManifestPaperSizeDoesNotDecideTheRender) {
    TempDir dir;
    const Sheet s = sheet_at("0-3", 20);
    save(dir / "s.png", render_png(s, 0, 150));
    auto j = nlohmann::json::parse(verify::png_manifest(dir / "s.png"));
    j["paper"]["height_mm"] = 1e5;
    const cv::Mat img = cv::imread((dir / "s.png").string(), cv::IMREAD_COLOR);
    write_png(dir / "tall.png", img, j.dump(), Profile::srgb().icc(), 150);
    FileResult r = verify_file(dir / "tall.png", options());
    EXPECT_TRUE(r.readable()) << r.read_error;
    EXPECT_FALSE(r.ok());
    EXPECT_NE(problems(r).find("mm but its manifest says 210.00 x 100000.00 mm"), std::string::npos)
        << problems(r);
    // SVG: its own width and height decide.
    const auto svg = render_svg(s, 0);
    auto js = nlohmann::json::parse(manifest_json(s, 0, 1));
    js["paper"]["height_mm"] = 1e5;
    save(dir / "tall.svg", with_manifest(std::string(svg.begin(), svg.end()), js.dump()));
    r = verify_file(dir / "tall.svg", options());
    EXPECT_TRUE(r.readable()) << r.read_error;
    EXPECT_NE(problems(r).find("but its manifest says 210.00 x 100000.00 mm"), std::string::npos) << problems(r);
    // An SVG 100 m wide and a centimetre tall: few pixels, but a side wider than Cairo draws.
    std::string wide(svg.begin(), svg.end());
    for (const auto& [from, to] : {std::pair<std::string, std::string>{"width=\"210mm\"", "width=\"100000mm\""},
                                   {"height=\"297mm\"", "height=\"10mm\""}}) {
        const auto at = wide.find(from);
        ASSERT_NE(at, std::string::npos) << from;
        wide.replace(at, from.size(), to);
    }
    save(dir / "wide.svg", wide);
    r = verify_file(dir / "wide.svg", options());
    EXPECT_FALSE(r.readable());
    EXPECT_NE(r.read_error.find("more than the verifier renders"), std::string::npos) << r.read_error;
    // A PDF page of 100 m a side is refused before Ghostscript runs.
    save(dir / "big.pdf", render_pdf(s));
    edit_pdf(dir / "big.pdf", [](QPDF& pdf) {
        QPDFPageObjectHelper page = QPDFPageDocumentHelper(pdf).getAllPages().at(0);
        page.getObjectHandle().replaceKey("/MediaBox", QPDFObjectHandle::newArray(QPDFObjectHandle::Rectangle(0, 0, 14400, 14400)));
    });
    VerifyOptions fine = options();
    fine.dpi = 1200;
    r = verify_file(dir / "big.pdf", fine);
    EXPECT_FALSE(r.readable());
    EXPECT_NE(r.read_error.find("more than the verifier renders"), std::string::npos) << r.read_error;
    // The remedy by the option's own name (VerifyOptions::dpi), no program's flag.
    EXPECT_NE(r.read_error.find("; try a lower resolution (dpi)"), std::string::npos) << r.read_error;
    EXPECT_EQ(r.read_error.find("--"), std::string::npos) << r.read_error;
}

TEST(Soundness, APageListingNoTagsFails) {
    TempDir dir;
    const Sheet s = sheet_at("0-3", 20);
    auto j = nlohmann::json::parse(manifest_json(s, 0, 1));
    j["pages"][0]["tags"] = nlohmann::json::array();
    const auto svg = render_svg(sheet_at("0", 20), 0);
    save(dir / "empty.svg", with_manifest(std::string(svg.begin(), svg.end()), j.dump()));
    const FileResult r = verify_file(dir / "empty.svg", options());
    EXPECT_FALSE(r.ok());
    EXPECT_NE(problems(r).find("its manifest lists no tags"), std::string::npos) << problems(r);
}

// A run against its own manifest: complete, then with a page deleted, a
// page doubled, a file of another run, and a format it did not write.
TEST(Soundness, ARunIsCheckedAsASet) {
    TempDir dir;
    OutputOptions o;
    o.dir = dir / "run";
    o.dpi = 150;
    o.manifest = dir / "run.json";
    std::vector<std::filesystem::path> files = write_sheet(sheet_at("0-59", 30), o);
    std::erase(files, o.manifest);
    ASSERT_EQ(files.size(), 7u);  // one PDF, three SVG, three PNG
    const Manifest run = read_run_manifest(o.manifest);
    EXPECT_EQ(run.set.tags, "0-59");
    EXPECT_EQ(run.formats, (std::vector<std::string>{"pdf", "svg", "png"}));
    std::vector<FileResult> results = verify_files(files, options());
    SetResult set = check_set(run, results);
    EXPECT_TRUE(set.ok()) << set.problems.front();
    EXPECT_EQ(set.pages, 3u);
    EXPECT_EQ(set.tags, 60u);

    // Page 2's SVG gone, page 3's PNG twice.
    std::vector<FileResult> tampered;
    for (const FileResult& f : results)
        if (f.path.filename() != "sheet-p2.svg") tampered.push_back(f);
    for (const FileResult& f : results)
        if (f.path.filename() == "sheet-p3.png") tampered.push_back(f);
    set = check_set(run, tampered);
    EXPECT_FALSE(set.ok());
    ASSERT_EQ(set.problems.size(), 2u);
    EXPECT_EQ(set.problems[0], "page 2 of 3 is missing in svg (tags 20-39)");
    EXPECT_EQ(set.problems[1], "page 3 of 3 is in 2 png files");

    // A file of another run (other ids) and a run that wrote PNG alone.
    OutputOptions other = o;
    other.dir = dir / "other";
    other.manifest = dir / "other.json";
    other.formats = {Format::png};
    write_sheet(sheet_at("100-159", 30), other);
    tampered = results;
    tampered.push_back(verify_file(other.dir / "sheet-p1.png", options()));
    set = check_set(run, tampered);
    ASSERT_EQ(set.problems.size(), 1u);
    EXPECT_NE(set.problems[0].find("belongs to set"), std::string::npos) << set.problems[0];
    set = check_set(read_run_manifest(other.manifest), results);
    EXPECT_FALSE(set.ok());
    EXPECT_NE(set.problems[0].find("belongs to set"), std::string::npos) << set.problems[0];
}

// A file's manifest is not a run's: the error says so, and its reason lets
// a caller name its own option for a run's manifest.
TEST(Soundness, AFilesManifestIsNotARunsManifest) {
    TempDir dir;
    save(dir / "page.json", manifest_json(sheet_at("0-3", 20), 0, 1));
    try {
        read_run_manifest(dir / "page.json");
        FAIL() << "a file's manifest was read as a run's";
    } catch (const ReadError& e) {
        EXPECT_EQ(e.reason(), ReadError::Reason::not_a_run);
        EXPECT_EQ(std::string(e.what()), (dir / "page.json").string() + ": is the manifest of one file, not of a run");
    }
    save(dir / "broken.json", "{");
    try {
        read_run_manifest(dir / "broken.json");
        FAIL() << "malformed JSON was read";
    } catch (const ReadError& e) {
        EXPECT_EQ(e.reason(), ReadError::Reason::other);
    }
}

// The same sheet twice gives the same set; another id list another.
TEST(Soundness, SetIdsFollowTheRunsContent) {
    const Manifest a = manifest_of(sheet_at("0-59", 30)), b = manifest_of(sheet_at("0-59", 30));
    EXPECT_EQ(a.set.id, b.set.id);
    EXPECT_EQ(a.set.id.size(), 16u);
    EXPECT_NE(a.set.id, manifest_of(sheet_at("0-58", 30)).set.id);
    EXPECT_NE(a.set.id, manifest_of(sheet_at("0-59", 25)).set.id);
    // Every page of a file, and every file of the run, names the same set.
    const Sheet s = sheet_at("0-59", 30);
    const Manifest p2 = manifest_of(s, 1, 1);
    EXPECT_EQ(p2.set.id, a.set.id);
    EXPECT_EQ(p2.page_numbers, (std::vector<std::size_t>{2}));
    EXPECT_EQ(p2.set.pages, 3u);
}
