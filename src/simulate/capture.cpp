// Simulated print and capture (docs/simulation.md): the inputs checked, the
// stages run in order from one seed.
#include <cmath>
#include <cstdint>
#include <stdexcept>
#include <string>

#include "simulate/stages.hpp"

namespace chromatag {
namespace {

void fail(const Capture& c, const std::string& what) { throw std::invalid_argument("capture '" + c.name + "': " + what); }

void check_geometry(const Capture& c) {
    if (!(c.edge_px >= 4 && c.edge_px <= 4000)) fail(c, "edge_px must be 4..4000");
    if (!(std::abs(c.tilt_deg) < 80)) fail(c, "tilt_deg must be within (-80, 80)");
    if (!(std::abs(c.roll_deg) <= 180)) fail(c, "roll_deg must be within +-180");
    if (!(std::hypot(c.shift_px.x, c.shift_px.y) <= 4)) fail(c, "shift_px must be finite and at most 4 px long");
}

void check_camera(const Capture& c) {
    if (!(c.blur_sigma_px >= 0 && c.blur_sigma_px <= 50)) fail(c, "blur_sigma_px must be 0..50");
    if (!(c.noise >= 0 && c.noise <= 1)) fail(c, "noise must be 0..1");
    if (!std::isfinite(c.exposure_ev) || std::abs(c.exposure_ev) > 10) fail(c, "exposure_ev must be within +-10");
    if (c.jpeg_quality < 0 || c.jpeg_quality > 100) fail(c, "jpeg_quality must be 0..100");
}

}  // namespace

using namespace simulate;  // the stages, in the order they run

SimFrame simulate_capture(const cv::Mat& print, const std::array<cv::Point2d, 4>& corners, const Capture& capture,
                          std::uint64_t seed) {
    if (print.empty() || print.type() != CV_8UC3) throw std::invalid_argument("the print must be a non-empty 8-bit BGR image");
    check_geometry(capture);
    check_camera(capture);
    cv::RNG rng(simulate::scramble_seed(seed));

    // Geometry first, as numbers only: every later stage needs the scale.
    const Placement g = place(corners, capture);

    // Decode sRGB: light adds in linear values, so everything below does too.
    const cv::Mat linear = decode_to_linear(print);
    const cv::Matx33d illum = illuminant_matrix(capture.illuminant);
    // White balance on the paper, as a camera told where the paper is would.
    const cv::Matx33d gains = capture.white_balance ? paper_gains(linear, illum) : cv::Matx33d::eye();
    cv::Mat frame = compose_scene(linear, g, camera_colour(capture, illum, gains), capture, rng);

    SimFrame result;
    result.bgr = develop(frame, capture, rng);
    for (std::size_t i = 0; i < 4; ++i) result.corners[i] = geometry::project(g.print_to_frame, g.at[i]);
    return result;
}

cv::Mat simulate_camera(const cv::Mat& bgr, const Capture& capture, std::uint64_t seed) {
    if (bgr.empty() || bgr.type() != CV_8UC3) throw std::invalid_argument("the frame must be a non-empty 8-bit BGR image");
    check_camera(capture);
    cv::RNG rng(simulate::scramble_seed(seed));
    cv::Mat frame = decode_to_linear(bgr);
    const cv::Matx33d illum = illuminant_matrix(capture.illuminant);
    // No paper to measure: white balance on what is grey in the frame.
    const cv::Matx33d gains = capture.white_balance ? neutral_gains(frame, illum) : cv::Matx33d::eye();
    cv::transform(frame, frame, camera_colour(capture, illum, gains));
    clip01(frame);
    return develop(frame, capture, rng);
}

}  // namespace chromatag
