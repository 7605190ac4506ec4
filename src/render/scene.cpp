#include "render/scene.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "chromatag/units.hpp"
#include "chromatag/version.hpp"
#include "common/text.hpp"

namespace chromatag::render {
namespace {

// Cells: the quiet-zone colour under the whole grid, then one box per run of
// equal cells in a row; PDF and SVG merge all boxes of an ink into one path.
void add_tag(Scene& s, const PlacedTag& t, double label_pt) {
    const int w = t.cells.width;
    const double c = t.cell_mm;
    s.boxes.push_back({t.x_mm, t.y_mm, w * c, w * c, cell_ink(kBitA | kBitB)});
    for (int y = 0; y < w; ++y)
        for (int x = 0; x < w;) {
            const int bits = t.cells.at(x, y);
            int end = x + 1;
            while (end < w && t.cells.at(end, y) == bits) ++end;
            if (bits != (kBitA | kBitB)) s.boxes.push_back({t.x_mm + x * c, t.y_mm + y * c, (end - x) * c, c, cell_ink(bits)});
            x = end;
        }
    if (t.label.empty()) return;
    const double label_mm = label_pt / kPtPerMm;
    s.texts.push_back({t.x_mm, t.y_mm + w * c + label_mm * 1.2, label_pt, t.label});
}

// Corner marks for cutting along the grid's edge, kept in the gap.
void add_cut_marks(Scene& s, const PlacedTag& t, double gap_mm) {
    const double e = t.cells.width * t.cell_mm;
    const double off = std::min(0.5, gap_mm / 4), len = std::min(3.0, gap_mm / 2 - off), th = 0.15;
    if (len <= 0) return;
    for (double cx : {t.x_mm, t.x_mm + e})
        for (double cy : {t.y_mm, t.y_mm + e}) {
            const double sx = cx == t.x_mm ? -1 : 1, sy = cy == t.y_mm ? -1 : 1;
            // Horizontal mark on the line of the edge, vertical likewise.
            s.boxes.push_back({sx < 0 ? cx - off - len : cx + off, cy - th / 2, len, th, Ink::black});
            s.boxes.push_back({cx - th / 2, sy < 0 ? cy - off - len : cy + off, th, len, Ink::black});
        }
}

// What a board is, where its tags carry no labels.
std::string board_note(const Sheet& sheet) {
    if (!sheet.board) return "";
    const auto& tags = sheet.pages.front().tags;
    std::vector<TagSpec> specs;
    for (const PlacedTag& t : tags) specs.push_back(t.spec);
    return text::format(".  Board %gx%g, spacing %g", sheet.board->cols, sheet.board->rows, sheet.board->spacing) +
           ", ids " + compact_id_list(specs) + " row by row";
}

void add_footer(Scene& s, const Sheet& sheet, std::size_t page) {
    const double left = sheet.margin_mm;
    const double top = sheet.paper.height_mm - sheet.margin_mm - sheet.footer_mm;
    const double usable = sheet.paper.width_mm - 2 * sheet.margin_mm;

    // Scale bar with 10 mm ticks: the one check of the printer's scaling.
    const double bar = usable >= 110 ? 100 : 50;
    s.texts.push_back({left, top + 3, 6,
                       text::format("%.0f mm: print at 100%% (no fit-to-page) and check this bar with a ruler", bar)});
    s.boxes.push_back({left, top + 5, bar, 0.6, Ink::black});
    for (int i = 0; i <= static_cast<int>(bar / 10); ++i)
        s.boxes.push_back({left + i * 10 - (i == 0 ? 0 : i == static_cast<int>(bar / 10) ? 0.3 : 0.15), top + 4,
                           0.3, 2.6, Ink::black});

    // Palette patches with the Lab each is meant to be seen as.
    for (int bits = 0; bits < 4; ++bits) {
        const Lab& lab = sheet.palette.swatches[static_cast<std::size_t>(bits)].lab;
        const double x = left + bits * std::min(32.0, usable / 4);
        s.boxes.push_back({x, top + 9, 4, 4, cell_ink(bits)});
        char text[96];
        std::snprintf(text, sizeof text, "a%d b%d  L%.0f a%.0f b%.0f", bits & 1, bits >> 1, lab.L, lab.a, lab.b);
        s.texts.push_back({x + 5, top + 12, 5, text});
    }

    const std::string note = (sheet.mode == TagMode::april ? "AprilTag " : "ChromaTag ") + sheet.family + ", size " + text::format("%.4g", sheet.tag_size_mm) +
                             " mm = edge where the black and white borders meet.  Profile " + sheet.palette.profile.name() +
                             board_note(sheet) + ".  Page " + std::to_string(page + 1) + "/" + std::to_string(sheet.pages.size()) +
                             ".  chromatag " + kVersion;
    s.texts.push_back({left, top + 19, 6, note});
}

}  // namespace

Scene page_scene(const Sheet& sheet, std::size_t page) {
    Scene s;
    s.width_mm = sheet.paper.width_mm;
    s.height_mm = sheet.paper.height_mm;
    for (const PlacedTag& t : sheet.pages.at(page).tags) {
        add_tag(s, t, sheet.label_pt);
        if (!sheet.board) add_cut_marks(s, t, sheet.gap_mm);  // a board is cut around, not apart
    }
    if (sheet.footer_mm > 0) add_footer(s, sheet, page);
    return s;
}

Sheet snap_to_pixels(const Sheet& sheet, std::size_t page, double ppm, double* worst_size_change) {
    Sheet out = sheet;
    double worst = 0;
    for (PlacedTag& t : out.pages.at(page).tags) {
        const double cell_px = std::max(1.0, std::round(t.cell_mm * ppm));
        worst = std::max(worst, std::abs(cell_px / ppm - t.cell_mm) / t.cell_mm);
        const double grid_px = cell_px * t.cells.width;
        t.x_mm = std::round(t.centre_x_mm() * ppm - grid_px / 2) / ppm;
        t.y_mm = std::round(t.centre_y_mm() * ppm - grid_px / 2) / ppm;
        t.size_mm *= cell_px / ppm / t.cell_mm;
        t.cell_mm = cell_px / ppm;
    }
    if (worst_size_change) *worst_size_change = worst;
    return out;
}

}  // namespace chromatag::render
