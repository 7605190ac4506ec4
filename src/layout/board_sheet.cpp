// A board laid out on its page: the tags at the board's pitch, the block
// centred in the usable area; and the board read back off the sheet.
#include <algorithm>
#include <cmath>
#include <cstdio>

#include "chromatag/sheet.hpp"
#include "chromatag/units.hpp"

namespace chromatag {
namespace {

constexpr double kFooterMm = 24;  // as a sheet's: scale bar, palette patches, notes

std::string mm(double v) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.4g mm", v);
    return buf;
}

// What overflows, in words: "130 mm too wide and 12.5 mm too tall".
std::string overflow(double over_w, double over_h) {
    std::string s;
    if (over_w > 0) s = mm(over_w) + " too wide";
    if (over_h > 0) s += (s.empty() ? "" : " and ") + mm(over_h) + " too tall";
    return s;
}

}  // namespace

Sheet layout_board(const ChromaFamily& family, const std::vector<TagSpec>& specs, const Palette& palette,
                   const SheetOptions& options, BoardGrid grid, double spacing) {
    if (options.per_tag) throw LayoutError("a board is one page: it cannot be printed one tag a file");
    if (options.margin_mm < 0) throw LayoutError("margin must not be negative");
    check_codes_for_mode(specs, options.mode);
    const Board board = make_board(family, grid, options.tag_size_mm / 1000, spacing, specs);

    Sheet sheet;
    sheet.family = family.name();
    sheet.palette = palette;
    sheet.tag_size_mm = options.tag_size_mm;
    sheet.mode = options.mode;
    sheet.margin_mm = options.margin_mm;
    sheet.footer_mm = kFooterMm;
    sheet.paper = options.paper;
    if (options.landscape != (sheet.paper.width_mm > sheet.paper.height_mm))
        std::swap(sheet.paper.width_mm, sheet.paper.height_mm);

    const double cell = options.tag_size_mm / family.width_at_border();
    const double quiet = family.border_offset() * cell;  // the grid beyond the size square, each side
    const double pitch = options.tag_size_mm * (1 + spacing);
    const double block_w = board.size_m().width * 1000 + 2 * quiet, block_h = board.size_m().height * 1000 + 2 * quiet;
    const double usable_w = sheet.paper.width_mm - 2 * options.margin_mm;
    const double usable_h = sheet.paper.height_mm - 2 * options.margin_mm - sheet.footer_mm;
    if (block_w > usable_w + 1e-9 || block_h > usable_h + 1e-9) {
        std::string msg = "the " + std::to_string(grid.cols) + "x" + std::to_string(grid.rows) + " board of " +
                          mm(options.tag_size_mm) + " tags (" + mm(block_w) + " x " + mm(block_h) +
                          " with their quiet zones) does not fit on " + sheet.paper.name + ": it is " +
                          overflow(block_w - usable_w, block_h - usable_h) + " for the " + mm(usable_w) + " x " +
                          mm(usable_h) + " within " + mm(options.margin_mm) + " margins and the " + mm(sheet.footer_mm) +
                          " footer";
        if (block_h <= usable_w && block_w <= usable_h) msg += "; it fits in the other orientation";
        throw LayoutError(msg, LayoutError::Reason::does_not_fit);
    }

    BoardGeometry g;
    g.cols = grid.cols;
    g.rows = grid.rows;
    g.spacing = spacing;
    g.origin_x_mm = options.margin_mm + (usable_w - block_w) / 2 + quiet;
    g.origin_y_mm = options.margin_mm + (usable_h - block_h) / 2 + quiet;
    sheet.board = g;
    // No labels between the tags: the footer names the board; at the usual
    // spacing there is no room for text outside the quiet zones.
    sheet.gap_mm = pitch - options.tag_size_mm - 2 * quiet;
    Page page;
    for (const BoardTag& t : board.tags) {
        PlacedTag p;
        p.spec = t.spec;
        p.cells = compose(family, t.spec);
        p.cell_mm = cell;
        p.size_mm = options.tag_size_mm;
        p.x_mm = g.origin_x_mm + t.col * pitch - quiet;
        p.y_mm = g.origin_y_mm + t.row * pitch - quiet;
        page.tags.push_back(p);
    }
    sheet.pages.push_back(std::move(page));
    return sheet;
}

Board board_of(const Sheet& sheet) {
    if (!sheet.board || sheet.pages.size() != 1) throw std::invalid_argument("the sheet is not a board");
    std::vector<TagSpec> specs;
    for (const PlacedTag& t : sheet.pages.front().tags) specs.push_back(t.spec);
    return make_board(ChromaFamily::get(sheet.family), {sheet.board->cols, sheet.board->rows}, sheet.tag_size_mm / 1000,
                      sheet.board->spacing, specs);
}

}  // namespace chromatag
