#pragma once
// A scene as one palette index a pixel: inks 0..5, then antialiased text as
// grey levels of black over paper. Cells are whole pixels already (see
// page_scene), so boxes fill exact pixel spans.
#include <cstdint>
#include <vector>

#include "render/inks.hpp"
#include "render/scene.hpp"

namespace chromatag::render {

inline constexpr int kTextLevels = 10;                       // coverage steps of text
inline constexpr int kRasterColours = kInks + kTextLevels - 1;  // 15: fits 4 bits a pixel

struct IndexedImage {
    int width = 0, height = 0;
    std::vector<std::uint8_t> index;  // row-major, one byte a pixel
};

IndexedImage rasterise(const Scene& scene, double px_per_mm);

// The colour of each index for these inks.
std::vector<Rgb> raster_colours(const InkTable& inks);

}  // namespace chromatag::render
