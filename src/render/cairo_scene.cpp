#include "render/cairo_scene.hpp"

#include <algorithm>

#include "chromatag/units.hpp"

namespace chromatag::render {

cairo_status_t append_to_vector(void* closure, const unsigned char* data, unsigned int length) {
    auto* out = static_cast<std::vector<std::uint8_t>*>(closure);
    out->insert(out->end(), data, data + length);
    return CAIRO_STATUS_SUCCESS;
}

void draw_scene(cairo_t* cr, const Scene& scene, const InkTable& inks) {
    // Inks in order of first use: the quiet-zone squares go under the cells.
    std::vector<Ink> order;
    for (const Box& b : scene.boxes)
        if (b.ink != Ink::paper && std::find(order.begin(), order.end(), b.ink) == order.end()) order.push_back(b.ink);
    for (Ink ink : order) {
        for (const Box& b : scene.boxes)
            if (b.ink == ink) cairo_rectangle(cr, b.x, b.y, b.w, b.h);
        const Rgb& c = inks[static_cast<int>(ink)];
        cairo_set_source_rgb(cr, c[0], c[1], c[2]);
        cairo_fill(cr);
    }
    cairo_select_font_face(cr, kFontFamily, CAIRO_FONT_SLANT_NORMAL, CAIRO_FONT_WEIGHT_NORMAL);
    const Rgb& black = inks[static_cast<int>(Ink::black)];
    cairo_set_source_rgb(cr, black[0], black[1], black[2]);
    for (const TextRun& t : scene.texts) {
        cairo_set_font_size(cr, t.size_pt / kPtPerMm);
        cairo_move_to(cr, t.x, t.y);
        cairo_show_text(cr, t.text.c_str());
    }
}

}  // namespace chromatag::render
