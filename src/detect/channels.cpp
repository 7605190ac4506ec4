#include "detect/channels.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <vector>

#include <opencv2/core/hal/intrin.hpp>
#include <opencv2/imgproc.hpp>

#include "colour/srgb.hpp"

namespace chromatag::detect {
namespace {

// sRGB (IEC 61966-2-1) to CIELab under D65, with OpenCV's constants, reduced
// to one chroma channel in fixed point: the detector needs b* of a few
// thousand pixels a tag (and a* of the whole frame when asked for it), never
// L*, and a full Lab conversion costs more than the quad detection itself.
// Within a level of the exact value (tests/test_channels.cpp).
struct Tables {
    std::array<std::uint32_t, 256> linear{};  // 8-bit sRGB to linear light, 0..65535
    std::vector<std::int16_t> f;              // Lab's f(t) for t = i/65535, in Q14 (half the cache of int32)

    Tables() : f(65536) {
        for (int i = 0; i < 256; ++i) {
            const double v = i / 255.0;
            const double lin = srgb::decode(v);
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

// A weighted sum of the 8-bit sRGB values in Q8, signed weights:
// (bias + sum of w c) >> 8. The positive terms and the bias, and the
// negative terms, are summed apart, each within 16 bits unsigned and the
// second never above the first, so OpenCV's arithmetic never saturates.
template <int kR, int kG, int kB, int kBias>
void weighted_row(const std::uint8_t* src, std::uint8_t* dst, int n) {
    constexpr int kPos = (kR > 0 ? kR : 0) + (kG > 0 ? kG : 0) + (kB > 0 ? kB : 0);
    constexpr int kNeg = (kR < 0 ? -kR : 0) + (kG < 0 ? -kG : 0) + (kB < 0 ? -kB : 0);
    static_assert(255 * kPos + kBias < 65536 && 255 * kNeg <= kBias, "16-bit sums without saturation");
    static_assert((255 * kPos + kBias) >> 8 <= 255, "levels within 0..255");
    int x = 0;
#if CV_SIMD
    constexpr int lanes = cv::v_uint8::nlanes;
    const cv::v_uint16 bias = cv::vx_setall_u16(kBias);
    // One term: the channel times |w|, onto the positive or the negative sum.
    const auto add = [](int w, const cv::v_uint16& c, cv::v_uint16& pos, cv::v_uint16& neg) {
        if (w > 0) pos = pos + cv::v_mul_wrap(c, cv::vx_setall_u16(static_cast<std::uint16_t>(w)));
        else if (w < 0) neg = neg + cv::v_mul_wrap(c, cv::vx_setall_u16(static_cast<std::uint16_t>(-w)));
    };
    for (; x + lanes <= n; x += lanes) {
        cv::v_uint8 b, g, r;
        cv::v_load_deinterleave(src + 3 * x, b, g, r);
        cv::v_uint16 b0, b1, g0, g1, r0, r1;
        cv::v_expand(b, b0, b1);
        cv::v_expand(g, g0, g1);
        cv::v_expand(r, r0, r1);
        cv::v_uint16 pos0 = bias, pos1 = bias, neg0 = cv::vx_setzero_u16(), neg1 = cv::vx_setzero_u16();
        add(kR, r0, pos0, neg0), add(kG, g0, pos0, neg0), add(kB, b0, pos0, neg0);
        add(kR, r1, pos1, neg1), add(kG, g1, pos1, neg1), add(kB, b1, pos1, neg1);
        cv::v_store(dst + x, cv::v_pack(cv::v_shr<8>(pos0 - neg0), cv::v_shr<8>(pos1 - neg1)));
    }
#endif
    for (; x < n; ++x)
        dst[x] = static_cast<std::uint8_t>((kR * src[3 * x + 2] + kG * src[3 * x + 1] + kB * src[3 * x] + kBias) >> 8);
}

// The opponent channel: 0.60 R - G + 0.40 B, halved into 0..255, mid-grey
// at 128. The weights sum to zero, so brightness alone never moves it.
constexpr int kOppR = 77, kOppB = 51, kOppG = 128, kOppBias = 128 * 256 + 127;
static_assert(kOppR + kOppB == kOppG, "brightness must cancel");
constexpr auto opponent_row = weighted_row<kOppR, -kOppG, kOppB, kOppBias>;

// The opponent channel less the luma (0.299 R + 0.587 G + 0.114 B), scaled
// so that the RGB cube spans 0..255: 0.139 R - 0.730 G + 0.132 B + 186.
// The bias also centres the weights' rounding, so every colour is within
// a level of the definition.
constexpr auto lightness_row = weighted_row<35, -187, 34, 186 * 256 + 196>;

// Code B's search channel: 0.84 Y + Cr - 0.55 Cb (JPEG's YCbCr), that is
// 0.844 R + 0.257 G - 0.261 B, scaled so that the RGB cube spans 0..255.
// The chroma part runs from the border's colour (a- b-) to the ring's
// (a+ b+), as far as both palettes' colours lie; the luma part lifts
// white paper to the ring's level, so the border's edge has light on its
// whole outer side, not a one-cell ring.
constexpr auto code_b_row = weighted_row<159, 48, -49, 12495 + 128>;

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

}  // namespace

ChannelRow lightness_row_fn() { return lightness_row; }
ChannelRow code_b_row_fn() { return code_b_row; }
ChannelRow opponent_row_fn() { return opponent_row; }
ChannelRow a_row_fn() { return a_row; }

cv::Mat whole_channel(const cv::Mat& bgr, ChannelRow row, int threads) { return per_row(bgr, threads, row); }

void fill_channel(const cv::Mat& bgr, const cv::Rect& rect, ChannelRow row, cv::Mat& out, int filled_every) {
    CV_Assert(bgr.type() == CV_8UC3 && out.type() == CV_8UC1 && out.size() == bgr.size() && filled_every >= 0);
    const cv::Rect r = rect & cv::Rect(0, 0, bgr.cols, bgr.rows);
    for (int y = r.y; y < r.y + r.height; ++y)
        if (filled_every == 0 || y % filled_every != 0)
            row(bgr.ptr<std::uint8_t>(y) + 3 * r.x, out.ptr<std::uint8_t>(y) + r.x, r.width);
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
