#pragma once
// Simulated print and capture: a tag as printed, seen by a camera under
// other light, at an angle and a distance, through its optics, sensor and
// codec; or any frame through that camera alone. Every random draw comes
// from a seed. The verifier and the benchmarks run it; its presets are
// named sets of captures.
#include <array>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include <opencv2/core.hpp>

#include "chromatag/camera.hpp"
#include "chromatag/export.hpp"

namespace chromatag {

enum class Illuminant { d65, a, f11 };   // daylight, tungsten, narrow-band fluorescent

// "D65", "A", "F11".
CHROMATAG_EXPORT const char* to_string(Illuminant illuminant);

struct Capture {
    std::string name;                       // e.g. "A, no white balance"
    Illuminant illuminant = Illuminant::d65;
    bool white_balance = true;              // camera white-balances on the paper
    double exposure_ev = 0;                 // applied in linear light, then clipped
    double tilt_deg = 0;                    // tag plane turned about its horizontal axis
    double edge_px = 120;                   // tag size-square edge in the frame (its frontal width)
    double roll_deg = 0;                    // the tag turned in the image about its centre, clockwise on screen
    cv::Point2d shift_px;                   // the tag centre moved in the frame (a phase against the pixel grid)
    double blur_sigma_px = 0;               // defocus, Gaussian, in frame pixels
    double noise = 0;                       // sensor noise sigma at full scale (linear), plus shot noise
    bool bayer = false;                     // RGGB mosaic, then OpenCV demosaic
    int jpeg_quality = 0;                   // 0: none; else JPEG at that quality, 4:2:0 chroma
};

struct SimPreset { std::string name, description; std::vector<Capture> captures; };

// The presets, in the order docs/simulation.md lists them.
CHROMATAG_EXPORT const std::vector<SimPreset>& simulation_presets();
CHROMATAG_EXPORT const SimPreset& simulation_preset(std::string_view name);  // throws std::invalid_argument naming it and listing the presets

struct SimFrame { cv::Mat bgr; std::array<cv::Point2d, 4> corners; };  // 8-bit BGR frame; where the tag's size-square corners landed

// `print`: 8-bit BGR sRGB image of the printed tag as a D65 white-balanced
// camera sees it face on (cut from a rasterised output file, with some
// paper around it); `corners`: its size-square corners in `print` pixels,
// in the order top-left, top-right, bottom-right, bottom-left of the tag as
// printed. Same inputs and seed, same frame.
//
// Pixel coordinates are OpenCV's (and so the detector's): pixel (i, j)'s
// centre is at (i, j), in the print and in the frame. The print's
// outermost ring (about 1/32 of its side, at least 2 pixels) must be paper:
// white balance measures the paper there. Throws std::invalid_argument for
// an empty or non-8-bit-BGR print, corners that are not a convex
// quadrilateral in that order, or capture values out of range (edge_px
// outside 4..4000, |tilt_deg| >= 80, |roll_deg| > 180, shift_px longer than
// 4 px, blur outside 0..50, noise outside 0..1, |exposure_ev| > 10, JPEG
// quality outside 0..100). docs/simulation.md describes the model and the
// presets.
CHROMATAG_EXPORT SimFrame simulate_capture(const cv::Mat& print, const std::array<cv::Point2d, 4>& corners, const Capture& capture, std::uint64_t seed);

// The camera without the geometry: `bgr`, an 8-bit BGR sRGB frame of a scene
// as a D65 white-balanced camera recorded it, as the capture's camera would
// record it instead: illuminant, white balance, exposure, blur, noise, Bayer
// and JPEG, in simulate_capture's order. edge_px, tilt_deg, roll_deg and
// shift_px are ignored (and not checked). With no paper to measure, white
// balance is measured on the frame's brightest neutral pixels (linear
// channels within 10% of each other, the brightest 1% of them): diagonal
// gains that bring that patch under the illuminant back to its colour as
// given, scaled so that white's strongest channel is at full scale; under
// D65 they are 1, and with no neutral pixel the patch is white. Returns a
// frame of the same size; same inputs and seed, same bytes. Throws std::invalid_argument for an empty or non-8-bit-BGR
// frame, or blur, noise, exposure or JPEG quality out of the ranges above.
CHROMATAG_EXPORT cv::Mat simulate_camera(const cv::Mat& bgr, const Capture& capture, std::uint64_t seed);

// Renders views of printed targets (a board, a page) through one camera
// (camera.hpp: its intrinsics, distortion and frame size). The rays of the
// camera's pixels (undistorted once, `supersample` x `supersample` a pixel)
// are kept, so that views after the first cost only the sampling.
class CHROMATAG_EXPORT ViewRenderer {
public:
    // Throws std::invalid_argument for a frame size outside 16..8192 a side,
    // a matrix that is not a finite pinhole (fx, fy > 0, no skew, bottom row
    // 0 0 1), a distortion of another length or not finite, or a supersample
    // outside 1..8.
    explicit ViewRenderer(const Camera& camera, int supersample = 3);

    // `print`: 8-bit BGR sRGB image of the target as a D65 white-balanced
    // camera sees it face on, at `px_per_mm` pixels a millimetre. The
    // target's frame: origin at the print's top-left corner (the outer
    // corner of pixel (0, 0)), x right, y down, z into the print, in metres,
    // so a point (x, y, 0) lies at print pixel coordinates 1000 x px_per_mm
    // (x, y) with pixel i spanning [i, i + 1). (rvec, tvec_m) takes target
    // points into the camera's frame, as cv::solvePnP and cv::projectPoints
    // have it. Each pixel averages the print, sampled bilinearly in linear
    // light, at its supersample points (the print first area-averaged, by a
    // whole factor, down to about the samples' spacing where they are
    // finest); what sees no print sees a neutral grey gradient. Then the
    // capture's camera: simulate_camera's stages on the linear frame, its
    // white balance measured on the frame's brightest neutral pixels (the
    // paper); the capture's geometry fields are ignored. Same inputs and
    // seed, same bytes. Throws std::invalid_argument for an empty or
    // non-8-bit-BGR print, px_per_mm outside (0, 1000], a pose not finite
    // or with the camera on the target's plane, or camera values out of
    // simulate_camera's ranges.
    cv::Mat render(const cv::Mat& print, double px_per_mm, const cv::Vec3d& rvec, const cv::Vec3d& tvec_m,
                   const Capture& capture, std::uint64_t seed) const;

    const Camera& camera() const { return camera_; }
    int supersample() const { return supersample_; }

private:
    Camera camera_;
    int supersample_ = 3;
    cv::Mat rays_;  // CV_32FC2, the frame supersample times larger: normalised image coordinates
};

// One view through a renderer made for it (ViewRenderer for several views).
CHROMATAG_EXPORT cv::Mat simulate_view(const cv::Mat& print, double px_per_mm, const Camera& camera, const cv::Vec3d& rvec,
                      const cv::Vec3d& tvec_m, const Capture& capture, std::uint64_t seed);

// The JPEG step on its own: `bgr` encoded by OpenCV's libjpeg at `quality`
// (1..100), 4:2:0 chroma subsampling. simulate_capture decodes exactly these bytes.
CHROMATAG_EXPORT std::vector<std::uint8_t> encode_jpeg(const cv::Mat& bgr, int quality);

}  // namespace chromatag
