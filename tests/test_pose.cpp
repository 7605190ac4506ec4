// Pose and corners against synthetic renders with a known camera and pose.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <vector>

#include <cstdio>

#include <opencv2/calib3d.hpp>

#include "chromatag/detect.hpp"
#include "chromatag/simulate.hpp"
#include "detect/pose.hpp"
#include "perspective.hpp"
#include "tag_image.hpp"
#include "throws.hpp"

using namespace chromatag;

namespace {

struct Case {
    double rx, ry, rz;
    cv::Vec3d t;
};

const Case kCases[] = {
    {0, 0, 0, {0, 0, 0.6}},        {25, 0, 0, {0.03, -0.02, 0.7}}, {0, 35, 10, {-0.05, 0.02, 0.8}},
    {-30, 20, 45, {0.02, 0.04, 0.5}}, {40, -25, -30, {0, 0, 0.9}},    {10, 45, 90, {0.06, 0.03, 0.75}},
};

const cv::Matx33d kK(1000, 0, 640, 0, 1000, 360, 0, 0, 1);
constexpr double kSize = 0.05;  // metres
constexpr int kPx = 48;         // print pixels a cell
constexpr int kMargin = 96;

struct Measured {
    double corner_error_px = 0;  // mean over tags and corners
    double worst_rotation_deg = 0, worst_translation = 0;  // translation as a fraction of the distance
    double frontal_rotation_deg = 0;  // the face-on case: the worst conditioned
    int found = 0;
};

// The tag drawn face on (12 on a*, 40 on b*), seen in each case; `blur_px`
// a Gaussian blur in linear light; the frames are grey for AprilTag.
std::vector<PerspectiveScene> scenes(bool april, double blur_px = 0) {
    const ChromaFamily& f = ChromaFamily::get("tag36h11");
    const Palette p = april ? black_and_white_palette(Profile::srgb()) : choose_palette(Profile::srgb());
    const cv::Mat print = draw_grid(compose(f, {12, 40}), p, kPx, kMargin);
    const double x0 = kMargin + f.border_offset() * kPx;
    std::vector<PerspectiveScene> out;
    for (const Case& c : kCases) {
        PerspectiveScene s = render_perspective(print, x0, x0, f.width_at_border(), kPx, kSize, kK,
                                                rotation_xyz(c.rx, c.ry, c.rz), c.t, {1280, 720}, {128, 128, 128}, blur_px);
        if (april) cv::cvtColor(s.frame, s.frame, cv::COLOR_BGR2GRAY);
        out.push_back(std::move(s));
    }
    return out;
}

// Detection and pose on each of `views` (scenes() of the same `april`).
Measured measure(bool april, bool refine, const std::vector<PerspectiveScene>& views) {
    const ChromaFamily& f = ChromaFamily::get("tag36h11");
    DetectorOptions o;
    o.mode = april ? TagMode::april : TagMode::chroma;
    o.camera = Camera::pinhole({kK(0, 0), kK(1, 1), kK(0, 2), kK(1, 2)});
    o.tag_size_m = kSize;
    o.refine_corners = refine;
    Detector det(f, o);
    Measured m;
    double corner_sum = 0;
    int corner_n = 0;
    for (std::size_t i = 0; i < std::size(kCases); ++i) {
        const Case& c = kCases[i];
        const PerspectiveScene& s = views[i];
        const cv::Matx33d R = rotation_xyz(c.rx, c.ry, c.rz);
        const auto found = det.detect(s.frame);
        if (found.size() != 1 || found[0].a.id != 12) continue;
        ++m.found;
        for (const auto& truth : s.corners) {
            double best = 1e9;
            for (const auto& got : found[0].corners) best = std::min(best, cv::norm(got - truth));
            corner_sum += best, ++corner_n;
        }
        const Pose& pose = *found[0].pose;
        const double cos_angle = std::clamp(((R.t() * pose.R).val[0] + (R.t() * pose.R).val[4] + (R.t() * pose.R).val[8] - 1) / 2, -1.0, 1.0);
        const double rot = std::acos(cos_angle) * 180 / CV_PI;
        std::printf("  %s case (%g, %g, %g) at %.2f m: rotation error %.3f deg, translation %.3f%%\n", april ? "april" : "chroma",
                    c.rx, c.ry, c.rz, cv::norm(c.t), rot, cv::norm(pose.t - c.t) / cv::norm(c.t) * 100);
        if (c.rx == 0 && c.ry == 0) m.frontal_rotation_deg = rot;
        else m.worst_rotation_deg = std::max(m.worst_rotation_deg, rot);
        m.worst_translation = std::max(m.worst_translation, cv::norm(pose.t - c.t) / cv::norm(c.t));
    }
    m.corner_error_px = corner_n ? corner_sum / corner_n : 1e9;
    return m;
}

Measured measure(bool april) { return measure(april, true, scenes(april)); }

}  // namespace

void expect_accurate(const char* system, const Measured& m, double frontal_limit_deg, double corner_limit_px = 0.3) {
    std::printf("%s: %d/6 found, worst rotation %.3f deg (face on %.3f), worst translation %.3f%%, "
                "mean corner error %.3f px\n",
                system, m.found, m.worst_rotation_deg, m.frontal_rotation_deg, m.worst_translation * 100, m.corner_error_px);
    EXPECT_EQ(m.found, 6);
    EXPECT_LT(m.worst_rotation_deg, 1.0);
    EXPECT_LT(m.frontal_rotation_deg, frontal_limit_deg);
    EXPECT_LT(m.worst_translation, 0.01);
    EXPECT_LE(m.corner_error_px, corner_limit_px);
}

// With its corners refitted to the border (DetectorOptions::refine_corners)
// ChromaTag holds a tenth of a degree even face on, where a planar pose is
// worst conditioned.
TEST(Pose, ChromaTagPoseWithinADegreeAndOnePercent) { expect_accurate("ChromaTag", measure(false), 0.25, 0.05); }

// The refit against libapriltag's own corners on the same channel, blurred
// (sharp, the test above holds it to 0.05 px): better, and within a degree.
TEST(Pose, RefittedCornersBeatLibapriltagsWhenBlurred) {
    const std::vector<PerspectiveScene> blurred = scenes(false, 1.5);  // rendered once, searched both ways
    const Measured own = measure(false, false, blurred), refit = measure(false, true, blurred);
    std::printf("blur 1.5 px: corner error %.3f px refitted, %.3f px libapriltag's\n", refit.corner_error_px, own.corner_error_px);
    EXPECT_EQ(refit.found, 6);
    EXPECT_LT(refit.corner_error_px, own.corner_error_px);
    EXPECT_LT(refit.worst_rotation_deg, 1.0);
    EXPECT_LT(refit.frontal_rotation_deg, 1.0);
}

// Face on, a planar pose turns on sub-pixel corner differences: at about 80 px
// a tag, a tenth of a pixel moves it by a degree or two.
TEST(Pose, AprilTagPoseWithinADegreeAndOnePercent) { expect_accurate("AprilTag", measure(true), 3.0); }

TEST(Pose, FrontalTagFacesTheCamera) {
    const ChromaFamily& f = ChromaFamily::get("tag36h11");
    const cv::Mat print = draw_grid(compose(f, {7, 7}), choose_palette(Profile::srgb()), kPx, kMargin);
    const double x0 = kMargin + f.border_offset() * kPx;
    const PerspectiveScene s = render_perspective(print, x0, x0, 8, kPx, kSize, kK, cv::Matx33d::eye(), {0, 0, 0.5}, {1280, 720});
    DetectorOptions o;
    o.camera = Camera::pinhole({1000, 1000, 640, 360});
    o.tag_size_m = kSize;
    const auto found = Detector(f, o).detect(s.frame);
    ASSERT_EQ(found.size(), 1u);
    ASSERT_TRUE(found[0].pose);
    EXPECT_NEAR(found[0].pose->t[2], 0.5, 0.005);
    EXPECT_NEAR(found[0].pose->R(0, 0), 1, 0.01);
    EXPECT_NEAR(found[0].pose->R(1, 1), 1, 0.01);
    EXPECT_NEAR(found[0].pose->R(2, 2), 1, 0.01);
    // A size for this id wins over the default: twice the size, twice as far.
    o.tag_sizes_m = {{7, 2 * kSize}, {8, kSize}};
    const auto sized = Detector(f, o).detect(s.frame);
    ASSERT_EQ(sized.size(), 1u);
    ASSERT_TRUE(sized[0].pose);
    EXPECT_NEAR(sized[0].pose->t[2], 1.0, 0.01);
}

// Every camera check_camera takes, out to the ends of its ranges, gives a
// pose or says why not: a principal point a million pixels off the frame
// once made OpenCV throw out of a worker thread, which ended the process.
TEST(Pose, EveryAcceptedCameraGivesAPoseOrAReason) {
    const std::array<cv::Point2d, 4> corners{{{409.5, 257.5}, {585.5, 257.5}, {585.5, 81.5}, {409.5, 81.5}}};
    std::vector<Camera> cameras;
    for (const CameraIntrinsics& k : {CameraIntrinsics{900, 900, 999999, 360}, CameraIntrinsics{1, 1, 1e-300, 1e-300},
                                      CameraIntrinsics{1e6, 1e6, 1e6, 1e6}, CameraIntrinsics{1, 1e6, 1e6, 1e-300}})
        cameras.push_back(Camera::pinhole(k));
    for (const std::size_t n : {4u, 5u, 8u, 12u, 14u})
        for (const double d : {1e6, -1e6}) {
            Camera c = Camera::pinhole({900, 900, 640, 360});
            c.distortion.assign(n, d);
            cameras.push_back(c);
        }
    for (const Camera& c : cameras) {
        ASSERT_NO_THROW(check_camera(c));
        const detect::PoseResult p = detect::tag_pose(corners, c, 0.03);
        EXPECT_TRUE(p.pose.has_value() != !p.why_not.empty()) << c.matrix(0, 2) << " " << c.distortion.size();
    }
}

TEST(Pose, RefusesBadIntrinsics) {
    const auto refused = [](const DetectorOptions& o, const std::string& why) {
        return throws<std::invalid_argument>([&] { Detector(ChromaFamily::get("tag36h11"), o); }, why);
    };
    DetectorOptions o;
    o.camera = Camera::pinhole({1000, 0, 640, 360});
    o.tag_size_m = 0.03;
    EXPECT_TRUE(refused(o, "camera focal lengths fx and fy must be"));
    // A size without the camera: no pose could come of it.
    o.camera.reset();
    EXPECT_TRUE(refused(o, "a tag size gives a pose only with the camera"));
    // Distortion OpenCV does not take.
    o.camera = Camera::pinhole({1000, 1000, 640, 360});
    o.camera->distortion = {0.1, 0.01, 0};
    EXPECT_TRUE(refused(o, "distortion coefficients, not 3"));
    o.camera->distortion = {0.1, std::numeric_limits<double>::quiet_NaN(), 0, 0};
    EXPECT_TRUE(refused(o, "distortion coefficient nan is not a usable number"));
    // Values no camera has.
    const double inf = std::numeric_limits<double>::infinity(), nan = std::numeric_limits<double>::quiet_NaN();
    const char* const focal = "camera focal lengths fx and fy";
    const char* const centre = "camera principal point cx and cy";
    for (const auto& [k, why] : {std::pair{CameraIntrinsics{900, 900, inf, 1}, centre}, {CameraIntrinsics{1e-300, 900, 640, 360}, focal},
                                 {CameraIntrinsics{900, 900, 1e300, 360}, centre}, {CameraIntrinsics{inf, 900, 640, 360}, focal},
                                 {CameraIntrinsics{900, nan, 640, 360}, focal}}) {
        o.camera = Camera::pinhole(k);
        o.tag_size_m = 0.03;
        EXPECT_TRUE(refused(o, why)) << k.fx << " " << k.fy << " " << k.cx;
    }
    o.camera = Camera::pinhole({900, 900, 640, 360});
    for (double size : {1e-303, inf, nan, 1e3}) {
        o.tag_size_m = size;
        EXPECT_TRUE(refused(o, "a tag size for the pose must be 0.1 mm to 100 m")) << size;
    }
    o.tag_size_m = 0.03;
    EXPECT_NO_THROW(Detector(ChromaFamily::get("tag36h11"), o));
    o.tag_size_m = 0;  // the camera alone: its distortion straightened out of the edges, no pose
    EXPECT_NO_THROW(Detector(ChromaFamily::get("tag36h11"), o));
    o.tag_sizes_m = {{3, 0.05}, {4, 0}};
    EXPECT_TRUE(refused(o, "the size of tag 4 must be 0.1 mm to 100 m"));
    o.tag_sizes_m = {{-1, 0.05}};
    EXPECT_TRUE(refused(o, "a tag size is given for id -1, which no tag has"));
    o.tag_sizes_m = {{3, 0.05}};
    o.camera.reset();
    EXPECT_TRUE(refused(o, "a tag size gives a pose only with the camera"));
}

namespace {

// A camera with a wide lens's barrel distortion (the calibration bench's,
// at half its resolution: the same field of view), and tags seen through it
// at several poses, off the frame's centre where the distortion bends edges.
Camera lens() {
    Camera c;
    c.matrix = cv::Matx33d(560, 0, 326.2, 0, 556, 235.9, 0, 0, 1);
    c.distortion = {-0.21, 0.052, 0.0009, -0.0006, 0};
    c.image_size = {640, 480};
    return c;
}

// Its rays, once: most of a view's cost.
const ViewRenderer& lens_renderer() {
    static const ViewRenderer r(lens(), 2);
    return r;
}

struct LensView {
    cv::Vec3d rvec, tvec;  // the tag's centre at the origin of its frame (x right, y down)
};

const LensView kLensViews[] = {
    {{0.0, 0.0, 0.0}, {0.0, 0.0, 0.225}},       {{0.35, -0.2, 0.3}, {0.045, -0.035, 0.25}}, {{-0.4, 0.3, -1.2}, {-0.06, 0.04, 0.275}},
    {{0.2, 0.55, 2.0}, {0.05, 0.055, 0.3}},     {{-0.6, -0.1, 0.7}, {-0.04, -0.05, 0.225}},
};

struct LensResult {
    double mean_offset = 0, rms = 0;  // px: signed outward of the tag, and against the truth
    double worst_rotation_deg = 0, worst_translation = 0;
    int found = 0;
};

// Each view rendered by ViewRenderer (light mixed in linear values), blurred
// by `blur_px` in linear light, with noise; the detector given the camera.
enum class Print { srgb, swop, april };  // ChromaTags on either palette, or a black-and-white AprilTag

LensResult through_lens(Print kind, bool refine, double blur_px) {
    const ChromaFamily& f = ChromaFamily::get("tag36h11");
    const bool april = kind == Print::april;
    const Palette p = april ? black_and_white_palette(Profile::srgb())
                            : choose_palette(kind == Print::swop ? Profile::load("swop") : Profile::srgb());
    constexpr int px = 30;  // print pixels a cell, at 8 px a mm: 3.75 mm cells, a 30 mm tag (7-9 px cells in the frame)
    constexpr double ppm = 8, margin = 4 * px;
    // As a camera sees the print: each cell its swatch's sRGB (SWOP's device values are inks).
    const cv::Mat print = swatch_print(compose(f, {12, 40}), p, px, static_cast<int>(margin));
    const double lo = margin + f.border_offset() * px, hi = lo + f.width_at_border() * px, mid = (lo + hi) / 2;
    const double size_m = (hi - lo) / ppm / 1000;
    const Camera cam = lens();
    const ViewRenderer& renderer = lens_renderer();
    DetectorOptions o;
    o.mode = april ? TagMode::april : TagMode::chroma;
    o.camera = cam;
    o.tag_size_m = size_m;
    o.refine_corners = refine;
    Detector det(f, o);
    Capture c;
    c.blur_sigma_px = blur_px, c.noise = 0.005;
    LensResult r;
    double sum = 0, sq = 0;
    int n = 0;
    for (std::size_t v = 0; v < std::size(kLensViews); ++v) {
        // The print's frame (its top-left corner, metres) moved so that the tag's centre is the pose's origin.
        const LensView& lv = kLensViews[v];
        cv::Matx33d R;
        cv::Rodrigues(lv.rvec, R);
        const cv::Vec3d centre(mid / ppm / 1000, mid / ppm / 1000, 0);
        const cv::Vec3d tvec = lv.tvec - R * centre;
        cv::Mat frame = renderer.render(print, ppm, lv.rvec, tvec, c, 10 + v);
        if (april) cv::cvtColor(frame, frame, cv::COLOR_BGR2GRAY);
        const auto found = det.detect(frame);
        if (found.size() != 1 || found[0].a.id != 12) continue;
        ++r.found;
        // The truth, in the corners' order: libapriltag's for code A, upright: bottom-left first.
        const std::vector<cv::Point3d> square{{lo, hi, 0}, {hi, hi, 0}, {hi, lo, 0}, {lo, lo, 0}};
        std::vector<cv::Point3d> in_print;
        for (const cv::Point3d& q : square) in_print.emplace_back(q.x / ppm / 1000, q.y / ppm / 1000, 0);
        std::vector<cv::Point2d> truth;
        cv::projectPoints(in_print, lv.rvec, tvec, cam.matrix, cam.distortion, truth);
        const cv::Point2d centre_px = (truth[0] + truth[1] + truth[2] + truth[3]) * 0.25;
        for (std::size_t k = 0; k < 4; ++k) {
            const cv::Point2d e = found[0].corners[k] - truth[k], out = truth[k] - centre_px;
            sum += e.dot(out) / cv::norm(out), sq += e.dot(e), ++n;
        }
        if (!found[0].pose) continue;
        const cv::Matx33d dR = R.t() * found[0].pose->R;
        const double rot = std::acos(std::clamp((cv::trace(dR) - 1) / 2, -1.0, 1.0)) * 180 / CV_PI;
        r.worst_rotation_deg = std::max(r.worst_rotation_deg, rot);
        r.worst_translation = std::max(r.worst_translation, cv::norm(found[0].pose->t - lv.tvec) / cv::norm(lv.tvec));
    }
    if (n) r.mean_offset = sum / n, r.rms = std::sqrt(sq / n);
    std::printf("%s, %s corners, blur %.1f px in linear light: %d/%zu found, offset %+.3f px, RMS %.3f px, worst rotation %.3f deg, "
                "translation %.3f%%\n",
                april ? "AprilTag" : kind == Print::swop ? "ChromaTag (SWOP palette)" : "ChromaTag", refine ? "refitted" : "libapriltag's",
                blur_px, r.found, std::size(kLensViews),
                r.mean_offset, r.rms, r.worst_rotation_deg, r.worst_translation * 100);
    return r;
}

}  // namespace

// Through a distorting lens, blurred in linear light as a lens blurs: the
// refitted corners are unbiased (the edges placed in linear light, the
// distortion taken off them), on both palettes and in april mode, and the pose uses the
// distortion too. (From 1.5 px of blur, a fifth of these 7-9 px cells, the
// border's neighbours reach into its profile. chromatag-bench-pose and
// docs/benchmarks.md have libapriltag's own corners and more blur beside.)
TEST(Pose, RefittedCornersUnbiasedThroughALens) {
    for (const Print kind : {Print::srgb, Print::swop, Print::april}) {
        for (const double blur : {0.0, 1.0, 1.5}) {
            if (kind == Print::swop && blur == 0.0) continue;
            const LensResult r = through_lens(kind, true, blur);
            EXPECT_EQ(r.found, static_cast<int>(std::size(kLensViews))) << static_cast<int>(kind) << " " << blur;
            // The bars: unbiased and 0.15 px up to the default
            // capture's blur; 0.3 px in the hard one's.
            if (blur <= 1) {
                EXPECT_LE(std::abs(r.mean_offset), 0.03) << static_cast<int>(kind) << " " << blur;
            }
            EXPECT_LE(r.rms, blur <= 1 ? 0.15 : 0.3) << static_cast<int>(kind) << " " << blur;
            EXPECT_LT(r.worst_rotation_deg, blur <= 1 ? 1.0 : 2.0) << static_cast<int>(kind) << " " << blur;
            EXPECT_LT(r.worst_translation, blur <= 1 ? 0.005 : 0.01) << static_cast<int>(kind) << " " << blur;
        }
    }
}

// What users do with the corners: cv::solvePnP with the calibrated camera
// gets the true pose back, as the detector's own pose does.
TEST(Pose, ReportedCornersGiveSolvePnPTheTruePose) {
    const ChromaFamily& f = ChromaFamily::get("tag36h11");
    constexpr int px = 24;
    constexpr double ppm = 8, margin = 4 * px;
    const cv::Mat print = draw_grid(compose(f, {7, 9}), choose_palette(Profile::srgb()), px, static_cast<int>(margin));
    const double lo = margin + f.border_offset() * px, hi = lo + f.width_at_border() * px;
    const Camera cam = lens();
    DetectorOptions o;
    o.camera = cam;
    Detector det(f, o);
    const cv::Vec3d rvec(0.3, -0.25, 0.4), tvec(0.025, -0.02, 0.2);  // the print's top-left corner
    const cv::Mat frame = lens_renderer().render(print, ppm, rvec, tvec, Capture{}, 1);
    const auto found = det.detect(frame);
    ASSERT_EQ(found.size(), 1u);
    // The size square in the print's frame (metres), in the corners' order.
    std::vector<cv::Point3d> object;
    for (const cv::Point2d q : {cv::Point2d(lo, hi), {hi, hi}, {hi, lo}, {lo, lo}}) object.emplace_back(q.x / ppm / 1000, q.y / ppm / 1000, 0);
    const std::vector<cv::Point2d> image(found[0].corners.begin(), found[0].corners.end());
    cv::Vec3d r, t;
    ASSERT_TRUE(cv::solvePnP(object, image, cam.matrix, cam.distortion, r, t));
    cv::Matx33d R, Rt;
    cv::Rodrigues(r, R), cv::Rodrigues(rvec, Rt);
    EXPECT_LT(std::acos(std::clamp((cv::trace(Rt.t() * R) - 1) / 2, -1.0, 1.0)) * 180 / CV_PI, 0.2);
    EXPECT_LT(cv::norm(t - tvec), 0.00025);  // 0.25 mm at 0.2 m
}

// Both solutions of the planar ambiguity, the true one first; and a quad no
// square can make gives no pose, with the reason.
TEST(Pose, BothSolutionsAndTheReasonWhenThereIsNone) {
    const Camera cam = Camera::pinhole({1000, 1000, 640, 360});
    const double s = 0.05;
    const cv::Matx33d R = rotation_xyz(20, 0, 0);
    const cv::Vec3d t(0.02, 0.01, 2.0);  // far: the two poses fit almost alike
    cv::Vec3d rvec;
    cv::Rodrigues(R, rvec);
    std::vector<cv::Point2d> img;
    cv::projectPoints(std::vector<cv::Point3d>{{-s / 2, s / 2, 0}, {s / 2, s / 2, 0}, {s / 2, -s / 2, 0}, {-s / 2, -s / 2, 0}}, rvec, t,
                      cam.matrix, cam.distortion, img);
    const detect::PoseResult p = detect::tag_pose({img[0], img[1], img[2], img[3]}, cam, s);
    ASSERT_TRUE(p.pose) << p.why_not;
    EXPECT_LT(cv::norm(p.pose->t - t), 1e-6);
    EXPECT_LT(cv::norm(cv::Mat(p.pose->R - R), cv::NORM_INF), 1e-6);
    ASSERT_TRUE(p.pose->alternative);
    EXPECT_GT(p.pose->alternative->error, p.pose->error);
    EXPECT_GT(cv::norm(cv::Mat(p.pose->alternative->R - R), cv::NORM_INF), 0.05) << "the mirror tilt";
    const detect::PoseResult flat = detect::tag_pose({cv::Point2d(0, 0), {10, 0}, {20, 0}, {30, 0}}, cam, s);
    EXPECT_FALSE(flat.pose);
    EXPECT_EQ(flat.why_not, "the corners do not make a quadrilateral");
    const detect::PoseResult bow = detect::tag_pose({cv::Point2d(0, 0), {10, 0}, {0, 10}, {10, 10}}, cam, s);
    EXPECT_FALSE(bow.pose);
    EXPECT_EQ(bow.why_not, "the corners do not make a convex quadrilateral");
}
