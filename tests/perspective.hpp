#pragma once
// A tag seen by a pinhole camera at a known pose, rendered with 8x8
// supersampling, with its true corners: ground truth for pose and corners.
// The print's coordinates are continuous (print pixel i spans [i, i+1));
// the frame's, K and the corners are OpenCV's (pixel i's centre at i), as
// the detector reports them.
#include <array>
#include <algorithm>
#include <cmath>
#include <cstdint>

#include <opencv2/imgproc.hpp>

#include "chromatag/chroma_family.hpp"

struct PerspectiveScene {
    cv::Mat frame;                        // 8-bit BGR
    std::array<cv::Point2d, 4> corners;   // of the size square: tag-image TL, TR, BR, BL
};

inline cv::Matx33d rotation_xyz(double rx_deg, double ry_deg, double rz_deg) {
    const double a = rx_deg * CV_PI / 180, b = ry_deg * CV_PI / 180, c = rz_deg * CV_PI / 180;
    const cv::Matx33d Rx(1, 0, 0, 0, std::cos(a), -std::sin(a), 0, std::sin(a), std::cos(a));
    const cv::Matx33d Ry(std::cos(b), 0, std::sin(b), 0, 1, 0, -std::sin(b), 0, std::cos(b));
    const cv::Matx33d Rz(std::cos(c), -std::sin(c), 0, std::sin(c), std::cos(c), 0, 0, 0, 1);
    return Rz * Ry * Rx;
}

// 8-bit sRGB to linear light and back (IEC 61966-2-1).
inline cv::Mat to_linear(const cv::Mat& srgb8) {
    cv::Mat lut(1, 256, CV_32F), out;
    for (int i = 0; i < 256; ++i) {
        const double v = i / 255.0;
        lut.at<float>(i) = static_cast<float>(v <= 0.04045 ? v / 12.92 : std::pow((v + 0.055) / 1.055, 2.4));
    }
    cv::Mat f;
    srgb8.convertTo(f, CV_32F);
    out.create(srgb8.size(), CV_32FC(srgb8.channels()));
    const int n = static_cast<int>(srgb8.total()) * srgb8.channels();
    const std::uint8_t* in = srgb8.isContinuous() ? srgb8.ptr<std::uint8_t>() : srgb8.clone().ptr<std::uint8_t>();
    for (int i = 0; i < n; ++i) out.ptr<float>()[i] = lut.at<float>(in[i]);
    return out;
}
inline cv::Mat to_srgb8(const cv::Mat& linear) {
    cv::Mat out(linear.size(), CV_8UC(linear.channels()));
    const int n = static_cast<int>(linear.total()) * linear.channels();
    for (int i = 0; i < n; ++i) {
        const double v = std::clamp(static_cast<double>(linear.ptr<float>()[i]), 0.0, 1.0);
        const double e = v <= 0.0031308 ? v * 12.92 : 1.055 * std::pow(v, 1 / 2.4) - 0.055;
        out.ptr<std::uint8_t>()[i] = static_cast<std::uint8_t>(std::lround(e * 255));
    }
    return out;
}

// `print`: the tag drawn face on, `px` pixels a cell, its size square from
// (x0, y0) on, `cells` cells across; `size_m` that square's edge. Light is
// mixed as a camera mixes it: the print's samples averaged into each pixel
// and `blur_px` of Gaussian defocus applied in linear light, then encoded.
inline PerspectiveScene render_perspective(const cv::Mat& print, double x0, double y0, int cells, int px, double size_m,
                                           const cv::Matx33d& K, const cv::Matx33d& R, const cv::Vec3d& t,
                                           cv::Size frame_size, cv::Scalar background = {128, 128, 128}, double blur_px = 0) {
    const double k = size_m / (cells * px), cx = x0 + cells * px / 2.0, cy = y0 + cells * px / 2.0;
    const cv::Matx33d A(k, 0, -k * cx, 0, k, -k * cy, 0, 0, 1);  // print pixels to the tag plane, metres
    const cv::Matx33d Rt(R(0, 0), R(0, 1), t[0], R(1, 0), R(1, 1), t[1], R(2, 0), R(2, 1), t[2]);
    const cv::Matx33d H = K * Rt * A;  // continuous print coordinates to OpenCV's frame coordinates
    constexpr int S = 8;
    // OpenCV's frame coordinates to those of the frame S times larger.
    const cv::Matx33d up(S, 0, (S - 1) / 2.0, 0, S, (S - 1) / 2.0, 0, 0, 1);
    const cv::Matx33d from_cv(1, 0, 0.5, 0, 1, 0.5, 0, 0, 1);
    cv::Mat big, frame, back(1, 1, print.type(), background);
    const cv::Scalar linear_background = cv::mean(to_linear(back));
    cv::warpPerspective(to_linear(print), big, cv::Mat(up * H * from_cv), frame_size * S, cv::INTER_LINEAR,
                        cv::BORDER_CONSTANT, linear_background);
    cv::resize(big, frame, frame_size, 0, 0, cv::INTER_AREA);
    if (blur_px > 0) cv::GaussianBlur(frame, frame, {0, 0}, blur_px);
    PerspectiveScene s{to_srgb8(frame), {}};
    const double e = cells * px;
    const cv::Point2d square[4] = {{x0, y0}, {x0 + e, y0}, {x0 + e, y0 + e}, {x0, y0 + e}};
    for (int i = 0; i < 4; ++i) {
        const cv::Vec3d p = H * cv::Vec3d(square[i].x, square[i].y, 1);
        s.corners[static_cast<std::size_t>(i)] = {p[0] / p[2], p[1] / p[2]};
    }
    return s;
}
