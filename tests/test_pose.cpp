// Pose and corners against synthetic renders with a known camera and pose.
#include <gtest/gtest.h>

#include <limits>
#include <vector>

#include <cstdio>

#include "chromatag/detect.hpp"
#include "perspective.hpp"
#include "tag_image.hpp"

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
// a Gaussian blur on the frames, which are grey for AprilTag.
std::vector<PerspectiveScene> scenes(bool april, double blur_px = 0) {
    const ChromaFamily& f = ChromaFamily::get("tag36h11");
    const Palette p = april ? black_and_white_palette(Profile::srgb()) : choose_palette(Profile::srgb());
    const cv::Mat print = draw_grid(compose(f, {12, 40}), p, kPx, kMargin);
    const double x0 = kMargin + f.border_offset() * kPx;
    std::vector<PerspectiveScene> out;
    for (const Case& c : kCases) {
        PerspectiveScene s = render_perspective(print, x0, x0, f.width_at_border(), kPx, kSize, kK,
                                                rotation_xyz(c.rx, c.ry, c.rz), c.t, {1280, 720});
        if (blur_px > 0) cv::GaussianBlur(s.frame, s.frame, {0, 0}, blur_px);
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
    o.camera = CameraIntrinsics{kK(0, 0), kK(1, 1), kK(0, 2), kK(1, 2)};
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
    o.camera = CameraIntrinsics{1000, 1000, 640, 360};
    o.tag_size_m = kSize;
    const auto found = Detector(f, o).detect(s.frame);
    ASSERT_EQ(found.size(), 1u);
    ASSERT_TRUE(found[0].pose);
    EXPECT_NEAR(found[0].pose->t[2], 0.5, 0.005);
    EXPECT_NEAR(found[0].pose->R(0, 0), 1, 0.01);
    EXPECT_NEAR(found[0].pose->R(1, 1), 1, 0.01);
    EXPECT_NEAR(found[0].pose->R(2, 2), 1, 0.01);
}

TEST(Pose, RefusesBadIntrinsics) {
    DetectorOptions o;
    o.camera = CameraIntrinsics{1000, 0, 640, 360};
    o.tag_size_m = 0.03;
    EXPECT_THROW(Detector(ChromaFamily::get("tag36h11"), o), std::invalid_argument);
    o.camera = CameraIntrinsics{1000, 1000, 640, 360};
    o.tag_size_m = 0;
    EXPECT_THROW(Detector(ChromaFamily::get("tag36h11"), o), std::invalid_argument);
    // Values libapriltag's pose code would abort on, or that are no camera.
    const double inf = std::numeric_limits<double>::infinity(), nan = std::numeric_limits<double>::quiet_NaN();
    for (const CameraIntrinsics& k : {CameraIntrinsics{900, 900, inf, 1}, CameraIntrinsics{1e-300, 900, 640, 360},
                                      CameraIntrinsics{900, 900, 1e300, 360}, CameraIntrinsics{inf, 900, 640, 360},
                                      CameraIntrinsics{900, nan, 640, 360}}) {
        o.camera = k;
        o.tag_size_m = 0.03;
        EXPECT_THROW(Detector(ChromaFamily::get("tag36h11"), o), std::invalid_argument) << k.fx << " " << k.fy << " " << k.cx;
    }
    o.camera = CameraIntrinsics{900, 900, 640, 360};
    for (double size : {1e-303, inf, nan, 1e3}) {
        o.tag_size_m = size;
        EXPECT_THROW(Detector(ChromaFamily::get("tag36h11"), o), std::invalid_argument) << size;
    }
    o.tag_size_m = 0.03;
    EXPECT_NO_THROW(Detector(ChromaFamily::get("tag36h11"), o));
}
