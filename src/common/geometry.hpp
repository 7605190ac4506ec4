#pragma once
// A point through a homography, written once for every stage that maps
// between a tag, a print and a frame.
#include <opencv2/core.hpp>

namespace chromatag::geometry {

inline cv::Point2d project(const cv::Matx33d& H, double x, double y) {
    const cv::Vec3d q = H * cv::Vec3d(x, y, 1);
    return {q[0] / q[2], q[1] / q[2]};
}
inline cv::Point2d project(const cv::Matx33d& H, cv::Point2d p) { return project(H, p.x, p.y); }

// The homography taking `from[k]` to `to[k]`, in doubles (OpenCV's
// getPerspectiveTransform takes floats, a hundredth of a micro-pixel off at
// best and 1e-4 px on a large frame). Normalised to H(2, 2) = 1; zero when
// the points are degenerate.
inline cv::Matx33d homography_of(const cv::Point2d (&from)[4], const cv::Point2d (&to)[4]) {
    cv::Matx<double, 8, 8> A;
    cv::Vec<double, 8> b;
    for (int k = 0; k < 4; ++k) {
        const double x = from[k].x, y = from[k].y, u = to[k].x, v = to[k].y;
        const double rx[8] = {x, y, 1, 0, 0, 0, -u * x, -u * y}, ry[8] = {0, 0, 0, x, y, 1, -v * x, -v * y};
        for (int c = 0; c < 8; ++c) A(2 * k, c) = rx[c], A(2 * k + 1, c) = ry[c];
        b[2 * k] = u, b[2 * k + 1] = v;
    }
    cv::Vec<double, 8> h;
    if (!cv::solve(A, b, h, cv::DECOMP_LU)) return cv::Matx33d::zeros();
    return {h[0], h[1], h[2], h[3], h[4], h[5], h[6], h[7], 1};
}

}  // namespace chromatag::geometry
