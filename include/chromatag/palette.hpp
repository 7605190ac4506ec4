#pragma once
// The four colours of a ChromaTag, one per (a-bit, b-bit), chosen at the
// corners of the a*b* region the device can reproduce.
#include <array>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

#include "chromatag/colour.hpp"
#include "chromatag/export.hpp"

namespace chromatag {

struct Swatch {
    std::vector<double> device;  // device values 0..1, profile.channels() of them
    Lab lab;                     // as an sRGB camera sees them
    std::array<double, 3> srgb{};  // what the camera records, 0..1: the on-screen proof
};

// Per axis, the smallest gap between the colours whose bit is 1 and those
// whose bit is 0, in Lab units.
struct Contrast {
    double a = 0, b = 0;
    double min() const { return a < b ? a : b; }
};

// Indexed by cell bits: kBitA | kBitB (see tag.hpp).
struct CHROMATAG_EXPORT Palette {
    Profile profile = Profile::srgb();  // the device the values are for
    std::array<Swatch, 4> swatches;
    Contrast contrast() const;
};

CHROMATAG_EXPORT Contrast contrast_of(const std::array<Lab, 4>& by_bits);

// A colour of the device and how the camera sees it.
struct GamutSample {
    std::array<double, 4> device{};
    Lab lab;
};

struct GamutOptions {
    double ink_limit = 3.0;  // CMYK: largest total of the four inks (3.0 = 300%)
};

// "300%" or "300" as an ink limit (3.0); throws std::invalid_argument naming
// the text unless it is a percentage above 0 and at most 400.
CHROMATAG_EXPORT double parse_ink_limit(const std::string& text);

// What the device can print, as the camera sees it, on a coarse grid. RGB:
// the cube's surface at every fifth 8-bit value; grey: every fifth level.
// CMYK: the whole
// grid within the ink limit (the fourth ink lets colours inside the cube
// reach the edges of a*b*), C, M and Y in 1/16 steps, K in 1/8.
CHROMATAG_EXPORT std::vector<GamutSample> sample_gamut(const Profile& profile, const GamutOptions& options = {});

// The four samples that maximise the smaller of the a* and b* contrasts:
// an exact sweep over the samples, O(n log n).
CHROMATAG_EXPORT Palette choose_palette(const Profile& profile, const std::vector<GamutSample>& samples);
// The generator's choice: the sweep on sample_gamut(), then again, up to 8
// rounds until it settles, with the finer grid (8-bit steps for RGB, 1/64
// for C, M, Y and K) around each of the four colours found.
CHROMATAG_EXPORT Palette choose_palette(const Profile& profile, const GamutOptions& options = {});

// The least contrast a ChromaTag palette needs on each axis, in Lab units:
// below it the print and the camera leave too little for the codes to read.
inline constexpr double kMinChromaContrast = 10;

// A device whose palette is too weak to carry ChromaTags.
class CHROMATAG_EXPORT PaletteError : public std::invalid_argument {
public:
    using std::invalid_argument::invalid_argument;
};

// Throws PaletteError, naming the profile and both contrasts, when the
// palette's contrast is under kMinChromaContrast on either axis.
CHROMATAG_EXPORT void check_chroma_contrast(const Palette& palette);

// The paper's hard-coded sRGB colours, for comparison.
CHROMATAG_EXPORT Palette seed_palette();

// Black and white by the a-bit alone: a plain AprilTag of code A, for
// comparing the two systems on the same device (black is K alone on CMYK).
CHROMATAG_EXPORT Palette black_and_white_palette(const Profile& profile);

}  // namespace chromatag
