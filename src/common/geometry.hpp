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

}  // namespace chromatag::geometry
