// The camera after the light: optics, sensor noise, the 8-bit encode, the
// Bayer mosaic and JPEG (docs/simulation.md, steps 6 to 10).
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <stdexcept>
#include <vector>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "simulate/stages.hpp"

namespace chromatag {

std::vector<std::uint8_t> encode_jpeg(const cv::Mat& bgr, int quality) {
    if (quality < 1 || quality > 100) throw std::invalid_argument("JPEG quality must be 1..100");
    // OpenCV 4.6 cannot choose the sampling; its libjpeg defaults to 4:2:0
    // (tests/test_simulate.cpp reads it back from the SOF0 marker).
    std::vector<std::uint8_t> bytes;
    if (!cv::imencode(".jpg", bgr, bytes, {cv::IMWRITE_JPEG_QUALITY, quality}))
        throw std::runtime_error("OpenCV could not encode a JPEG");
    return bytes;
}

namespace simulate {
namespace {

// Optics: defocus spreads light, so it blurs linear values.
void optics(cv::Mat& frame, const Capture& capture) {
    if (capture.blur_sigma_px > 0) cv::GaussianBlur(frame, frame, cv::Size(), capture.blur_sigma_px);
}

// Sensor: read noise plus shot noise, whose variance grows with the signal.
void sensor_noise(cv::Mat& frame, const Capture& capture, cv::RNG& rng) {
    if (capture.noise <= 0) return;
    cv::Mat z(frame.size(), CV_32FC3);
    rng.fill(z, cv::RNG::NORMAL, 0.0, 1.0);
    const float k = static_cast<float>(capture.noise);
    for (int y = 0; y < frame.rows; ++y) {
        float* f = frame.ptr<float>(y);
        const float* g = z.ptr<float>(y);
        for (int i = 0; i < frame.cols * 3; ++i) f[i] += k * std::sqrt(1 + std::max(f[i], 0.0f)) * g[i];
    }
}

// Bayer: one colour per pixel, the other two interpolated back, which
// smears colour at edges, the very thing b* decoding reads.
cv::Mat mosaic(const cv::Mat& bgr8) {
    cv::Mat raw(bgr8.size(), CV_8UC1), out;
    for (int y = 0; y < bgr8.rows; ++y) {
        const cv::Vec3b* in = bgr8.ptr<cv::Vec3b>(y);
        std::uint8_t* r = raw.ptr<std::uint8_t>(y);
        for (int x = 0; x < bgr8.cols; ++x) {
            const int channel = (y % 2 == 0) ? (x % 2 == 0 ? 2 : 1) : (x % 2 == 0 ? 1 : 0);  // R G / G B
            r[x] = in[x][channel];
        }
    }
    cv::cvtColor(raw, out, cv::COLOR_BayerRGGB2BGR_EA);
    return out;
}

// JPEG: the codec halves chroma resolution and quantises it hardest.
cv::Mat jpeg(const cv::Mat& bgr8, int quality) {
    cv::Mat out = cv::imdecode(encode_jpeg(bgr8, quality), cv::IMREAD_COLOR);
    if (out.empty()) throw std::runtime_error("OpenCV could not decode its own JPEG");
    return out;
}

}  // namespace

cv::Mat develop(cv::Mat& frame, const Capture& capture, cv::RNG& rng) {
    optics(frame, capture);
    sensor_noise(frame, capture, rng);
    // Encode: the camera writes 8-bit sRGB.
    cv::Mat out = encode_to_srgb8(frame);
    if (capture.bayer) out = mosaic(out);
    if (capture.jpeg_quality > 0) out = jpeg(out, capture.jpeg_quality);
    return out;
}

}  // namespace simulate
}  // namespace chromatag
