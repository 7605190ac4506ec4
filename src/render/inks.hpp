#pragma once
// What each ink is in a given writer's colour values.
#include <array>

#include "chromatag/palette.hpp"
#include "render/scene.hpp"

namespace chromatag::render {

using Rgb = std::array<double, 3>;
using InkTable = std::array<Rgb, kInks>;

// RGB values of the inks: with `device_values`, the device's own when its
// profile is RGB (the file then carries that profile); otherwise the sRGB
// proof of the printed colours.
inline InkTable rgb_inks(const Palette& palette, bool device_values) {
    InkTable t;
    t[static_cast<int>(Ink::paper)] = {1, 1, 1};
    t[static_cast<int>(Ink::black)] = {0, 0, 0};
    for (int bits = 0; bits < 4; ++bits) {
        const Swatch& s = palette.swatches[static_cast<std::size_t>(bits)];
        t[static_cast<int>(cell_ink(bits))] =
            device_values && s.device.size() == 3 ? Rgb{s.device[0], s.device[1], s.device[2]} : s.srgb;
    }
    return t;
}

// True when the files can carry the palette's own device values as RGB.
inline bool device_is_rgb(const Palette& palette) { return palette.profile.space() == DeviceSpace::rgb; }

}  // namespace chromatag::render
