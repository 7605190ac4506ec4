#include "detect/channels.hpp"

#include <algorithm>
#include <array>
#include <cmath>

#include <opencv2/imgproc.hpp>

namespace chromatag::detect {
namespace {

// sRGB (IEC 61966-2-1) to CIELab under D65, the formulas and constants
// OpenCV's BGR2Lab uses, reduced to one chroma channel: the detector needs
// a* of the whole frame and b* of a few quads, never L*, and a full Lab
// conversion of the frame cost more than the quad detection itself.
struct Tables {
    std::array<float, 256> linear{};  // 8-bit sRGB to linear light
    static constexpr int kSteps = 4096;
    std::array<float, kSteps + 2> f{};  // Lab's f(t) on [0, 1], linearly interpolated

    Tables() {
        for (int i = 0; i < 256; ++i) {
            const double v = i / 255.0;
            linear[static_cast<std::size_t>(i)] =
                static_cast<float>(v <= 0.04045 ? v / 12.92 : std::pow((v + 0.055) / 1.055, 2.4));
        }
        for (int i = 0; i <= kSteps + 1; ++i) {
            const double t = static_cast<double>(i) / kSteps;
            f[static_cast<std::size_t>(i)] = static_cast<float>(t > 0.008856 ? std::cbrt(t) : 7.787 * t + 16.0 / 116.0);
        }
    }
    float fn(float t) const {
        const float x = std::clamp(t, 0.0f, 1.0f) * kSteps;
        const int i = static_cast<int>(x);
        const float w = x - static_cast<float>(i);
        return f[static_cast<std::size_t>(i)] * (1 - w) + f[static_cast<std::size_t>(i) + 1] * w;
    }
};

const Tables& tables() {
    static const Tables t;
    return t;
}

// XYZ rows of the sRGB matrix, already divided by the D65 white.
constexpr float kX[3] = {0.412453f / 0.950456f, 0.357580f / 0.950456f, 0.180423f / 0.950456f};
constexpr float kY[3] = {0.212671f, 0.715160f, 0.072169f};
constexpr float kZ[3] = {0.019334f / 1.088754f, 0.119193f / 1.088754f, 0.950227f / 1.088754f};

template <typename Chroma>
cv::Mat channel(const cv::Mat& bgr, Chroma chroma) {
    const Tables& t = tables();
    cv::Mat out(bgr.size(), CV_8UC1);
    cv::parallel_for_(cv::Range(0, bgr.rows), [&](const cv::Range& rows) {
        for (int y = rows.start; y < rows.end; ++y) {
            const auto* src = bgr.ptr<cv::Vec3b>(y);
            auto* dst = out.ptr<std::uint8_t>(y);
            for (int x = 0; x < bgr.cols; ++x) {
                const float b = t.linear[src[x][0]], g = t.linear[src[x][1]], r = t.linear[src[x][2]];
                const float v = chroma(t, r, g, b);
                dst[x] = static_cast<std::uint8_t>(std::clamp(std::lround(v + 128.0f), 0L, 255L));
            }
        }
    });
    return out;
}

}  // namespace

cv::Mat a_channel(const cv::Mat& bgr) {
    return channel(bgr, [](const Tables& t, float r, float g, float b) {
        return 500.0f * (t.fn(kX[0] * r + kX[1] * g + kX[2] * b) - t.fn(kY[0] * r + kY[1] * g + kY[2] * b));
    });
}

cv::Mat b_channel(const cv::Mat& bgr, const cv::Rect& roi) {
    return channel(bgr(roi), [](const Tables& t, float r, float g, float b) {
        return 200.0f * (t.fn(kY[0] * r + kY[1] * g + kY[2] * b) - t.fn(kZ[0] * r + kZ[1] * g + kZ[2] * b));
    });
}

cv::Mat grey(const cv::Mat& frame) {
    if (frame.channels() == 1) return frame;
    cv::Mat g;
    cv::cvtColor(frame, g, frame.channels() == 4 ? cv::COLOR_BGRA2GRAY : cv::COLOR_BGR2GRAY);
    return g;
}

}  // namespace chromatag::detect
