#include "detect/passes.hpp"

#include <algorithm>

#include "detect/regions.hpp"

namespace chromatag::detect {

const char* to_string(PassKind kind) {
    switch (kind) {
    case PassKind::primary: return "primary";
    case PassKind::lightness: return "lightness";
    case PassKind::full_resolution: return "full_resolution";
    case PassKind::grown: return "grown";
    case PassKind::code_b: return "code_b";
    case PassKind::code_b_full_resolution: return "code_b_full_resolution";
    }
    return "?";
}

std::vector<Pass> plan_retries(const DetectorOptions& o, const std::vector<cv::Rect>& regions,
                               const std::vector<cv::Rect>& undecoded, const cv::Rect& whole, int step, int& retried) {
    const bool chroma = o.mode == TagMode::chroma;
    std::vector<bool> again(undecoded.size(), false);
    std::vector<Pass> passes;
    // lightness. With the opponent+lightness channel, every region: the
    // lightness search is then part of the channel, not a retry.
    if (chroma && o.channel == ChromaChannel::opponent_and_lightness && !regions.empty()) {
        passes.push_back({PassKind::lightness, Channel::lightness, regions, false});
        std::fill(again.begin(), again.end(), true);
    } else if (chroma && o.retry_lightness && !undecoded.empty()) {
        passes.push_back({PassKind::lightness, Channel::lightness, undecoded, false});
        std::fill(again.begin(), again.end(), true);
    }
    const bool lightness = !passes.empty();
    // full_resolution: a quad that formed and did not decode may be a tag too small or
    // blurred for the decimated image (and under JPEG's 4:2:0 a chroma
    // channel has half the frame's resolution to begin with). Such a tag
    // lies in a small region.
    if (o.retry_full_resolution && step > 1) {
        std::vector<cv::Rect> small;
        for (std::size_t i = 0; i < undecoded.size(); ++i)
            if (std::max(undecoded[i].width, undecoded[i].height) <= kMaxFullResolutionSide * step) {
                small.push_back(undecoded[i]);
                again[i] = true;
            }
        if (!small.empty()) {
            passes.push_back({PassKind::full_resolution, Channel::search, small, true});
            if (lightness) passes.push_back({PassKind::full_resolution, Channel::lightness, small, true});
        }
    }
    // grown, april mode: a region holds the black border's edges and a tile
    // around them, but libapriltag's decoder also samples the white ring half
    // a cell outside the border; where cells are larger than about two
    // tiles that lies outside the region, and the quad fails to decode.
    if (!chroma && o.retry_grown) {
        std::vector<cv::Rect> grown;
        for (std::size_t i = 0; i < undecoded.size(); ++i)
            if (const cv::Rect g = grown_region(undecoded[i], whole, step, 0.25); g != undecoded[i]) {
                grown.push_back(g);
                again[i] = true;
            }
        if (!grown.empty()) passes.push_back({PassKind::grown, Channel::search, grown, false});
    }
    retried = static_cast<int>(std::count(again.begin(), again.end(), true));
    return passes;
}

std::vector<cv::Rect> plan_code_b(const std::vector<cv::Rect>& regions, const std::vector<Detection>& found, int step) {
    std::vector<cv::Rect> bare;
    for (const cv::Rect& r : regions)
        if (std::max(r.width, r.height) <= kMaxCodeBSide * step && std::min(r.width, r.height) >= kMinCodeBSide * step &&
            std::none_of(found.begin(), found.end(), [&](const Detection& d) { return r.contains(cv::Point(d.centre)); }))
            bare.push_back(r);
    return bare;
}

Pass plan_code_b_full_resolution(const DetectorOptions& o, const std::vector<cv::Rect>& undecoded, int step) {
    Pass p{PassKind::code_b_full_resolution, Channel::code_b, {}, true};
    if (o.code_b_full_resolution && step > 1) p.regions = undecoded;
    return p;
}

}  // namespace chromatag::detect
