// The palette chart: the a*b* plane as the camera sees it, every printable
// sample in its own colour, the four swatches and the thresholds between them.
#include <cairo.h>

#include <cmath>
#include <cstdio>
#include <stdexcept>

#include "chromatag/render.hpp"
#include "chromatag/tag.hpp"
#include "io/handles.hpp"
#include "render/cairo_scene.hpp"

namespace chromatag {

std::vector<std::uint8_t> render_palette_chart(const Palette& palette, const std::vector<GamutSample>& samples) {
    constexpr int kSize = 900, kPlot = 760, kLeft = 90, kTop = 60;
    constexpr double kRange = 128;
    const io::CairoSurface surface(cairo_image_surface_create(CAIRO_FORMAT_RGB24, kSize, kSize));
    io::CairoContext context(cairo_create(surface.get()));
    cairo_t* cr = context.get();
    const auto X = [&](double a) { return kLeft + (a + kRange) / (2 * kRange) * kPlot; };
    const auto Y = [&](double b) { return kTop + (kRange - b) / (2 * kRange) * kPlot; };

    cairo_set_source_rgb(cr, 1, 1, 1);
    cairo_paint(cr);
    cairo_select_font_face(cr, render::kFontFamily, CAIRO_FONT_SLANT_NORMAL, CAIRO_FONT_WEIGHT_NORMAL);
    cairo_set_line_width(cr, 1);
    for (int v = -120; v <= 120; v += 20) {
        cairo_set_source_rgb(cr, v == 0 ? 0.55 : 0.88, v == 0 ? 0.55 : 0.88, v == 0 ? 0.55 : 0.88);
        cairo_move_to(cr, X(v), Y(-kRange));
        cairo_line_to(cr, X(v), Y(kRange));
        cairo_move_to(cr, X(-kRange), Y(v));
        cairo_line_to(cr, X(kRange), Y(v));
        cairo_stroke(cr);
        char t[8];
        std::snprintf(t, sizeof t, "%d", v);
        cairo_set_source_rgb(cr, 0.3, 0.3, 0.3);
        cairo_set_font_size(cr, 13);
        cairo_move_to(cr, X(v) - 10, Y(-kRange) + 20);
        cairo_show_text(cr, t);
        cairo_move_to(cr, X(-kRange) - 40, Y(v) + 5);
        cairo_show_text(cr, t);
    }

    // Every sample in the colour the camera records for it.
    const CameraView camera(palette.profile);
    std::vector<double> device;
    for (const GamutSample& s : samples)
        device.insert(device.end(), s.device.begin(), s.device.begin() + palette.profile.channels());
    const std::vector<double> rgb = camera.srgb(device);
    for (std::size_t i = 0; i < samples.size(); ++i) {
        cairo_set_source_rgb(cr, rgb[3 * i], rgb[3 * i + 1], rgb[3 * i + 2]);
        cairo_rectangle(cr, X(samples[i].lab.a) - 1.5, Y(samples[i].lab.b) - 1.5, 3, 3);
        cairo_fill(cr);
    }

    // The thresholds the contrasts are measured across.
    const auto& w = palette.swatches;
    const double a_lo = std::max(w[0].lab.a, w[kBitB].lab.a), a_hi = std::min(w[kBitA].lab.a, w[3].lab.a);
    const double b_lo = std::max(w[0].lab.b, w[kBitA].lab.b), b_hi = std::min(w[kBitB].lab.b, w[3].lab.b);
    const double dash[] = {6, 4};
    cairo_set_dash(cr, dash, 2, 0);
    cairo_set_source_rgb(cr, 0.2, 0.2, 0.2);
    cairo_set_line_width(cr, 1.5);
    for (double a : {a_lo, a_hi}) {
        cairo_move_to(cr, X(a), Y(-kRange));
        cairo_line_to(cr, X(a), Y(kRange));
    }
    for (double b : {b_lo, b_hi}) {
        cairo_move_to(cr, X(-kRange), Y(b));
        cairo_line_to(cr, X(kRange), Y(b));
    }
    cairo_stroke(cr);
    cairo_set_dash(cr, nullptr, 0, 0);

    for (int bits = 0; bits < 4; ++bits) {
        const Swatch& s = w[static_cast<std::size_t>(bits)];
        cairo_new_path(cr);
        cairo_arc(cr, X(s.lab.a), Y(s.lab.b), 11, 0, 2 * M_PI);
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
        cairo_move_to(cr, X(s.lab.a) + (s.lab.a > 0 ? 16 : -16 - ext.width), Y(s.lab.b) + (s.lab.b > 0 ? -16 : 28));
        cairo_show_text(cr, t);
    }

    const Contrast c = palette.contrast();
    char title[160];
    std::snprintf(title, sizeof title, "%s: what it can print, as an sRGB camera sees it. Contrast a* %.1f, b* %.1f",
                  palette.profile.name().c_str(), c.a, c.b);
    cairo_set_source_rgb(cr, 0, 0, 0);
    cairo_set_font_size(cr, 17);
    cairo_move_to(cr, kLeft - 40, 35);
    cairo_show_text(cr, title);
    cairo_set_font_size(cr, 15);
    cairo_move_to(cr, X(0) - 10, kSize - 22);
    cairo_show_text(cr, "a*");
    cairo_move_to(cr, 15, Y(0) - 12);
    cairo_show_text(cr, "b*");
    context.reset();

    std::vector<std::uint8_t> out;
    if (cairo_surface_write_to_png_stream(surface.get(), render::append_to_vector, &out) != CAIRO_STATUS_SUCCESS)
        throw std::runtime_error("cannot encode the palette chart");
    return out;
}

}  // namespace chromatag
