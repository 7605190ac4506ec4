#include "render/raster.hpp"

#include <cairo.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <string>

#include "chromatag/sheet.hpp"
#include "chromatag/units.hpp"
#include "io/handles.hpp"

namespace chromatag::render {
namespace {

void fill_box(IndexedImage& img, const Box& b, double ppm) {
    const int x0 = std::clamp(static_cast<int>(std::lround(b.x * ppm)), 0, img.width);
    const int x1 = std::clamp(static_cast<int>(std::lround((b.x + b.w) * ppm)), 0, img.width);
    const int y0 = std::clamp(static_cast<int>(std::lround(b.y * ppm)), 0, img.height);
    const int y1 = std::clamp(static_cast<int>(std::lround((b.y + b.h) * ppm)), 0, img.height);
    // Marks thinner than a pixel still show as one.
    const int xe = std::max(x1, std::min(x0 + 1, img.width)), ye = std::max(y1, std::min(y0 + 1, img.height));
    for (int y = y0; y < ye; ++y)
        std::memset(img.index.data() + static_cast<std::size_t>(y) * img.width + x0, static_cast<int>(b.ink), xe - x0);
}

// Every font option set: Cairo resolves a font face once a process, with
// the options of whichever surface first draws it (the SVG writer's, when
// it runs first), so options left to the surface would make a PNG's text
// depend on what else the process drew.
void set_font(cairo_t* cr) {
    cairo_select_font_face(cr, kFontFamily, CAIRO_FONT_SLANT_NORMAL, CAIRO_FONT_WEIGHT_NORMAL);
    cairo_font_options_t* o = cairo_font_options_create();
    cairo_font_options_set_antialias(o, CAIRO_ANTIALIAS_GRAY);
    cairo_font_options_set_subpixel_order(o, CAIRO_SUBPIXEL_ORDER_DEFAULT);
    cairo_font_options_set_hint_style(o, CAIRO_HINT_STYLE_NONE);
    cairo_font_options_set_hint_metrics(o, CAIRO_HINT_METRICS_OFF);
    cairo_set_font_options(cr, o);
    cairo_font_options_destroy(o);
}

// Text through Cairo onto a small coverage mask, then into the page as
// grey levels. Text only ever sits on paper.
void draw_text(IndexedImage& img, const TextRun& t, double ppm, cairo_t* measure) {
    const double size_px = t.size_pt / kPtPerMm * ppm;
    cairo_set_font_size(measure, size_px);
    cairo_text_extents_t ext;
    cairo_text_extents(measure, t.text.c_str(), &ext);
    const int pad = 2;
    const int w = static_cast<int>(std::ceil(ext.width)) + 2 * pad, h = static_cast<int>(std::ceil(ext.height)) + 2 * pad;
    if (w <= 2 * pad || h <= 2 * pad) return;
    const io::CairoSurface mask(cairo_image_surface_create(CAIRO_FORMAT_A8, w, h));
    const io::CairoContext cr(cairo_create(mask.get()));
    set_font(cr.get());
    cairo_set_font_size(cr.get(), size_px);
    // Origin so that the baseline start lands on a whole pixel of the page.
    const int ox = static_cast<int>(std::lround(t.x * ppm + ext.x_bearing)) - pad;
    const int oy = static_cast<int>(std::lround(t.y * ppm + ext.y_bearing)) - pad;
    cairo_move_to(cr.get(), t.x * ppm - ox, t.y * ppm - oy);
    cairo_show_text(cr.get(), t.text.c_str());
    cairo_surface_flush(mask.get());
    const unsigned char* data = cairo_image_surface_get_data(mask.get());
    const int stride = cairo_image_surface_get_stride(mask.get());
    for (int y = 0; y < h; ++y) {
        const int py = oy + y;
        if (py < 0 || py >= img.height) continue;
        for (int x = 0; x < w; ++x) {
            const int px = ox + x;
            if (px < 0 || px >= img.width) continue;
            const int level = (data[y * stride + x] * kTextLevels + 127) / 255;
            if (level == 0) continue;
            img.index[static_cast<std::size_t>(py) * img.width + px] =
                static_cast<std::uint8_t>(level == kTextLevels ? static_cast<int>(Ink::black) : kInks - 1 + level);
        }
    }
}

}  // namespace

IndexedImage rasterise(const Scene& scene, double ppm) {
    IndexedImage img;
    const double w = std::round(scene.width_mm * ppm), h = std::round(scene.height_mm * ppm);
    if (!(w >= 1 && h >= 1 && w <= 200000 && h <= 200000 && w * h <= 2e9))
        throw LayoutError("a page of " + std::to_string(w) + " x " + std::to_string(h) +
                              " pixels is out of range (at most 200000 a side, 2e9 in all)",
                          LayoutError::Reason::page_too_large);
    img.width = static_cast<int>(w);
    img.height = static_cast<int>(h);
    img.index.assign(static_cast<std::size_t>(img.width) * img.height, static_cast<std::uint8_t>(Ink::paper));
    for (const Box& b : scene.boxes) fill_box(img, b, ppm);
    const io::CairoSurface scratch(cairo_image_surface_create(CAIRO_FORMAT_A8, 1, 1));
    const io::CairoContext measure(cairo_create(scratch.get()));
    set_font(measure.get());
    for (const TextRun& t : scene.texts) draw_text(img, t, ppm, measure.get());
    return img;
}

std::vector<Rgb> raster_colours(const InkTable& inks) {
    std::vector<Rgb> out(inks.begin(), inks.end());
    const Rgb& paper = inks[static_cast<int>(Ink::paper)];
    const Rgb& black = inks[static_cast<int>(Ink::black)];
    for (int level = 1; level < kTextLevels; ++level) {
        const double a = static_cast<double>(level) / kTextLevels;
        out.push_back({paper[0] * (1 - a) + black[0] * a, paper[1] * (1 - a) + black[1] * a, paper[2] * (1 - a) + black[2] * a});
    }
    return out;
}

}  // namespace chromatag::render
