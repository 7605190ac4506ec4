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
#include <vector>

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

// 8-bit sRGB to linear light and back (IEC 61966-2-1), by tables.
inline cv::Mat to_linear(const cv::Mat& srgb8) {
    static const std::vector<float> lut = [] {
        std::vector<float> t(256);
        for (int i = 0; i < 256; ++i) {
            const double v = i / 255.0;
            t[static_cast<std::size_t>(i)] = static_cast<float>(v <= 0.04045 ? v / 12.92 : std::pow((v + 0.055) / 1.055, 2.4));
        }
        return t;
    }();
    const cv::Mat in = srgb8.isContinuous() ? srgb8 : srgb8.clone();
    cv::Mat out(in.size(), CV_32FC(in.channels()));
    const std::size_t n = in.total() * static_cast<std::size_t>(in.channels());
    for (std::size_t i = 0; i < n; ++i) out.ptr<float>()[i] = lut[in.ptr<std::uint8_t>()[i]];
    return out;
}
inline cv::Mat to_srgb8(const cv::Mat& linear) {
    constexpr int kSteps = 1 << 16;  // a hundredth of a level or finer, even where the curve is steepest
    static const std::vector<std::uint8_t> lut = [] {
        std::vector<std::uint8_t> t(kSteps + 1);
        for (int i = 0; i <= kSteps; ++i) {
            const double v = static_cast<double>(i) / kSteps;
            const double e = v <= 0.0031308 ? v * 12.92 : 1.055 * std::pow(v, 1 / 2.4) - 0.055;
            t[static_cast<std::size_t>(i)] = static_cast<std::uint8_t>(std::lround(e * 255));
        }
        return t;
    }();
    const cv::Mat in = linear.isContinuous() ? linear : linear.clone();
    cv::Mat out(in.size(), CV_8UC(in.channels()));
    const std::size_t n = in.total() * static_cast<std::size_t>(in.channels());
    for (std::size_t i = 0; i < n; ++i) {
        const float v = std::clamp(in.ptr<float>()[i], 0.0f, 1.0f);
        out.ptr<std::uint8_t>()[i] = lut[static_cast<std::size_t>(std::lround(v * kSteps))];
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
    cv::Mat big, back(1, 1, print.type(), background);
    const cv::Scalar linear_background = cv::mean(to_linear(back));
    // Only the print's bounding box is supersampled (and a ring for the blur);
    // the rest of the frame is the background.
    cv::Rect box;
    {
        std::vector<cv::Point2f> at;
        for (const cv::Point2d c : {cv::Point2d(0, 0), {double(print.cols), 0}, {double(print.cols), double(print.rows)}, {0, double(print.rows)}}) {
            const cv::Vec3d q = H * cv::Vec3d(c.x, c.y, 1);
            at.emplace_back(static_cast<float>(q[0] / q[2]), static_cast<float>(q[1] / q[2]));
        }
        const int ring = 2 + static_cast<int>(std::ceil(4 * blur_px));
        box = (cv::boundingRect(at) + cv::Size(2 * ring, 2 * ring) - cv::Point(ring, ring)) & cv::Rect(cv::Point(), frame_size);
    }
    cv::Mat frame(frame_size, CV_32FC(print.channels()), linear_background), part;
    if (!box.empty()) {
        const cv::Matx33d shift(1, 0, -box.x, 0, 1, -box.y, 0, 0, 1);
        cv::warpPerspective(to_linear(print), big, cv::Mat(up * shift * H * from_cv), box.size() * S, cv::INTER_LINEAR,
                            cv::BORDER_CONSTANT, linear_background);
        cv::resize(big, part, box.size(), 0, 0, cv::INTER_AREA);
        part.copyTo(frame(box));
    }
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
