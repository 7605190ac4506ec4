#pragma once
// The one drawing routine every surface shares: a page of the sheet onto a
// Cairo context whose user unit is the millimetre.
#include <cairo.h>

#include <array>
#include <cstdint>
#include <span>
#include <vector>

#include "chromatag/sheet.hpp"

namespace chromatag::render {

struct DrawStyle {
    bool crisp_cells = false;  // raster: cells already on whole pixels, no antialiasing
};

void draw_page(cairo_t* cr, const Sheet& sheet, std::size_t page, const DrawStyle& style);

// The sRGB values a display shows for the swatch of these cell bits.
std::array<double, 3> display_rgb(const Palette& palette, int bits);

// Collects a Cairo stream into memory.
cairo_status_t append_to_vector(void* closure, const unsigned char* data, unsigned int length);

}  // namespace chromatag::render
