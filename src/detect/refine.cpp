#include "detect/refine.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

#include <opencv2/calib3d.hpp>

#include "colour/srgb.hpp"
#include "detect/decode.hpp"

namespace chromatag::detect {
namespace {

constexpr int kMaxNormals = 24;   // per edge: a few hundredths of a pixel on the line
constexpr double kMaxReach = 16;  // pixels each side of the edge a profile spans: room for blur, not more
constexpr double kStep = 0.5;     // pixels between a profile's samples; coarser biases the area
constexpr double kMinContrast = 0.01;  // linear light between the border and the ring; less is noise

// A profile's samples, channel by channel: `channels` values a sample.
struct Profiles {
    int channels = 1, samples = 0;  // a profile's
    std::vector<float> values;      // profile after profile
    std::vector<cv::Point2d> from, to;
    const float* at(std::size_t p) const { return values.data() + p * static_cast<std::size_t>(samples * channels); }
};

// The frame in linear light, sampled bilinearly (pixel centres at i + 0.5)
// at `steps` + 1 even steps from `from` to `to`, appended to `out`; false
// when a sample would need a pixel off the frame. The box of valid positions
// is convex, so checking the ends checks the whole segment.
bool sample(const cv::Mat& frame, const std::array<float, 256>& linear, cv::Point2d from, cv::Point2d to, int steps,
            Profiles& out) {
    const double x0 = from.x - 0.5, y0 = from.y - 0.5, x1 = to.x - 0.5, y1 = to.y - 0.5;
    const auto inside = [&](double x, double y) { return x >= 0 && y >= 0 && x < frame.cols - 1 && y < frame.rows - 1; };
    if (!inside(x0, y0) || !inside(x1, y1)) return false;
    const int c = out.channels;
    const std::size_t stride = frame.step[0];
    for (int i = 0; i <= steps; ++i) {
        const double t = static_cast<double>(i) / steps;
        const double x = x0 + (x1 - x0) * t, y = y0 + (y1 - y0) * t;
        const int ix = static_cast<int>(x), iy = static_cast<int>(y);  // both >= 0: truncation is floor
        const float fx = static_cast<float>(x - ix), fy = static_cast<float>(y - iy);
        const std::uint8_t* r0 = frame.data + static_cast<std::size_t>(iy) * stride + static_cast<std::size_t>(ix * c);
        const std::uint8_t* r1 = r0 + stride;
        for (int k = 0; k < c; ++k) {
            const float top = linear[r0[k]] * (1 - fx) + linear[r0[k + c]] * fx;
            const float bottom = linear[r1[k]] * (1 - fx) + linear[r1[k + c]] * fx;
            out.values.push_back(top * (1 - fy) + bottom * fy);
        }
    }
    out.from.push_back(from), out.to.push_back(to);
    return true;
}

// Where each profile steps from the border to the ring. The two colours are
// the mean of the profiles' ends (their outer sixth); each sample is
// projected on the difference, a matched filter that stays linear in the
// light, so the area under the step (scaled 0..1 between the profile's own
// ends) places the edge without bias under any symmetric blur.
std::vector<cv::Point2d> steps_of(const Profiles& p) {
    std::vector<cv::Point2d> points;
    const std::size_t n = p.from.size();
    if (!n) return points;
    const int steps = p.samples - 1, c = p.channels, k = std::max(1, steps / 6);
    double lo[3] = {0, 0, 0}, hi[3] = {0, 0, 0};
    for (std::size_t j = 0; j < n; ++j) {
        const float* v = p.at(j);
        for (int i = 0; i < k; ++i)
            for (int ch = 0; ch < c; ++ch) lo[ch] += v[i * c + ch], hi[ch] += v[(steps - i) * c + ch];
    }
    double dd = 0;
    for (int ch = 0; ch < c; ++ch) lo[ch] /= static_cast<double>(n * k), hi[ch] /= static_cast<double>(n * k), dd += (hi[ch] - lo[ch]) * (hi[ch] - lo[ch]);
    if (std::sqrt(dd) < kMinContrast) return points;
    std::vector<double> s(static_cast<std::size_t>(p.samples));
    for (std::size_t j = 0; j < n; ++j) {
        const float* v = p.at(j);
        for (int i = 0; i <= steps; ++i) {
            double dot = 0;
            for (int ch = 0; ch < c; ++ch) dot += (v[i * c + ch] - lo[ch]) * (hi[ch] - lo[ch]);
            s[static_cast<std::size_t>(i)] = dot / dd;
        }
        double a = 0, b = 0;
        for (int i = 0; i < k; ++i) a += s[static_cast<std::size_t>(i)], b += s[static_cast<std::size_t>(steps - i)];
        a /= k, b /= k;
        if ((b - a) * std::sqrt(dd) < kMinContrast || b - a < 0.5) continue;  // faint here, or not this step
        double area = 0;  // trapezoids, in units of the whole profile
        for (int i = 0; i < steps; ++i) area += (s[static_cast<std::size_t>(i)] + s[static_cast<std::size_t>(i + 1)] - 2 * a) / (2 * (b - a));
        const double t = 1 - area / steps;
        if (t <= 0 || t >= 1) continue;
        points.push_back(p.from[j] + (p.to[j] - p.from[j]) * t);
    }
    return points;
}

struct Line {
    cv::Point2d p, d;  // a point and the unit direction
};

// The line minimising Huber's loss of the points' distances to it (knee at
// 1.345 px, as cv::fitLine's DIST_HUBER): least squares, reweighted until
// the weights settle. Started from the plain fit, it ends after one pass
// unless a point is off; cv::fitLine restarts from random subsets, which
// two dozen accurate points do not need.
Line fit_huber(const std::vector<cv::Point2d>& pts) {
    constexpr double kKnee = 1.345;
    std::vector<double> w(pts.size(), 1.0);
    Line line;
    for (int pass = 0; pass < 10; ++pass) {
        double sw = 0, mx = 0, my = 0;
        for (std::size_t i = 0; i < pts.size(); ++i) sw += w[i], mx += w[i] * pts[i].x, my += w[i] * pts[i].y;
        mx /= sw, my /= sw;
        double sxx = 0, sxy = 0, syy = 0;
        for (std::size_t i = 0; i < pts.size(); ++i) {
            const double dx = pts[i].x - mx, dy = pts[i].y - my;
            sxx += w[i] * dx * dx, sxy += w[i] * dx * dy, syy += w[i] * dy * dy;
        }
        const double angle = 0.5 * std::atan2(2 * sxy, sxx - syy);  // the principal axis
        line = {{mx, my}, {std::cos(angle), std::sin(angle)}};
        bool settled = true;
        for (std::size_t i = 0; i < pts.size(); ++i) {
            const double r = std::abs(line.d.x * (pts[i].y - my) - line.d.y * (pts[i].x - mx));
            const double next = r <= kKnee ? 1.0 : kKnee / r;
            settled = settled && std::abs(next - w[i]) < 1e-3;
            w[i] = next;
        }
        if (settled) break;
    }
    return line;
}

std::optional<cv::Point2d> intersect(const Line& a, const Line& b) {
    const double den = a.d.x * b.d.y - a.d.y * b.d.x;
    if (std::abs(den) < 1e-6) return std::nullopt;  // parallel: no corner
    const cv::Point2d w = b.p - a.p;
    const double s = (w.x * b.d.y - w.y * b.d.x) / den;
    return a.p + a.d * s;
}

// A known lens's distortion taken off points and put back, in the
// detector's pixel convention (the camera's is OpenCV's, half a pixel back).
bool distorted(const Camera* camera) {
    if (!camera) return false;
    for (double k : camera->distortion)
        if (k != 0) return true;
    return false;
}

void undistort(const Camera& camera, std::vector<cv::Point2d>& pts) {
    for (cv::Point2d& p : pts) p -= cv::Point2d(0.5, 0.5);
    cv::undistortPoints(pts, pts, camera.matrix, camera.distortion, cv::noArray(), camera.matrix);
    for (cv::Point2d& p : pts) p += cv::Point2d(0.5, 0.5);
}

cv::Point2d redistort(const Camera& camera, cv::Point2d p) {
    const cv::Matx33d& k = camera.matrix;
    const std::vector<cv::Point3d> ray{{(p.x - 0.5 - k(0, 2)) / k(0, 0), (p.y - 0.5 - k(1, 2)) / k(1, 1), 1}};
    std::vector<cv::Point2d> out;
    cv::projectPoints(ray, cv::Vec3d(), cv::Vec3d(), k, camera.distortion, out);
    return out[0] + cv::Point2d(0.5, 0.5);
}

}  // namespace

const std::array<float, 256>& linear_table(ToneCurve curve) {
    static const std::array<float, 256> srgb = [] {
        std::array<float, 256> t{};
        for (int i = 0; i < 256; ++i) t[static_cast<std::size_t>(i)] = static_cast<float>(srgb::decode(i / 255.0));
        return t;
    }();
    static const std::array<float, 256> linear = [] {
        std::array<float, 256> t{};
        for (int i = 0; i < 256; ++i) t[static_cast<std::size_t>(i)] = static_cast<float>(i / 255.0);
        return t;
    }();
    return curve == ToneCurve::linear ? linear : srgb;
}

std::optional<std::array<cv::Point2d, 4>> refine_corners(const cv::Mat& frame, const std::array<float, 256>& linear,
                                                         const cv::Matx33d& H, int width_at_border, const Camera* camera) {
    if (frame.depth() != CV_8U || (frame.channels() != 1 && frame.channels() != 3)) return std::nullopt;  // grey or BGR only
    const bool straighten = distorted(camera);
    // The corners in tag coordinates, libapriltag's order, and the edge
    // between each and the next.
    const cv::Point2d tag[4] = {{-1, 1}, {1, 1}, {1, -1}, {-1, -1}};
    const double cell = 2.0 / width_at_border;
    std::array<Line, 4> edges;
    double cell_px_min = 1e9;
    Profiles profiles;
    profiles.channels = frame.channels();
    for (int e = 0; e < 4; ++e) {
        const cv::Point2d a = tag[e], b = tag[(e + 1) % 4];
        const cv::Point2d along = (b - a) * 0.5, outward = cv::Point2d(a.x + b.x, a.y + b.y) * 0.5;  // unit in tag units
        const double length_px = cv::norm(project(H, b.x, b.y) - project(H, a.x, a.y));
        const double cell_px = length_px / width_at_border;
        if (cell_px < 2) return std::nullopt;  // too small to find an edge in
        cell_px_min = std::min(cell_px_min, cell_px);
        // About a normal a pixel, at most kMaxNormals. Each reaches 0.6 of a
        // cell either side, inside the border and the ring, or kMaxReach
        // pixels on large tags; sampled every kStep pixels.
        const int n = std::clamp(static_cast<int>(length_px), 8, kMaxNormals);
        const double reach = std::min(0.6 * cell, kMaxReach / cell_px * cell);  // tag units
        const int steps = std::max(6, static_cast<int>(std::ceil(2 * reach / cell * cell_px / kStep)));
        profiles.samples = steps + 1;
        profiles.values.clear(), profiles.from.clear(), profiles.to.clear();
        // Away from the corners by a cell, where the normals stay on this edge.
        for (int i = 0; i < n; ++i) {
            const double s = -1 + cell + (2 - 2 * cell) * (i + 0.5) / n;
            const cv::Point2d on = (a + b) * 0.5 + along * s;
            const cv::Point2d in = on - outward * reach, out = on + outward * reach;
            sample(frame, linear, project(H, in.x, in.y), project(H, out.x, out.y), steps, profiles);
        }
        std::vector<cv::Point2d> points = steps_of(profiles);
        if (static_cast<int>(points.size()) < n / 2) return std::nullopt;
        if (straighten) undistort(*camera, points);  // straight again, as the tag's edge is
        edges[static_cast<std::size_t>(e)] = fit_huber(points);
    }
    std::array<cv::Point2d, 4> corners;
    // Corner k lies on edges k-1 and k. A refit that moves a corner by more
    // than 0.4 of a cell (an occluded or broken edge) is not trusted;
    // libapriltag's own corners of a blurred black-and-white tag are a
    // pixel or more inside (a threshold of encoded levels).
    const double most = std::max(2.0, 0.4 * cell_px_min);
    for (int k = 0; k < 4; ++k) {
        const cv::Point2d was = project(H, tag[k].x, tag[k].y);
        auto c = intersect(edges[static_cast<std::size_t>((k + 3) % 4)], edges[static_cast<std::size_t>(k)]);
        if (c && straighten) c = redistort(*camera, *c);
        if (!c || cv::norm(*c - was) > most) return std::nullopt;
        corners[static_cast<std::size_t>(k)] = *c;
    }
    return corners;
}

}  // namespace chromatag::detect
