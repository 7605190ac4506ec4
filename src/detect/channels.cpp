#include "detect/channels.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <vector>

#include <opencv2/imgproc.hpp>

namespace chromatag::detect {
namespace {

// sRGB (IEC 61966-2-1) to CIELab under D65, with OpenCV's constants, reduced
// to one chroma channel in fixed point: the detector needs a* of the whole
// frame and b* of a few quads, never L*, and a full Lab conversion cost more
// than the quad detection itself. Within a level of the exact value
// (tests/test_channels.cpp).
struct Tables {
    std::array<std::uint32_t, 256> linear{};  // 8-bit sRGB to linear light, 0..65535
    std::vector<std::int16_t> f;              // Lab's f(t) for t = i/65535, in Q14 (half the cache of int32)

    Tables() : f(65536) {
        for (int i = 0; i < 256; ++i) {
            const double v = i / 255.0;
            const double lin = v <= 0.04045 ? v / 12.92 : std::pow((v + 0.055) / 1.055, 2.4);
            linear[static_cast<std::size_t>(i)] = static_cast<std::uint32_t>(std::lround(lin * 65535));
        }
        for (int i = 0; i < 65536; ++i) {
            const double t = i / 65535.0;
            const double ft = t > 0.008856 ? std::cbrt(t) : 7.787 * t + 16.0 / 116.0;
            f[static_cast<std::size_t>(i)] = static_cast<std::int16_t>(std::lround(ft * 16384));
        }
    }
};

const Tables& tables() {
    static const Tables t;
    return t;
}

// Rows of the sRGB to XYZ matrix over the D65 white, in Q15: a row times
// linear light (Q16) fits 32 bits unsigned.
constexpr std::uint32_t q(double v) { return static_cast<std::uint32_t>(v * 32768 + 0.5); }
constexpr std::uint32_t kX[3] = {q(0.412453 / 0.950456), q(0.357580 / 0.950456), q(0.180423 / 0.950456)};
constexpr std::uint32_t kY[3] = {q(0.212671), q(0.715160), q(0.072169)};
constexpr std::uint32_t kZ[3] = {q(0.019334 / 1.088754), q(0.119193 / 1.088754), q(0.950227 / 1.088754)};

inline std::size_t unit(std::uint32_t v) { return std::min<std::uint32_t>(v >> 15, 65535); }

// One chroma channel: `scale` * (f(P) - f(Q)) + 128 for rows P, Q of the matrix.
cv::Mat channel(const cv::Mat& bgr, const std::uint32_t (&p)[3], const std::uint32_t (&qrow)[3], int scale, int threads) {
    const Tables& t = tables();
    cv::Mat out(bgr.size(), CV_8UC1);
    const auto rows_of = [&](const cv::Range& rows) {
        const std::int16_t* f = t.f.data();
        for (int y = rows.start; y < rows.end; ++y) {
            const auto* src = bgr.ptr<cv::Vec3b>(y);
            auto* dst = out.ptr<std::uint8_t>(y);
            for (int x = 0; x < bgr.cols; ++x) {
                const std::uint32_t b = t.linear[src[x][0]], g = t.linear[src[x][1]], r = t.linear[src[x][2]];
                const int fp = f[unit(p[0] * r + p[1] * g + p[2] * b)];
                const int fq = f[unit(qrow[0] * r + qrow[1] * g + qrow[2] * b)];
                // f is Q14; the difference times `scale`, back to units, rounded.
                const int v = ((fp - fq) * scale + (1 << 13)) >> 14;
                dst[x] = static_cast<std::uint8_t>(std::clamp(v + 128, 0, 255));
            }
        }
    };
    if (threads > 1) cv::parallel_for_(cv::Range(0, bgr.rows), rows_of, threads);
    else rows_of(cv::Range(0, bgr.rows));
    return out;
}

}  // namespace

cv::Mat a_channel(const cv::Mat& bgr, int threads) { return channel(bgr, kX, kY, 500, threads); }

cv::Mat b_channel(const cv::Mat& bgr, const cv::Rect& roi) { return channel(bgr(roi), kY, kZ, 200, 1); }

cv::Mat grey(const cv::Mat& frame) {
    if (frame.channels() == 1) return frame;
    cv::Mat g;
    cv::cvtColor(frame, g, frame.channels() == 4 ? cv::COLOR_BGRA2GRAY : cv::COLOR_BGR2GRAY);
    return g;
}

}  // namespace chromatag::detect
