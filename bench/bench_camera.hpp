#pragma once
// The camera the calibration and pose benches render through: 4:3, the
// principal point off the centre, fy a little under fx, barrel distortion
// as a wide webcam lens has.
#include "chromatag/camera.hpp"

inline chromatag::Camera bench_camera() {
    chromatag::Camera c;
    c.image_size = {1280, 960};
    c.matrix = cv::Matx33d(1120, 0, 652.4, 0, 1112, 471.8, 0, 0, 1);
    c.distortion = {-0.21, 0.052, 0.0009, -0.0006, 0};
    return c;
}
