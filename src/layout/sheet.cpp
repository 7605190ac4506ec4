#include "chromatag/sheet.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "chromatag/units.hpp"
#include "common/text.hpp"

namespace chromatag {
namespace {

std::string format_mm(double mm) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.4g mm", mm);
    return buf;
}

constexpr double kFooterMm = 24;  // scale bar, palette patches, notes

// Sizes every tag of a sheet shares, in millimetres.
struct TagBox {
    double cell = 0;     // one cell
    double grid = 0;     // the cell grid, quiet zone included
    double label_h = 0;  // the label's line below the grid
};

// A tag composed, sized and labelled, its grid's top-left corner at (x, y).
struct Placer {
    const ChromaFamily& family;
    const SheetOptions& options;
    double cell;
    PlacedTag operator()(const TagSpec& spec, double x, double y) const {
        PlacedTag t;
        t.spec = spec;
        t.cells = compose(family, spec);
        t.cell_mm = cell;
        t.size_mm = options.tag_size_mm;
        t.x_mm = x;
        t.y_mm = y;
        t.label = family.name() + "  " + to_string(spec) + "  " + format_mm(options.tag_size_mm) +
                  (options.mode == TagMode::april ? "  AprilTag" : "");
        return t;
    }
};

// One page a tag, just big enough for the tag, its label and a margin of one gap.
void pages_per_tag(Sheet& sheet, const std::vector<TagSpec>& specs, const TagBox& box, const Placer& place) {
    const double gap = sheet.gap_mm;
    sheet.margin_mm = gap;
    sheet.paper = {"tag", box.grid + 2 * gap, box.grid + box.label_h + 2 * gap};
    for (const TagSpec& spec : specs) sheet.pages.push_back({{place(spec, gap, gap)}});
}

// The tags in a grid on the paper as oriented, row by row, as many pages as
// they need, the block of used columns centred; the footer below.
void pages_on_paper(Sheet& sheet, const std::vector<TagSpec>& specs, const SheetOptions& options, const TagBox& box,
                    const Placer& place) {
    const double gap = sheet.gap_mm, grid = box.grid;
    sheet.paper = options.paper;
    if (options.landscape != (sheet.paper.width_mm > sheet.paper.height_mm))
        std::swap(sheet.paper.width_mm, sheet.paper.height_mm);
    sheet.footer_mm = kFooterMm;
    const double usable_w = sheet.paper.width_mm - 2 * options.margin_mm;
    const double usable_h = sheet.paper.height_mm - 2 * options.margin_mm - sheet.footer_mm;
    const double pitch_x = grid + gap, pitch_y = grid + box.label_h + gap;
    // Capped: paper is at most 100 m, but a grid that large is still no page.
    const int cols = static_cast<int>(std::clamp(std::floor((usable_w + gap) / pitch_x), -1.0, 10000.0));
    const int rows = static_cast<int>(std::clamp(std::floor((usable_h + gap) / pitch_y), -1.0, 10000.0));
    if (cols < 1 || rows < 1 || usable_w < 60)
        throw LayoutError("a " + format_mm(options.tag_size_mm) + " tag (" + format_mm(grid) +
                              " with its quiet zone) does not fit on " + sheet.paper.name + " within " +
                              format_mm(options.margin_mm) + " margins and the " + format_mm(sheet.footer_mm) +
                              " footer",
                          LayoutError::Reason::does_not_fit);

    const int used_cols = static_cast<int>(std::min<std::size_t>(static_cast<std::size_t>(cols), specs.size()));
    const double block_w = used_cols * grid + (used_cols - 1) * gap;
    const double x0 = (sheet.paper.width_mm - block_w) / 2;
    const double y0 = options.margin_mm;
    const std::size_t per_page = static_cast<std::size_t>(cols * rows);
    for (std::size_t i = 0; i < specs.size(); ++i) {
        if (i % per_page == 0) sheet.pages.emplace_back();
        const int slot = static_cast<int>(i % per_page);
        sheet.pages.back().tags.push_back(place(specs[i], x0 + (slot % cols) * pitch_x, y0 + (slot / cols) * pitch_y));
    }
}

}  // namespace

Paper paper_by_name(std::string_view name) {
    static const Paper kPapers[] = {
        {"A3", 297, 420}, {"A4", 210, 297}, {"A5", 148, 210}, {"Letter", 215.9, 279.4}, {"Legal", 215.9, 355.6}};
    const std::string key = text::lower(name);
    for (const Paper& p : kPapers)
        if (text::lower(p.name) == key) return p;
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

std::string tag_file_stem(const std::string& family, const TagSpec& spec) {
    return family + "-" + std::to_string(spec.a) + (spec.a == spec.b ? "" : "_" + std::to_string(spec.b));
}

void check_codes_for_mode(const std::vector<TagSpec>& specs, TagMode mode) {
    if (mode != TagMode::april) return;
    for (const TagSpec& s : specs)
        if (s.a != s.b)
            throw LayoutError("AprilTags carry one code: '" + to_string(s) + "' is a ChromaTag pair",
                              LayoutError::Reason::two_codes_in_april);
}

Sheet layout_sheet(const ChromaFamily& family, const std::vector<TagSpec>& specs, const Palette& palette,
                   const SheetOptions& options) {
    if (!(options.tag_size_mm > 0)) throw LayoutError("tag size must be positive");
    if (options.margin_mm < 0) throw LayoutError("margin must not be negative");
    check_codes_for_mode(specs, options.mode);
    Sheet sheet;
    sheet.family = family.name();
    sheet.palette = palette;
    sheet.tag_size_mm = options.tag_size_mm;
    sheet.per_tag = options.per_tag;
    sheet.mode = options.mode;
    sheet.margin_mm = options.margin_mm;

    TagBox box;
    box.cell = options.tag_size_mm / family.width_at_border();
    box.grid = box.cell * family.total_width();
    // Labels scale with the tag, within what stays legible and unobtrusive.
    sheet.label_pt = std::clamp(options.tag_size_mm * 0.2, 5.0, 9.0);
    box.label_h = sheet.label_pt / kPtPerMm * 1.8;
    sheet.gap_mm = std::max(box.cell, 4.0);  // never less than one quiet zone

    const Placer place{family, options, box.cell};
    if (options.per_tag) pages_per_tag(sheet, specs, box, place);
    else pages_on_paper(sheet, specs, options, box, place);
    return sheet;
}

}  // namespace chromatag
