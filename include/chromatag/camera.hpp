#pragma once
// A camera's intrinsics.
namespace chromatag {

// A pinhole camera, in pixels.
struct CameraIntrinsics {
    double fx = 0, fy = 0, cx = 0, cy = 0;
};

}  // namespace chromatag
