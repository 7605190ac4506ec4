#include "chromatag/sheet.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>

#include "chromatag/units.hpp"

namespace chromatag {
namespace {

std::string lower(std::string_view s) {
    std::string out(s);
    for (char& c : out) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    return out;
}

std::string format_mm(double mm) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.4g mm", mm);
    return buf;
}

}  // namespace

Paper paper_by_name(std::string_view name) {
    static const Paper kPapers[] = {
        {"A3", 297, 420}, {"A4", 210, 297}, {"A5", 148, 210}, {"Letter", 215.9, 279.4}, {"Legal", 215.9, 355.6}};
    const std::string key = lower(name);
    for (const Paper& p : kPapers)
        if (lower(p.name) == key) return p;
    if (auto x = key.find('x'); x != std::string::npos) {
        // WxH: the unit of the height applies to both when the width has none.
        std::string w(key.substr(0, x)), h(key.substr(x + 1));
        std::size_t unit_at = h.find_first_not_of("0123456789.");
        if (unit_at != std::string::npos && w.find_first_not_of("0123456789.") == std::string::npos)
            w += h.substr(unit_at);
        try {
            return {std::string(name), parse_length_mm(w), parse_length_mm(h)};
        } catch (const UnitError& e) {
            throw std::invalid_argument("bad paper size '" + std::string(name) + "': " + e.what());
        }
    }
    throw std::invalid_argument("unknown paper '" + std::string(name) +
                                "' (use A3, A4, A5, Letter, Legal or WxH such as 100x150mm)");
}

Sheet layout_sheet(const Family& family, const std::vector<TagSpec>& specs, const Palette& palette,
                   const SheetOptions& options) {
    if (!(options.tag_size_mm > 0)) throw LayoutError("tag size must be positive");
    Sheet sheet;
    sheet.family = family.name();
    sheet.paper = options.paper;
    sheet.palette = palette;
    sheet.tag_size_mm = options.tag_size_mm;

    const double cell = options.tag_size_mm / family.width_at_border();
    const double grid = cell * family.total_width();
    // Labels scale with the tag, within what stays legible and unobtrusive.
    sheet.label_pt = std::clamp(options.tag_size_mm * 0.2, 5.0, 9.0);
    const double label_h = sheet.label_pt / kPtPerMm * 1.8;
    const double gap = std::max(cell, 4.0);  // never less than one quiet zone

    const double usable_w = options.paper.width_mm - 2 * options.margin_mm;
    const double usable_h = options.paper.height_mm - 2 * options.margin_mm;
    const double pitch_x = grid + gap, pitch_y = grid + label_h + gap;
    const int cols = static_cast<int>(std::floor((usable_w + gap) / pitch_x));
    const int rows = static_cast<int>(std::floor((usable_h + gap) / pitch_y));
    if (cols < 1 || rows < 1)
        throw LayoutError("a " + format_mm(options.tag_size_mm) + " tag (" + format_mm(grid) +
                          " with its quiet zone) does not fit on " + options.paper.name + " within " +
                          format_mm(options.margin_mm) + " margins");

    // Centre the block of used columns on the page.
    const int used_cols = static_cast<int>(std::min<std::size_t>(static_cast<std::size_t>(cols), specs.size()));
    const double block_w = used_cols * grid + (used_cols - 1) * gap;
    const double x0 = (options.paper.width_mm - block_w) / 2;
    const double y0 = options.margin_mm;
    const std::size_t per_page = static_cast<std::size_t>(cols * rows);
    for (std::size_t i = 0; i < specs.size(); ++i) {
        if (i % per_page == 0) sheet.pages.emplace_back();
        const int slot = static_cast<int>(i % per_page);
        PlacedTag t;
        t.spec = specs[i];
        t.cells = compose(family, specs[i]);
        t.cell_mm = cell;
        t.size_mm = options.tag_size_mm;
        t.x_mm = x0 + (slot % cols) * pitch_x;
        t.y_mm = y0 + (slot / cols) * pitch_y;
        t.label = family.name() + "  " + to_string(specs[i]) + "  " + format_mm(options.tag_size_mm);
        sheet.pages.back().tags.push_back(std::move(t));
    }
    return sheet;
}

}  // namespace chromatag
