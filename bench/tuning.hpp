#pragma once
// What tunes AprilTag alike with ChromaTag, for every bench that sets the two side by side.
#include <algorithm>
#include <cmath>

#include <opencv2/core.hpp>

#include "chromatag/palette.hpp"
#include "chromatag/tag.hpp"
#include "detect/channels.hpp"

namespace chromatag::bench {

// The palette's gap on the opponent channel: between the a-bit 1 colours'
// lower level and the a-bit 0 colours' higher.
inline int opponent_gap(const Palette& palette) {
    cv::Mat swatches(1, 4, CV_8UC3);
    for (int bits = 0; bits < 4; ++bits) {
        const auto& c = palette.swatches[static_cast<std::size_t>(bits)].srgb;
        swatches.at<cv::Vec3b>(0, bits) = cv::Vec3b(static_cast<uchar>(std::lround(c[2] * 255)), static_cast<uchar>(std::lround(c[1] * 255)),
                                                    static_cast<uchar>(std::lround(c[0] * 255)));
    }
    const cv::Mat levels = detect::opponent_channel(swatches);
    return std::min(levels.at<uchar>(0, kBitA), levels.at<uchar>(0, kBitA | kBitB)) -
           std::max(levels.at<uchar>(0, 0), levels.at<uchar>(0, kBitB));
}

// The floor (min_white_black_diff) that is the same share of the
// black-and-white print's 255 levels as ChromaTag's `chroma_floor` is of
// its palette's gap on the opponent channel: 63 for the sRGB palette's 30.
inline int april_floor_alike(const Palette& palette, int chroma_floor) {
    return static_cast<int>(std::lround(255.0 * chroma_floor / opponent_gap(palette)));
}

}  // namespace chromatag::bench
