#pragma once
// A camera, one type for every stage that knows one: the detector's tag
// poses (CameraIntrinsics), a board's pose and a calibration (calibrate.hpp),
// the camera file, and the simulated views of a printed target
// (simulate.hpp). Whether a camera is usable for a pose is check_camera
// (implemented with the tag's pose, in src/detect/); ViewRenderer checks
// what it renders through itself.
#include <vector>

#include <opencv2/core.hpp>

#include "chromatag/export.hpp"

namespace chromatag {

// A pinhole camera, in pixels.
struct CameraIntrinsics {
    double fx = 0, fy = 0, cx = 0, cy = 0;
};

// A camera as OpenCV models it, in OpenCV's convention (pixel (i, j)
// centred on (i, j), as cv::projectPoints puts points): the matrix
// [fx 0 cx; 0 fy cy; 0 0 1] and the distortion coefficients in OpenCV's
// order (k1 k2 p1 p2 [k3 [k4 k5 k6 [s1 s2 s3 s4 [tx ty]]]]: 0, 4, 5, 8, 12
// or 14 of them; empty: none), for frames of image_size (0x0: not known).
struct Camera {
    cv::Matx33d matrix = cv::Matx33d::eye();
    std::vector<double> distortion;
    cv::Size image_size;

    static Camera pinhole(const CameraIntrinsics& k, cv::Size image_size = {}) {
        Camera c;
        c.matrix = cv::Matx33d(k.fx, 0, k.cx, 0, k.fy, k.cy, 0, 0, 1);
        c.image_size = image_size;
        return c;
    }
    CameraIntrinsics intrinsics() const {
        return {matrix(0, 0), matrix(1, 1), matrix(0, 2), matrix(1, 2)};
    }
};

// Throws std::invalid_argument naming what is wrong: focal lengths not 1 to
// 10^6 px, a principal point not in (0, 10^6] px, a skew or a last row
// other than [0 0 1], a distortion count OpenCV does not take (0, 4, 5, 8,
// 12, 14) or a coefficient that is not finite.
CHROMATAG_EXPORT void check_camera(const Camera& camera);

}  // namespace chromatag
