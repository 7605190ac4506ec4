// Simulated print and capture (docs/simulation.md). The frame is computed in
// linear light, float, BGR order as OpenCV keeps it; colour matrices are
// written in RGB and swapped to BGR where they are applied.
#include "chromatag/simulate.hpp"

#include <lcms2.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

namespace chromatag {

const char* to_string(Illuminant illuminant) {
    switch (illuminant) {
    case Illuminant::d65: return "D65";
    case Illuminant::a: return "A";
    case Illuminant::f11: return "F11";
    }
    return "?";
}

namespace {

// The camera stands this many tag edges from the tag centre: across a frame
// 3 edges wide that is a 53-degree field of view, a phone's kind of
// perspective.
constexpr double kCameraDistance = 3.0;

// IEC 61966-2-1: linear sRGB to XYZ, D65.
const cv::Matx33d kSrgbToXyz(0.4124564, 0.3575761, 0.1804375,
                             0.2126729, 0.7151522, 0.0721750,
                             0.0193339, 0.1191920, 0.9503041);

cv::Vec3d xyz_of_white(double x, double y) { return {x / y, 1.0, (1 - x - y) / y}; }

cv::Vec3d white_xyz(Illuminant il) {
    switch (il) {
    case Illuminant::d65: return kSrgbToXyz * cv::Vec3d(1, 1, 1);  // exactly the sRGB white: D65 to D65 is the identity
    case Illuminant::a: return xyz_of_white(0.44757, 0.40745);
    case Illuminant::f11: return xyz_of_white(0.38052, 0.37713);
    }
    return kSrgbToXyz * cv::Vec3d(1, 1, 1);
}

// Little CMS's Bradford transform from D65 to the illuminant's white, as a
// matrix (the adaptation is linear, so its action on the unit vectors is it).
cv::Matx33d bradford_from_d65(Illuminant il) {
    const cv::Vec3d s = white_xyz(Illuminant::d65), d = white_xyz(il);
    const cmsCIEXYZ src{s[0], s[1], s[2]}, dst{d[0], d[1], d[2]};
    cv::Matx33d m;
    for (int c = 0; c < 3; ++c) {
        cmsCIEXYZ in{c == 0 ? 1.0 : 0.0, c == 1 ? 1.0 : 0.0, c == 2 ? 1.0 : 0.0}, out{};
        if (!cmsAdaptToIlluminant(&out, &src, &dst, &in)) throw std::runtime_error("Little CMS could not adapt to the illuminant");
        m(0, c) = out.X, m(1, c) = out.Y, m(2, c) = out.Z;
    }
    return m;
}

// Linear sRGB of a surface under D65 to the linear RGB a camera that assumes
// D65 records under `il`. Scaled so that the paper white's strongest channel
// just reaches full scale: the light is as bright as the camera's exposure
// wants, so that without white balance the paper is tinted, not clipped.
cv::Matx33d illuminant_matrix(Illuminant il) {
    const cv::Matx33d m = kSrgbToXyz.inv() * bradford_from_d65(il) * kSrgbToXyz;
    const cv::Vec3d white = m * cv::Vec3d(1, 1, 1);
    return m * (1.0 / std::max({white[0], white[1], white[2]}));
}

// An RGB matrix for pixels stored B, G, R.
cv::Matx33f to_bgr_order(const cv::Matx33d& rgb) {
    cv::Matx33f out;
    for (int r = 0; r < 3; ++r)
        for (int c = 0; c < 3; ++c) out(2 - r, 2 - c) = static_cast<float>(rgb(r, c));
    return out;
}

double srgb_decode(double v) { return v <= 0.04045 ? v / 12.92 : std::pow((v + 0.055) / 1.055, 2.4); }
double srgb_encode(double v) { return v <= 0.0031308 ? v * 12.92 : 1.055 * std::pow(v, 1 / 2.4) - 0.055; }

cv::Mat decode_to_linear(const cv::Mat& bgr8) {
    static const cv::Mat lut = [] {
        cv::Mat t(1, 256, CV_32F);
        for (int i = 0; i < 256; ++i) t.at<float>(i) = static_cast<float>(srgb_decode(i / 255.0));
        return t;
    }();
    cv::Mat out;
    cv::LUT(bgr8, lut, out);
    return out;
}

// Linear [0, 1] to 8-bit sRGB through a 16-bit table: a linear step of
// 1/65535 is a twentieth of an 8-bit step even where the curve is steepest.
cv::Mat encode_to_srgb8(const cv::Mat& linear) {
    static const std::vector<std::uint8_t> lut = [] {
        std::vector<std::uint8_t> t(65536);
        for (std::size_t i = 0; i < t.size(); ++i)
            t[i] = cv::saturate_cast<std::uint8_t>(std::lround(255 * srgb_encode(static_cast<double>(i) / 65535)));
        return t;
    }();
    cv::Mat out(linear.size(), CV_8UC3);
    for (int y = 0; y < linear.rows; ++y) {
        const float* in = linear.ptr<float>(y);
        std::uint8_t* o = out.ptr<std::uint8_t>(y);
        for (int i = 0; i < linear.cols * 3; ++i) {
            const float v = std::clamp(in[i], 0.0f, 1.0f);
            o[i] = lut[static_cast<std::size_t>(v * 65535.0f + 0.5f)];
        }
    }
    return out;
}

void clip01(cv::Mat& m) {
    cv::max(m, 0.0, m);
    cv::min(m, 1.0, m);
}

// The paper, measured where the print is paper by contract: its outer ring.
// The per-channel median ignores a label or cut mark reaching the edge.
cv::Vec3d paper_colour(const cv::Mat& linear_bgr, const cv::Matx33f& to_camera) {
    const int w = linear_bgr.cols, h = linear_bgr.rows;
    const int ring = std::max(2, std::min(w, h) / 32);
    std::vector<cv::Vec3f> px;
    for (int y = 0; y < h; ++y) {
        const bool edge_row = y < ring || y >= h - ring;
        const cv::Vec3f* row = linear_bgr.ptr<cv::Vec3f>(y);
        for (int x = 0; x < w; ++x)
            if (edge_row || x < ring || x >= w - ring) px.push_back(to_camera * row[x]);
    }
    cv::Vec3d out;
    for (int c = 0; c < 3; ++c) {
        std::vector<float> v(px.size());
        for (std::size_t i = 0; i < px.size(); ++i) v[i] = px[i][c];
        std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2), v.end());
        out[c] = v[v.size() / 2];
    }
    return out;  // B, G, R
}

cv::Point2d apply(const cv::Matx33d& h, cv::Point2d p) {
    const cv::Vec3d q = h * cv::Vec3d(p.x, p.y, 1);
    return {q[0] / q[2], q[1] / q[2]};
}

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

std::uint64_t splitmix64(std::uint64_t x) {
    x += 0x9e3779b97f4a7c15ULL;
    x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ULL;
    x = (x ^ (x >> 27)) * 0x94d049bb133111ebULL;
    return x ^ (x >> 31);
}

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

// Where the print lands in the square frame, as homographies on OpenCV's
// pixel centres.
struct Placement {
    std::array<cv::Point2d, 4> at;  // the print's corners, OpenCV's way
    cv::Matx33d print_to_plane, print_to_frame;
    int n = 0;  // the frame's side
};

Placement place(const std::array<cv::Point2d, 4>& corners, const Capture& capture) {
    // OpenCV puts pixel centres on integers, libapriltag on half-integers.
    Placement g;
    std::array<cv::Point2f, 4> src, plane;
    for (std::size_t i = 0; i < 4; ++i) {
        g.at[i] = corners[i] - cv::Point2d(0.5, 0.5);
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

// Illuminant: the surface's colour under the other light, by Bradford,
// recorded by a camera that still assumes D65 (no spectra: see the doc).
// White balance: diagonal `gains` in camera RGB, as a camera applies them,
// so the reference is neutral again but saturated colours keep an error.
// Exposure: more or less light on the sensor, which saturates (clipped by
// the caller). One matrix, for pixels stored B, G, R.
cv::Matx33f camera_colour(const Capture& capture, const cv::Matx33d& illum, const cv::Matx33d& gains) {
    return to_bgr_order(std::pow(2.0, capture.exposure_ev) * gains * illum);
}

// Gains that make the paper neutral, relative to its strongest channel so
// that it returns to full scale.
cv::Matx33d paper_gains(const cv::Mat& linear_print, const cv::Matx33d& illum) {
    cv::Matx33d gains = cv::Matx33d::eye();
    const cv::Vec3d paper = paper_colour(linear_print, to_bgr_order(illum));  // B, G, R
    const double top = std::max({paper[0], paper[1], paper[2]});
    for (int c = 0; c < 3; ++c) gains(2 - c, 2 - c) = top / std::max(paper[c], 1e-6);
    return gains;
}

// Gains from the frame's brightest neutral pixels (a grey world is no
// good: Bradford is not diagonal in RGB, so a coloured mean can lose a
// channel under A). They bring that patch under the illuminant back to its
// colour as given (seen under D65), scaled so that white's strongest
// channel is at full scale again; under D65 they are 1. With no neutral
// pixel the patch is white itself.
cv::Matx33d neutral_gains(const cv::Mat& linear_bgr, const cv::Matx33d& illum) {
    std::vector<cv::Vec3f> grey;
    for (int y = 0; y < linear_bgr.rows; ++y) {
        const cv::Vec3f* row = linear_bgr.ptr<cv::Vec3f>(y);
        for (int x = 0; x < linear_bgr.cols; ++x) {
            const cv::Vec3f& p = row[x];
            const float hi = std::max({p[0], p[1], p[2]}), lo = std::min({p[0], p[1], p[2]});
            if (hi > 0 && hi - lo <= 0.1f * hi) grey.push_back(p);  // within 10% of grey
        }
    }
    cv::Vec3d patch(1, 1, 1);  // B, G, R
    if (!grey.empty()) {
        // The brightest 1%, by the per-channel median like the paper.
        const auto brighter = [](const cv::Vec3f& a, const cv::Vec3f& b) { return a[0] + a[1] + a[2] > b[0] + b[1] + b[2]; };
        const std::size_t k = std::max<std::size_t>(1, grey.size() / 100);
        std::nth_element(grey.begin(), grey.begin() + static_cast<std::ptrdiff_t>(k - 1), grey.end(), brighter);
        for (int c = 0; c < 3; ++c) {
            std::vector<float> v(k);
            for (std::size_t i = 0; i < k; ++i) v[i] = grey[i][c];
            std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(k / 2), v.end());
            patch[c] = v[k / 2];
        }
    }
    const cv::Vec3d given(patch[2], patch[1], patch[0]);  // R, G, B
    const cv::Vec3d lit = illum * given, white = illum * cv::Vec3d(1, 1, 1);
    cv::Vec3d ratio;
    double top = 0;
    for (int c = 0; c < 3; ++c) {
        ratio[c] = given[c] / std::max(lit[c], 1e-6);
        top = std::max(top, ratio[c] * white[c]);
    }
    cv::Matx33d gains = cv::Matx33d::eye();
    for (int c = 0; c < 3; ++c) gains(c, c) = ratio[c] / top;
    return gains;
}

// The print resampled into the frame over a background, in linear camera
// values, `colour` applied and clipped.
cv::Mat compose_scene(const cv::Mat& linear, const Placement& g, const cv::Matx33f& colour, const Capture& capture, cv::RNG& rng) {
    const int n = g.n;
    const cv::Matx33d& print_to_frame = g.print_to_frame;
    // Resample: area-average the print down to the scale at the tag centre
    // first (a sensor pixel integrates its footprint; bilinear warping alone
    // would alias small tags), then let the perspective warp do the rest.
    const cv::Point2d centre = apply(g.print_to_plane.inv(), {0, 0});
    const auto [sx_need, sy_need] = local_scale(print_to_frame, centre);
    cv::Mat small = linear;
    cv::Matx33d print_to_small = cv::Matx33d::eye();
    const int sw = std::max(1, static_cast<int>(std::lround(linear.cols * std::min(1.0, sx_need))));
    const int sh = std::max(1, static_cast<int>(std::lround(linear.rows * std::min(1.0, sy_need))));
    if (sw < linear.cols || sh < linear.rows) {
        cv::resize(linear, small, cv::Size(sw, sh), 0, 0, cv::INTER_AREA);
        const double fx = static_cast<double>(sw) / linear.cols, fy = static_cast<double>(sh) / linear.rows;
        print_to_small = cv::Matx33d(fx, 0, 0.5 * fx - 0.5, 0, fy, 0.5 * fy - 0.5, 0, 0, 1);
    }
    // The colour step is linear, so applying it after averaging is the same;
    // and a sensor pixel clips what it has gathered, not each print pixel.
    cv::transform(small, small, colour);
    clip01(small);
    const cv::Matx33d small_to_frame = print_to_frame * print_to_small.inv();

    // Paper behind the camera's own plane (a big print at a steep tilt) is
    // not seen; without this the homography would fold it back in.
    cv::Mat cover(small.size(), CV_32F, cv::Scalar(1));
    if (capture.tilt_deg != 0) {
        const cv::Point2d cs = apply(print_to_small, centre);
        // The homogeneous w is proportional to depth: keep what lies at
        // least 5% of the centre's depth in front of the camera.
        const double wc = (small_to_frame * cv::Vec3d(cs.x, cs.y, 1))[2];
        const double a = small_to_frame(2, 0) / wc, b = small_to_frame(2, 1) / wc, k = small_to_frame(2, 2) / wc;
        for (int y = 0; y < small.rows; ++y)
            for (int x = 0; x < small.cols; ++x)
                if (a * x + b * y + k < 0.05) cover.at<float>(y, x) = 0, small.at<cv::Vec3f>(y, x) = cv::Vec3f();
    }

    // The scene: the print over a grey background under the same light,
    // white balance and exposure (the colour step is per pixel, so applying
    // it to each part separately is the same as to the whole).
    cv::Mat scene = background(n, rng);
    cv::transform(scene, scene, colour);
    clip01(scene);
    // One warp carries colour and coverage, and only over the print's
    // footprint (warping float images is the costliest step here).
    cv::Mat layers;
    cv::merge(std::vector<cv::Mat>{small, cover}, layers);
    cv::Rect roi(0, 0, n, n);
    {
        // The print's corners (with the bilinear fringe), if all are well in
        // front of the camera; else the whole frame.
        const cv::Point2d cs = apply(print_to_small, centre);
        const double wc = (small_to_frame * cv::Vec3d(cs.x, cs.y, 1))[2];
        std::vector<cv::Point2f> ends;
        bool in_front = true;
        for (const cv::Point2d q : {cv::Point2d(-1, -1), {small.cols + 0.0, -1}, {small.cols + 0.0, small.rows + 0.0}, {-1, small.rows + 0.0}}) {
            const cv::Vec3d h = small_to_frame * cv::Vec3d(q.x, q.y, 1);
            in_front &= h[2] / wc > 0.05;
            ends.emplace_back(static_cast<float>(h[0] / h[2]), static_cast<float>(h[1] / h[2]));
        }
        if (in_front) {
            cv::Rect box = cv::boundingRect(ends);
            box.x -= 2, box.y -= 2, box.width += 4, box.height += 4;
            roi &= box;
        }
    }
    cv::Mat frame = scene;
    if (!roi.empty()) {
        const cv::Matx33d shift(1, 0, -roi.x, 0, 1, -roi.y, 0, 0, 1);
        cv::Mat warped;
        cv::warpPerspective(layers, warped, cv::Mat(shift * small_to_frame), roi.size(), cv::INTER_LINEAR, cv::BORDER_CONSTANT);
        // Both fade to zero at the print's edge: the colour is premultiplied.
        for (int y = 0; y < roi.height; ++y) {
            const cv::Vec4f* w = warped.ptr<cv::Vec4f>(y);
            cv::Vec3f* f = frame.ptr<cv::Vec3f>(roi.y + y) + roi.x;
            for (int x = 0; x < roi.width; ++x) {
                const float rest = 1 - w[x][3];
                f[x] = cv::Vec3f(w[x][0] + f[x][0] * rest, w[x][1] + f[x][1] * rest, w[x][2] + f[x][2] * rest);
            }
        }
    }
    return frame;
}

// Optics: defocus spreads light, so it blurs linear values.
void optics(cv::Mat& frame, const Capture& capture) {
    if (capture.blur_sigma_px > 0) cv::GaussianBlur(frame, frame, cv::Size(), capture.blur_sigma_px);
}

// Sensor: read noise plus shot noise, whose variance grows with the signal.
void sensor_noise(cv::Mat& frame, const Capture& capture, cv::RNG& rng) {
    if (capture.noise <= 0) return;
    cv::Mat z(frame.size(), CV_32FC3);
    rng.fill(z, cv::RNG::NORMAL, 0.0, 1.0);
    const float k = static_cast<float>(capture.noise);
    for (int y = 0; y < frame.rows; ++y) {
        float* f = frame.ptr<float>(y);
        const float* g = z.ptr<float>(y);
        for (int i = 0; i < frame.cols * 3; ++i) f[i] += k * std::sqrt(1 + std::max(f[i], 0.0f)) * g[i];
    }
}

// Bayer: one colour per pixel, the other two interpolated back, which
// smears colour at edges, the very thing b* decoding reads.
cv::Mat mosaic(const cv::Mat& bgr8) {
    cv::Mat raw(bgr8.size(), CV_8UC1), out;
    for (int y = 0; y < bgr8.rows; ++y) {
        const cv::Vec3b* in = bgr8.ptr<cv::Vec3b>(y);
        std::uint8_t* r = raw.ptr<std::uint8_t>(y);
        for (int x = 0; x < bgr8.cols; ++x) {
            const int channel = (y % 2 == 0) ? (x % 2 == 0 ? 2 : 1) : (x % 2 == 0 ? 1 : 0);  // R G / G B
            r[x] = in[x][channel];
        }
    }
    cv::cvtColor(raw, out, cv::COLOR_BayerRGGB2BGR_EA);
    return out;
}

// JPEG: the codec halves chroma resolution and quantises it hardest.
cv::Mat jpeg(const cv::Mat& bgr8, int quality) {
    cv::Mat out = cv::imdecode(encode_jpeg(bgr8, quality), cv::IMREAD_COLOR);
    if (out.empty()) throw std::runtime_error("OpenCV could not decode its own JPEG");
    return out;
}

// Everything after the light reaches the sensor: blur, noise, the 8-bit
// sRGB encode, mosaic and codec. `frame` is linear camera values.
cv::Mat develop(cv::Mat& frame, const Capture& capture, cv::RNG& rng) {
    optics(frame, capture);
    sensor_noise(frame, capture, rng);
    // Encode: the camera writes 8-bit sRGB.
    cv::Mat out = encode_to_srgb8(frame);
    if (capture.bayer) out = mosaic(out);
    if (capture.jpeg_quality > 0) out = jpeg(out, capture.jpeg_quality);
    return out;
}

}  // namespace

std::vector<std::uint8_t> encode_jpeg(const cv::Mat& bgr, int quality) {
    if (quality < 1 || quality > 100) throw std::invalid_argument("JPEG quality must be 1..100");
    // OpenCV 4.6 cannot choose the sampling; its libjpeg defaults to 4:2:0
    // (tests/test_simulate.cpp reads it back from the SOF0 marker).
    std::vector<std::uint8_t> bytes;
    if (!cv::imencode(".jpg", bgr, bytes, {cv::IMWRITE_JPEG_QUALITY, quality}))
        throw std::runtime_error("OpenCV could not encode a JPEG");
    return bytes;
}

SimFrame simulate_capture(const cv::Mat& print, const std::array<cv::Point2d, 4>& corners, const Capture& capture,
                          std::uint64_t seed) {
    if (print.empty() || print.type() != CV_8UC3) throw std::invalid_argument("the print must be a non-empty 8-bit BGR image");
    check_geometry(capture);
    check_camera(capture);
    cv::RNG rng(splitmix64(seed));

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
    for (std::size_t i = 0; i < 4; ++i) {
        const cv::Point2d p = apply(g.print_to_frame, g.at[i]);
        result.corners[i] = {p.x + 0.5, p.y + 0.5};
    }
    return result;
}

cv::Mat simulate_camera(const cv::Mat& bgr, const Capture& capture, std::uint64_t seed) {
    if (bgr.empty() || bgr.type() != CV_8UC3) throw std::invalid_argument("the frame must be a non-empty 8-bit BGR image");
    check_camera(capture);
    cv::RNG rng(splitmix64(seed));
    cv::Mat frame = decode_to_linear(bgr);
    const cv::Matx33d illum = illuminant_matrix(capture.illuminant);
    // No paper to measure: white balance on what is grey in the frame.
    const cv::Matx33d gains = capture.white_balance ? neutral_gains(frame, illum) : cv::Matx33d::eye();
    cv::transform(frame, frame, camera_colour(capture, illum, gains));
    clip01(frame);
    return develop(frame, capture, rng);
}

namespace {

Capture named(std::string name, Capture c) {
    c.name = std::move(name);
    return c;
}

std::string ev_name(double ev) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%+g EV", ev);
    return buf;
}

std::string num(double v) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%g", v);
    return buf;
}

Capture phone_capture() {
    Capture c;
    c.illuminant = Illuminant::f11;
    c.exposure_ev = 0.3;
    c.tilt_deg = 35;
    c.edge_px = 80;
    c.blur_sigma_px = 0.7;
    c.noise = 0.01;
    c.bayer = true;
    c.jpeg_quality = 80;
    c.name = "phone: F11, +0.3 EV, 35 degrees, 80 px, blur 0.7, noise 0.01, Bayer, JPEG 80";
    return c;
}

std::vector<SimPreset> make_presets() {
    std::vector<SimPreset> out;
    const Capture base;  // D65, white balanced, 0 EV, frontal, 120 px, nothing else

    out.push_back({"clean", "D65, white balanced, frontal, 120 px, no blur, noise or codec: the print as it is", {named("D65, frontal, 120 px", base)}});

    SimPreset il{"illuminants",
                 "D65, A (tungsten) and F11 (fluorescent), each with and without white balance on the paper; frontal, 120 px",
                 {}};
    for (Illuminant i : {Illuminant::d65, Illuminant::a, Illuminant::f11})
        for (bool wb : {true, false}) {
            Capture c = base;
            c.illuminant = i;
            c.white_balance = wb;
            il.captures.push_back(named(std::string(to_string(i)) + (wb ? ", with white balance" : ", no white balance"), c));
        }
    out.push_back(il);

    SimPreset ex{"exposure", "D65, frontal, 120 px, exposure -2 to +2 EV in linear light, clipped", {}};
    for (double ev : {-2.0, -1.5, -1.0, -0.5, 0.5, 1.0, 1.5, 2.0}) {
        Capture c = base;
        c.exposure_ev = ev;
        ex.captures.push_back(named(ev_name(ev), c));
    }
    out.push_back(ex);

    SimPreset ti{"tilt", "D65, 120 px frontal width, the tag turned 30, 45 and 60 degrees about its horizontal axis", {}};
    for (double deg : {30.0, 45.0, 60.0}) {
        Capture c = base;
        c.tilt_deg = deg;
        ti.captures.push_back(named(num(deg) + " degrees", c));
    }
    out.push_back(ti);

    SimPreset di{"distance", "D65, frontal, tag edge 200 px down to 10 px", {}};
    for (double px : {200.0, 140.0, 100.0, 70.0, 50.0, 35.0, 25.0, 18.0, 13.0, 10.0}) {
        Capture c = base;
        c.edge_px = px;
        di.captures.push_back(named(num(px) + " px", c));
    }
    out.push_back(di);

    SimPreset bl{"blur", "D65, frontal, 100 px, Gaussian defocus sigma 0.5 to 2.5 px", {}};
    for (double s : {0.5, 1.0, 1.5, 2.5}) {
        Capture c = base;
        c.edge_px = 100;
        c.blur_sigma_px = s;
        bl.captures.push_back(named("blur " + num(s) + " px at 100 px", c));
    }
    out.push_back(bl);

    SimPreset no{"noise", "D65, frontal, 120 px, sensor noise sigma 0.01 to 0.04 of full scale plus shot noise", {}};
    for (double s : {0.01, 0.02, 0.04}) {
        Capture c = base;
        c.noise = s;
        no.captures.push_back(named("noise " + num(s), c));
    }
    out.push_back(no);

    SimPreset ba{"bayer", "D65, frontal, RGGB mosaic and OpenCV's edge-aware demosaic at 100 and 40 px", {}};
    for (double px : {100.0, 40.0}) {
        Capture c = base;
        c.edge_px = px;
        c.bayer = true;
        ba.captures.push_back(named("Bayer at " + num(px) + " px", c));
    }
    out.push_back(ba);

    SimPreset jp{"jpeg", "D65, frontal, 100 px, JPEG 4:2:0 at quality 90, 70 and 50", {}};
    for (int q : {90, 70, 50}) {
        Capture c = base;
        c.edge_px = 100;
        c.jpeg_quality = q;
        jp.captures.push_back(named("JPEG " + std::to_string(q) + " at 100 px", c));
    }
    out.push_back(jp);

    out.push_back({"phone", "a phone under office light: F11 white balanced, +0.3 EV, 35 degrees, 80 px, blur 0.7, noise 0.01, Bayer, JPEG 80",
                   {phone_capture()}});

    // Where tags are lost: small, soft, dim, coloured, compressed at once.
    SimPreset ha{"hard", "combinations at the edge of decoding, to tell systems apart: small tags with blur, JPEG, "
                         "underexposure, noise or untreated coloured light", {}};
    const auto hard = [&](const std::string& name, double px, double blur, int jpeg, double ev, double noise, bool bayer,
                          Illuminant light, bool wb, double tilt) {
        Capture c = base;
        c.edge_px = px, c.blur_sigma_px = blur, c.jpeg_quality = jpeg, c.exposure_ev = ev, c.noise = noise;
        c.bayer = bayer, c.illuminant = light, c.white_balance = wb, c.tilt_deg = tilt;
        ha.captures.push_back(named(name, c));
    };
    hard("24 px, blur 1, JPEG 70", 24, 1.0, 70, 0, 0, false, Illuminant::d65, true, 0);
    hard("30 px, A without white balance, noise 0.02", 30, 0, 0, 0, 0.02, false, Illuminant::a, false, 0);
    hard("40 px, -1.5 EV, noise 0.03, Bayer", 40, 0, 0, -1.5, 0.03, true, Illuminant::d65, true, 0);
    hard("60 px, 60 degrees, blur 1.5", 60, 1.5, 0, 0, 0, false, Illuminant::d65, true, 60);
    hard("20 px, Bayer, JPEG 80", 20, 0, 80, 0, 0, true, Illuminant::d65, true, 0);
    hard("32 px, F11 without white balance, blur 1, JPEG 60", 32, 1.0, 60, 0, 0, false, Illuminant::f11, false, 0);
    out.push_back(ha);

    Capture tungsten = base;
    tungsten.illuminant = Illuminant::a;
    tungsten.edge_px = 90;
    tungsten.jpeg_quality = 85;
    out.push_back({"default",
                   "what CI runs on every tag of a family: the phone capture, and A white balanced at 90 px with JPEG 85",
                   {phone_capture(), named("A, with white balance, 90 px, JPEG 85", tungsten)}});
    return out;
}

}  // namespace

const std::vector<SimPreset>& simulation_presets() {
    static const std::vector<SimPreset> presets = make_presets();
    return presets;
}

const SimPreset& simulation_preset(std::string_view name) {
    for (const SimPreset& p : simulation_presets())
        if (p.name == name) return p;
    std::string known;
    for (const SimPreset& p : simulation_presets()) known += (known.empty() ? "" : ", ") + p.name;
    throw std::invalid_argument("unknown simulation preset '" + std::string(name) + "' (presets: " + known + ")");
}

}  // namespace chromatag
