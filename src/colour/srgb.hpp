#pragma once
// The sRGB transfer curve (IEC 61966-2-1), for the code that needs it on
// raw values rather than through a Little CMS transform: the detector's
// tables and the simulated camera.
#include <cmath>

namespace chromatag::srgb {

// An encoded value 0..1 to linear light 0..1.
inline double decode(double v) { return v <= 0.04045 ? v / 12.92 : std::pow((v + 0.055) / 1.055, 2.4); }
// Linear light 0..1 to an encoded value 0..1.
inline double encode(double v) { return v <= 0.0031308 ? v * 12.92 : 1.055 * std::pow(v, 1 / 2.4) - 0.055; }

}  // namespace chromatag::srgb
