// The detector's options table: each knob's name, flag, range, default and
// help, read by the Detector, chromatag-detect and the Python module alike.
#include "chromatag/detector_options.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>

namespace chromatag {

namespace {

constexpr std::array<ChromaChannel, 3> kChannels = {ChromaChannel::opponent, ChromaChannel::lab_a,
                                                    ChromaChannel::opponent_and_lightness};
constexpr const char* kChannelWords[] = {"opponent", "lab_a", "opponent+lightness"};
constexpr const char* kModeWords[] = {"chroma", "april"};
constexpr std::array<ToneCurve, 2> kCurves = {ToneCurve::srgb, ToneCurve::linear};
constexpr const char* kCurveWords[] = {"srgb", "linear"};

// Accessors for the table's rows: a field of each type, by pointer to member.
template <auto Field>
OptionValue get_flag(const DetectorOptions& o) {
    return static_cast<bool>(o.*Field);
}
template <auto Field>
void set_flag(DetectorOptions& o, const OptionValue& v) {
    o.*Field = std::get<bool>(v);
}
template <auto Field>
OptionValue get_whole(const DetectorOptions& o) {
    return static_cast<long long>(o.*Field);
}
template <auto Field>
void set_whole(DetectorOptions& o, const OptionValue& v) {
    o.*Field = static_cast<int>(std::get<long long>(v));
}
template <auto Field>
OptionValue get_number(const DetectorOptions& o) {
    return static_cast<double>(o.*Field);
}
template <auto Field>
void set_number(DetectorOptions& o, const OptionValue& v) {
    using T = std::remove_reference_t<decltype(o.*Field)>;
    o.*Field = static_cast<T>(std::get<double>(v));
}
template <auto Field>
OptionValue get_unset_whole(const DetectorOptions& o) {
    return o.*Field ? OptionValue(static_cast<long long>(*(o.*Field))) : OptionValue();
}
template <auto Field>
void set_unset_whole(DetectorOptions& o, const OptionValue& v) {
    if (std::holds_alternative<std::monostate>(v)) (o.*Field).reset();
    else o.*Field = static_cast<int>(std::get<long long>(v));
}

OptionValue get_mode(const DetectorOptions& o) { return std::string(to_string(o.mode)); }
void set_mode(DetectorOptions& o, const OptionValue& v) { o.mode = *parse_tag_mode(std::get<std::string>(v)); }
OptionValue get_channel(const DetectorOptions& o) { return std::string(to_string(o.channel)); }
void set_channel(DetectorOptions& o, const OptionValue& v) { o.channel = *parse_chroma_channel(std::get<std::string>(v)); }
OptionValue get_curve(const DetectorOptions& o) { return std::string(to_string(o.tone_curve)); }
void set_curve(DetectorOptions& o, const OptionValue& v) { o.tone_curve = *parse_tone_curve(std::get<std::string>(v)); }

// retry_undecoded: every pass that searches undecoded regions again.
constexpr bool DetectorOptions::*kRetries[] = {&DetectorOptions::retry_lightness, &DetectorOptions::retry_full_resolution,
                                                &DetectorOptions::retry_grown, &DetectorOptions::code_b_full_resolution};
OptionValue get_retries(const DetectorOptions& o) {
    return std::all_of(std::begin(kRetries), std::end(kRetries), [&](auto f) { return o.*f; });
}
void set_retries(DetectorOptions& o, const OptionValue& v) {
    for (auto f : kRetries) o.*f = std::get<bool>(v);
}

using O = DetectorOptions;
using T = OptionType;

const DetectorOption kOptions[] = {
    {"mode", "mode", T::word, 0, 0, kModeWords, false, false, "chroma",
     "chroma: ChromaTags (a* searched, b* read in each quad); april: black-and-white AprilTags on grey", get_mode, set_mode},
    {"channel", "channel", T::word, 0, 0, kChannelWords, false, false, "opponent",
     "chroma mode's search channel: opponent (0.60 R - G + 0.40 B, fast), lab_a (CIELab a*, as the seed paper), "
     "opponent+lightness (every region again on the opponent channel less the luma; about twice the time)",
     get_channel, set_channel},
    {"min_white_black_diff", "min-diff", T::whole, 0, 255, {}, true, false, "30 in chroma mode, 5 in april mode",
     "libapriltag's min_white_black_diff: a tile whose levels span less is left out of the quad search",
     get_unset_whole<&O::min_white_black_diff>, set_unset_whole<&O::min_white_black_diff>},
    {"region_min_diff", "region-diff", T::whole, 0, 255, {}, true, false, "min_white_black_diff",
     "contrast a part of the frame needs to be searched at all", get_unset_whole<&O::region_min_diff>,
     set_unset_whole<&O::region_min_diff>},
    {"threads", "threads", T::whole, 1, 64, {}, false, false, "1", "detector threads", get_whole<&O::threads>,
     set_whole<&O::threads>},
    {"quad_decimate", "decimate", T::number, 1, 8, {}, false, false, "2",
     "libapriltag's quad_decimate: quads are sought on an image this many times smaller", get_number<&O::quad_decimate>,
     set_number<&O::quad_decimate>},
    {"quad_sigma", "quad-sigma", T::number, 0, 10, {}, false, false, "0",
     "libapriltag's quad_sigma: Gaussian blur of that image, sigma in pixels", get_number<&O::quad_sigma>,
     set_number<&O::quad_sigma>},
    {"refine_edges", "refine-edges", T::flag, 0, 0, {}, false, false, "on",
     "libapriltag's refine_edges: quad edges refitted on the full-resolution image", get_flag<&O::refine_edges>,
     set_flag<&O::refine_edges>},
    {"decode_sharpening", "decode-sharpening", T::number, 0, 10, {}, false, false, "0.25",
     "libapriltag's decode_sharpening: sharpening of the sampled bits", get_number<&O::decode_sharpening>,
     set_number<&O::decode_sharpening>},
    {"max_hamming", "max-hamming", T::whole, 0, 3, {}, false, false, "2",
     "bits corrected per channel (libapriltag corrects at most 3)", get_whole<&O::max_hamming>, set_whole<&O::max_hamming>},
    {"refine_corners", "refine-corners", T::flag, 0, 0, {}, false, false, "on",
     "corners refitted to the border's edges, placed in linear light on the full-resolution frame", get_flag<&O::refine_corners>,
     set_flag<&O::refine_corners>},
    {"tone_curve", "tone-curve", T::word, 0, 0, kCurveWords, false, false, "srgb",
     "how the frame's levels encode light, undone by the corner refit: srgb (cameras, image files) or linear (raw frames)",
     get_curve, set_curve},
    {"search_regions", "search-regions", T::flag, 0, 0, {}, false, false, "on",
     "search only the regions where the threshold finds contrast (a whole quad_decimate)", get_flag<&O::search_regions>,
     set_flag<&O::search_regions>},
    {"pairs_only", "pairs-only", T::flag, 0, 0, {}, false, false, "off",
     "chroma mode: report only tags whose code B was read too", get_flag<&O::pairs_only>, set_flag<&O::pairs_only>},
    {"average_noisy", "average-noisy", T::flag, 0, 0, {}, false, false, "on",
     "a noisy region decimated on block means rather than single pixels", get_flag<&O::average_noisy>,
     set_flag<&O::average_noisy>},
    {"upsample", "upsample", T::whole, 1, 2, {}, false, false, "1",
     "regions searched at this many times their size (2 with quad_decimate 1: the far setting)", get_whole<&O::upsample>,
     set_whole<&O::upsample>},
    {"retry_lightness", "retry-lightness", T::flag, 0, 0, {}, false, false, "on",
     "pass lightness, chroma mode: undecoded regions again on the opponent channel less the luma (casts, clipped light inks)",
     get_flag<&O::retry_lightness>, set_flag<&O::retry_lightness>},
    {"retry_full_resolution", "retry-full-resolution", T::flag, 0, 0, {}, false, false, "on",
     "pass full_resolution: small undecoded regions again without decimation (small or blurred tags)",
     get_flag<&O::retry_full_resolution>, set_flag<&O::retry_full_resolution>},
    {"retry_grown", "retry-grown", T::flag, 0, 0, {}, false, false, "on",
     "pass grown, april mode: undecoded regions again grown by a quarter (large cells)", get_flag<&O::retry_grown>,
     set_flag<&O::retry_grown>},
    {"search_code_b", "search-code-b", T::flag, 0, 0, {}, false, false, "on",
     "pass code_b, chroma mode: small regions with no tag searched for code B on its own channel, code A read inside",
     get_flag<&O::search_code_b>, set_flag<&O::search_code_b>},
    {"code_b_full_resolution", "code-b-full-resolution", T::flag, 0, 0, {}, false, false, "on",
     "pass code_b_full_resolution: code_b's undecoded regions again without decimation", get_flag<&O::code_b_full_resolution>,
     set_flag<&O::code_b_full_resolution>},
    {"retry_undecoded", "retry-undecoded", T::flag, 0, 0, {}, false, true, "on",
     "every second search of undecoded regions: retry_lightness, retry_full_resolution, retry_grown and code_b_full_resolution",
     get_retries, set_retries},
};

// An enum's word in the table's list, and back.
template <typename E, std::size_t N>
const char* word_of(const std::array<E, N>& values, const char* const (&words)[N], E v) {
    for (std::size_t i = 0; i < N; ++i)
        if (values[i] == v) return words[i];
    return "?";
}
template <typename E, std::size_t N>
std::optional<E> value_of(const std::array<E, N>& values, const char* const (&words)[N], std::string_view word) {
    for (std::size_t i = 0; i < N; ++i)
        if (word == words[i]) return values[i];
    return std::nullopt;
}

std::string number_text(double v) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%g", v);
    return buf;
}

}  // namespace

const char* to_string(ChromaChannel channel) { return word_of(kChannels, kChannelWords, channel); }
std::optional<ChromaChannel> parse_chroma_channel(std::string_view word) { return value_of(kChannels, kChannelWords, word); }
std::vector<std::string> chroma_channel_names() { return {std::begin(kChannelWords), std::end(kChannelWords)}; }

const char* to_string(ToneCurve curve) { return word_of(kCurves, kCurveWords, curve); }
std::optional<ToneCurve> parse_tone_curve(std::string_view word) { return value_of(kCurves, kCurveWords, word); }

std::span<const DetectorOption> detector_options() { return kOptions; }

const DetectorOption* find_detector_option(std::string_view name) {
    for (const DetectorOption& o : kOptions)
        if (o.name == name) return &o;
    return nullptr;
}

std::string check_option(const DetectorOption& option, const OptionValue& value) {
    if (std::holds_alternative<std::monostate>(value)) return option.may_be_unset ? "" : "must be set";
    const std::string range = number_text(option.min) + " to " + number_text(option.max);
    switch (option.type) {
    case OptionType::flag:
        return std::holds_alternative<bool>(value) ? "" : "must be on or off";
    case OptionType::whole: {
        const long long* v = std::get_if<long long>(&value);
        return v && static_cast<double>(*v) >= option.min && static_cast<double>(*v) <= option.max ? "" : "must be a whole number from " + range;
    }
    case OptionType::number: {
        const double* v = std::get_if<double>(&value);
        // Written to pass only a number in range: NaN fails both comparisons.
        return v && *v >= option.min && *v <= option.max ? "" : "must be a number from " + range;
    }
    case OptionType::word: {
        const std::string* v = std::get_if<std::string>(&value);
        if (v && std::find(option.words.begin(), option.words.end(), *v) != option.words.end()) return "";
        std::string known;
        for (const char* w : option.words) known += (known.empty() ? "" : ", ") + std::string(w);
        return "must be one of " + known;
    }
    }
    return "is of no known type";
}

std::string option_text(const OptionValue& value) {
    if (const bool* b = std::get_if<bool>(&value)) return *b ? "on" : "off";
    if (const long long* w = std::get_if<long long>(&value)) return std::to_string(*w);
    if (const double* n = std::get_if<double>(&value)) return number_text(*n);
    if (const std::string* s = std::get_if<std::string>(&value)) return "'" + *s + "'";
    return "unset";
}

}  // namespace chromatag
