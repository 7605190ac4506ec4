// The camera's colour: the sRGB curve, the light by Bradford, white balance
// and exposure (docs/simulation.md, steps 1 to 4).
#include <lcms2.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <stdexcept>
#include <vector>

#include "colour/srgb.hpp"
#include "simulate/stages.hpp"

namespace chromatag {

const char* to_string(Illuminant illuminant) {
    static constexpr const char* kNames[] = {"D65", "A", "F11"};  // Illuminant's order
    return kNames[static_cast<int>(illuminant)];
}

namespace simulate {
namespace {

// IEC 61966-2-1: linear sRGB to XYZ, D65.
const cv::Matx33d kSrgbToXyz(0.4124564, 0.3575761, 0.1804375,
                             0.2126729, 0.7151522, 0.0721750,
                             0.0193339, 0.1191920, 0.9503041);

cv::Vec3d xyz_of_white(double x, double y) { return {x / y, 1.0, (1 - x - y) / y}; }

cv::Vec3d white_xyz(Illuminant il) {
    switch (il) {
    case Illuminant::d65: return kSrgbToXyz * cv::Vec3d(1, 1, 1);  // exactly the sRGB white: D65 to D65 is the identity
    case Illuminant::a: return xyz_of_white(0.44757, 0.40745);
    case Illuminant::f11: return xyz_of_white(0.38052, 0.37713);
    }
    return kSrgbToXyz * cv::Vec3d(1, 1, 1);
}

// Little CMS's Bradford transform from D65 to the illuminant's white, as a
// matrix (the adaptation is linear, so its action on the unit vectors is it).
cv::Matx33d bradford_from_d65(Illuminant il) {
    const cv::Vec3d s = white_xyz(Illuminant::d65), d = white_xyz(il);
    const cmsCIEXYZ src{s[0], s[1], s[2]}, dst{d[0], d[1], d[2]};
    cv::Matx33d m;
    for (int c = 0; c < 3; ++c) {
        cmsCIEXYZ in{c == 0 ? 1.0 : 0.0, c == 1 ? 1.0 : 0.0, c == 2 ? 1.0 : 0.0}, out{};
        if (!cmsAdaptToIlluminant(&out, &src, &dst, &in)) throw std::runtime_error("Little CMS could not adapt to the illuminant");
        m(0, c) = out.X, m(1, c) = out.Y, m(2, c) = out.Z;
    }
    return m;
}

// An RGB matrix for pixels stored B, G, R.
cv::Matx33f to_bgr_order(const cv::Matx33d& rgb) {
    cv::Matx33f out;
    for (int r = 0; r < 3; ++r)
        for (int c = 0; c < 3; ++c) out(2 - r, 2 - c) = static_cast<float>(rgb(r, c));
    return out;
}

// The paper, measured where the print is paper by contract: its outer ring.
// The per-channel median ignores a label or cut mark reaching the edge.
cv::Vec3d paper_colour(const cv::Mat& linear_bgr, const cv::Matx33f& to_camera) {
    const int w = linear_bgr.cols, h = linear_bgr.rows;
    const int ring = std::max(2, std::min(w, h) / 32);
    std::vector<cv::Vec3f> px;
    for (int y = 0; y < h; ++y) {
        const bool edge_row = y < ring || y >= h - ring;
        const cv::Vec3f* row = linear_bgr.ptr<cv::Vec3f>(y);
        for (int x = 0; x < w; ++x)
            if (edge_row || x < ring || x >= w - ring) px.push_back(to_camera * row[x]);
    }
    cv::Vec3d out;
    for (int c = 0; c < 3; ++c) {
        std::vector<float> v(px.size());
        for (std::size_t i = 0; i < px.size(); ++i) v[i] = px[i][c];
        std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2), v.end());
        out[c] = v[v.size() / 2];
    }
    return out;  // B, G, R
}

}  // namespace

// Linear sRGB of a surface under D65 to the linear RGB a camera that assumes
// D65 records under `il`. Scaled so that the paper white's strongest channel
// just reaches full scale: the light is as bright as the camera's exposure
// wants, so that without white balance the paper is tinted, not clipped.
cv::Matx33d illuminant_matrix(Illuminant il) {
    const cv::Matx33d m = kSrgbToXyz.inv() * bradford_from_d65(il) * kSrgbToXyz;
    const cv::Vec3d white = m * cv::Vec3d(1, 1, 1);
    return m * (1.0 / std::max({white[0], white[1], white[2]}));
}

cv::Mat decode_to_linear(const cv::Mat& bgr8) {
    static const cv::Mat lut = [] {
        cv::Mat t(1, 256, CV_32F);
        for (int i = 0; i < 256; ++i) t.at<float>(i) = static_cast<float>(srgb::decode(i / 255.0));
        return t;
    }();
    cv::Mat out;
    cv::LUT(bgr8, lut, out);
    return out;
}

// Linear [0, 1] to 8-bit sRGB through a 16-bit table: a linear step of
// 1/65535 is a twentieth of an 8-bit step even where the curve is steepest.
cv::Mat encode_to_srgb8(const cv::Mat& linear) {
    static const std::vector<std::uint8_t> lut = [] {
        std::vector<std::uint8_t> t(65536);
        for (std::size_t i = 0; i < t.size(); ++i)
            t[i] = cv::saturate_cast<std::uint8_t>(std::lround(255 * srgb::encode(static_cast<double>(i) / 65535)));
        return t;
    }();
    cv::Mat out(linear.size(), CV_8UC3);
    for (int y = 0; y < linear.rows; ++y) {
        const float* in = linear.ptr<float>(y);
        std::uint8_t* o = out.ptr<std::uint8_t>(y);
        for (int i = 0; i < linear.cols * 3; ++i) {
            const float v = std::clamp(in[i], 0.0f, 1.0f);
            o[i] = lut[static_cast<std::size_t>(v * 65535.0f + 0.5f)];
        }
    }
    return out;
}

void clip01(cv::Mat& m) {
    cv::max(m, 0.0, m);
    cv::min(m, 1.0, m);
}

// Illuminant: the surface's colour under the other light, by Bradford,
// recorded by a camera that still assumes D65 (no spectra: see the doc).
// White balance: diagonal `gains` in camera RGB, as a camera applies them,
// so the reference is neutral again but saturated colours keep an error.
// Exposure: more or less light on the sensor, which saturates (clipped by
// the caller). One matrix, for pixels stored B, G, R.
cv::Matx33f camera_colour(const Capture& capture, const cv::Matx33d& illum, const cv::Matx33d& gains) {
    return to_bgr_order(std::pow(2.0, capture.exposure_ev) * gains * illum);
}

// Gains that make the paper neutral, relative to its strongest channel so
// that it returns to full scale.
cv::Matx33d paper_gains(const cv::Mat& linear_print, const cv::Matx33d& illum) {
    cv::Matx33d gains = cv::Matx33d::eye();
    const cv::Vec3d paper = paper_colour(linear_print, to_bgr_order(illum));  // B, G, R
    const double top = std::max({paper[0], paper[1], paper[2]});
    for (int c = 0; c < 3; ++c) gains(2 - c, 2 - c) = top / std::max(paper[c], 1e-6);
    return gains;
}

// Gains from the frame's brightest neutral pixels (a grey world is no
// good: Bradford is not diagonal in RGB, so a coloured mean can lose a
// channel under A). They bring that patch under the illuminant back to its
// colour as given (seen under D65), scaled so that white's strongest
// channel is at full scale again; under D65 they are 1. With no neutral
// pixel the patch is white itself.
cv::Matx33d neutral_gains(const cv::Mat& linear_bgr, const cv::Matx33d& illum) {
    std::vector<cv::Vec3f> grey;
    for (int y = 0; y < linear_bgr.rows; ++y) {
        const cv::Vec3f* row = linear_bgr.ptr<cv::Vec3f>(y);
        for (int x = 0; x < linear_bgr.cols; ++x) {
            const cv::Vec3f& p = row[x];
            const float hi = std::max({p[0], p[1], p[2]}), lo = std::min({p[0], p[1], p[2]});
            if (hi > 0 && hi - lo <= 0.1f * hi) grey.push_back(p);  // within 10% of grey
        }
    }
    cv::Vec3d patch(1, 1, 1);  // B, G, R
    if (!grey.empty()) {
        // The brightest 1%, by the per-channel median like the paper.
        const auto brighter = [](const cv::Vec3f& a, const cv::Vec3f& b) { return a[0] + a[1] + a[2] > b[0] + b[1] + b[2]; };
        const std::size_t k = std::max<std::size_t>(1, grey.size() / 100);
        std::nth_element(grey.begin(), grey.begin() + static_cast<std::ptrdiff_t>(k - 1), grey.end(), brighter);
        for (int c = 0; c < 3; ++c) {
            std::vector<float> v(k);
            for (std::size_t i = 0; i < k; ++i) v[i] = grey[i][c];
            std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(k / 2), v.end());
            patch[c] = v[k / 2];
        }
    }
    const cv::Vec3d given(patch[2], patch[1], patch[0]);  // R, G, B
    const cv::Vec3d lit = illum * given, white = illum * cv::Vec3d(1, 1, 1);
    cv::Vec3d ratio;
    double top = 0;
    for (int c = 0; c < 3; ++c) {
        ratio[c] = given[c] / std::max(lit[c], 1e-6);
        top = std::max(top, ratio[c] * white[c]);
    }
    cv::Matx33d gains = cv::Matx33d::eye();
    for (int c = 0; c < 3; ++c) gains(c, c) = ratio[c] / top;
    return gains;
}

}  // namespace simulate
}  // namespace chromatag
