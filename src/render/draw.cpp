#include "render/draw.hpp"

#include <string>

#include "chromatag/units.hpp"
#include "chromatag/version.hpp"

namespace chromatag::render {

std::array<double, 3> display_rgb(const Palette& palette, int bits) {
    const Swatch& s = palette.swatches[static_cast<std::size_t>(bits)];
    if (s.device.size() == 3) return {s.device[0], s.device[1], s.device[2]};
    const std::vector<double> rgb = CameraView(Profile::srgb()).srgb(s.device);
    return {rgb[0], rgb[1], rgb[2]};
}

cairo_status_t append_to_vector(void* closure, const unsigned char* data, unsigned int length) {
    auto* out = static_cast<std::vector<std::uint8_t>*>(closure);
    out->insert(out->end(), data, data + length);
    return CAIRO_STATUS_SUCCESS;
}

namespace {

// One path per colour, cells of a row merged into runs: compact files and no
// hairline seams between cells of the same colour.
void draw_cells(cairo_t* cr, const PlacedTag& tag, const std::array<std::array<double, 3>, 4>& rgb) {
    const int w = tag.cells.width;
    const double c = tag.cell_mm;
    // The quiet-zone colour (both bits set) underlies the whole grid.
    const auto& under = rgb[kBitA | kBitB];
    cairo_set_source_rgb(cr, under[0], under[1], under[2]);
    cairo_rectangle(cr, tag.x_mm, tag.y_mm, w * c, w * c);
    cairo_fill(cr);
    for (int bits = 0; bits < 3; ++bits) {
        bool any = false;
        for (int y = 0; y < w; ++y)
            for (int x = 0; x < w;) {
                if (tag.cells.at(x, y) != bits) {
                    ++x;
                    continue;
                }
                int end = x;
                while (end < w && tag.cells.at(end, y) == bits) ++end;
                cairo_rectangle(cr, tag.x_mm + x * c, tag.y_mm + y * c, (end - x) * c, c);
                any = true;
                x = end;
            }
        if (!any) continue;
        const auto& col = rgb[static_cast<std::size_t>(bits)];
        cairo_set_source_rgb(cr, col[0], col[1], col[2]);
        cairo_fill(cr);
    }
}

void draw_text(cairo_t* cr, double x, double y, double size_pt, const std::string& text) {
    cairo_select_font_face(cr, "DejaVu Sans", CAIRO_FONT_SLANT_NORMAL, CAIRO_FONT_WEIGHT_NORMAL);
    cairo_set_font_size(cr, size_pt / kPtPerMm);
    cairo_set_source_rgb(cr, 0.1, 0.1, 0.1);
    cairo_move_to(cr, x, y);
    cairo_show_text(cr, text.c_str());
}

}  // namespace

void draw_page(cairo_t* cr, const Sheet& sheet, std::size_t page, const DrawStyle& style) {
    cairo_set_source_rgb(cr, 1, 1, 1);
    cairo_paint(cr);

    std::array<std::array<double, 3>, 4> rgb;
    for (int bits = 0; bits < 4; ++bits) rgb[static_cast<std::size_t>(bits)] = display_rgb(sheet.palette, bits);

    const Page& p = sheet.pages.at(page);
    cairo_save(cr);
    if (style.crisp_cells) cairo_set_antialias(cr, CAIRO_ANTIALIAS_NONE);
    for (const PlacedTag& tag : p.tags) draw_cells(cr, tag, rgb);
    cairo_restore(cr);

    const double label_mm = sheet.label_pt / kPtPerMm;
    for (const PlacedTag& tag : p.tags)
        draw_text(cr, tag.x_mm, tag.y_mm + tag.cells.width * tag.cell_mm + label_mm * 1.2, sheet.label_pt, tag.label);

    char size[32];
    std::snprintf(size, sizeof size, "%.4g", sheet.tag_size_mm);
    const std::string footer = "ChromaTag " + sheet.family + ", size " + size +
                               " mm = edge where the black and white borders meet. Print at 100%.  Page " +
                               std::to_string(page + 1) + "/" + std::to_string(sheet.pages.size()) +
                               "  chromatag " + kVersion;
    draw_text(cr, 10, sheet.paper.height_mm - 5, 6, footer);
}

}  // namespace chromatag::render
