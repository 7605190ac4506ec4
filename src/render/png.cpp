#include <png.h>

#include <cmath>
#include <memory>
#include <stdexcept>

#include "chromatag/render.hpp"
#include "chromatag/units.hpp"
#include "render/draw.hpp"

namespace chromatag {
namespace {

// The page with every tag moved to whole pixels and every cell a whole
// number of pixels wide, so cell edges are sharp and sizes exact in pixels.
Sheet snapped(const Sheet& sheet, std::size_t page, double dpi, double* worst) {
    Sheet out = sheet;
    const double px_per_mm = dpi / kMmPerInch;
    *worst = 0;
    for (PlacedTag& t : out.pages[page].tags) {
        const double cell_px = std::max(1.0, std::round(t.cell_mm * px_per_mm));
        *worst = std::max(*worst, std::abs(cell_px / px_per_mm - t.cell_mm) / t.cell_mm);
        t.x_mm = std::round(t.x_mm * px_per_mm) / px_per_mm;
        t.y_mm = std::round(t.y_mm * px_per_mm) / px_per_mm;
        t.cell_mm = cell_px / px_per_mm;
    }
    return out;
}

void append(png_structp png, png_bytep data, png_size_t length) {
    auto* out = static_cast<std::vector<std::uint8_t>*>(png_get_io_ptr(png));
    out->insert(out->end(), data, data + length);
}

struct EncodeInput {
    const unsigned char* pixels;  // Cairo RGB24 rows
    int width, height, stride;
    double dpi;
    const std::vector<std::uint8_t>* icc;
    std::string* manifest;
    png_byte* row;  // width * 3 bytes of scratch
};

// libpng reports errors by longjmp, so nothing with a destructor lives here.
bool encode(const EncodeInput& in, std::vector<std::uint8_t>* out) {
    png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, nullptr, nullptr, nullptr);
    if (!png) return false;
    png_infop info = png_create_info_struct(png);
    if (!info || setjmp(png_jmpbuf(png))) {
        png_destroy_write_struct(&png, &info);
        return false;
    }
    png_set_write_fn(png, out, append, nullptr);
    png_set_IHDR(png, info, static_cast<png_uint_32>(in.width), static_cast<png_uint_32>(in.height), 8,
                 PNG_COLOR_TYPE_RGB, PNG_INTERLACE_NONE, PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
    const auto ppm = static_cast<png_uint_32>(std::lround(in.dpi / 0.0254));
    png_set_pHYs(png, info, ppm, ppm, PNG_RESOLUTION_METER);
    png_set_iCCP(png, info, "sRGB", PNG_COMPRESSION_TYPE_BASE, in.icc->data(),
                 static_cast<png_uint_32>(in.icc->size()));
    png_text text{};
    text.compression = PNG_ITXT_COMPRESSION_zTXt;
    text.key = const_cast<char*>("chromatag-manifest");
    text.text = in.manifest->data();
    text.itxt_length = in.manifest->size();
    png_set_text(png, info, &text, 1);
    png_set_compression_level(png, 6);
    png_write_info(png, info);
    for (int y = 0; y < in.height; ++y) {
        const auto* px = reinterpret_cast<const std::uint32_t*>(in.pixels + static_cast<std::ptrdiff_t>(y) * in.stride);
        for (int x = 0; x < in.width; ++x) {
            in.row[x * 3 + 0] = static_cast<png_byte>((px[x] >> 16) & 0xff);
            in.row[x * 3 + 1] = static_cast<png_byte>((px[x] >> 8) & 0xff);
            in.row[x * 3 + 2] = static_cast<png_byte>(px[x] & 0xff);
        }
        png_write_row(png, in.row);
    }
    png_write_end(png, info);
    png_destroy_write_struct(&png, &info);
    return true;
}

}  // namespace

std::vector<std::uint8_t> render_png(const Sheet& sheet, std::size_t page, double dpi, PngReport* report) {
    double worst = 0;
    const Sheet s = snapped(sheet, page, dpi, &worst);
    if (report) report->worst_size_change = worst;

    const double px_per_mm = dpi / kMmPerInch;
    const int width = static_cast<int>(std::lround(sheet.paper.width_mm * px_per_mm));
    const int height = static_cast<int>(std::lround(sheet.paper.height_mm * px_per_mm));
    std::unique_ptr<cairo_surface_t, decltype(&cairo_surface_destroy)> surface(
        cairo_image_surface_create(CAIRO_FORMAT_RGB24, width, height), cairo_surface_destroy);
    if (cairo_surface_status(surface.get()) != CAIRO_STATUS_SUCCESS)
        throw std::runtime_error("cannot allocate a " + std::to_string(width) + "x" + std::to_string(height) +
                                 " image at " + std::to_string(dpi) + " dpi");
    cairo_t* cr = cairo_create(surface.get());
    cairo_scale(cr, px_per_mm, px_per_mm);
    render::draw_page(cr, s, page, {.crisp_cells = true});
    cairo_destroy(cr);
    cairo_surface_flush(surface.get());

    const std::vector<std::uint8_t> icc = Profile::srgb().icc();
    std::string manifest = manifest_json(sheet, static_cast<int>(page));
    std::vector<png_byte> row(static_cast<std::size_t>(width) * 3);
    const EncodeInput in{cairo_image_surface_get_data(surface.get()), width, height,
                         cairo_image_surface_get_stride(surface.get()), dpi, &icc, &manifest, row.data()};
    std::vector<std::uint8_t> out;
    if (!encode(in, &out)) throw std::runtime_error("PNG encoding failed");
    return out;
}

}  // namespace chromatag
