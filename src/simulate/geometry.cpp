// Where the print lands in the frame, and the scene it lands in: the print
// resampled through the camera's perspective over a background
// (docs/simulation.md, step 5).
#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <utility>
#include <vector>

#include <opencv2/imgproc.hpp>

#include "simulate/stages.hpp"

namespace chromatag::simulate {
namespace {

// The camera stands this many tag edges from the tag centre: across a frame
// 3 edges wide that is a 53-degree field of view, a phone's kind of
// perspective.
constexpr double kCameraDistance = 3.0;

// How many frame pixels one print pixel step in x and in y moves, at p.
std::pair<double, double> local_scale(const cv::Matx33d& h, cv::Point2d p) {
    const cv::Vec3d q = h * cv::Vec3d(p.x, p.y, 1);
    const double u = q[0] / q[2], v = q[1] / q[2], w = q[2];
    const double dux = (h(0, 0) - u * h(2, 0)) / w, dvx = (h(1, 0) - v * h(2, 0)) / w;
    const double duy = (h(0, 1) - u * h(2, 1)) / w, dvy = (h(1, 1) - v * h(2, 1)) / w;
    return {std::hypot(dux, dvx), std::hypot(duy, dvy)};
}

// A mid-grey scene behind the print, neutral under D65: a smooth gradient in
// a random direction with a gentle undulation, so that libapriltag's
// thresholding sees a scene, not a flat field.
cv::Mat background(int n, cv::RNG& rng) {
    const double angle = rng.uniform(0.0, 2 * CV_PI);
    const double phase = rng.uniform(0.0, 2 * CV_PI);
    const double level = rng.uniform(0.14, 0.22);
    const double ca = std::cos(angle), sa = std::sin(angle);
    // sin(a + b) = sin a cos b + cos a sin b: one sine a row and a column.
    std::vector<double> su(n), cu(n), sv(n), cv_(n);
    for (int i = 0; i < n; ++i) {
        const double u = (i - n / 2.0) / n;
        su[i] = std::sin(2 * CV_PI * 1.3 * u + phase), cu[i] = std::cos(2 * CV_PI * 1.3 * u + phase);
        sv[i] = std::sin(-2 * CV_PI * 0.9 * u), cv_[i] = std::cos(-2 * CV_PI * 0.9 * u);
    }
    cv::Mat out(n, n, CV_32FC3);
    for (int y = 0; y < n; ++y) {
        cv::Vec3f* row = out.ptr<cv::Vec3f>(y);
        const double v = (y - n / 2.0) / n;
        for (int x = 0; x < n; ++x) {
            const double u = (x - n / 2.0) / n;
            const double wave = su[x] * cv_[y] + cu[x] * sv[y];
            row[x] = cv::Vec3f::all(static_cast<float>(level * (1 + 0.6 * (u * ca + v * sa) + 0.08 * wave)));
        }
    }
    return out;
}

}  // namespace

Placement place(const std::array<cv::Point2d, 4>& corners, const Capture& capture) {
    Placement g;
    std::array<cv::Point2f, 4> src, plane;
    for (std::size_t i = 0; i < 4; ++i) {
        g.at[i] = corners[i];
        if (!std::isfinite(g.at[i].x) || !std::isfinite(g.at[i].y)) throw std::invalid_argument("the tag corners must be finite");
        src[i] = cv::Point2f(static_cast<float>(g.at[i].x), static_cast<float>(g.at[i].y));
    }
    plane = {cv::Point2f(-0.5f, -0.5f), {0.5f, -0.5f}, {0.5f, 0.5f}, {-0.5f, 0.5f}};
    // Top-left, top-right, bottom-right, bottom-left turn clockwise on screen.
    for (std::size_t i = 0; i < 4; ++i) {
        const cv::Point2d u = g.at[(i + 1) % 4] - g.at[i], v = g.at[(i + 2) % 4] - g.at[(i + 1) % 4];
        if (u.cross(v) < 1)
            throw std::invalid_argument("the tag corners must be a convex quadrilateral: top-left, top-right, bottom-right, bottom-left");
    }
    g.print_to_plane = cv::Matx33d(cv::getPerspectiveTransform(src.data(), plane.data()));
    // Pinhole camera kCameraDistance edges away, looking at the tag centre;
    // the plane turned about its horizontal axis, top edge away from the camera.
    g.n = std::max(64, 2 * static_cast<int>(std::ceil(1.5 * capture.edge_px)));
    const double c0 = (g.n - 1) / 2.0, e = capture.edge_px, d = kCameraDistance;
    const double t = capture.tilt_deg * CV_PI / 180, st = std::sin(t), ct = std::cos(t);
    cv::Matx33d plane_to_frame(e, -c0 * st / d, c0,
                               0, e * ct - c0 * st / d, c0,
                               0, -st / d, 1);
    // Roll and shift act on the image, as a camera turned about its axis and
    // moved a little; skipped when zero so that the default frames keep
    // their bytes.
    if (capture.roll_deg != 0 || capture.shift_px != cv::Point2d()) {
        const double r = capture.roll_deg * CV_PI / 180, sr = std::sin(r), cr = std::cos(r);
        const cv::Point2d to = cv::Point2d(c0, c0) + capture.shift_px;
        const cv::Matx33d turn(cr, -sr, to.x - (cr * c0 - sr * c0),
                               sr, cr, to.y - (sr * c0 + cr * c0),
                               0, 0, 1);
        plane_to_frame = turn * plane_to_frame;
    }
    g.print_to_frame = plane_to_frame * g.print_to_plane;
    return g;
}

namespace {

// The print, area-averaged down to the scale at the tag centre (a sensor
// pixel integrates its footprint; bilinear warping alone would alias small
// tags), and the map from the result's pixels to the frame.
struct Resampled {
    cv::Mat image;
    cv::Matx33d print_to_small = cv::Matx33d::eye();
};

Resampled resample(const cv::Mat& linear, const cv::Matx33d& print_to_frame, cv::Point2d centre) {
    const auto [sx_need, sy_need] = local_scale(print_to_frame, centre);
    Resampled r{linear};
    const int sw = std::max(1, static_cast<int>(std::lround(linear.cols * std::min(1.0, sx_need))));
    const int sh = std::max(1, static_cast<int>(std::lround(linear.rows * std::min(1.0, sy_need))));
    if (sw < linear.cols || sh < linear.rows) {
        cv::resize(linear, r.image, cv::Size(sw, sh), 0, 0, cv::INTER_AREA);
        const double fx = static_cast<double>(sw) / linear.cols, fy = static_cast<double>(sh) / linear.rows;
        r.print_to_small = cv::Matx33d(fx, 0, 0.5 * fx - 0.5, 0, fy, 0.5 * fy - 0.5, 0, 0, 1);
    }
    return r;
}

// The print's coverage: 0 where it lies behind the camera's own plane (a
// big print at a steep tilt), which the homography would fold back in. The
// homogeneous w is proportional to depth: what lies at least 5% of the
// centre's depth in front of the camera is kept. `wc` is w at the centre.
cv::Mat coverage(cv::Mat& small, const cv::Matx33d& small_to_frame, double wc) {
    cv::Mat cover(small.size(), CV_32F, cv::Scalar(1));
    const double a = small_to_frame(2, 0) / wc, b = small_to_frame(2, 1) / wc, k = small_to_frame(2, 2) / wc;
    for (int y = 0; y < small.rows; ++y)
        for (int x = 0; x < small.cols; ++x)
            if (a * x + b * y + k < 0.05) cover.at<float>(y, x) = 0, small.at<cv::Vec3f>(y, x) = cv::Vec3f();
    return cover;
}

// The frame pixels the print covers (with the bilinear fringe), if all its
// corners are well in front of the camera; else the whole frame.
cv::Rect footprint(cv::Size small, const cv::Matx33d& small_to_frame, double wc, int n) {
    cv::Rect roi(0, 0, n, n);
    std::vector<cv::Point2f> ends;
    bool in_front = true;
    const double w = small.width, h = small.height;
    for (const cv::Point2d q : {cv::Point2d(-1, -1), {w, -1}, {w, h}, {-1, h}}) {
        const cv::Vec3d p = small_to_frame * cv::Vec3d(q.x, q.y, 1);
        in_front &= p[2] / wc > 0.05;
        ends.emplace_back(static_cast<float>(p[0] / p[2]), static_cast<float>(p[1] / p[2]));
    }
    if (in_front) {
        cv::Rect box = cv::boundingRect(ends);
        box.x -= 2, box.y -= 2, box.width += 4, box.height += 4;
        roi &= box;
    }
    return roi;
}

// Warps colour and coverage together onto `frame` inside `roi`. Both fade
// to zero at the print's edge: the colour is premultiplied.
void composite(const cv::Mat& layers, const cv::Matx33d& small_to_frame, const cv::Rect& roi, cv::Mat& frame) {
    const cv::Matx33d shift(1, 0, -roi.x, 0, 1, -roi.y, 0, 0, 1);
    cv::Mat warped;
    cv::warpPerspective(layers, warped, cv::Mat(shift * small_to_frame), roi.size(), cv::INTER_LINEAR, cv::BORDER_CONSTANT);
    for (int y = 0; y < roi.height; ++y) {
        const cv::Vec4f* w = warped.ptr<cv::Vec4f>(y);
        cv::Vec3f* f = frame.ptr<cv::Vec3f>(roi.y + y) + roi.x;
        for (int x = 0; x < roi.width; ++x) {
            const float rest = 1 - w[x][3];
            f[x] = cv::Vec3f(w[x][0] + f[x][0] * rest, w[x][1] + f[x][1] * rest, w[x][2] + f[x][2] * rest);
        }
    }
}

}  // namespace

cv::Mat compose_scene(const cv::Mat& linear, const Placement& g, const cv::Matx33f& colour, const Capture& capture, cv::RNG& rng) {
    const cv::Point2d centre = geometry::project(g.print_to_plane.inv(), {0, 0});
    Resampled r = resample(linear, g.print_to_frame, centre);
    cv::Mat& small = r.image;
    // The colour step is linear, so applying it after averaging is the same;
    // and a sensor pixel clips what it has gathered, not each print pixel.
    cv::transform(small, small, colour);
    clip01(small);
    const cv::Matx33d small_to_frame = g.print_to_frame * r.print_to_small.inv();
    const cv::Point2d cs = geometry::project(r.print_to_small, centre);
    const double wc = (small_to_frame * cv::Vec3d(cs.x, cs.y, 1))[2];
    const cv::Mat cover = capture.tilt_deg != 0 ? coverage(small, small_to_frame, wc) : cv::Mat(small.size(), CV_32F, cv::Scalar(1));

    // The scene: the print over a grey background under the same light,
    // white balance and exposure (the colour step is per pixel, so applying
    // it to each part separately is the same as to the whole).
    cv::Mat frame = background(g.n, rng);
    cv::transform(frame, frame, colour);
    clip01(frame);
    // One warp carries colour and coverage, and only over the print's
    // footprint (warping float images is the costliest step here).
    cv::Mat layers;
    cv::merge(std::vector<cv::Mat>{small, cover}, layers);
    const cv::Rect roi = footprint(small.size(), small_to_frame, wc, g.n);
    if (!roi.empty()) composite(layers, small_to_frame, roi, frame);
    return frame;
}

}  // namespace chromatag::simulate
