#include "detect/channels.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <vector>

#include <opencv2/core/hal/intrin.hpp>
#include <opencv2/imgproc.hpp>

namespace chromatag::detect {
namespace {

// sRGB (IEC 61966-2-1) to CIELab under D65, with OpenCV's constants, reduced
// to one chroma channel in fixed point: the detector needs b* of a few
// thousand pixels a tag (and a* of the whole frame when asked for it), never
// L*, and a full Lab conversion cost more than the quad detection itself.
// Within a level of the exact value (tests/test_channels.cpp).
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

// One chroma channel of one pixel: `scale` * (f(P) - f(Q)) + 128 for rows
// P, Q of the matrix.
inline std::uint8_t chroma_pixel(const Tables& t, const std::uint8_t* bgr, const std::uint32_t (&p)[3],
                                 const std::uint32_t (&qrow)[3], int scale) {
    const std::int16_t* f = t.f.data();
    const std::uint32_t b = t.linear[bgr[0]], g = t.linear[bgr[1]], r = t.linear[bgr[2]];
    const int fp = f[unit(p[0] * r + p[1] * g + p[2] * b)];
    const int fq = f[unit(qrow[0] * r + qrow[1] * g + qrow[2] * b)];
    // f is Q14; the difference times `scale`, back to units, rounded.
    const int v = ((fp - fq) * scale + (1 << 13)) >> 14;
    return static_cast<std::uint8_t>(std::clamp(v + 128, 0, 255));
}

// The opponent channel's weights in Q8 on 8-bit sRGB: 0.60 R - G + 0.40 B,
// halved into 0..255. They sum to zero, so brightness alone never moves it.
constexpr int kOppR = 77, kOppB = 51, kOppG = 128;
static_assert(kOppR + kOppB == kOppG, "brightness must cancel");
static_assert(kOppG == 1 << 7, "the SIMD path shifts G by 7");
constexpr int kOppBias = 128 * 256 + 127;  // mid-grey at 128; keeps every sum in 16 bits unsigned

inline std::uint8_t opponent_pixel(int b, int g, int r) {
    return static_cast<std::uint8_t>((kOppR * r + kOppB * b + kOppBias - kOppG * g) >> 8);
}

void opponent_row(const std::uint8_t* src, std::uint8_t* dst, int n) {
    int x = 0;
#if CV_SIMD
    // 77 R + 51 B + bias stays below 65536 and 128 G below that sum, so
    // OpenCV's saturating 16-bit arithmetic never saturates here.
    const cv::v_uint16 wr = cv::vx_setall_u16(kOppR), wb = cv::vx_setall_u16(kOppB), bias = cv::vx_setall_u16(kOppBias);
    constexpr int lanes = cv::v_uint8::nlanes;
    for (; x + lanes <= n; x += lanes) {
        cv::v_uint8 b, g, r;
        cv::v_load_deinterleave(src + 3 * x, b, g, r);
        cv::v_uint16 b0, b1, g0, g1, r0, r1;
        cv::v_expand(b, b0, b1);
        cv::v_expand(g, g0, g1);
        cv::v_expand(r, r0, r1);
        const cv::v_uint16 lo = cv::v_shr<8>(cv::v_mul_wrap(r0, wr) + cv::v_mul_wrap(b0, wb) + bias - cv::v_shl<7>(g0));
        const cv::v_uint16 hi = cv::v_shr<8>(cv::v_mul_wrap(r1, wr) + cv::v_mul_wrap(b1, wb) + bias - cv::v_shl<7>(g1));
        cv::v_store(dst + x, cv::v_pack(lo, hi));
    }
#endif
    for (; x < n; ++x) dst[x] = opponent_pixel(src[3 * x], src[3 * x + 1], src[3 * x + 2]);
}

// One output row per input row, on `threads` threads.
template <typename Row>
cv::Mat per_row(const cv::Mat& bgr, int threads, Row row) {
    CV_Assert(bgr.type() == CV_8UC3);
    cv::Mat out(bgr.size(), CV_8UC1);
    const auto rows_of = [&](const cv::Range& rows) {
        for (int y = rows.start; y < rows.end; ++y) row(bgr.ptr<std::uint8_t>(y), out.ptr<std::uint8_t>(y), bgr.cols);
    };
    if (threads > 1) cv::parallel_for_(cv::Range(0, bgr.rows), rows_of, threads);
    else rows_of(cv::Range(0, bgr.rows));
    return out;
}

void a_row(const std::uint8_t* src, std::uint8_t* dst, int n) {
    const Tables& t = tables();
    for (int x = 0; x < n; ++x) dst[x] = chroma_pixel(t, src + 3 * x, kX, kY, 500);
}

// The opponent channel less the luma (0.299 R + 0.587 G + 0.114 B), scaled
// so that the RGB cube spans 0..255: 0.139 R - 0.730 G + 0.132 B + 186, in
// Q8. Only the search regions are computed, so plain integer arithmetic.
constexpr int kLightR = 35, kLightG = 187, kLightB = 34, kLightBias = 186 * 256 + 128;

void lightness_row(const std::uint8_t* src, std::uint8_t* dst, int n) {
    for (int x = 0; x < n; ++x) {
        const int v = (kLightR * src[3 * x + 2] + kLightB * src[3 * x] + kLightBias - kLightG * src[3 * x + 1]) >> 8;
        dst[x] = static_cast<std::uint8_t>(std::clamp(v, 0, 255));
    }
}

}  // namespace

ChannelRow lightness_row_fn() { return lightness_row; }
ChannelRow opponent_row_fn() { return opponent_row; }
ChannelRow a_row_fn() { return a_row; }

cv::Mat whole_channel(const cv::Mat& bgr, ChannelRow row, int threads) { return per_row(bgr, threads, row); }

void fill_channel(const cv::Mat& bgr, const cv::Rect& rect, ChannelRow row, cv::Mat& out) {
    CV_Assert(bgr.type() == CV_8UC3 && out.type() == CV_8UC1 && out.size() == bgr.size());
    const cv::Rect r = rect & cv::Rect(0, 0, bgr.cols, bgr.rows);
    for (int y = r.y; y < r.y + r.height; ++y) row(bgr.ptr<std::uint8_t>(y) + 3 * r.x, out.ptr<std::uint8_t>(y) + r.x, r.width);
}

cv::Mat opponent_channel(const cv::Mat& bgr, int threads) { return per_row(bgr, threads, opponent_row); }

cv::Mat a_channel(const cv::Mat& bgr, int threads) { return per_row(bgr, threads, a_row); }

int b_at(const cv::Mat& bgr, int x, int y) { return chroma_pixel(tables(), bgr.ptr<std::uint8_t>(y) + 3 * x, kY, kZ, 200); }

cv::Mat grey(const cv::Mat& frame) {
    if (frame.channels() == 1) return frame;
    cv::Mat g;
    cv::cvtColor(frame, g, frame.channels() == 4 ? cv::COLOR_BGRA2GRAY : cv::COLOR_BGR2GRAY);
    return g;
}

}  // namespace chromatag::detect
