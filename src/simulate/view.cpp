// A camera's view of a printed, planar target (docs/simulation.md, "Views
// of a printed target"): each pixel's rays undistorted once, intersected
// with the target's plane, the print sampled there in linear light, then
// the camera stages simulate_camera runs.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>

#include "simulate/stages.hpp"

namespace chromatag {
namespace {

// The seed's scrambling, as simulate_capture's, so that nearby seeds give
// unrelated draws.
std::uint64_t splitmix64(std::uint64_t x) {
    x += 0x9e3779b97f4a7c15ULL;
    x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ULL;
    x = (x ^ (x >> 27)) * 0x94d049bb133111ebULL;
    return x ^ (x >> 31);
}

[[noreturn]] void bad(const std::string& what) { throw std::invalid_argument("simulate_view: " + what); }

void check_camera_stages(const Capture& c) {
    const std::string n = "capture '" + c.name + "': ";
    if (!(c.blur_sigma_px >= 0 && c.blur_sigma_px <= 50)) bad(n + "blur_sigma_px must be 0..50");
    if (!(c.noise >= 0 && c.noise <= 1)) bad(n + "noise must be 0..1");
    if (!std::isfinite(c.exposure_ev) || std::abs(c.exposure_ev) > 10) bad(n + "exposure_ev must be within +-10");
    if (c.jpeg_quality < 0 || c.jpeg_quality > 100) bad(n + "jpeg_quality must be 0..100");
}

void check_view_camera(const ViewCamera& c) {
    if (c.image_size.width < 16 || c.image_size.height < 16 || c.image_size.width > 8192 || c.image_size.height > 8192)
        bad("the image size must be 16..8192 pixels a side");
    const cv::Matx33d& k = c.matrix;
    for (int i = 0; i < 9; ++i)
        if (!std::isfinite(k.val[i])) bad("the camera matrix must be finite");
    if (!(k(0, 0) > 0 && k(1, 1) > 0) || k(0, 1) != 0 || k(1, 0) != 0 || k(2, 0) != 0 || k(2, 1) != 0 || k(2, 2) != 1)
        bad("the camera matrix must be fx 0 cx / 0 fy cy / 0 0 1 with fx, fy > 0");
    const std::size_t n = c.distortion.size();
    if (n != 0 && n != 4 && n != 5 && n != 8 && n != 12 && n != 14) bad("the distortion must have 0, 4, 5, 8, 12 or 14 coefficients");
    for (const double d : c.distortion)
        if (!std::isfinite(d)) bad("the distortion coefficients must be finite");
}

// The scene behind the target: neutral mid grey, a gentle gradient in a
// random direction, so that a detector's thresholding sees a scene rather
// than a flat field, and nothing with edges of its own.
struct Background {
    double level = 0, ca = 0, sa = 0;
    float at(double u, double v) const { return static_cast<float>(level * (1 + 0.5 * (u * ca + v * sa))); }
};

// Where a ray meets the target: print pixel coordinates (pixel i spans
// [i, i + 1)); false behind the camera.
struct PlaneMap {
    cv::Matx33d to_target;  // normalised image coordinates to the target's plane, homogeneous
    double px_per_m = 0;
    bool operator()(float xn, float yn, double& px, double& py) const {
        const cv::Matx33d& h = to_target;
        const double w = h(2, 0) * xn + h(2, 1) * yn + h(2, 2);
        if (!(w > 0)) return false;  // w is the inverse depth
        px = (h(0, 0) * xn + h(0, 1) * yn + h(0, 2)) / w * px_per_m;
        py = (h(1, 0) * xn + h(1, 1) * yn + h(1, 2)) / w * px_per_m;
        return true;
    }
};

// The whole factor the print can be area-averaged by and still have pixels
// no larger than the samples' spacing where the samples are densest on it.
int reduction(const cv::Mat& rays, int s, const PlaneMap& map, cv::Size print) {
    double finest = std::numeric_limits<double>::infinity();
    // The same sample of neighbouring pixels, a pixel apart: s spacings.
    const int stride = 4 * s;
    for (int y = 0; y + s < rays.rows; y += stride) {
        const cv::Vec2f* row = rays.ptr<cv::Vec2f>(y);
        const cv::Vec2f* below = rays.ptr<cv::Vec2f>(y + s);
        for (int x = 0; x + s < rays.cols; x += stride) {
            double px, py, qx, qy, rx, ry;
            if (!map(row[x][0], row[x][1], px, py) || px < 0 || py < 0 || px >= print.width || py >= print.height) continue;
            if (!map(row[x + s][0], row[x + s][1], qx, qy) || !map(below[x][0], below[x][1], rx, ry)) continue;
            finest = std::min({finest, std::hypot(qx - px, qy - py) / s, std::hypot(rx - px, ry - py) / s});
        }
    }
    if (!std::isfinite(finest)) return 1;
    return std::clamp(static_cast<int>(std::floor(finest)), 1, std::max(1, std::min(print.width, print.height) / 4));
}

// The print in linear light, each k x k block averaged (light adds in
// linear values); the last blocks padded by repeating the edge, which the
// coverage test leaves out anyway.
cv::Mat reduced_linear(const cv::Mat& print, int k) {
    cv::Mat linear = simulate::decode_to_linear(print);
    if (k == 1) return linear;
    const int pw = (print.cols + k - 1) / k * k, ph = (print.rows + k - 1) / k * k;
    if (pw != print.cols || ph != print.rows)
        cv::copyMakeBorder(linear, linear, 0, ph - print.rows, 0, pw - print.cols, cv::BORDER_REPLICATE);
    cv::Mat small;
    cv::resize(linear, small, cv::Size(pw / k, ph / k), 0, 0, cv::INTER_AREA);
    return small;
}

}  // namespace

ViewRenderer::ViewRenderer(const ViewCamera& camera, int supersample) : camera_(camera), supersample_(supersample) {
    check_view_camera(camera);
    if (supersample < 1 || supersample > 8) bad("the supersample must be 1..8");
    const int s = supersample, w = camera.image_size.width * s, h = camera.image_size.height * s;
    rays_.create(h, w, CV_32FC2);
    const cv::Matx33d& k = camera.matrix;
    std::vector<cv::Point2d> in(static_cast<std::size_t>(w)), out;
    for (int y = 0; y < h; ++y) {
        // Sample (a, b) of pixel (i, j), kept at (i s + a, j s + b), sits in
        // the pixel's cell (a, b) of s x s, at the a s + b-th of s^2 places
        // across and the b s + a-th down: no two samples share a column or a
        // row, so an edge along either axis is antialiased in s^2 steps,
        // not s. The pixel centre is OpenCV's (i, j).
        const int j = y / s, b = y % s;
        for (int x = 0; x < w; ++x) {
            const int i = x / s, a = x % s;
            in[static_cast<std::size_t>(x)] = {i - 0.5 + (a * s + b + 0.5) / (s * s), j - 0.5 + (b * s + a + 0.5) / (s * s)};
        }
        if (camera.distortion.empty()) {
            out.resize(in.size());
            for (std::size_t i = 0; i < in.size(); ++i) out[i] = {(in[i].x - k(0, 2)) / k(0, 0), (in[i].y - k(1, 2)) / k(1, 1)};
        } else {
            // OpenCV's default of 5 iterations leaves hundredths of a pixel
            // near the corners of a strongly distorted frame.
            cv::undistortPoints(in, out, k, camera.distortion, cv::noArray(), cv::noArray(),
                                cv::TermCriteria(cv::TermCriteria::COUNT | cv::TermCriteria::EPS, 100, 1e-12));
        }
        cv::Vec2f* row = rays_.ptr<cv::Vec2f>(y);
        for (int x = 0; x < w; ++x) {
            const cv::Point2d& p = out[static_cast<std::size_t>(x)];
            row[x] = cv::Vec2f(static_cast<float>(p.x), static_cast<float>(p.y));
        }
    }
}

cv::Mat ViewRenderer::render(const cv::Mat& print, double px_per_mm, const cv::Vec3d& rvec, const cv::Vec3d& tvec_m,
                             const Capture& capture, std::uint64_t seed) const {
    if (print.empty() || print.type() != CV_8UC3) bad("the print must be a non-empty 8-bit BGR image");
    if (!(px_per_mm > 0 && px_per_mm <= 1000)) bad("px_per_mm must be within (0, 1000]");
    for (int i = 0; i < 3; ++i)
        if (!std::isfinite(rvec[i]) || !std::isfinite(tvec_m[i])) bad("the pose must be finite");
    check_camera_stages(capture);

    cv::Matx33d r;
    cv::Rodrigues(rvec, r);
    // Points (x, y, 0) of the target land at [r1 r2 t] (x, y, 1), up to depth.
    const cv::Matx33d to_image(r(0, 0), r(0, 1), tvec_m[0], r(1, 0), r(1, 1), tvec_m[1], r(2, 0), r(2, 1), tvec_m[2]);
    const double on_plane = r(0, 2) * tvec_m[0] + r(1, 2) * tvec_m[1] + r(2, 2) * tvec_m[2];
    if (!(std::abs(on_plane) > 1e-9 * std::max(1e-3, cv::norm(tvec_m)))) bad("the camera lies on the target's plane");
    const PlaneMap map{to_image.inv(), 1000 * px_per_mm};

    cv::RNG rng(splitmix64(seed));
    Background bg;
    const double angle = rng.uniform(0.0, 2 * CV_PI);
    bg.level = rng.uniform(0.14, 0.22), bg.ca = std::cos(angle), bg.sa = std::sin(angle);

    const int k = reduction(rays_, supersample_, map, print.size());
    const cv::Mat small = reduced_linear(print, k);
    const int s = supersample_, width = camera_.image_size.width, height = camera_.image_size.height;
    const double pw = print.cols, ph = print.rows;
    const float inv = 1.0f / static_cast<float>(s * s);

    cv::Mat frame(camera_.image_size, CV_32FC3);
    // A strip of rows at a time keeps the maps and samples small.
    constexpr int strip = 32;
    cv::Mat mapx, mapy, inside, sampled;
    for (int y0 = 0; y0 < height; y0 += strip) {
        const int rows = std::min(strip, height - y0);
        mapx.create(rows * s, width * s, CV_32F);
        mapy.create(rows * s, width * s, CV_32F);
        inside.create(rows * s, width * s, CV_8U);
        for (int y = 0; y < rows * s; ++y) {
            const cv::Vec2f* ray = rays_.ptr<cv::Vec2f>(y0 * s + y);
            float* mx = mapx.ptr<float>(y);
            float* my = mapy.ptr<float>(y);
            std::uint8_t* in = inside.ptr<std::uint8_t>(y);
            for (int x = 0; x < width * s; ++x) {
                double px = -1, py = -1;
                const bool hit = map(ray[x][0], ray[x][1], px, py) && px >= 0 && py >= 0 && px < pw && py < ph;
                in[x] = hit ? 1 : 0;
                // remap centres pixel i on i, the print's pixel i spans [i, i + 1).
                mx[x] = hit ? static_cast<float>(px / k - 0.5) : 0.0f;
                my[x] = hit ? static_cast<float>(py / k - 0.5) : 0.0f;
            }
        }
        cv::remap(small, sampled, mapx, mapy, cv::INTER_LINEAR, cv::BORDER_REPLICATE);
        for (int j = 0; j < rows; ++j) {
            cv::Vec3f* out = frame.ptr<cv::Vec3f>(y0 + j);
            const double v = (y0 + j + 0.5) / height - 0.5;
            for (int i = 0; i < width; ++i) {
                const float back = bg.at((i + 0.5) / width - 0.5, v);
                cv::Vec3f sum;
                for (int b = 0; b < s; ++b) {
                    const cv::Vec3f* sp = sampled.ptr<cv::Vec3f>(j * s + b) + i * s;
                    const std::uint8_t* in = inside.ptr<std::uint8_t>(j * s + b) + i * s;
                    for (int a = 0; a < s; ++a) sum += in[a] ? sp[a] : cv::Vec3f::all(back);
                }
                out[i] = sum * inv;
            }
        }
    }

    // The camera, as simulate_camera has it: the paper is the frame's
    // brightest neutral, so white balance finds it there.
    const cv::Matx33d illum = simulate::illuminant_matrix(capture.illuminant);
    const cv::Matx33d gains = capture.white_balance ? simulate::neutral_gains(frame, illum) : cv::Matx33d::eye();
    cv::transform(frame, frame, simulate::camera_colour(capture, illum, gains));
    simulate::clip01(frame);
    return simulate::develop(frame, capture, rng);
}

cv::Mat simulate_view(const cv::Mat& print, double px_per_mm, const ViewCamera& camera, const cv::Vec3d& rvec,
                      const cv::Vec3d& tvec_m, const Capture& capture, std::uint64_t seed) {
    return ViewRenderer(camera).render(print, px_per_mm, rvec, tvec_m, capture, seed);
}

}  // namespace chromatag
