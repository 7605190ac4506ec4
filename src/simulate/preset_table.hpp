#pragma once
// The simulation presets as data: what each preset is for, then one row per
// capture, grouped by preset, in the order docs/simulation.md lists them.
// The columns are Capture's fields (simulate.hpp); roll and shift are 0 in
// every preset.
#include <string_view>

#include "chromatag/simulate.hpp"

namespace chromatag::simulate::table {

struct PresetRow {
    std::string_view name, description;
};

struct CaptureRow {
    std::string_view preset;
    Illuminant illuminant;
    bool white_balance;
    double exposure_ev, tilt_deg, edge_px, blur_sigma_px, noise;
    bool bayer;
    int jpeg_quality;
    std::string_view name;
};

inline constexpr PresetRow kPresets[] = {
    {"clean", "D65, white balanced, frontal, 120 px, no blur, noise or codec: the print as it is"},
    {"illuminants", "D65, A (tungsten) and F11 (fluorescent), each with and without white balance on the paper; frontal, 120 px"},
    {"exposure", "D65, frontal, 120 px, exposure -2 to +2 EV in linear light, clipped"},
    {"tilt", "D65, 120 px frontal width, the tag turned 30, 45 and 60 degrees about its horizontal axis"},
    {"distance", "D65, frontal, tag edge 200 px down to 10 px"},
    {"blur", "D65, frontal, 100 px, Gaussian defocus sigma 0.5 to 2.5 px"},
    {"noise", "D65, frontal, 120 px, sensor noise sigma 0.01 to 0.04 of full scale plus shot noise"},
    {"bayer", "D65, frontal, RGGB mosaic and OpenCV's edge-aware demosaic at 100 and 40 px"},
    {"jpeg", "D65, frontal, 100 px, JPEG 4:2:0 at quality 90, 70 and 50"},
    {"phone", "a phone under office light: F11 white balanced, +0.3 EV, 35 degrees, 80 px, blur 0.7, noise 0.01, Bayer, JPEG 80"},
    {"hard", "combinations at the edge of decoding, to tell systems apart: small tags with blur, JPEG, "
             "underexposure, noise or untreated coloured light"},
    {"default", "what CI runs on every tag of a family: the phone capture, and A white balanced at 90 px with JPEG 85"},
};

inline constexpr Illuminant D65 = Illuminant::d65, A = Illuminant::a, F11 = Illuminant::f11;
inline constexpr bool wb = true, no_wb = false, bayer = true, no_bayer = false;

inline constexpr CaptureRow kCaptures[] = {
    // preset       light balance    EV  tilt  edge  blur  noise  Bayer     JPEG  name
    {"clean",       D65,  wb,         0,    0,  120,    0,     0, no_bayer,    0, "D65, frontal, 120 px"},

    {"illuminants", D65,  wb,         0,    0,  120,    0,     0, no_bayer,    0, "D65, with white balance"},
    {"illuminants", D65,  no_wb,      0,    0,  120,    0,     0, no_bayer,    0, "D65, no white balance"},
    {"illuminants", A,    wb,         0,    0,  120,    0,     0, no_bayer,    0, "A, with white balance"},
    {"illuminants", A,    no_wb,      0,    0,  120,    0,     0, no_bayer,    0, "A, no white balance"},
    {"illuminants", F11,  wb,         0,    0,  120,    0,     0, no_bayer,    0, "F11, with white balance"},
    {"illuminants", F11,  no_wb,      0,    0,  120,    0,     0, no_bayer,    0, "F11, no white balance"},

    {"exposure",    D65,  wb,      -2.0,    0,  120,    0,     0, no_bayer,    0, "-2 EV"},
    {"exposure",    D65,  wb,      -1.5,    0,  120,    0,     0, no_bayer,    0, "-1.5 EV"},
    {"exposure",    D65,  wb,      -1.0,    0,  120,    0,     0, no_bayer,    0, "-1 EV"},
    {"exposure",    D65,  wb,      -0.5,    0,  120,    0,     0, no_bayer,    0, "-0.5 EV"},
    {"exposure",    D65,  wb,       0.5,    0,  120,    0,     0, no_bayer,    0, "+0.5 EV"},
    {"exposure",    D65,  wb,       1.0,    0,  120,    0,     0, no_bayer,    0, "+1 EV"},
    {"exposure",    D65,  wb,       1.5,    0,  120,    0,     0, no_bayer,    0, "+1.5 EV"},
    {"exposure",    D65,  wb,       2.0,    0,  120,    0,     0, no_bayer,    0, "+2 EV"},

    {"tilt",        D65,  wb,         0,   30,  120,    0,     0, no_bayer,    0, "30 degrees"},
    {"tilt",        D65,  wb,         0,   45,  120,    0,     0, no_bayer,    0, "45 degrees"},
    {"tilt",        D65,  wb,         0,   60,  120,    0,     0, no_bayer,    0, "60 degrees"},

    {"distance",    D65,  wb,         0,    0,  200,    0,     0, no_bayer,    0, "200 px"},
    {"distance",    D65,  wb,         0,    0,  140,    0,     0, no_bayer,    0, "140 px"},
    {"distance",    D65,  wb,         0,    0,  100,    0,     0, no_bayer,    0, "100 px"},
    {"distance",    D65,  wb,         0,    0,   70,    0,     0, no_bayer,    0, "70 px"},
    {"distance",    D65,  wb,         0,    0,   50,    0,     0, no_bayer,    0, "50 px"},
    {"distance",    D65,  wb,         0,    0,   35,    0,     0, no_bayer,    0, "35 px"},
    {"distance",    D65,  wb,         0,    0,   25,    0,     0, no_bayer,    0, "25 px"},
    {"distance",    D65,  wb,         0,    0,   18,    0,     0, no_bayer,    0, "18 px"},
    {"distance",    D65,  wb,         0,    0,   13,    0,     0, no_bayer,    0, "13 px"},
    {"distance",    D65,  wb,         0,    0,   10,    0,     0, no_bayer,    0, "10 px"},

    {"blur",        D65,  wb,         0,    0,  100,  0.5,     0, no_bayer,    0, "blur 0.5 px at 100 px"},
    {"blur",        D65,  wb,         0,    0,  100,  1.0,     0, no_bayer,    0, "blur 1 px at 100 px"},
    {"blur",        D65,  wb,         0,    0,  100,  1.5,     0, no_bayer,    0, "blur 1.5 px at 100 px"},
    {"blur",        D65,  wb,         0,    0,  100,  2.5,     0, no_bayer,    0, "blur 2.5 px at 100 px"},

    {"noise",       D65,  wb,         0,    0,  120,    0,  0.01, no_bayer,    0, "noise 0.01"},
    {"noise",       D65,  wb,         0,    0,  120,    0,  0.02, no_bayer,    0, "noise 0.02"},
    {"noise",       D65,  wb,         0,    0,  120,    0,  0.04, no_bayer,    0, "noise 0.04"},

    {"bayer",       D65,  wb,         0,    0,  100,    0,     0, bayer,       0, "Bayer at 100 px"},
    {"bayer",       D65,  wb,         0,    0,   40,    0,     0, bayer,       0, "Bayer at 40 px"},

    {"jpeg",        D65,  wb,         0,    0,  100,    0,     0, no_bayer,   90, "JPEG 90 at 100 px"},
    {"jpeg",        D65,  wb,         0,    0,  100,    0,     0, no_bayer,   70, "JPEG 70 at 100 px"},
    {"jpeg",        D65,  wb,         0,    0,  100,    0,     0, no_bayer,   50, "JPEG 50 at 100 px"},

    {"phone",       F11,  wb,       0.3,   35,   80,  0.7,  0.01, bayer,      80, "phone: F11, +0.3 EV, 35 degrees, 80 px, blur 0.7, noise 0.01, Bayer, JPEG 80"},

    // Where tags are lost: small, soft, dim, coloured, compressed at once.
    {"hard",        D65,  wb,         0,    0,   24,  1.0,     0, no_bayer,   70, "24 px, blur 1, JPEG 70"},
    {"hard",        A,    no_wb,      0,    0,   30,    0,  0.02, no_bayer,    0, "30 px, A without white balance, noise 0.02"},
    {"hard",        D65,  wb,      -1.5,    0,   40,    0,  0.03, bayer,       0, "40 px, -1.5 EV, noise 0.03, Bayer"},
    {"hard",        D65,  wb,         0,   60,   60,  1.5,     0, no_bayer,    0, "60 px, 60 degrees, blur 1.5"},
    {"hard",        D65,  wb,         0,    0,   20,    0,     0, bayer,      80, "20 px, Bayer, JPEG 80"},
    {"hard",        F11,  no_wb,      0,    0,   32,  1.0,     0, no_bayer,   60, "32 px, F11 without white balance, blur 1, JPEG 60"},

    // The phone capture again, as the phone preset has it.
    {"default",     F11,  wb,       0.3,   35,   80,  0.7,  0.01, bayer,      80, "phone: F11, +0.3 EV, 35 degrees, 80 px, blur 0.7, noise 0.01, Bayer, JPEG 80"},
    {"default",     A,    wb,         0,    0,   90,    0,     0, no_bayer,   85, "A, with white balance, 90 px, JPEG 85"},
};

// Every capture belongs to a listed preset.
constexpr bool every_capture_in_a_preset() {
    for (const CaptureRow& c : kCaptures) {
        bool listed = false;
        for (const PresetRow& p : kPresets) listed |= c.preset == p.name;
        if (!listed) return false;
    }
    return true;
}
static_assert(every_capture_in_a_preset());

}  // namespace chromatag::simulate::table
