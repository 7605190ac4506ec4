#pragma once
// The device cube's surface sampled evenly: a reference for the generator's
// search (tests compare it with an exhaustive sweep), not a second way for
// users to choose a palette.
#include <vector>

#include "chromatag/palette.hpp"

namespace chromatag {

// Samples of the surface of the device cube, `levels` a channel (for RGB the
// extremes of a* and b* lie on that surface).
std::vector<GamutSample> sample_gamut_surface(const Profile& profile, int levels);
// The sweep of choose_palette on those samples.
Palette choose_palette(const Profile& profile, int levels);

}  // namespace chromatag
