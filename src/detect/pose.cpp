// A tag's pose from its corners: OpenCV's IPPE for a square, which gives
// both solutions of its planar ambiguity through the camera's distortion
// (Debian's libapriltag exports estimate_tag_pose, which keeps one), each
// with libapriltag's object-space error.
#include "detect/pose.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <vector>

#include <opencv2/calib3d.hpp>

#include "common/text.hpp"

namespace chromatag {

void check_camera(const Camera& camera) {
    const cv::Matx33d& K = camera.matrix;
    const auto focal_ok = [](double f) { return f >= 1 && f <= 1e6; };  // false for NaN
    const auto centre_ok = [](double c) { return c > 0 && c <= 1e6; };
    if (!focal_ok(K(0, 0)) || !focal_ok(K(1, 1)))
        throw std::invalid_argument(text::format("camera focal lengths fx and fy must be 1 to 1000000 pixels (fx %g, fy %g)",
                                                 K(0, 0), K(1, 1)));
    if (!centre_ok(K(0, 2)) || !centre_ok(K(1, 2)))
        throw std::invalid_argument(text::format(
            "camera principal point cx and cy must be positive and at most 1000000 pixels (cx %g, cy %g)", K(0, 2), K(1, 2)));
    if (K(0, 1) != 0 || K(1, 0) != 0 || K(2, 0) != 0 || K(2, 1) != 0 || K(2, 2) != 1)
        throw std::invalid_argument("a camera matrix must be [fx 0 cx; 0 fy cy; 0 0 1]");
    const std::size_t n = camera.distortion.size();
    if (n != 0 && n != 4 && n != 5 && n != 8 && n != 12 && n != 14)
        throw std::invalid_argument("a camera has 0, 4, 5, 8, 12 or 14 distortion coefficients, not " + std::to_string(n));
    for (double d : camera.distortion)
        if (!std::isfinite(d) || std::abs(d) > 1e6)
            throw std::invalid_argument(text::format("distortion coefficient %g is not a usable number", d));
}

namespace detect {
namespace {

// libapriltag's object-space error of a pose: how far each corner, moved by
// the pose, lies off the ray through its image (m^2, summed).
double object_space_error(const std::vector<cv::Point3d>& object, const std::vector<cv::Point2d>& rays, const cv::Matx33d& R,
                          const cv::Vec3d& t) {
    double e = 0;
    for (std::size_t k = 0; k < object.size(); ++k) {
        const cv::Vec3d q = R * cv::Vec3d(object[k].x, object[k].y, object[k].z) + t;
        const cv::Vec3d v(rays[k].x, rays[k].y, 1);
        const cv::Vec3d off = q - v * (q.dot(v) / v.dot(v));
        e += off.dot(off);
    }
    return e;
}

}  // namespace

PoseResult tag_pose(const std::array<cv::Point2d, 4>& corners, const Camera& camera, double size_m) {
    // The corners in the tag's frame (x right, y down, z into the tag), in
    // the order SOLVEPNP_IPPE_SQUARE takes them, which is libapriltag's.
    const double h = size_m / 2;
    const std::vector<cv::Point3d> object{{-h, h, 0}, {h, h, 0}, {h, -h, 0}, {-h, -h, 0}};
    const std::vector<cv::Point2d> image(corners.begin(), corners.end());
    for (const cv::Point2d& p : image)
        if (!std::isfinite(p.x) || !std::isfinite(p.y)) return {std::nullopt, "a corner is not a finite point"};
    // A square seen from in front is a convex quad, its corners in turn.
    double turn = 0;
    for (int k = 0; k < 4; ++k) {
        const cv::Point2d a = image[(k + 1) % 4] - image[k], b = image[(k + 2) % 4] - image[(k + 1) % 4];
        const double cross = a.x * b.y - a.y * b.x;
        if (!(std::abs(cross) > 1e-9 * (a.dot(a) + b.dot(b)))) return {std::nullopt, "the corners do not make a quadrilateral"};
        if (k && (cross > 0) != (turn > 0)) return {std::nullopt, "the corners do not make a convex quadrilateral"};
        turn = cross;
    }
    std::vector<cv::Point2d> rays;  // normalised, the distortion taken off
    std::vector<cv::Mat> rvecs, tvecs;
    std::vector<PoseSolution> found;
    // OpenCV asserts on what a far-off camera makes of the corners (a
    // principal point a million pixels away): an exception out of a worker
    // thread ended the process.
    try {
        cv::undistortPoints(image, rays, camera.matrix, camera.distortion);
        cv::solvePnPGeneric(object, image, camera.matrix, camera.distortion, rvecs, tvecs, false, cv::SOLVEPNP_IPPE_SQUARE);
        // IPPE solves the homography of the four corners, which has two
        // degrees of freedom more than a pose; Levenberg-Marquardt then fits
        // the pose itself to them (the least squares of the pixel error).
        for (std::size_t i = 0; i < rvecs.size(); ++i)
            cv::solvePnPRefineLM(object, image, camera.matrix, camera.distortion, rvecs[i], tvecs[i]);
    } catch (const cv::Exception&) {
        return {std::nullopt, "the pose could not be solved"};
    }
    for (std::size_t i = 0; i < rvecs.size(); ++i) {
        PoseSolution s;
        cv::Rodrigues(rvecs[i], s.R);
        s.t = cv::Vec3d(tvecs[i]);
        bool finite = std::isfinite(s.t[0]) && std::isfinite(s.t[1]) && std::isfinite(s.t[2]);
        for (double v : s.R.val) finite = finite && std::isfinite(v);
        if (!finite || !(s.t[2] > 0)) continue;  // not in front of the camera
        s.error = object_space_error(object, rays, s.R, s.t);
        found.push_back(s);
    }
    if (found.empty()) return {std::nullopt, "no pose puts the tag in front of the camera"};
    std::sort(found.begin(), found.end(), [](const PoseSolution& x, const PoseSolution& y) { return x.error < y.error; });
    Pose pose;
    static_cast<PoseSolution&>(pose) = found[0];
    if (found.size() > 1) pose.alternative = found[1];
    return {pose, ""};
}

}  // namespace detect
}  // namespace chromatag
