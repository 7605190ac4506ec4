#pragma once
// The detector's knobs (DetectorOptions) and the one table that names,
// ranges and explains each of them (detector_options()): the Detector checks
// its options against the table, and chromatag-detect's flags and the
// Python module's keywords are made from it.
#include <map>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

#include "chromatag/camera.hpp"
#include "chromatag/tag.hpp"
#include "chromatag/export.hpp"

namespace chromatag {

// Chroma mode's tile contrast floor, in channel levels. The palettes' gap on
// the opponent channel is about 120 levels (sRGB) and 70 (SWOP); on sRGB
// every simulated capture finds the same tags from 5 to 40 but for one tag
// in two rows (docs/benchmarks.md), and a higher floor leaves more of a
// natural scene out of the quad search.
inline constexpr int kChromaMinWhiteBlackDiff = 30;

// The channel chroma mode hands libapriltag (docs/method.md, the channels).
enum class ChromaChannel {
    opponent,                // 0.60 R - G + 0.40 B: a* to first order, a multiply-add a pixel
    lab_a,                   // CIELab a* itself, as the seed paper has it
    opponent_and_lightness,  // the opponent channel, then every region again on it less the luma
};
// "opponent", "lab_a", "opponent+lightness".
CHROMATAG_EXPORT const char* to_string(ChromaChannel channel);
CHROMATAG_EXPORT std::optional<ChromaChannel> parse_chroma_channel(std::string_view word);
CHROMATAG_EXPORT std::vector<std::string> chroma_channel_names();

// How the frame's 8-bit levels encode light. A lens blurs light, not
// levels: the corner refit undoes the curve to place edges where they are.
enum class ToneCurve {
    srgb,    // IEC 61966-2-1, what cameras and image files use
    linear,  // levels proportional to light (raw or linear machine-vision frames)
};
// "srgb", "linear".
CHROMATAG_EXPORT const char* to_string(ToneCurve curve);
CHROMATAG_EXPORT std::optional<ToneCurve> parse_tone_curve(std::string_view word);

// The knobs, named as libapriltag names its own. The search runs in passes,
// each with its own switch but the first; docs/method.md has the table of
// passes and why each exists.
struct DetectorOptions {
    TagMode mode = TagMode::chroma;                   // chroma: a* to libapriltag, b* read in each quad; april: grey
    ChromaChannel channel = ChromaChannel::opponent;  // chroma mode's search channel
    std::optional<int> min_white_black_diff;          // libapriltag's tile floor, 0..255; unset: 30 chroma, 5 april
    std::optional<int> region_min_diff;               // a region's contrast to be searched at all; unset: the tile floor
    int threads = 1;                                  // 1..64
    float quad_decimate = 2.0f;                       // libapriltag: quads sought on an image this much smaller, 1..8
    float quad_sigma = 0.0f;                          // libapriltag: Gaussian blur of that image, sigma in px, 0..10
    bool refine_edges = true;                         // libapriltag: quad edges refitted on the full image
    double decode_sharpening = 0.25;                  // libapriltag: sharpening of the sampled bits, 0..10
    int max_hamming = 2;                              // bits corrected per channel, 0..3
    bool refine_corners = true;                       // corners refitted to the border's edges in linear light
    ToneCurve tone_curve = ToneCurve::srgb;           // how the frame's levels encode light, for the refit
    bool search_regions = true;                       // only regions with contrast searched (whole quad_decimate)
    bool pairs_only = false;                          // chroma: only tags whose code B was read too
    bool average_noisy = true;                        // a noisy region decimated on block means (whole quad_decimate >= 2)
    int upsample = 1;                                 // regions searched at 1 or 2 times their size (2: "far")
    bool retry_lightness = true;                      // pass lightness: undecoded regions on opponent less luma
    bool retry_full_resolution = true;                // pass full_resolution: small undecoded regions undecimated
    bool retry_grown = true;                          // pass grown, april: undecoded regions grown by a quarter
    bool search_code_b = true;                        // pass code_b, chroma: small regions with no tag, for code B
    bool code_b_full_resolution = true;               // pass code_b_full_resolution: code_b's undecoded, undecimated
    // The camera (matrix and distortion, OpenCV's convention; camera.hpp):
    // the refit straightens its distortion out of each edge, and with a
    // tag size each detection gets its pose.
    std::optional<Camera> camera;
    double tag_size_m = 0;                            // edge where black and white borders meet, m (0.1 mm..100 m); 0: no pose
    std::map<int, double> tag_sizes_m;                // by code A id, for the tags whose size is not tag_size_m (read_tag_sizes)
};

// A value of one of the table's options.
using OptionValue = std::variant<std::monostate, bool, long long, double, std::string>;  // monostate: unset

enum class OptionType {
    flag,    // bool
    whole,   // long long, in [min, max]
    number,  // double, finite, in [min, max]
    word,    // std::string, one of words
};

// One row of the table. camera, tag_size_m and tag_sizes_m are not in it: a
// pose's inputs, checked by the Detector (check_camera, and the sizes' range).
struct CHROMATAG_EXPORT DetectorOption {
    std::string_view name;  // DetectorOptions' field, and the Python keyword
    std::string_view flag;  // chromatag-detect's long flag, without "--"
    OptionType type;
    double min = 0, max = 0;                // whole, number
    std::span<const char* const> words;     // word
    bool may_be_unset = false;              // unset (monostate) stands for default_text's rule
    // Sets other options rather than one field (retry_undecoded): reading it
    // says whether all of them are on.
    bool shorthand = false;
    std::string_view default_text;  // "2", "on", "30 in chroma mode, 5 in april mode"
    std::string_view help;          // one line
    OptionValue (*get)(const DetectorOptions&);
    void (*set)(DetectorOptions&, const OptionValue&);  // the value must pass check_option
};

// Every option, in DetectorOptions' order, shorthands last.
CHROMATAG_EXPORT std::span<const DetectorOption> detector_options();
// The row named `name`, or nullptr.
CHROMATAG_EXPORT const DetectorOption* find_detector_option(std::string_view name);
// Why `value` is not one `option` takes ("must be a whole number from 0 to
// 3"), or empty when it is. The caller names the option its own way.
CHROMATAG_EXPORT std::string check_option(const DetectorOption& option, const OptionValue& value);
// What an option is set to, as a user would write it ("2", "on", "unset").
CHROMATAG_EXPORT std::string option_text(const OptionValue& value);

}  // namespace chromatag
