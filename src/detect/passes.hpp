#pragma once
// Planning the detector's search: its passes (docs/method.md's table), and
// the regions each hands libapriltag, from what the earlier passes found.
#include <vector>

#include <opencv2/core.hpp>

#include "chromatag/detect.hpp"

namespace chromatag::detect {

// The passes, in the order they run; each but the first has its own switch.
enum class PassKind {
    primary,                 // always: the search channel's regions with contrast (or the whole frame)
    lightness,               // chroma, retry_lightness: primary's undecoded regions on the opponent channel less luma
    full_resolution,         // retry_full_resolution: primary's small undecoded regions without decimation
    grown,                   // april, retry_grown: primary's undecoded regions grown by a quarter
    code_b,                  // chroma, search_code_b: small regions with no tag, for code B
    code_b_full_resolution,  // code_b_full_resolution: code_b's undecoded regions without decimation
};
const char* to_string(PassKind kind);

// The frame's channels a pass may search.
enum class Channel {
    search,     // the mode's: the opponent channel (or Lab a*) in chroma mode, grey in april mode
    lightness,  // the opponent channel less the luma (lightness, full_resolution)
    code_b,     // code B's border dark, its ring and the paper light (code_b, code_b_full_resolution)
};

// One search: a pass's regions on one channel.
struct Pass {
    PassKind kind = PassKind::primary;
    Channel channel = Channel::search;
    std::vector<cv::Rect> regions;
    bool full_resolution = false;  // libapriltag's decimation off
};

// The largest undecoded region full_resolution searches again without decimation,
// in decimated pixels a side: 128 px at quad_decimate 2 holds a tag of 40 px
// turned 45 degrees with its ring and a tile round it, and tags of 40 px
// and more decode decimated (docs/benchmarks.md, the JPEG sweep). A full
// resolution search costs step squared times the decimated one.
inline constexpr int kMaxFullResolutionSide = 64;
// The regions code_b searches, in decimated pixels a side. At
// most: a tag of code B that the opponent channel lost is small (its ring
// washed out by blur and 4:2:0 first), and a large region already has its
// tags or none. At least five threshold tiles: the region test adds a tile
// each side of what has contrast, so a narrower one holds at most three
// tiles of tag and ring, a tag under 20 px at quad_decimate 2, under 1.25
// decimated pixels a cell, which no decimated search finds. Most of a
// scene's small regions are narrower.
inline constexpr int kMaxCodeBSide = 64;
inline constexpr int kMinCodeBSide = 20;

// Passes lightness, full_resolution and grown, in the order they run, from
// the primary pass's `regions` and those of them left `undecoded`; `step` is quad_decimate's whole part. `retried` receives how many undecoded regions they search again.
// full_resolution searches the lightness channel too when lightness ran.
std::vector<Pass> plan_retries(const DetectorOptions& o, const std::vector<cv::Rect>& regions,
                               const std::vector<cv::Rect>& undecoded, const cv::Rect& whole, int step, int& retried);

// code_b's regions: the primary pass's between kMinCodeBSide and kMaxCodeBSide
// decimated pixels a side that hold no detection's centre.
std::vector<cv::Rect> plan_code_b(const std::vector<cv::Rect>& regions, const std::vector<Detection>& found, int step);

// code_b_full_resolution's pass, from code_b's undecoded regions; no regions when off.
Pass plan_code_b_full_resolution(const DetectorOptions& o, const std::vector<cv::Rect>& undecoded, int step);

}  // namespace chromatag::detect
