#pragma once
// A tag seen by a pinhole camera at a known pose, rendered with 8x8
// supersampling, with its true corners: ground truth for pose and corners.
// Coordinates are continuous (pixel i spans [i, i+1)), as libapriltag's.
#include <array>
#include <cmath>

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

// `print`: the tag drawn face on, `px` pixels a cell, its size square from
// (x0, y0) on, `cells` cells across; `size_m` that square's edge.
inline PerspectiveScene render_perspective(const cv::Mat& print, double x0, double y0, int cells, int px, double size_m,
                                           const cv::Matx33d& K, const cv::Matx33d& R, const cv::Vec3d& t,
                                           cv::Size frame_size, cv::Scalar background = {128, 128, 128}) {
    const double k = size_m / (cells * px), cx = x0 + cells * px / 2.0, cy = y0 + cells * px / 2.0;
    const cv::Matx33d A(k, 0, -k * cx, 0, k, -k * cy, 0, 0, 1);  // print pixels to the tag plane, metres
    const cv::Matx33d Rt(R(0, 0), R(0, 1), t[0], R(1, 0), R(1, 1), t[1], R(2, 0), R(2, 1), t[2]);
    const cv::Matx33d H = K * Rt * A;  // continuous print coordinates to continuous frame coordinates
    constexpr int S = 8;
    const cv::Matx33d up(S, 0, 0, 0, S, 0, 0, 0, 1);
    const cv::Matx33d to_cv(1, 0, -0.5, 0, 1, -0.5, 0, 0, 1), from_cv(1, 0, 0.5, 0, 1, 0.5, 0, 0, 1);
    cv::Mat big, frame;
    cv::warpPerspective(print, big, cv::Mat(to_cv * up * H * from_cv), frame_size * S, cv::INTER_LINEAR,
                        cv::BORDER_CONSTANT, background);
    cv::resize(big, frame, frame_size, 0, 0, cv::INTER_AREA);
    PerspectiveScene s{frame, {}};
    const double e = cells * px;
    const cv::Point2d square[4] = {{x0, y0}, {x0 + e, y0}, {x0 + e, y0 + e}, {x0, y0 + e}};
    for (int i = 0; i < 4; ++i) {
        const cv::Vec3d p = H * cv::Vec3d(square[i].x, square[i].y, 1);
        s.corners[static_cast<std::size_t>(i)] = {p[0] / p[2], p[1] / p[2]};
    }
    return s;
}
