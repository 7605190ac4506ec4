// The gate proves what is printed, not what it samples: tampered files a
// sampler, a renderer's blind spot or a set compared by ids alone would let
// through, each failing for its own reason.
#include <gtest/gtest.h>

#include "file_edits.hpp"  // first: it sets up qpdf's headers

#include <qpdf/QPDFPageDocumentHelper.hh>
#include <qpdf/QPDFPageObjectHelper.hh>
#include <zlib.h>

#include <nlohmann/json.hpp>

#include "chromatag/units.hpp"
#include "common/text.hpp"
#include "verify/png_manifest.hpp"

using namespace chromatag;
using namespace chromatag::test;

namespace {

const ChromaFamily& family() { return ChromaFamily::get("tag36h11"); }

Sheet sheet_at(const char* ids, double size_mm) {
    SheetOptions o;
    o.tag_size_mm = size_mm;
    return layout_sheet(family(), parse_tag_specs(ids, family()), palette(), o);
}

// Cell (x, y) of a tag, in page mm: its top-left corner and edge.
struct CellMm {
    double x, y, edge;
};
CellMm cell_mm(const ManifestTag& t, int x, int y) {
    const double cell = t.size_mm / family().width_at_border();
    const double half = cell * family().total_width() / 2;
    return {t.centre_x_mm - half + x * cell, t.centre_y_mm - half + y * cell, cell};
}

// Eight data cells of tag 36h11 (grid coordinates), each a row or column apart.
const std::vector<cv::Point> kEightCells = {{2, 3}, {3, 5}, {4, 2}, {5, 6}, {6, 4}, {7, 7}, {2, 7}, {7, 2}};

std::size_t count(const std::string& text, const std::string& what) {
    std::size_t n = 0;
    for (auto at = text.find(what); at != std::string::npos; at = text.find(what, at + 1)) ++n;
    return n;
}

// Tags 0-3 at 2 cm, a 300 dpi PNG read back as a third party would.
struct Png {
    explicit Png(const TempDir& dir) : folder(dir.path()) {
        save(dir / "s.png", render_png(sheet_at("0-3", 20), 0, 300));
        stated = verify::png_manifest(dir / "s.png");
        manifest = parse_manifest(stated, "s.png");
        pixels = cv::imread((dir / "s.png").string(), cv::IMREAD_COLOR);
        grid = compose(family(), tag().spec);
    }
    const ManifestTag& tag() const { return manifest.pages[0][0]; }
    // Pixel box of a rectangle given in mm (cells are whole pixels).
    cv::Rect box(double x, double y, double w, double h) const {
        const auto px = [&](double mm) { return static_cast<int>(std::lround(mm * ppm)); };
        return {cv::Point(px(x), px(y)), cv::Point(px(x + w), px(y + h))};
    }
    // Pixel box of cell `p` of tag 0.
    cv::Rect cell(cv::Point p) const {
        const CellMm c = cell_mm(tag(), p.x, p.y);
        return box(c.x, c.y, c.edge, c.edge);
    }
    // The colour of cells of `bits` in tag 0.
    cv::Vec3b colour(std::size_t bits) const {
        for (int y = 0; y < grid.width; ++y)
            for (int x = 0; x < grid.width; ++x)
                if (grid.at(x, y) == bits) return pixels.at<cv::Vec3b>(cell({x, y}).tl() + cv::Point(4, 4));
        throw std::logic_error("no cell of those bits");
    }
    // The file rewritten as `name` with `edit` done to a copy of its pixels
    // (manifest, profile and resolution kept), and verified.
    FileResult edited(const std::string& name, const std::function<void(cv::Mat&)>& edit) const {
        cv::Mat img = pixels.clone();
        edit(img);
        write_png(folder / name, img, stated, Profile::srgb().icc(), 300);
        return verify_file(folder / name, options());
    }
    // The same with cell `p` of tag 0 painted `bgr` whole.
    FileResult with_cell(const std::string& name, cv::Point p, const cv::Scalar& bgr) const {
        return edited(name, [&](cv::Mat& img) { img(cell(p)).setTo(bgr); });
    }
    std::filesystem::path folder;
    std::string stated;
    Manifest manifest;
    CellGrid grid;
    cv::Mat pixels;
    double ppm = 300 / kMmPerInch;
};

}  // namespace

// The outer fifth of eight cells of tag 0 repainted in the opposite bits'
// colour, their middles left alone: every one is found.
TEST(Gate, RepaintedCellRimsFailInAPng) {
    TempDir dir;
    const Png png(dir);
    const FileResult r = png.edited("rim.png", [&](cv::Mat& img) {
        for (const cv::Point& p : kEightCells) {
            const CellMm c = cell_mm(png.tag(), p.x, p.y);
            const cv::Rect middle = png.box(c.x + c.edge / 5, c.y + c.edge / 5, c.edge * 3 / 5, c.edge * 3 / 5);
            const cv::Mat keep = img(middle).clone();
            img(png.cell(p)).setTo(png.colour(png.grid.at(p.x, p.y) ^ (kBitA | kBitB)));
            keep.copyTo(img(middle));
        }
    });
    ASSERT_EQ(r.tags.size(), 4u) << problems(r);
    EXPECT_FALSE(r.ok());
    EXPECT_EQ(r.tags[0].found, 1) << "a decoder reads through rims";
    EXPECT_EQ(r.tags[0].wrong_cells, 8) << problems(r);
    EXPECT_EQ(count(problems(r), "page 1 tag 0: 8 cells differ from its code (column 4, row 2 is a"), 1u) << problems(r);
    for (std::size_t i = 1; i < 4; ++i) EXPECT_TRUE(r.tags[i].ok()) << problems(r);
}

// A whole border cell repainted but for the nine points a 3 x 3 sampler
// would read (at 0.3, 0.5 and 0.7 of its edge).
TEST(Gate, CellRepaintedAroundSamplePointsFails) {
    TempDir dir;
    const Png png(dir);
    const CellMm c = cell_mm(png.tag(), 3, 8);
    const cv::Vec3b own = png.colour(png.grid.at(3, 8)), other = png.colour(png.grid.at(3, 8) ^ (kBitA | kBitB));
    const FileResult r = png.edited("dots.png", [&](cv::Mat& img) {
        img(png.cell({3, 8})).setTo(other);
        for (const double fy : {0.3, 0.5, 0.7})
            for (const double fx : {0.3, 0.5, 0.7})
                img.at<cv::Vec3b>(static_cast<int>((c.y + fy * c.edge) * png.ppm), static_cast<int>((c.x + fx * c.edge) * png.ppm)) = own;
    });
    EXPECT_FALSE(r.ok());
    EXPECT_EQ(r.tags[0].wrong_cells, 1) << problems(r);
    EXPECT_EQ(count(problems(r), "tag 0: 1 cell differs from its code (column 3, row 8 is a"), 1u) << problems(r);
}

// The same rims drawn over an SVG, as a vector editor would add them.
TEST(Gate, RepaintedCellRimsFailInAnSvg) {
    TempDir dir;
    const Sheet s = sheet_at("0-3", 20);
    const auto bytes = render_svg(s, 0);
    std::string svg(bytes.begin(), bytes.end());
    const Manifest m = parse_manifest(manifest_json(s, 0, 1), "s.svg");
    const ManifestTag& t = m.pages[0][0];
    const CellGrid grid = compose(family(), t.spec);
    std::string rims;
    for (const cv::Point& p : kEightCells) {
        const CellMm c = cell_mm(t, p.x, p.y);
        const auto& device = m.device[grid.at(p.x, p.y) ^ (kBitA | kBitB)];
        const double i = c.edge / 5, w = c.edge;
        rims += text::format("<path style=\"fill-rule:evenodd;fill:rgb(%.0f,%.0f,%.0f)\" ", device[0] * 255, device[1] * 255, device[2] * 255) +
                text::format("d=\"M %.4f %.4f h %.4f", c.x, c.y, w) + text::format(" v %.4f h %.4f Z", w, -w) +
                text::format(" M %.4f %.4f h %.4f", c.x + i, c.y + i, w - 2 * i) + text::format(" v %.4f h %.4f Z\"/>\n", w - 2 * i, -(w - 2 * i));
    }
    svg.insert(svg.rfind("</svg>"), rims);
    save(dir / "rim.svg", svg);
    const FileResult r = verify_file(dir / "rim.svg", options());
    ASSERT_TRUE(r.readable()) << r.read_error;
    EXPECT_FALSE(r.ok());
    EXPECT_EQ(r.tags[0].found, 1);
    EXPECT_EQ(r.tags[0].wrong_cells, 8) << problems(r);
    EXPECT_EQ(count(problems(r), "page 1 tag 0: 8 cells differ from its code (column 4, row 2 is a"), 1u) << problems(r);
    for (std::size_t i = 1; i < 4; ++i) EXPECT_TRUE(r.tags[i].ok()) << problems(r);
}

// A rim of one cell tinted (a quarter grey): still nearest its own colour,
// so no cell differs from the code, but the pixels are not the palette's,
// though the tag's mean colours are.
TEST(Gate, TintedCellRimFailsOnItsPixels) {
    TempDir dir;
    const Png png(dir);
    const CellMm c = cell_mm(png.tag(), 4, 2);
    const FileResult r = png.edited("tint.png", [&](cv::Mat& img) {
        cv::Mat rim = img(png.box(c.x, c.y, c.edge, c.edge / 5));
        cv::addWeighted(rim, 0.75, cv::Mat(rim.size(), rim.type(), cv::Scalar(128, 128, 128)), 0.25, 0, rim);
    });
    EXPECT_FALSE(r.ok());
    EXPECT_EQ(r.tags[0].wrong_cells, 0) << problems(r);
    EXPECT_EQ(count(problems(r), "page 1 tag 0: cells"), 1u) << problems(r);
    EXPECT_EQ(count(problems(r), " hold a pixel at ("), 1u) << problems(r);
    for (std::size_t i = 1; i < 4; ++i) EXPECT_TRUE(r.tags[i].ok()) << problems(r);
}

namespace {

// `png` with a chunk of `type` and `data` inserted after its PLTE.
std::string with_chunk_after_plte(const std::string& png, const char* type, const std::string& data) {
    const auto be32 = [](std::uint32_t v) {
        return std::string{static_cast<char>(v >> 24), static_cast<char>(v >> 16), static_cast<char>(v >> 8), static_cast<char>(v)};
    };
    const std::size_t plte = png.find("PLTE") - 4;
    const auto length = static_cast<std::uint32_t>(static_cast<unsigned char>(png[plte]) << 24 | static_cast<unsigned char>(png[plte + 1]) << 16 |
                                                   static_cast<unsigned char>(png[plte + 2]) << 8 | static_cast<unsigned char>(png[plte + 3]));
    const std::size_t after = plte + 12 + length;
    const std::string body = std::string(type) + data;
    const auto crc = static_cast<std::uint32_t>(crc32(0, reinterpret_cast<const Bytef*>(body.data()), static_cast<uInt>(body.size())));
    return png.substr(0, after) + be32(static_cast<std::uint32_t>(data.size())) + body + be32(crc) + png.substr(after);
}

}  // namespace

// A tRNS chunk making the palette's entry of one tag colour transparent: a
// viewer shows paper there, a printer prints none, so the cells are white.
TEST(Gate, TransparentPaletteEntriesFail) {
    TempDir dir;
    const auto bytes = render_png(sheet_at("0-3", 20), 0, 300);
    const std::string png(bytes.begin(), bytes.end());
    const std::size_t entries = static_cast<unsigned char>(png[png.find("PLTE") - 1]) / 3u;  // under 256 entries
    ASSERT_GE(entries, 5u);
    save(dir / "opaque.png", with_chunk_after_plte(png, "tRNS", std::string(entries, '\xff')));
    EXPECT_TRUE(verify_file(dir / "opaque.png", options()).ok()) << problems(verify_file(dir / "opaque.png", options()));
    // The palette's order is the generator's: find the entries by trying each.
    int failed = 0;
    for (int entry = 0; entry < 5; ++entry) {
        std::string alpha(entries, '\xff');
        alpha[static_cast<std::size_t>(entry)] = '\0';
        save(dir / "t.png", with_chunk_after_plte(png, "tRNS", alpha));
        const FileResult r = verify_file(dir / "t.png", options());
        ASSERT_TRUE(r.readable()) << r.read_error;
        failed += !r.ok();
        // Paper where the entry's cells were: they show white, or the tag is lost.
        if (!r.ok()) {
            EXPECT_TRUE(count(problems(r), "page 1 tag 0: not found") == 1 || count(problems(r), "shows Lab (100, ") > 0)
                << entry << "\n" << problems(r);
        }
    }
    EXPECT_EQ(failed, 4) << "the four tag colours, each made transparent (the paper's entry passes)";
}

// One tag's pixels at alpha 0 in an RGBA rewrite: that tag is gone; the
// same file fully opaque passes.
TEST(Gate, TransparentPixelsAreCompositedOverPaper) {
    TempDir dir;
    const Png png(dir);
    cv::Mat alpha(png.pixels.size(), CV_8U, cv::Scalar(255));
    write_png(dir / "opaque.png", png.pixels, png.stated, Profile::srgb().icc(), 300, alpha);
    const FileResult opaque = verify_file(dir / "opaque.png", options());
    EXPECT_TRUE(opaque.ok()) << problems(opaque);
    alpha(png.cell({0, 0}) | png.cell({9, 9})).setTo(0);
    write_png(dir / "gone.png", png.pixels, png.stated, Profile::srgb().icc(), 300, alpha);
    const FileResult r = verify_file(dir / "gone.png", options());
    EXPECT_FALSE(r.ok());
    EXPECT_EQ(r.tags[0].found, 0) << problems(r);
    EXPECT_EQ(count(problems(r), "page 1 tag 0: not found"), 1u) << problems(r);
    for (std::size_t i = 1; i < 4; ++i) EXPECT_TRUE(r.tags[i].ok()) << problems(r);
}

// What librsvg ignores or renders unlike a browser or a print driver, each
// added to a good SVG: refused, naming it. The good SVG itself passes.
TEST(Gate, SvgMarkupTheGeneratorNeverWritesIsRefused) {
    TempDir dir;
    const auto bytes = render_svg(sheet_at("0-3", 20), 0);
    const std::string svg(bytes.begin(), bytes.end());
    save(dir / "good.svg", svg);
    EXPECT_TRUE(verify_file(dir / "good.svg", options()).ok());
    const auto before_end = [&](const std::string& markup) { std::string s = svg; return s.insert(s.rfind("</svg>"), markup); };
    const auto after_root = [&](const std::string& markup) { std::string s = svg; return s.insert(s.find('>', s.find("<svg")) + 1, markup); };
    const std::vector<std::pair<std::string, std::string>> cases = {
        {before_end("<style>@media all { path { fill: white !important } }</style>"), "an element <style>"},
        {before_end("<foreignObject x=\"0\" y=\"0\" width=\"210\" height=\"297\"><div xmlns=\"http://www.w3.org/1999/xhtml\">x</div></foreignObject>"),
         "an element <foreignObject>"},
        {before_end("<script>document.querySelector('path').remove()</script>"), "an element <script>"},
        {before_end("<use xlink:href=\"other.svg#tag\" x=\"0\" y=\"0\"/>"), "a reference outside the file: other.svg#tag"},
        {before_end("<filter id=\"f\"><feTurbulence numOctaves=\"1000000\"/></filter>"), "an element <filter>"},
        {before_end("<path style=\"fill:rgb(0%,0%,0%);filter:url(#f)\" d=\"M 0 0 h 1 v 1 Z\"/>"), "a style property 'filter'"},
        {before_end("<path style=\"fill:white !important\" d=\"M 0 0 h 1 v 1 Z\"/>"), "a style value 'white !important' for fill"},
        {before_end("<path fill=\"white\" d=\"M 0 0 h 1 v 1 Z\"/>"), "an attribute fill=\"...\" on <path>"},
        {[&] { std::string s = after_root("<g opacity=\"0\">"); return s.insert(s.rfind("</svg>"), "</g>"); }(), "an attribute opacity=\"...\" on <g>"},
        {"<?xml version=\"1.0\"?>\n<?xml-stylesheet href=\"print.css\"?>\n" + svg.substr(svg.find("<svg")), "markup the generator never writes (<?xml-stylesheet"},
        {"<?xml version=\"1.0\"?>\n<!DOCTYPE svg [<!ENTITY x \"&#60;rect/&#62;\">]>\n" + svg.substr(svg.find("<svg")), "markup the generator never writes (<!DOCTYPE"},
        {before_end("<g>tag 0 is 1</g>"), "text outside <metadata>"},
    };
    for (std::size_t i = 0; i < cases.size(); ++i) {
        const auto path = dir / ("bad" + std::to_string(i) + ".svg");
        save(path, cases[i].first);
        const FileResult r = verify_file(path, options());
        EXPECT_FALSE(r.readable()) << cases[i].second;
        EXPECT_NE(r.read_error.find(path.string() + ": refused: " + cases[i].second), std::string::npos) << r.read_error;
    }
}

// Overprint turned on in a SWOP PDF, as a prepress tool might: Ghostscript
// renders the page to RGB as if it were off, a RIP lays the inks over each
// other. Refused, whether the graphics state is direct or an object of its own.
TEST(Gate, PdfWithOverprintIsRefused) {
    TempDir dir;
    const Sheet s = layout_sheet(family(), parse_tag_specs("0-3", family()), palette("swop"), {});
    save(dir / "good.pdf", render_pdf(s));
    EXPECT_TRUE(verify_file(dir / "good.pdf", options()).ok());
    for (const bool indirect : {false, true}) {
        const auto path = dir / (indirect ? "indirect.pdf" : "direct.pdf");
        std::filesystem::copy_file(dir / "good.pdf", path);
        edit_pdf(path, [indirect](QPDF& pdf) {
            QPDFPageObjectHelper page = QPDFPageDocumentHelper(pdf).getAllPages().at(0);
            // /OP alone (stroking, and filling when /op is absent) in one, /op alone (filling) in the other.
            QPDFObjectHandle gs = QPDFObjectHandle::parse(indirect ? "<< /Type /ExtGState /OP true /OPM 1 >>" : "<< /Type /ExtGState /op true /OPM 1 >>");
            if (indirect) gs = pdf.makeIndirectObject(gs);
            QPDFObjectHandle resources = page.getAttribute("/Resources", true);
            if (!resources.hasKey("/ExtGState")) resources.replaceKey("/ExtGState", QPDFObjectHandle::newDictionary());
            resources.getKey("/ExtGState").replaceKey("/GSop", gs);
            page.addPageContents(QPDFObjectHandle::newStream(&pdf, "/GSop gs\n"), true);
        });
        const FileResult r = verify_file(path, options());
        EXPECT_FALSE(r.readable()) << path;
        EXPECT_EQ(r.read_error, path.string() + ": refused: it turns overprint on (" + (indirect ? "/OP" : "/op") +
                                    " true), which the generator never does: "
                                               "a RIP would lay its inks otherwise than this check renders them");
    }
}

namespace {

// A run of tags 0-59 at 3 cm (three pages) in every format, and its results.
struct RunFiles {
    RunFiles(const TempDir& dir, const std::string& name, double margin_mm = 10, double dpi = 150) {
        SheetOptions so;
        so.margin_mm = margin_mm;
        const Sheet s = layout_sheet(family(), parse_tag_specs("0-59", family()), palette(), so);
        OutputOptions o;
        o.dir = dir / name;
        o.dpi = dpi;
        o.manifest = dir / (name + ".json");
        files = write_sheet(s, o);
        std::erase(files, o.manifest);
        manifest = read_run_manifest(o.manifest);
        results = verify_files(files, options());
    }
    const FileResult& file(const std::string& name) const {
        for (const FileResult& r : results)
            if (r.path.filename() == name) return r;
        throw std::logic_error("no file " + name);
    }
    std::vector<std::filesystem::path> files;
    Manifest manifest;
    std::vector<FileResult> results;
};

std::string joined(const std::vector<std::string>& lines) {
    std::string s;
    for (const std::string& l : lines) s += l + "\n";
    return s;
}

}  // namespace

// The same ids with other margins are another run: its files are foreign.
TEST(Gate, ARunWithOtherMarginsIsAnotherSet) {
    TempDir dir;
    const RunFiles run(dir, "run"), other(dir, "other", 5);
    ASSERT_TRUE(check_set(run.manifest, run.results).ok());
    EXPECT_NE(other.manifest.set.id, run.manifest.set.id);
    std::vector<FileResult> mixed = run.results;
    mixed.push_back(other.file("sheet-p2.svg"));
    const SetResult set = check_set(run.manifest, mixed);
    ASSERT_EQ(set.problems.size(), 1u) << joined(set.problems);
    EXPECT_EQ(set.problems[0], (dir / "other" / "sheet-p2.svg").string() + ": belongs to set " + other.manifest.set.id +
                                   ", not this run's " + run.manifest.set.id);
}

// A file of the run whose manifest was edited to match its tampered
// pixels (the file's own check then passes): a tag moved 2 mm, a tag 2%
// larger, two tags swapped, the paper 2% larger. Each differs from the
// run's own manifest, which --set holds it to. Half a pixel is a PNG's
// due: its tags are snapped to its pixels.
TEST(Gate, FilesAreHeldToTheRunsPlacesSizesAndPaper) {
    TempDir dir;
    const RunFiles run(dir, "run");
    ASSERT_TRUE(check_set(run.manifest, run.results).ok());
    const auto tampered = [&](const std::string& name, const std::function<void(Manifest&)>& edit) {
        std::vector<FileResult> files;
        for (const FileResult& r : run.results)
            if (r.path.filename() != name) files.push_back(r);
        FileResult f = run.file(name);
        edit(f.manifest);
        files.push_back(f);
        return check_set(run.manifest, files).problems;
    };
    const std::string svg = (dir / "run" / "sheet-p1.svg").string(), png = (dir / "run" / "sheet-p1.png").string();
    std::vector<std::string> p = tampered("sheet-p1.svg", [](Manifest& m) { m.pages[0][3].centre_x_mm += 2; });
    ASSERT_EQ(p.size(), 1u) << joined(p);
    EXPECT_EQ(p[0].rfind(svg + ": page 1 puts tag 3 at (", 0), 0u) << p[0];
    EXPECT_NE(p[0].find(" (its centre differs)"), std::string::npos) << p[0];
    p = tampered("sheet-p1.png", [](Manifest& m) { m.pages[0][3].size_mm *= 1.02; });
    ASSERT_EQ(p.size(), 1u) << joined(p);
    EXPECT_NE(p[0].find(png + ": page 1 puts tag 3 at "), std::string::npos) << p[0];
    EXPECT_NE(p[0].find(" (its size differs)"), std::string::npos) << p[0];
    p = tampered("sheet-p1.png", [](Manifest& m) { std::swap(m.pages[0][3].spec, m.pages[0][4].spec); });
    ASSERT_EQ(p.size(), 1u) << joined(p);
    EXPECT_EQ(p[0], png + ": page 1 does not carry the run's tags of that page");
    p = tampered("sheet-p1.svg", [](Manifest& m) { std::swap(m.pages[0][3].centre_x_mm, m.pages[0][4].centre_x_mm); });
    ASSERT_EQ(p.size(), 1u) << joined(p);
    EXPECT_NE(p[0].find("(its centre differs)"), std::string::npos) << p[0];
    p = tampered("sheet.pdf", [](Manifest& m) { m.paper_width_mm *= 1.02, m.paper_height_mm *= 1.02; });
    ASSERT_EQ(p.size(), 1u) << joined(p);
    EXPECT_EQ(p[0], (dir / "run" / "sheet.pdf").string() + ": its manifest's paper is not the run's");
    // Within half a pixel is a snap, not a move; more is a move.
    const double half_px = 0.5 * kMmPerInch / 150;
    EXPECT_TRUE(tampered("sheet-p1.png", [&](Manifest& m) { m.pages[0][3].centre_x_mm = run.manifest.pages[0][3].centre_x_mm + 0.9 * half_px; }).empty());
    EXPECT_EQ(tampered("sheet-p1.png", [&](Manifest& m) { m.pages[0][3].centre_x_mm = run.manifest.pages[0][3].centre_x_mm + 1.2 * half_px; }).size(), 1u);
    EXPECT_EQ(tampered("sheet-p1.svg", [](Manifest& m) { m.pages[0][3].centre_x_mm += 0.001; }).size(), 1u);
}

// A PNG of the same run at another resolution: its cells are other pixels.
TEST(Gate, APngAtAnotherResolutionIsNotTheRuns) {
    TempDir dir;
    const RunFiles run(dir, "run", 10, 150), finer(dir, "finer", 10, 300);
    EXPECT_EQ(finer.manifest.set.id, run.manifest.set.id) << "the layout is the same";
    EXPECT_EQ(run.manifest.png_dpi, 150);
    std::vector<FileResult> files;
    for (const FileResult& r : run.results)
        if (r.path.filename() != "sheet-p2.png") files.push_back(r);
    files.push_back(finer.file("sheet-p2.png"));
    const SetResult set = check_set(run.manifest, files);
    ASSERT_EQ(set.problems.size(), 1u) << joined(set.problems);
    EXPECT_EQ(set.problems[0], (dir / "finer" / "sheet-p2.png").string() + ": is at 300.00 dpi, the run wrote its PNGs at 150.00");
}

// One cell at each edge of the grid (the quiet zone's first and last
// column and row), each in a file of its own with its b* bit flipped (its
// a* bit kept, so the a* quad is found as before): each is found, by its
// place.
TEST(Gate, EveryCellOfTheGridIsChecked) {
    TempDir dir;
    const Png png(dir);
    const int last = png.grid.width - 1;
    for (const cv::Point& p : {cv::Point(0, 5), cv::Point(last, 4), cv::Point(5, 0), cv::Point(4, last)}) {
        const FileResult r = png.with_cell("edge.png", p, png.colour(png.grid.at(p.x, p.y) ^ kBitB));
        const std::string where = "column " + std::to_string(p.x) + ", row " + std::to_string(p.y);
        ASSERT_EQ(r.tags.size(), 4u) << problems(r);
        ASSERT_EQ(r.tags[0].found, 1) << where << "\n" << problems(r);
        EXPECT_EQ(r.tags[0].wrong_cells, 1) << where << "\n" << problems(r);
        EXPECT_EQ(count(problems(r), "tag 0: 1 cell differs from its code (" + where + " is a"), 1u) << problems(r);
    }
}

// A cell with its b* bit alone wrong: its a* bit is right, so only a
// check of both bits sees it.
TEST(Gate, ACellWithOnlyItsBBitWrongFails) {
    TempDir dir;
    const Png png(dir);
    const FileResult r = png.with_cell("b.png", {4, 4}, png.colour(png.grid.at(4, 4) ^ kBitB));
    ASSERT_EQ(r.tags[0].found, 1) << problems(r);
    EXPECT_EQ(r.tags[0].wrong_cells, 1) << problems(r);
    EXPECT_EQ(count(problems(r), "tag 0: 1 cell differs from its code (column 4, row 4 is a"), 1u) << problems(r);
}

// A cell painted grey shows none of the palette's colours: it is wrong,
// whichever colour it is nearest to.
TEST(Gate, ACellInNoPaletteColourFails) {
    TempDir dir;
    const Png png(dir);
    const FileResult r = png.with_cell("grey.png", {5, 5}, cv::Scalar(128, 128, 128));
    ASSERT_EQ(r.tags[0].found, 1) << problems(r);
    EXPECT_EQ(r.tags[0].wrong_cells, 1) << problems(r);
    EXPECT_EQ(count(problems(r), "(column 5, row 5 shows Lab (54, 0, "), 1u) << problems(r);
    EXPECT_EQ(count(problems(r), "), no palette colour at pixel ("), 1u) << problems(r);
}

// A manifest stating a tag 1 mm from where it is printed: found, and
// failed for its place (the tolerance is 0.2 mm).
TEST(Gate, ATagAMillimetreFromItsStatedPlaceFails) {
    TempDir dir;
    const Sheet s = sheet_at("0-3", 20);
    nlohmann::json j = nlohmann::json::parse(manifest_json(s, 0, 1));
    j["pages"][0]["tags"][2]["centre_mm"][1] = j["pages"][0]["tags"][2]["centre_mm"][1].get<double>() + 1.0;
    const auto bytes = render_svg(s, 0);
    save(dir / "moved.svg", with_manifest(std::string(bytes.begin(), bytes.end()), j.dump()));
    const FileResult r = verify_file(dir / "moved.svg", options());
    ASSERT_EQ(r.tags.size(), 4u) << problems(r);
    EXPECT_EQ(r.tags[2].found, 1) << problems(r);
    EXPECT_NEAR(r.tags[2].centre_error_mm, 1.0, 0.05);
    EXPECT_EQ(count(problems(r), "tag 2: centre 0.9") + count(problems(r), "tag 2: centre 1.0"), 1u) << problems(r);
    EXPECT_EQ(count(problems(r), " mm from its stated place (allowed 0.20)"), 1u) << problems(r);
    for (const std::size_t i : {0u, 1u, 3u}) EXPECT_TRUE(r.tags[i].ok()) << problems(r);
}

// A file of the run in a format its manifest says it did not write.
TEST(Gate, AFileOfAFormatTheRunDidNotWriteIsNotCounted) {
    TempDir dir;
    const RunFiles run(dir, "run");
    Manifest pdf_only = run.manifest;
    pdf_only.formats = {"pdf"};
    const SetResult set = check_set(pdf_only, run.results);
    ASSERT_EQ(set.problems.size(), 6u) << joined(set.problems);  // three SVG and three PNG pages
    EXPECT_EQ(set.problems[0].rfind((dir / "run").string() + "/sheet-p", 0), 0u) << set.problems[0];
    EXPECT_EQ(std::count_if(set.problems.begin(), set.problems.end(),
                            [](const std::string& p) { return p.find(": is svg, a format the run did not write") != std::string::npos; }), 3);
    EXPECT_EQ(std::count_if(set.problems.begin(), set.problems.end(),
                            [](const std::string& p) { return p.find(": is png, a format the run did not write") != std::string::npos; }), 3);
}

// A run's manifest that lists fewer pages than its set has is not a run's
// whole manifest: refused as it is read, before any file is held to it.
TEST(Gate, ARunsManifestMissingAPageIsRefused) {
    TempDir dir;
    const RunFiles run(dir, "run");
    nlohmann::json j = nlohmann::json::parse(load(dir / "run.json"));
    ASSERT_EQ(j["pages"].size(), 3u);
    j["pages"].erase(2);
    save(dir / "short.json", j.dump());
    try {
        read_run_manifest(dir / "short.json");
        ADD_FAILURE() << "a run's manifest without its last page was read";
    } catch (const ReadError& e) {
        EXPECT_EQ(std::string(e.what()), (dir / "short.json").string() + ": holds 2 pages of a set of 3");
    }
}
