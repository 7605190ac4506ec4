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
#include <opencv2/core/utility.hpp>
#include <opencv2/imgproc.hpp>

#include "simulate/stages.hpp"

namespace chromatag {
namespace {

[[noreturn]] void bad(const std::string& what) { throw std::invalid_argument("simulate_view: " + what); }

void check_camera_stages(const Capture& c) {
    const std::string n = "capture '" + c.name + "': ";
    if (!(c.blur_sigma_px >= 0 && c.blur_sigma_px <= 50)) bad(n + "blur_sigma_px must be 0..50");
    if (!(c.noise >= 0 && c.noise <= 1)) bad(n + "noise must be 0..1");
    if (!std::isfinite(c.exposure_ev) || std::abs(c.exposure_ev) > 10) bad(n + "exposure_ev must be within +-10");
    if (c.jpeg_quality < 0 || c.jpeg_quality > 100) bad(n + "jpeg_quality must be 0..100");
}

void check_view_camera(const Camera& c) {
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

// The part `area` of the print in linear light, each k x k block averaged
// (light adds in linear values), straight from the 8-bit pixels: a page at
// 600 dpi would be half a gigabyte as float. Blocks cut by the print's
// edge average what they hold.
cv::Mat reduced_linear(const cv::Mat& print, cv::Rect area, int k) {
    static const std::vector<float> lut = [] {
        cv::Mat ramp(1, 256, CV_8UC3);
        for (int i = 0; i < 256; ++i) ramp.at<cv::Vec3b>(0, i) = cv::Vec3b::all(static_cast<std::uint8_t>(i));
        const cv::Mat lin = simulate::decode_to_linear(ramp);
        std::vector<float> t(256);
        for (int i = 0; i < 256; ++i) t[static_cast<std::size_t>(i)] = lin.at<cv::Vec3f>(0, i)[0];
        return t;
    }();
    const int w = (area.width + k - 1) / k, h = (area.height + k - 1) / k;
    cv::Mat out(h, w, CV_32FC3);
    cv::parallel_for_(cv::Range(0, h), [&](const cv::Range& range) {
        for (int j = range.start; j < range.end; ++j) {
            const int rows = std::min(k, area.height - j * k);
            float* o = out.ptr<float>(j);
            for (int i = 0; i < w; ++i) {
                const int cols = std::min(k, area.width - i * k);
                float sum[3] = {0, 0, 0};
                for (int y = 0; y < rows; ++y) {
                    const std::uint8_t* in = print.ptr<std::uint8_t>(area.y + j * k + y) + 3 * (area.x + i * k);
                    for (int x = 0; x < 3 * cols; x += 3) sum[0] += lut[in[x]], sum[1] += lut[in[x + 1]], sum[2] += lut[in[x + 2]];
                }
                const float n = static_cast<float>(rows * cols);
                o[3 * i] = sum[0] / n, o[3 * i + 1] = sum[1] / n, o[3 * i + 2] = sum[2] / n;
            }
        }
    });
    return out;
}

}  // namespace

ViewRenderer::ViewRenderer(const Camera& camera, int supersample) : camera_(camera), supersample_(supersample) {
    check_view_camera(camera);
    if (supersample < 1 || supersample > 8) bad("the supersample must be 1..8");
    const int s = supersample, w = camera.image_size.width * s, h = camera.image_size.height * s;
    rays_.create(h, w, CV_32FC2);
    const cv::Matx33d& k = camera.matrix;
    // Rows side by side: undistorting a frame's samples is the costliest
    // step of all, and done once.
    cv::parallel_for_(cv::Range(0, h), [&](const cv::Range& range) {
        std::vector<cv::Point2d> in(static_cast<std::size_t>(w)), out;
        for (int y = range.start; y < range.end; ++y) {
            // Sample (a, b) of pixel (i, j), kept at (i s + a, j s + b), sits in
            // the pixel's cell (a, b) of s x s, at the a s + b-th of s^2 places
            // across and the b s + a-th down: no two samples share a column or
            // a row, so an edge along either axis is antialiased in s^2 steps,
            // not s. The pixel centre is OpenCV's (i, j).
            const int j = y / s, b = y % s;
            for (int x = 0; x < w; ++x) {
                const int i = x / s, a = x % s;
                in[static_cast<std::size_t>(x)] = {i - 0.5 + (a * s + b + 0.5) / (s * s), j - 0.5 + (b * s + a + 0.5) / (s * s)};
            }
            if (camera.distortion.empty()) {
                out.resize(in.size());
                for (std::size_t q = 0; q < in.size(); ++q) out[q] = {(in[q].x - k(0, 2)) / k(0, 0), (in[q].y - k(1, 2)) / k(1, 1)};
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
    });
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

    const int k = reduction(rays_, supersample_, map, print.size());
    const int s = supersample_, width = camera_.image_size.width, height = camera_.image_size.height;
    const double pw = print.cols, ph = print.rows;

    // The part of the print the samples reach, so that only that part is
    // decoded (a page at 600 dpi is half a gigabyte as float).
    double x0 = pw, y0 = ph, x1 = 0, y1 = 0;
    for (int y = 0; y < rays_.rows; ++y) {
        const cv::Vec2f* ray = rays_.ptr<cv::Vec2f>(y);
        for (int x = 0; x < rays_.cols; ++x) {
            double px = -1, py = -1;
            if (map(ray[x][0], ray[x][1], px, py) && px >= 0 && py >= 0 && px < pw && py < ph)
                x0 = std::min(x0, px), y0 = std::min(y0, py), x1 = std::max(x1, px), y1 = std::max(y1, py);
        }
    }
    cv::Mat small;
    cv::Point2d offset;
    if (x1 >= x0) {
        // Two blocks of margin, for the bilinear neighbours at the area's edge.
        const int ax = std::max(0, static_cast<int>(std::floor(x0)) - 2 * k), ay = std::max(0, static_cast<int>(std::floor(y0)) - 2 * k);
        const int bx = std::min(print.cols, static_cast<int>(std::ceil(x1)) + 2 * k),
                  by = std::min(print.rows, static_cast<int>(std::ceil(y1)) + 2 * k);
        small = reduced_linear(print, cv::Rect(ax, ay, bx - ax, by - ay), k);
        offset = {static_cast<double>(ax), static_cast<double>(ay)};
    }

    cv::RNG rng(simulate::scramble_seed(seed));
    Background bg;
    const double angle = rng.uniform(0.0, 2 * CV_PI);
    bg.level = rng.uniform(0.14, 0.22), bg.ca = std::cos(angle), bg.sa = std::sin(angle);

    cv::Mat frame(camera_.image_size, CV_32FC3);
    const float inv = 1.0f / static_cast<float>(s * s);
    // Strips of rows, side by side: each sample's place in the reduced
    // print (NaN where it sees none), remapped, then averaged a pixel.
    constexpr int strip = 32;
    cv::parallel_for_(cv::Range(0, (height + strip - 1) / strip), [&](const cv::Range& range) {
        cv::Mat sx, sy, sampled;
        for (int n = range.start; n < range.end; ++n) {
            const int r0 = n * strip, rows = std::min(strip, height - r0);
            sx.create(rows * s, width * s, CV_32F);
            sy.create(rows * s, width * s, CV_32F);
            for (int y = 0; y < rows * s; ++y) {
                const cv::Vec2f* ray = rays_.ptr<cv::Vec2f>(r0 * s + y);
                float* mx = sx.ptr<float>(y);
                float* my = sy.ptr<float>(y);
                for (int x = 0; x < width * s; ++x) {
                    double px = -1, py = -1;
                    if (map(ray[x][0], ray[x][1], px, py) && px >= 0 && py >= 0 && px < pw && py < ph) {
                        // remap centres pixel i on i; the print's pixel i spans [i, i + 1).
                        mx[x] = static_cast<float>((px - offset.x) / k - 0.5), my[x] = static_cast<float>((py - offset.y) / k - 0.5);
                    } else {
                        mx[x] = my[x] = std::numeric_limits<float>::quiet_NaN();
                    }
                }
            }
            if (!small.empty()) cv::remap(small, sampled, sx, sy, cv::INTER_LINEAR, cv::BORDER_REPLICATE);
            for (int j = 0; j < rows; ++j) {
                cv::Vec3f* out = frame.ptr<cv::Vec3f>(r0 + j);
                const double v = (r0 + j + 0.5) / height - 0.5;
                for (int i = 0; i < width; ++i) {
                    const float back = bg.at((i + 0.5) / width - 0.5, v);
                    cv::Vec3f sum;
                    for (int b = 0; b < s; ++b) {
                        const float* hit = sx.ptr<float>(j * s + b) + i * s;
                        const cv::Vec3f* sp = small.empty() ? nullptr : sampled.ptr<cv::Vec3f>(j * s + b) + i * s;
                        for (int a = 0; a < s; ++a) sum += std::isnan(hit[a]) ? cv::Vec3f::all(back) : sp[a];
                    }
                    out[i] = sum * inv;
                }
            }
        }
    });

    // The camera, as simulate_camera has it: the paper is the frame's
    // brightest neutral, so white balance finds it there.
    const cv::Matx33d illum = simulate::illuminant_matrix(capture.illuminant);
    const cv::Matx33d gains = capture.white_balance ? simulate::neutral_gains(frame, illum) : cv::Matx33d::eye();
    cv::transform(frame, frame, simulate::camera_colour(capture, illum, gains));
    simulate::clip01(frame);
    return simulate::develop(frame, capture, rng);
}

cv::Mat simulate_view(const cv::Mat& print, double px_per_mm, const Camera& camera, const cv::Vec3d& rvec,
                      const cv::Vec3d& tvec_m, const Capture& capture, std::uint64_t seed) {
    return ViewRenderer(camera).render(print, px_per_mm, rvec, tvec_m, capture, seed);
}

}  // namespace chromatag
