// The gate proves what is printed, not what it samples: tampered files a
// sampler, a renderer's blind spot or a set compared by ids alone would let
// through, each failing for its own reason.
#include <gtest/gtest.h>

#include "file_edits.hpp"  // first: it sets up qpdf's headers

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
    explicit Png(const TempDir& dir) {
        save(dir / "s.png", render_png(sheet_at("0-3", 20), 0, 300));
        stated = verify::png_manifest(dir / "s.png");
        manifest = parse_manifest(stated, "s.png");
        pixels = cv::imread((dir / "s.png").string(), cv::IMREAD_COLOR);
    }
    // Pixel box of a rectangle given in mm (cells are whole pixels).
    cv::Rect box(double x, double y, double w, double h) const {
        const auto px = [&](double mm) { return static_cast<int>(std::lround(mm * ppm)); };
        return {cv::Point(px(x), px(y)), cv::Point(px(x + w), px(y + h))};
    }
    // The colour of cells of `bits` in tag 0.
    cv::Vec3b colour(std::size_t bits) const {
        const ManifestTag& t = manifest.pages[0][0];
        const CellGrid grid = compose(family(), t.spec);
        for (int y = 0; y < grid.width; ++y)
            for (int x = 0; x < grid.width; ++x)
                if (grid.at(x, y) == bits) {
                    const CellMm c = cell_mm(t, x, y);
                    return pixels.at<cv::Vec3b>(box(c.x, c.y, c.edge, c.edge).tl() + cv::Point(4, 4));
                }
        throw std::logic_error("no cell of those bits");
    }
    std::string stated;
    Manifest manifest;
    cv::Mat pixels;
    double ppm = 300 / kMmPerInch;
};

}  // namespace

// The outer fifth of eight cells of tag 0 repainted in the opposite bits'
// colour, their middles left alone: every one is found.
TEST(Gate, RepaintedCellRimsFailInAPng) {
    TempDir dir;
    const Png png(dir);
    const ManifestTag& t = png.manifest.pages[0][0];
    const CellGrid grid = compose(family(), t.spec);
    cv::Mat img = png.pixels.clone();
    for (const cv::Point& p : kEightCells) {
        const CellMm c = cell_mm(t, p.x, p.y);
        const cv::Rect whole = png.box(c.x, c.y, c.edge, c.edge);
        const cv::Rect middle = png.box(c.x + c.edge / 5, c.y + c.edge / 5, c.edge * 3 / 5, c.edge * 3 / 5);
        const cv::Mat keep = img(middle).clone();
        img(whole).setTo(png.colour(grid.at(p.x, p.y) ^ (kBitA | kBitB)));
        keep.copyTo(img(middle));
    }
    write_png(dir / "rim.png", img, png.stated, Profile::srgb().icc(), 300);
    const FileResult r = verify_file(dir / "rim.png", options());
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
    const ManifestTag& t = png.manifest.pages[0][0];
    const CellGrid grid = compose(family(), t.spec);
    cv::Mat img = png.pixels.clone();
    const CellMm c = cell_mm(t, 3, 8);
    const cv::Vec3b own = png.colour(grid.at(3, 8)), other = png.colour(grid.at(3, 8) ^ (kBitA | kBitB));
    img(png.box(c.x, c.y, c.edge, c.edge)).setTo(other);
    for (const double fy : {0.3, 0.5, 0.7})
        for (const double fx : {0.3, 0.5, 0.7})
            img.at<cv::Vec3b>(static_cast<int>((c.y + fy * c.edge) * png.ppm), static_cast<int>((c.x + fx * c.edge) * png.ppm)) = own;
    write_png(dir / "dots.png", img, png.stated, Profile::srgb().icc(), 300);
    const FileResult r = verify_file(dir / "dots.png", options());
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
        rims += text::format("<path fill-rule=\"evenodd\" fill=\"rgb(%.0f,%.0f,%.0f)\" ", device[0] * 255, device[1] * 255, device[2] * 255) +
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
    for (std::size_t i = 1; i < 4; ++i) EXPECT_TRUE(r.tags[i].ok()) << problems(r);
}

// A rim of one cell tinted (a quarter grey): still nearest its own colour,
// so no cell differs from the code, but the pixels are not the palette's,
// though the tag's mean colours are.
TEST(Gate, TintedCellRimFailsOnItsPixels) {
    TempDir dir;
    const Png png(dir);
    const ManifestTag& t = png.manifest.pages[0][0];
    cv::Mat img = png.pixels.clone();
    const CellMm c = cell_mm(t, 4, 2);
    cv::Mat rim = img(png.box(c.x, c.y, c.edge, c.edge / 5));
    cv::addWeighted(rim, 0.75, cv::Mat(rim.size(), rim.type(), cv::Scalar(128, 128, 128)), 0.25, 0, rim);
    write_png(dir / "tint.png", img, png.stated, Profile::srgb().icc(), 300);
    const FileResult r = verify_file(dir / "tint.png", options());
    EXPECT_FALSE(r.ok());
    EXPECT_EQ(r.tags[0].wrong_cells, 0) << problems(r);
    EXPECT_EQ(count(problems(r), "page 1 tag 0: cells"), 1u) << problems(r);
    EXPECT_EQ(count(problems(r), " hold a pixel at ("), 1u) << problems(r);
    for (std::size_t i = 1; i < 4; ++i) EXPECT_TRUE(r.tags[i].ok()) << problems(r);
}
