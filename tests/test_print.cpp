// Print-grade output: device values in the PDF, embedded profiles, exact
// geometry through independent rasterisers, per-tag files, sheet furniture.
#include <gtest/gtest.h>

#include <png.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>

#include "chromatag/detect.hpp"
#include "chromatag/io.hpp"
#include "chromatag/manifest.hpp"
#include "chromatag/render.hpp"
#include "chromatag/units.hpp"
#include "chromatag/verify.hpp"
#include "pdf_reader.hpp"
#include "render/scene.hpp"
#include "temp_dir.hpp"
#include "throws.hpp"
#include "verify/png_manifest.hpp"

using namespace chromatag;

namespace {

const Palette& palette_for(const char* profile) {
    static std::map<std::string, Palette> cache;
    auto it = cache.find(profile);
    if (it == cache.end()) it = cache.emplace(profile, choose_palette(Profile::load(profile))).first;
    return it->second;
}

Sheet sheet_of(const char* profile, const char* ids, bool per_tag = false, bool landscape = false) {
    const ChromaFamily& f = ChromaFamily::get("tag36h11");
    SheetOptions o;
    o.per_tag = per_tag;
    o.landscape = landscape;
    return layout_sheet(f, parse_tag_specs(ids, f), palette_for(profile), o);
}

void save(const std::filesystem::path& p, const std::vector<std::uint8_t>& b) {
    std::ofstream(p, std::ios::binary).write(reinterpret_cast<const char*>(b.data()), static_cast<std::streamsize>(b.size()));
}

bool same_values(const std::vector<double>& a, const std::vector<double>& b) {
    if (a.size() != b.size()) return false;
    for (std::size_t i = 0; i < a.size(); ++i)
        if (std::abs(a[i] - b[i]) > 1e-6) return false;
    return true;
}

}  // namespace

TEST(PrintPdf, CmykCellsCarryTheExactDeviceValues) {
    const Sheet s = sheet_of("swop", "12,40");
    QPDF pdf;
    const PdfContents c = read_pdf(pdf, render_pdf(s));
    EXPECT_FALSE(c.warnings);
    EXPECT_EQ(c.pages, 1u);
    EXPECT_EQ(c.colour_ops.count("rg"), 0u) << "no RGB fill may remain in a CMYK sheet";
    ASSERT_EQ(c.colour_ops.count("k"), 1u);
    for (int bits = 0; bits < 4; ++bits) {
        const auto& want = s.palette.swatches[static_cast<std::size_t>(bits)].device;
        bool found = false;
        for (const auto& used : c.colour_ops.at("k")) found |= same_values(used, want);
        EXPECT_TRUE(found) << "swatch " << bits << " not filled with its CMYK values";
    }
    // Text and marks in black ink alone.
    bool k_only = false;
    for (const auto& used : c.colour_ops.at("k")) k_only |= same_values(used, {0, 0, 0, 1});
    EXPECT_TRUE(k_only);
    EXPECT_FALSE(c.text_ops.empty()) << "labels are real text";
}

TEST(PrintPdf, OutputIntentEmbedsTheProfile) {
    for (const char* name : {"swop", "srgb", "adobergb"}) {
        SCOPED_TRACE(name);
        const Sheet s = sheet_of(name, "12");
        QPDF pdf;
        read_pdf(pdf, render_pdf(s));
        QPDFObjectHandle intents = pdf.getRoot().getKey("/OutputIntents");
        ASSERT_TRUE(intents.isArray());
        ASSERT_EQ(intents.getArrayNItems(), 1);
        QPDFObjectHandle intent = intents.getArrayItem(0);
        EXPECT_EQ(intent.getKey("/S").getName(), "/GTS_PDFX");
        QPDFObjectHandle icc = intent.getKey("/DestOutputProfile");
        ASSERT_TRUE(icc.isStream());
        EXPECT_EQ(icc.getDict().getKey("/N").getIntValue(), s.palette.profile.channels());
        const auto data = icc.getStreamData();
        const auto want = s.palette.profile.icc();
        ASSERT_EQ(data->getSize(), want.size());
        EXPECT_TRUE(std::equal(want.begin(), want.end(), data->getBuffer()));
    }
}

TEST(PrintPdf, RgbProfileKeepsItsOwnValues) {
    const Sheet s = sheet_of("adobergb", "12");
    QPDF pdf;
    const PdfContents c = read_pdf(pdf, render_pdf(s));
    EXPECT_EQ(c.colour_ops.count("k"), 0u);
    ASSERT_EQ(c.colour_ops.count("rg"), 1u);
    for (int bits = 0; bits < 4; ++bits) {
        bool found = false;
        for (const auto& used : c.colour_ops.at("rg"))
            found |= same_values(used, s.palette.swatches[static_cast<std::size_t>(bits)].device);
        EXPECT_TRUE(found) << bits;
    }
}

TEST(PrintPdf, ManifestInTheDocumentInfo) {
    const Sheet s = sheet_of("swop", "0-40");
    QPDF pdf;
    const PdfContents c = read_pdf(pdf, render_pdf(s));
    EXPECT_EQ(c.pages, s.pages.size());
    const auto m = nlohmann::json::parse(pdf.getTrailer().getKey("/Info").getKey(kPdfManifestKey).getUTF8Value());
    EXPECT_EQ(m["family"], "tag36h11");
    EXPECT_EQ(m["pages"].size(), s.pages.size());
    EXPECT_EQ(m["profile"]["name"], "swop");
    EXPECT_EQ(m["profile"]["md5"], s.palette.profile.md5());
    std::size_t tags = 0;
    for (const auto& p : m["pages"]) tags += p["tags"].size();
    EXPECT_EQ(tags, 41u);
}

TEST(PrintPdf, SameInputSameBytes) {
    const Sheet s = sheet_of("swop", "12,40");
    EXPECT_EQ(render_pdf(s), render_pdf(s));
}

// Geometry: tag corners where the manifest says, within a pixel, whichever
// program rasterises the file.
namespace {

void expect_geometry(const std::filesystem::path& raster, const Sheet& s, double dpi) {
    const cv::Mat img = cv::imread(raster.string(), cv::IMREAD_COLOR);
    ASSERT_FALSE(img.empty()) << raster;
    Detector det(ChromaFamily::get("tag36h11"));
    const auto found = det.detect(img);
    ASSERT_EQ(found.size(), s.pages[0].tags.size()) << raster;
    const double ppm = dpi / kMmPerInch;
    for (const PlacedTag& t : s.pages[0].tags) {
        bool matched = false;
        for (const Detection& d : found) {
            if (d.a.id != static_cast<int>(t.spec.a)) continue;
            matched = true;
            // The detector reports OpenCV's pixel convention: pixel i's centre at i.
            EXPECT_NEAR(d.centre.x, t.centre_x_mm() * ppm - 0.5, 0.5) << raster;
            EXPECT_NEAR(d.centre.y, t.centre_y_mm() * ppm - 0.5, 0.5) << raster;
            const double edge = std::hypot(d.corners[1].x - d.corners[0].x, d.corners[1].y - d.corners[0].y);
            // libapriltag's quads come out about 0.8 px wide of an antialiased
            // edge here; the detector work measures and corrects that.
            EXPECT_NEAR(edge, t.size_mm * ppm, 1.0) << raster;
        }
        EXPECT_TRUE(matched) << t.spec.a;
    }
}

}  // namespace

TEST(PrintPdf, GhostscriptAndPopplerAgreeOnGeometry) {
    TempDir dir;
    const Sheet s = sheet_of("swop", "12,40");
    save(dir / "s.pdf", render_pdf(s));
    const std::string pdf = (dir / "s.pdf").string();
    ASSERT_EQ(std::system(("gs -q -dSAFER -dBATCH -dNOPAUSE -sDEVICE=png16m -r200 -sOutputFile=" + (dir / "gs.png").string() +
                           " " + pdf).c_str()), 0);
    ASSERT_EQ(std::system(("pdftoppm -r 200 -png -singlefile " + pdf + " " + (dir / "poppler").string()).c_str()), 0);
    ASSERT_EQ(std::system(("qpdf --check " + pdf + " > /dev/null").c_str()), 0);
    expect_geometry(dir / "gs.png", s, 200);
    expect_geometry(dir / "poppler.png", s, 200);
}

TEST(PrintSvg, LibrsvgRendersTheGeometry) {
    TempDir dir;
    const Sheet s = sheet_of("srgb", "12,40");
    save(dir / "s.svg", render_svg(s, 0));
    ASSERT_EQ(std::system(("rsvg-convert -d 200 -p 200 -o " + (dir / "s.png").string() + " " + (dir / "s.svg").string()).c_str()), 0);
    expect_geometry(dir / "s.png", s, 200);
}

TEST(PrintSvg, ABrowserRendersTheSameGeometry) {
    // Headless Chromium at two device pixels a CSS pixel: 192 dpi.
    TempDir dir;
    const Sheet s = sheet_of("srgb", "12,40");
    save(dir / "s.svg", render_svg(s, 0));
    const std::string cmd =
        "chromium --headless --no-sandbox --disable-gpu --disable-quic --no-first-run --disable-background-networking "
        "--disable-component-update --disable-sync --hide-scrollbars --user-data-dir=" + (dir / "profile").string() +
        " --force-device-scale-factor=2 --window-size=794,1123 --screenshot=" + (dir / "shot.png").string() +
        " file://" + (dir / "s.svg").string() + " > /dev/null 2>&1";
    ASSERT_EQ(std::system(cmd.c_str()), 0) << cmd;
    expect_geometry(dir / "shot.png", s, 192);
}

TEST(PrintPng, CarriesTheDeviceValuesOrTheProof) {
    TempDir dir;
    for (const char* name : {"adobergb", "swop"}) {
        SCOPED_TRACE(name);
        const Sheet s = sheet_of(name, "12");
        save(dir / "s.png", render_png(s, 0, 100));
        std::FILE* f = std::fopen((dir / "s.png").c_str(), "rb");
        png_structp png = png_create_read_struct(PNG_LIBPNG_VER_STRING, nullptr, nullptr, nullptr);
        png_infop info = png_create_info_struct(png);
        png_init_io(png, f);
        png_read_info(png, info);
        png_charp pname = nullptr;
        int comp = 0;
        png_bytep profile = nullptr;
        png_uint_32 len = 0;
        ASSERT_TRUE(png_get_iCCP(png, info, &pname, &comp, &profile, &len));
        const bool rgb = s.palette.profile.space() == DeviceSpace::rgb;
        const auto want_icc = rgb ? s.palette.profile.icc() : Profile::srgb().icc();
        EXPECT_EQ(std::vector<std::uint8_t>(profile, profile + len), want_icc);
        png_colorp plte = nullptr;
        int n = 0;
        ASSERT_TRUE(png_get_PLTE(png, info, &plte, &n));
        for (int bits = 0; bits < 4; ++bits) {
            const Swatch& w = s.palette.swatches[static_cast<std::size_t>(bits)];
            const auto& v = rgb ? std::array<double, 3>{w.device[0], w.device[1], w.device[2]} : w.srgb;
            const png_color c = plte[1 + bits];
            EXPECT_EQ(c.red, std::lround(v[0] * 255));
            EXPECT_EQ(c.green, std::lround(v[1] * 255));
            EXPECT_EQ(c.blue, std::lround(v[2] * 255));
        }
        png_destroy_read_struct(&png, &info, nullptr);
        std::fclose(f);
    }
}

TEST(PrintPng, WarnsWhenSnappingChangesTheSize) {
    TempDir dir;
    const Sheet s = sheet_of("srgb", "12");
    OutputOptions o;
    o.dir = dir.path();
    o.formats = {Format::png};
    std::vector<std::string> warnings;
    WriteHooks hooks;
    hooks.warn = [&](const std::string& w) { warnings.push_back(w); };
    o.dpi = 600;  // 3.75 mm cells: 88.58 -> 89 px, 0.47%
    write_sheet(s, o, hooks);
    EXPECT_TRUE(warnings.empty());
    o.dpi = 100;  // 14.76 -> 15 px, 1.6%
    o.force = true;
    write_sheet(s, o, hooks);
    ASSERT_EQ(warnings.size(), 1u);
    EXPECT_NE(warnings[0].find("1.6"), std::string::npos) << warnings[0];
}

TEST(Sheets, PerTagFilesNamedByFamilyAndIds) {
    TempDir dir;
    const Sheet s = sheet_of("srgb", "12,5:9", true);
    ASSERT_EQ(s.pages.size(), 2u);
    EXPECT_LT(s.paper.width_mm, 60);  // sized to the tag, not to A4
    OutputOptions o;
    o.dir = dir.path();
    o.dpi = 150;
    o.manifest = dir / "manifest.json";
    const auto written = write_sheet(s, o);
    for (const char* name : {"tag36h11-12.pdf", "tag36h11-12.svg", "tag36h11-12.png", "tag36h11-5_9.pdf",
                             "tag36h11-5_9.svg", "tag36h11-5_9.png", "manifest.json"})
        EXPECT_TRUE(std::filesystem::exists(dir / name)) << name;
    EXPECT_EQ(written.size(), 7u);
    EXPECT_EQ(verify::read_png_manifest(dir / "tag36h11-5_9.png").tags, (std::vector<TagSpec>{{5, 9}}));
    std::ifstream in(dir / "manifest.json");
    const auto m = nlohmann::json::parse(in);
    EXPECT_EQ(m["pages"].size(), 2u);
    EXPECT_TRUE(m["per_tag"].get<bool>());
}

TEST(Sheets, DuplicatePerTagNamesAreRefused) {
    TempDir dir;
    OutputOptions o;
    o.dir = dir / "out";
    const ChromaFamily& f = ChromaFamily::get("tag36h11");
    SheetOptions so;
    so.per_tag = true;
    const Sheet twice = layout_sheet(f, parse_tag_specs("12,12", f, Copies::allow), palette_for("srgb"), so);
    EXPECT_TRUE(throws<OutputError>([&] { write_sheet(twice, o); },
                                    "two outputs would be written to " + (o.dir / "tag36h11-12.pdf").string()));
    EXPECT_FALSE(std::filesystem::exists(dir / "out"));
}

TEST(Sheets, LandscapeTurnsThePaper) {
    const Sheet s = sheet_of("srgb", "0-9", false, true);
    EXPECT_DOUBLE_EQ(s.paper.width_mm, 297);
    EXPECT_DOUBLE_EQ(s.paper.height_mm, 210);
}

TEST(Sheets, FooterHasAScaleBarPatchesAndNotes) {
    const Sheet s = sheet_of("swop", "0-30");
    const render::Scene scene = render::page_scene(s, 0);
    bool bar = false;
    int patches = 0;
    for (const auto& b : scene.boxes) {
        bar |= b.ink == render::Ink::black && std::abs(b.w - 100) < 1e-9;
        patches += b.w == 4 && b.h == 4;
    }
    EXPECT_TRUE(bar) << "a 100 mm scale bar";
    EXPECT_EQ(patches, 4);
    std::string all;
    for (const auto& t : scene.texts) all += t.text + "\n";
    EXPECT_NE(all.find("print at 100%"), std::string::npos);
    EXPECT_NE(all.find("Profile swop"), std::string::npos);
    // Each patch's label: its bits and its Lab target, every axis, as numbers.
    int labelled = 0;
    for (const auto& t : scene.texts) {
        int a_bit = -1, b_bit = -1;
        double L = 0, a = 0, b = 0;
        if (std::sscanf(t.text.c_str(), "a%d b%d  L%lf a%lf b%lf", &a_bit, &b_bit, &L, &a, &b) != 5) continue;
        ASSERT_TRUE((a_bit == 0 || a_bit == 1) && (b_bit == 0 || b_bit == 1)) << t.text;
        const Lab& want = s.palette.swatches[static_cast<std::size_t>(a_bit | b_bit << 1)].lab;
        EXPECT_NEAR(L, want.L, 0.5) << t.text;
        EXPECT_NEAR(a, want.a, 0.5) << t.text;
        EXPECT_NEAR(b, want.b, 0.5) << t.text;
        ++labelled;
    }
    EXPECT_EQ(labelled, 4) << all;
    // Nothing on the page overlaps the footer band.
    const double footer_top = s.paper.height_mm - s.margin_mm - s.footer_mm;
    for (const PlacedTag& t : s.pages[0].tags) EXPECT_LT(t.y_mm + t.cells.width * t.cell_mm + 4, footer_top);
}

TEST(Sheets, CutMarksStayInTheGap) {
    const Sheet s = sheet_of("srgb", "0-5");
    const render::Scene scene = render::page_scene(s, 0);
    int marks = 0;
    const double footer_top = s.paper.height_mm - s.margin_mm - s.footer_mm;
    for (const auto& b : scene.boxes) {
        if (b.ink != render::Ink::black || b.y > footer_top) continue;
        ++marks;
        for (const PlacedTag& t : s.pages[0].tags) {
            const double e = t.cells.width * t.cell_mm;
            const bool overlaps = b.x < t.x_mm + e && b.x + b.w > t.x_mm && b.y < t.y_mm + e && b.y + b.h > t.y_mm;
            EXPECT_FALSE(overlaps) << "mark on a tag";
        }
    }
    EXPECT_EQ(marks, 6 * 8);
}
