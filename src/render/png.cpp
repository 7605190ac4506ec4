#include <png.h>
#include <zlib.h>

#include <cmath>
#include <cstring>
#include <stdexcept>

#include "chromatag/manifest.hpp"
#include "chromatag/render.hpp"
#include "chromatag/units.hpp"
#include "io/handles.hpp"
#include "render/raster.hpp"

namespace chromatag {
namespace {

void append(png_structp png, png_bytep data, png_size_t length) {
    auto* out = static_cast<std::vector<std::uint8_t>*>(png_get_io_ptr(png));
    out->insert(out->end(), data, data + length);
}

struct EncodeInput {
    const render::IndexedImage* image;
    const std::vector<render::Rgb>* colours;
    double dpi;
    const char* profile_name;
    const std::vector<std::uint8_t>* icc;
    std::string* manifest;
    png_byte* row;  // (width + 1) / 2 bytes of scratch
};

// libpng reports errors by longjmp, so nothing with a destructor is made
// after setjmp. Four bits a pixel, unfiltered: a page is mostly rows equal
// to the one above, which deflate's fastest level turns into a few long
// matches.
bool encode(const EncodeInput& in, std::vector<std::uint8_t>* out) {
    const io::PngWriter writer;
    if (!writer || setjmp(png_jmpbuf(writer.png()))) return false;
    png_structp png = writer.png();
    png_infop info = writer.info();
    const render::IndexedImage& img = *in.image;
    png_set_write_fn(png, out, append, nullptr);
    png_set_IHDR(png, info, static_cast<png_uint_32>(img.width), static_cast<png_uint_32>(img.height), 4,
                 PNG_COLOR_TYPE_PALETTE, PNG_INTERLACE_NONE, PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
    png_color plte[16];
    const std::size_t n = in.colours->size();
    for (std::size_t i = 0; i < n; ++i) {
        const auto& c = (*in.colours)[i];
        plte[i] = {static_cast<png_byte>(std::lround(c[0] * 255)), static_cast<png_byte>(std::lround(c[1] * 255)),
                   static_cast<png_byte>(std::lround(c[2] * 255))};
    }
    png_set_PLTE(png, info, plte, static_cast<int>(n));
    // Indices come from the ink table and are always in range; libpng's
    // per-pixel check of that costs more than compressing the page.
    png_set_check_for_invalid_index(png, 0);
    const auto ppm = static_cast<png_uint_32>(std::lround(in.dpi / 0.0254));
    png_set_pHYs(png, info, ppm, ppm, PNG_RESOLUTION_METER);
    png_set_iCCP(png, info, in.profile_name, PNG_COMPRESSION_TYPE_BASE, in.icc->data(),
                 static_cast<png_uint_32>(in.icc->size()));
    png_text text{};
    text.compression = PNG_ITXT_COMPRESSION_zTXt;
    text.key = const_cast<char*>(kManifestKey);
    text.text = in.manifest->data();
    text.itxt_length = in.manifest->size();
    png_set_text(png, info, &text, 1);
    // No filter: deflate's fastest level finds a row equal to the one above
    // as a few long matches, cheaper than filtering it to zeros first.
    png_set_filter(png, 0, PNG_NO_FILTERS);
    png_set_compression_level(png, 1);
    png_set_compression_buffer_size(png, 1 << 20);
    png_write_info(png, info);
    const int pairs = img.width / 2;
    for (int y = 0; y < img.height; ++y) {
        const std::uint8_t* px = img.index.data() + static_cast<std::size_t>(y) * img.width;
        // Most rows repeat the one above: pack only those that differ.
        if (y == 0 || std::memcmp(px, px - img.width, static_cast<std::size_t>(img.width)) != 0) {
            for (int i = 0; i < pairs; ++i) in.row[i] = static_cast<png_byte>((px[2 * i] << 4) | px[2 * i + 1]);
            if (img.width % 2) in.row[pairs] = static_cast<png_byte>(px[img.width - 1] << 4);
        }
        png_write_row(png, in.row);
    }
    png_write_end(png, info);
    return true;
}

}  // namespace

std::vector<std::uint8_t> render_png(const Sheet& sheet, std::size_t page, double dpi, PngReport* report) {
    // A board's description states its corners exactly: its cells are made
    // whole pixels by the resolution, not by changing their size (pHYs
    // holds the resolution to a pixel a metre: a few parts in 1e5).
    if (sheet.board && !sheet.pages.at(page).tags.empty()) {
        const double cell = sheet.pages[page].tags.front().cell_mm;
        dpi = std::max(1.0, std::round(cell * dpi / kMmPerInch)) * kMmPerInch / cell;
        dpi = static_cast<double>(std::lround(dpi / 0.0254)) * 0.0254;
    }
    if (report) report->dpi = dpi;
    const double ppm = dpi / kMmPerInch;
    double worst = 0;
    const Sheet snapped = render::snap_to_pixels(sheet, page, ppm, &worst);
    const render::IndexedImage img = render::rasterise(render::page_scene(snapped, page), ppm);
    if (report) report->worst_size_change = worst;

    // RGB devices get their own values and profile; others an sRGB proof.
    const bool own = render::device_is_rgb(sheet.palette);
    const std::vector<render::Rgb> colours = render::raster_colours(render::rgb_inks(sheet.palette, own));
    const Profile profile = own ? sheet.palette.profile : Profile::srgb();
    const std::vector<std::uint8_t> icc = profile.icc();
    // Places as snapped, the set as laid out: the run's other files name it too.
    Manifest stated = manifest_of(snapped, page, 1);
    stated.set = manifest_of(sheet, page, 1).set;
    std::string manifest = to_json(stated);
    std::vector<png_byte> row(static_cast<std::size_t>(img.width + 1) / 2);
    const std::string name = own ? profile.name() : "sRGB";
    const EncodeInput in{&img, &colours, dpi, name.c_str(), &icc, &manifest, row.data()};
    std::vector<std::uint8_t> out;
    if (!encode(in, &out)) throw std::runtime_error("PNG encoding failed");
    return out;
}

}  // namespace chromatag
