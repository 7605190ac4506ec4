#pragma once
// A page as a flat list of boxes and text runs in millimetres: what every
// writer draws. Built once per page from the sheet; the PDF and SVG writers
// hand it to Cairo, the PNG writer rasterises it into palette indices.
#include <cstdint>
#include <string>
#include <vector>

#include "chromatag/sheet.hpp"

namespace chromatag::render {

// What a box is printed with. Writers map inks to their own colour values.
enum class Ink : std::uint8_t { paper = 0, cell00, cell10, cell01, cell11, black };
inline Ink cell_ink(int bits) { return static_cast<Ink>(1 + bits); }
inline constexpr int kInks = 6;

struct Box {
    double x, y, w, h;  // mm, y down
    Ink ink;
};

struct TextRun {
    double x, y;  // mm, left end of the baseline
    double size_pt;
    std::string text;
};

struct Scene {
    double width_mm = 0, height_mm = 0;
    std::vector<Box> boxes;  // in painting order
    std::vector<TextRun> texts;
};

// The page's scene.
Scene page_scene(const Sheet& sheet, std::size_t page);

// The sheet with that page's tags fitted to a pixel grid for raster output:
// every cell a whole number of pixels wide, every grid on whole pixels as
// near its centre as that allows. The raster's manifest states this
// geometry, which is what the file holds. `worst_size_change` gets the
// largest relative change of a tag's size.
Sheet snap_to_pixels(const Sheet& sheet, std::size_t page, double px_per_mm, double* worst_size_change);

// The font every writer uses, so text measures the same everywhere.
inline constexpr const char* kFontFamily = "DejaVu Sans";

}  // namespace chromatag::render
