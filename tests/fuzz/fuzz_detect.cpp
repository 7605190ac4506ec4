// The detector on any small frame. The first four bytes choose the frame
// and the detector; the rest are the pixels, row by row (zeros past the
// input's end):
//   byte 0, 1   width and height, 1 to 64 pixels
//   byte 2      bits 0-1 channels (1, 3, 4; 3 again), bit 2 april mode,
//               bits 3-4 chroma channel (opponent, lab_a, opponent and
//               lightness), bit 5 upsample 2, bit 6 pairs only, bit 7
//               quad_decimate 1 (else 2)
//   byte 3      bits 0-1 family (tag36h11, tag16h5, tag25h9), bit 2 no
//               corner refit, bit 3 no search regions
// Detection either throws std::invalid_argument (a frame it cannot take)
// or returns tags whose ids are in their families and corners finite.
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <map>
#include <memory>

#include "chromatag/detect.hpp"

using namespace chromatag;

namespace {

constexpr int kMaxSide = 64;

// Building a detector builds libapriltag's decode table (megabytes): the
// last few option sets' are kept.
constexpr std::size_t kKept = 8;

Detector& detector_for(std::uint8_t mode_bits, std::uint8_t family_bits) {
    static std::map<int, std::unique_ptr<Detector>> made;
    static const char* const kFamilies[] = {"tag36h11", "tag16h5", "tag25h9", "tag36h11"};
    const int key = (family_bits & 0x0f) << 8 | (mode_bits & 0xfc);
    if (made.size() >= kKept && !made.count(key)) made.clear();
    auto& d = made[key];
    if (!d) {
        DetectorOptions o;
        o.mode = mode_bits & 0x04 ? TagMode::april : TagMode::chroma;
        static constexpr ChromaChannel kChannels[] = {ChromaChannel::opponent, ChromaChannel::lab_a,
                                                      ChromaChannel::opponent_and_lightness, ChromaChannel::opponent};
        o.channel = kChannels[(mode_bits >> 3) & 3];
        o.upsample = mode_bits & 0x20 ? 2 : 1;
        o.pairs_only = (mode_bits & 0x40) != 0;
        o.quad_decimate = mode_bits & 0x80 ? 1.0f : 2.0f;
        o.refine_corners = (family_bits & 0x04) == 0;
        o.search_regions = (family_bits & 0x08) == 0;
        d = std::make_unique<Detector>(ChromaFamily::get(kFamilies[family_bits & 3]), o);
    }
    return *d;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    if (size < 4) return 0;
    const int w = 1 + data[0] % kMaxSide, h = 1 + data[1] % kMaxSide;
    static constexpr int kChannels[] = {1, 3, 4, 3};
    const int channels = kChannels[data[2] & 3];
    Detector& detector = detector_for(data[2], data[3]);
    cv::Mat frame(h, w, CV_8UC(channels), cv::Scalar::all(0));
    std::memcpy(frame.data, data + 4, std::min(size - 4, frame.total() * frame.elemSize()));
    try {
        for (const Detection& d : detector.detect(frame)) {
            if (d.a.id < 0 || static_cast<std::uint32_t>(d.a.id) >= detector.family().a().size()) __builtin_trap();
            if (d.b && (d.b->id < 0 || static_cast<std::uint32_t>(d.b->id) >= detector.family().b().size())) __builtin_trap();
            for (const cv::Point2d& c : d.corners)
                if (!std::isfinite(c.x) || !std::isfinite(c.y)) __builtin_trap();
        }
    } catch (const std::invalid_argument&) {
    }
    return 0;
}
