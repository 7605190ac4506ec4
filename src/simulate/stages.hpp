#pragma once
// The stages of the simulated camera, shared by simulate_capture and
// simulate_camera. Frames are linear light, float, BGR order as OpenCV
// keeps them; colour matrices are written in RGB and swapped to BGR where
// they are applied.
#include <array>
#include <cstdint>

#include <opencv2/core.hpp>

#include "chromatag/simulate.hpp"

#include "common/geometry.hpp"

namespace chromatag::simulate {

// A seed scrambled (splitmix64), so that nearby seeds give unrelated draws.
inline std::uint64_t scramble_seed(std::uint64_t x) {
    x += 0x9e3779b97f4a7c15ULL;
    x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ULL;
    x = (x ^ (x >> 27)) * 0x94d049bb133111ebULL;
    return x ^ (x >> 31);
}

// Colour (colour.cpp): the sRGB curve both ways, the light, white balance
// and exposure.
cv::Mat decode_to_linear(const cv::Mat& bgr8);
cv::Mat encode_to_srgb8(const cv::Mat& linear);
void clip01(cv::Mat& m);
cv::Matx33d illuminant_matrix(Illuminant il);
cv::Matx33f camera_colour(const Capture& capture, const cv::Matx33d& illum, const cv::Matx33d& gains);
cv::Matx33d paper_gains(const cv::Mat& linear_print, const cv::Matx33d& illum);
cv::Matx33d neutral_gains(const cv::Mat& linear_bgr, const cv::Matx33d& illum);

// Geometry (geometry.cpp): where the print lands, and the scene it lands in.
// Where the print lands in the square frame, as homographies on OpenCV's
// pixel centres.
struct Placement {
    std::array<cv::Point2d, 4> at;  // the print's corners, OpenCV's way
    cv::Matx33d print_to_plane, print_to_frame;
    int n = 0;  // the frame's side
};

Placement place(const std::array<cv::Point2d, 4>& corners, const Capture& capture);
// The print resampled into the frame over a background, in linear camera
// values, `colour` applied and clipped.
cv::Mat compose_scene(const cv::Mat& linear, const Placement& g, const cv::Matx33f& colour, const Capture& capture, cv::RNG& rng);

// Sensor (sensor.cpp): everything after the light reaches the sensor: blur,
// noise, the 8-bit sRGB encode, mosaic and codec. `frame` is linear camera
// values.
cv::Mat develop(cv::Mat& frame, const Capture& capture, cv::RNG& rng);

}  // namespace chromatag::simulate
