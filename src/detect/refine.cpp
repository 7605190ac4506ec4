#include "detect/refine.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

#include <opencv2/core.hpp>

#include "detect/decode.hpp"

namespace chromatag::detect {
namespace {

constexpr int kMaxNormals = 24;   // per edge: a few hundredths of a pixel on the line
constexpr double kMaxReach = 16;  // pixels each side of the edge a profile spans: room for blur, not more
constexpr double kStep = 0.5;     // pixels between a profile's samples; coarser biases the area
constexpr double kMinStep = 6;  // levels between the border and the ring; less is noise

// The channel sampled bilinearly (pixel centres at i + 0.5) at `steps` + 1
// even steps from `from` to `to`, into `v`; false when a sample would need
// a pixel off the frame. The box of valid positions is convex, so checking
// the ends checks the whole segment; the samples then need no test, and
// this loop is most of the refit's time.
bool profile(const cv::Mat& ch, cv::Point2d from, cv::Point2d to, int steps, std::vector<double>& v) {
    const double x0 = from.x - 0.5, y0 = from.y - 0.5, x1 = to.x - 0.5, y1 = to.y - 0.5;
    const auto inside = [&](double x, double y) { return x >= 0 && y >= 0 && x < ch.cols - 1 && y < ch.rows - 1; };
    if (!inside(x0, y0) || !inside(x1, y1)) return false;
    v.resize(static_cast<std::size_t>(steps + 1));
    const std::uint8_t* data = ch.data;
    const std::size_t stride = ch.step[0];
    for (int i = 0; i <= steps; ++i) {
        const double t = static_cast<double>(i) / steps;
        const double x = x0 + (x1 - x0) * t, y = y0 + (y1 - y0) * t;
        const int ix = static_cast<int>(x), iy = static_cast<int>(y);  // both >= 0: truncation is floor
        const double fx = x - ix, fy = y - iy;
        const std::uint8_t* r0 = data + static_cast<std::size_t>(iy) * stride + ix;
        const std::uint8_t* r1 = r0 + stride;
        v[static_cast<std::size_t>(i)] = (r0[0] * (1 - fx) + r0[1] * fx) * (1 - fy) + (r1[0] * (1 - fx) + r1[1] * fx) * fy;
    }
    return true;
}

// Where the profile from `inside` (the dark border) to `outside` (the light
// ring) steps, by its area: the end minus the integral of the profile scaled
// 0..1 between the levels at its ends. Unlike a mid-level crossing of
// interpolated pixels, this is unbiased wherever the edge falls in a pixel,
// and under any symmetric blur. `v` is room for the samples, reused.
std::optional<cv::Point2d> step_at(const cv::Mat& ch, cv::Point2d inside, cv::Point2d outside, int steps, std::vector<double>& v) {
    // A straight line in the tag is one in the image: sampled evenly there.
    if (!profile(ch, inside, outside, steps, v)) return std::nullopt;
    // The levels: the outer sixth at each end.
    const int k = std::max(1, steps / 6);
    double lo = 0, hi = 0;
    for (int i = 0; i < k; ++i) lo += v[static_cast<std::size_t>(i)], hi += v[static_cast<std::size_t>(steps - i)];
    lo /= k, hi /= k;
    if (hi - lo < kMinStep) return std::nullopt;
    double area = 0;  // trapezoids, in units of the whole profile
    for (int i = 0; i < steps; ++i) area += (v[static_cast<std::size_t>(i)] + v[static_cast<std::size_t>(i + 1)] - 2 * lo) / (2 * (hi - lo));
    const double t = 1 - area / steps;
    if (t <= 0 || t >= 1) return std::nullopt;
    return inside + (outside - inside) * t;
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

}  // namespace

std::optional<std::array<cv::Point2d, 4>> refine_corners(const cv::Mat& channel, const cv::Matx33d& H,
                                                         int width_at_border) {
    // The corners in tag coordinates, libapriltag's order, and the edge
    // between each and the next.
    const cv::Point2d tag[4] = {{-1, 1}, {1, 1}, {1, -1}, {-1, -1}};
    const double cell = 2.0 / width_at_border;
    std::array<Line, 4> lines;
    double cell_px_min = 1e9;
    std::vector<double> samples;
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
        std::vector<cv::Point2d> points;
        // Away from the corners by a cell, where the normals stay on this edge.
        for (int i = 0; i < n; ++i) {
            const double s = -1 + cell + (2 - 2 * cell) * (i + 0.5) / n;
            const cv::Point2d on = (a + b) * 0.5 + along * s;
            const cv::Point2d in = on - outward * reach, out = on + outward * reach;
            const auto c = step_at(channel, project(H, in.x, in.y), project(H, out.x, out.y), steps, samples);
            if (c) points.push_back(*c);
        }
        if (static_cast<int>(points.size()) < n / 2) return std::nullopt;
        lines[static_cast<std::size_t>(e)] = fit_huber(points);
    }
    std::array<cv::Point2d, 4> corners;
    // Corner k lies on edges k-1 and k. A refit that moves a corner by more
    // than a quarter cell (an occluded or broken edge) is not trusted.
    const double most = std::max(1.5, 0.25 * cell_px_min);
    for (int k = 0; k < 4; ++k) {
        const auto c = intersect(lines[static_cast<std::size_t>((k + 3) % 4)], lines[static_cast<std::size_t>(k)]);
        if (!c || cv::norm(*c - project(H, tag[k].x, tag[k].y)) > most) return std::nullopt;
        corners[static_cast<std::size_t>(k)] = *c;
    }
    return corners;
}

}  // namespace chromatag::detect
