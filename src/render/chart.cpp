// The palette chart: the a*b* plane as the camera sees it, every printable
// sample in its own colour, the four swatches and the thresholds between them.
#include <cairo.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>

#include "chromatag/render.hpp"
#include "chromatag/tag.hpp"
#include "io/handles.hpp"
#include "render/cairo_scene.hpp"

namespace chromatag {
namespace {

constexpr int kSize = 900, kPlot = 760, kLeft = 90, kTop = 60;  // pixels
constexpr double kRange = 128;  // a* and b* run from -kRange to kRange

// Chart pixels of an a* and a b* value.
double chart_x(double a) { return kLeft + (a + kRange) / (2 * kRange) * kPlot; }
double chart_y(double b) { return kTop + (kRange - b) / (2 * kRange) * kPlot; }

// White paper, grid lines every 20 units (the axes darker) and their values.
void draw_grid(cairo_t* cr) {
    cairo_set_source_rgb(cr, 1, 1, 1);
    cairo_paint(cr);
    cairo_select_font_face(cr, render::kFontFamily, CAIRO_FONT_SLANT_NORMAL, CAIRO_FONT_WEIGHT_NORMAL);
    cairo_set_line_width(cr, 1);
    for (int v = -120; v <= 120; v += 20) {
        cairo_set_source_rgb(cr, v == 0 ? 0.55 : 0.88, v == 0 ? 0.55 : 0.88, v == 0 ? 0.55 : 0.88);
        cairo_move_to(cr, chart_x(v), chart_y(-kRange));
        cairo_line_to(cr, chart_x(v), chart_y(kRange));
        cairo_move_to(cr, chart_x(-kRange), chart_y(v));
        cairo_line_to(cr, chart_x(kRange), chart_y(v));
        cairo_stroke(cr);
        char t[8];
        std::snprintf(t, sizeof t, "%d", v);
        cairo_set_source_rgb(cr, 0.3, 0.3, 0.3);
        cairo_set_font_size(cr, 13);
        cairo_move_to(cr, chart_x(v) - 10, chart_y(-kRange) + 20);
        cairo_show_text(cr, t);
        cairo_move_to(cr, chart_x(-kRange) - 40, chart_y(v) + 5);
        cairo_show_text(cr, t);
    }
}

// Every sample in the colour the camera records for it.
void draw_samples(cairo_t* cr, const Palette& palette, const std::vector<GamutSample>& samples) {
    const CameraView camera(palette.profile);
    std::vector<double> device;
    for (const GamutSample& s : samples)
        device.insert(device.end(), s.device.begin(), s.device.begin() + palette.profile.channels());
    const std::vector<double> rgb = camera.srgb(device);
    for (std::size_t i = 0; i < samples.size(); ++i) {
        cairo_set_source_rgb(cr, rgb[3 * i], rgb[3 * i + 1], rgb[3 * i + 2]);
        cairo_rectangle(cr, chart_x(samples[i].lab.a) - 1.5, chart_y(samples[i].lab.b) - 1.5, 3, 3);
        cairo_fill(cr);
    }
}

// The thresholds the contrasts are measured across, dashed.
void draw_thresholds(cairo_t* cr, const Palette& palette) {
    const auto& w = palette.swatches;
    const double a_lo = std::max(w[0].lab.a, w[kBitB].lab.a), a_hi = std::min(w[kBitA].lab.a, w[3].lab.a);
    const double b_lo = std::max(w[0].lab.b, w[kBitA].lab.b), b_hi = std::min(w[kBitB].lab.b, w[3].lab.b);
    const double dash[] = {6, 4};
    cairo_set_dash(cr, dash, 2, 0);
    cairo_set_source_rgb(cr, 0.2, 0.2, 0.2);
    cairo_set_line_width(cr, 1.5);
    for (double a : {a_lo, a_hi}) {
        cairo_move_to(cr, chart_x(a), chart_y(-kRange));
        cairo_line_to(cr, chart_x(a), chart_y(kRange));
    }
    for (double b : {b_lo, b_hi}) {
        cairo_move_to(cr, chart_x(-kRange), chart_y(b));
        cairo_line_to(cr, chart_x(kRange), chart_y(b));
    }
    cairo_stroke(cr);
    cairo_set_dash(cr, nullptr, 0, 0);
}

// The four swatches as ringed discs, each labelled with its bits and a*b*.
void draw_swatches(cairo_t* cr, const Palette& palette) {
    for (int bits = 0; bits < 4; ++bits) {
        const Swatch& s = palette.swatches[static_cast<std::size_t>(bits)];
        cairo_new_path(cr);
        cairo_arc(cr, chart_x(s.lab.a), chart_y(s.lab.b), 11, 0, 2 * M_PI);
        cairo_set_source_rgb(cr, s.srgb[0], s.srgb[1], s.srgb[2]);
        cairo_fill_preserve(cr);
        cairo_set_source_rgb(cr, 0, 0, 0);
        cairo_set_line_width(cr, 2.5);
        cairo_stroke(cr);
        char t[64];
        std::snprintf(t, sizeof t, "a%d b%d  (%.0f, %.0f)", bits & 1, bits >> 1, s.lab.a, s.lab.b);
        // Labels outside the gamut, away from the centre.
        cairo_set_font_size(cr, 15);
        cairo_text_extents_t ext;
        cairo_text_extents(cr, t, &ext);
        cairo_move_to(cr, chart_x(s.lab.a) + (s.lab.a > 0 ? 16 : -16 - ext.width),
                      chart_y(s.lab.b) + (s.lab.b > 0 ? -16 : 28));
        cairo_show_text(cr, t);
    }
}

// The title with the profile and its contrasts, and the axes' names.
void draw_titles(cairo_t* cr, const Palette& palette) {
    const Contrast c = palette.contrast();
    char title[160];
    std::snprintf(title, sizeof title, "%s: what it can print, as an sRGB camera sees it. Contrast a* %.1f, b* %.1f",
                  palette.profile.name().c_str(), c.a, c.b);
    cairo_set_source_rgb(cr, 0, 0, 0);
    cairo_set_font_size(cr, 17);
    cairo_move_to(cr, kLeft - 40, 35);
    cairo_show_text(cr, title);
    cairo_set_font_size(cr, 15);
    cairo_move_to(cr, chart_x(0) - 10, kSize - 22);
    cairo_show_text(cr, "a*");
    cairo_move_to(cr, 15, chart_y(0) - 12);
    cairo_show_text(cr, "b*");
}

}  // namespace

std::vector<std::uint8_t> render_palette_chart(const Palette& palette, const std::vector<GamutSample>& samples) {
    const io::CairoSurface surface(cairo_image_surface_create(CAIRO_FORMAT_RGB24, kSize, kSize));
    io::CairoContext context(cairo_create(surface.get()));
    draw_grid(context.get());
    draw_samples(context.get(), palette, samples);
    draw_thresholds(context.get(), palette);
    draw_swatches(context.get(), palette);
    draw_titles(context.get(), palette);
    context.reset();

    std::vector<std::uint8_t> out;
    if (cairo_surface_write_to_png_stream(surface.get(), render::append_to_vector, &out) != CAIRO_STATUS_SUCCESS)
        throw std::runtime_error("cannot encode the palette chart");
    return out;
}

}  // namespace chromatag
