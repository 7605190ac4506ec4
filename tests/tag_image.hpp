#pragma once
// Test images drawn directly from a cell grid, independent of the renderers.
#include <cmath>

#include <opencv2/core.hpp>

#include "chromatag/palette.hpp"
#include "chromatag/tag.hpp"

inline cv::Vec3b bgr_of(const chromatag::Palette& p, int bits) {
    const auto& d = p.swatches[static_cast<std::size_t>(bits)].device;
    return {cv::saturate_cast<uchar>(d[2] * 255), cv::saturate_cast<uchar>(d[1] * 255), cv::saturate_cast<uchar>(d[0] * 255)};
}

// The grid at `px` pixels a cell, on white paper with `margin` pixels around.
inline cv::Mat draw_grid(const chromatag::CellGrid& g, const chromatag::Palette& p, int px, int margin) {
    const int side = g.width * px + 2 * margin;
    cv::Mat img(side, side, CV_8UC3, cv::Scalar(255, 255, 255));
    for (int y = 0; y < g.width; ++y)
        for (int x = 0; x < g.width; ++x)
            img(cv::Rect(margin + x * px, margin + y * px, px, px)).setTo(bgr_of(p, g.at(x, y)));
    return img;
}

// A tag as a white-balanced camera sees its print: each cell the swatch's
// sRGB (not its device values, which for a press profile are inks), `px`
// pixels a cell, `margin` of paper round it.
inline cv::Mat swatch_print(const chromatag::CellGrid& g, const chromatag::Palette& palette, int px, int margin) {
    cv::Mat print(g.width * px + 2 * margin, g.width * px + 2 * margin, CV_8UC3, cv::Scalar(255, 255, 255));
    for (int y = 0; y < g.width; ++y)
        for (int x = 0; x < g.width; ++x) {
            const auto& rgb = palette.swatches[g.at(x, y)].srgb;
            print(cv::Rect(margin + x * px, margin + y * px, px, px))
                .setTo(cv::Scalar(std::round(rgb[2] * 255), std::round(rgb[1] * 255), std::round(rgb[0] * 255)));
        }
    return print;
}
