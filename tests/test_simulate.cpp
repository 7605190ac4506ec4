#include <gtest/gtest.h>

#include <map>

#include <cstdio>
#include <optional>
#include <set>

#include <opencv2/calib3d.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "chromatag/detect.hpp"
#include "chromatag/simulate.hpp"
#include "tag_image.hpp"
#include "throws.hpp"

using namespace chromatag;

namespace {

const ChromaFamily& family() { return ChromaFamily::get("tag36h11"); }

const Palette& palette() {
    static const Palette p = choose_palette(Profile::srgb());
    return p;
}

// Tag 12:40 drawn at `px` a cell with `margin` pixels of paper around it;
// its size square in the print (libapriltag's pixel coordinates: pixel i
// spans [i, i+1)).
struct Print {
    cv::Mat img;
    std::array<cv::Point2d, 4> corners;
    int px = 0, margin = 0;
};

Print make_print(int px = 26, int margin = 40) {
    Print p;
    p.px = px, p.margin = margin;
    p.img = draw_grid(compose(family(), {12, 40}), palette(), px, margin);
    // The size square's corners in OpenCV's pixel convention (pixel i's centre at i).
    const double lo = margin + px * family().border_offset() - 0.5, hi = lo + px * family().width_at_border();
    p.corners = {cv::Point2d(lo, lo), {hi, lo}, {hi, hi}, {lo, hi}};
    return p;
}

const Print& print() {
    static const Print p = make_print();
    return p;
}

Capture capture(double edge_px = 120) {
    Capture c;
    c.name = "test";
    c.edge_px = edge_px;
    return c;
}

Detector& detector() {
    static Detector d(family());
    return d;
}

std::optional<Detection> find_tag(const cv::Mat& frame) {
    for (const Detection& d : detector().detect(frame))
        if (d.a.id == 12 && d.b && d.b->id == 40) return d;
    return std::nullopt;
}

// libapriltag's corners run bottom-left, bottom-right, top-right, top-left
// for an upright code A; ours top-left, top-right, bottom-right, bottom-left.
double corner_error(const Detection& d, const SimFrame& f) {
    double worst = 0;
    for (std::size_t i = 0; i < 4; ++i) worst = std::max(worst, cv::norm(d.corners[3 - i] - f.corners[i]));
    return worst;
}

// Where a print pixel landed in the frame, by the homography the corners give.
cv::Point2d to_frame(const Print& p, const SimFrame& f, cv::Point2d print_xy) {
    std::array<cv::Point2f, 4> a, b;
    for (std::size_t i = 0; i < 4; ++i)
        a[i] = cv::Point2f(static_cast<float>(p.corners[i].x), static_cast<float>(p.corners[i].y)),
        b[i] = cv::Point2f(static_cast<float>(f.corners[i].x), static_cast<float>(f.corners[i].y));
    const cv::Matx33d h(cv::getPerspectiveTransform(a.data(), b.data()));
    const cv::Vec3d q = h * cv::Vec3d(print_xy.x, print_xy.y, 1);
    return {q[0] / q[2], q[1] / q[2]};
}

// OpenCV's Lab (D65, float) of the mean of a 5x5 patch around `at`
// (OpenCV's pixel coordinates).
cv::Vec3f lab_at(const cv::Mat& bgr, cv::Point2d at) {
    const cv::Rect r(static_cast<int>(std::lround(at.x)) - 2, static_cast<int>(std::lround(at.y)) - 2, 5, 5);
    const cv::Scalar m = cv::mean(bgr(r));
    cv::Mat px(1, 1, CV_32FC3, cv::Scalar(m[0] / 255, m[1] / 255, m[2] / 255)), lab;
    cv::cvtColor(px, lab, cv::COLOR_BGR2Lab);
    return lab.at<cv::Vec3f>(0, 0);
}

// The middle of the paper left of the tag, in print pixels.
cv::Point2d paper_point(const Print& p) { return {p.margin / 2.0, p.img.rows / 2.0}; }

int saturated_values(const cv::Mat& bgr) {
    cv::Mat sat = bgr.reshape(1) == 255;
    return cv::countNonZero(sat);
}

double high_frequency_energy(const cv::Mat& bgr) {
    cv::Mat grey, lap;
    cv::cvtColor(bgr, grey, cv::COLOR_BGR2GRAY);
    cv::Laplacian(grey, lap, CV_64F);
    return cv::mean(lap.mul(lap))[0];
}

}  // namespace

TEST(Simulate, SameSeedSameBytesOtherSeedOtherNoise) {
    const Capture c = simulation_preset("phone").captures.at(0);  // noise, Bayer and JPEG
    const SimFrame a = simulate_capture(print().img, print().corners, c, 7);
    const SimFrame b = simulate_capture(print().img, print().corners, c, 7);
    const SimFrame other = simulate_capture(print().img, print().corners, c, 8);
    ASSERT_EQ(a.bgr.size(), b.bgr.size());
    EXPECT_EQ(cv::norm(a.bgr, b.bgr, cv::NORM_INF), 0);
    EXPECT_EQ(a.corners, b.corners);
    // The geometry is the seed's business only through the noise: corners stay.
    EXPECT_EQ(a.corners, other.corners);
    // The noise differs on the tag itself, not only in the background.
    std::vector<cv::Point> quad;
    for (const auto& p : a.corners) quad.emplace_back(static_cast<int>(p.x), static_cast<int>(p.y));
    cv::Mat inside(a.bgr.size(), CV_8U, cv::Scalar(0)), diff;
    cv::fillConvexPoly(inside, quad, cv::Scalar(255));
    cv::absdiff(a.bgr, other.bgr, diff);
    cv::cvtColor(diff, diff, cv::COLOR_BGR2GRAY);
    const int changed = cv::countNonZero((diff > 0) & inside);
    EXPECT_GT(changed, cv::countNonZero(inside) / 4) << "another seed should draw other noise over the tag";
}

TEST(Simulate, CleanCaptureDecodesWithExactCorners) {
    const Capture c = simulation_preset("clean").captures.at(0);
    const SimFrame f = simulate_capture(print().img, print().corners, c, 1);
    EXPECT_EQ(f.bgr.type(), CV_8UC3);
    EXPECT_EQ(f.bgr.cols, 360);  // 3 tag edges
    EXPECT_EQ(f.bgr.rows, 360);
    // Frontal, centred, 120 px: pixels 120 to 239, edges half a pixel out.
    EXPECT_NEAR(f.corners[0].x, 119.5, 1e-6);
    EXPECT_NEAR(f.corners[0].y, 119.5, 1e-6);
    EXPECT_NEAR(f.corners[2].x, 239.5, 1e-6);
    EXPECT_NEAR(f.corners[2].y, 239.5, 1e-6);
    const auto d = find_tag(f.bgr);
    ASSERT_TRUE(d) << "clean capture lost tag 12:40";
    EXPECT_EQ(d->a.hamming, 0);
    EXPECT_EQ(d->b->hamming, 0);
    EXPECT_LT(corner_error(*d, f), 1.5);
}

TEST(Simulate, CornersAreWhereTheDetectorFindsThem) {
    for (double tilt : {0.0, 45.0}) {
        Capture c = capture(100);
        c.tilt_deg = tilt;
        const SimFrame f = simulate_capture(print().img, print().corners, c, 3);
        const auto d = find_tag(f.bgr);
        ASSERT_TRUE(d) << tilt;
        EXPECT_LT(corner_error(*d, f), 1.5) << tilt << " degrees";
        const double top = cv::norm(f.corners[1] - f.corners[0]), bottom = cv::norm(f.corners[2] - f.corners[3]);
        const double height = (f.corners[3].y + f.corners[2].y - f.corners[0].y - f.corners[1].y) / 2;
        if (tilt == 0) {
            EXPECT_NEAR(top, 100, 1e-6);
            EXPECT_NEAR(height, 100, 1e-6);
        } else {
            // Top edge turned away: farther, so shorter; the square foreshortened.
            EXPECT_LT(top, 97);
            EXPECT_GT(bottom, 103);
            EXPECT_NEAR(height, 100 * std::cos(45 * CV_PI / 180), 4);
        }
    }
}

TEST(Simulate, OverexposureClips) {
    const Print& p = print();
    // The middle of the left border: cyan (0, 203, 255), green unsaturated.
    const cv::Point2d border(p.margin + 1.5 * p.px, p.img.rows / 2.0);
    Capture c = capture(100);
    const SimFrame zero = simulate_capture(p.img, p.corners, c, 1);
    c.exposure_ev = 1.5;
    const SimFrame over = simulate_capture(p.img, p.corners, c, 1);
    c.exposure_ev = -1.5;
    const SimFrame under = simulate_capture(p.img, p.corners, c, 1);
    std::printf("saturated channel values at 100 px: -1.5 EV %d, 0 EV %d, +1.5 EV %d\n", saturated_values(under.bgr),
                saturated_values(zero.bgr), saturated_values(over.bgr));
    // The paper and the palette's full channels saturate at 0 EV already;
    // +1.5 EV adds the channels that were not full.
    EXPECT_GT(saturated_values(over.bgr), saturated_values(zero.bgr) * 11 / 10);
    EXPECT_EQ(saturated_values(under.bgr), 0);
    const cv::Point2d at = to_frame(p, over, border);
    const auto green = [&](const SimFrame& f) { return f.bgr.at<cv::Vec3b>(static_cast<int>(at.y), static_cast<int>(at.x))[1]; };
    EXPECT_NEAR(green(zero), 203, 3);
    EXPECT_EQ(green(over), 255);
}

TEST(Simulate, TungstenTintsThePaperUnlessWhiteBalanced) {
    const Print& p = print();
    for (Illuminant il : {Illuminant::d65, Illuminant::a, Illuminant::f11})
        for (bool wb : {false, true}) {
            Capture c = capture(100);
            c.illuminant = il;
            c.white_balance = wb;
            const SimFrame f = simulate_capture(p.img, p.corners, c, 1);
            const cv::Vec3f lab = lab_at(f.bgr, to_frame(p, f, paper_point(p)));
            std::printf("paper under %s, %s white balance: L* %.1f a* %.1f b* %.1f\n", to_string(il), wb ? "with" : "no",
                        lab[0], lab[1], lab[2]);
            if (wb || il == Illuminant::d65) {
                EXPECT_LT(std::abs(lab[1]), 3) << to_string(il);
                EXPECT_LT(std::abs(lab[2]), 3) << to_string(il);
            } else if (il == Illuminant::a) {
                EXPECT_GT(lab[2], 15) << "paper under tungsten, no white balance, should be orange";
                EXPECT_GT(lab[1], 0);
            } else {
                EXPECT_GT(lab[2], 5) << "F11 (4000 K) is warmer than D65";
            }
        }
}

TEST(Simulate, BayerChangesTheFrameButTheTagSurvives) {
    Capture c = capture(100);
    const SimFrame plain = simulate_capture(print().img, print().corners, c, 1);
    c.bayer = true;
    const SimFrame mosaic = simulate_capture(print().img, print().corners, c, 1);
    cv::Mat diff;
    cv::absdiff(plain.bgr, mosaic.bgr, diff);
    EXPECT_GT(cv::countNonZero(diff.reshape(1) > 8), 100) << "demosaicing should smear colour at cell edges";
    // RGGB read back as RGGB: flat colours keep their colour (a mismatched
    // pattern would swap red and blue). The quiet zone is red.
    const Print& p = print();
    const cv::Point2d quiet = to_frame(p, mosaic, {p.margin + p.px / 2.0, p.img.rows / 2.0});
    const cv::Vec3f a = lab_at(plain.bgr, quiet), b = lab_at(mosaic.bgr, quiet);
    EXPECT_NEAR(a[1], b[1], 3);
    EXPECT_NEAR(a[2], b[2], 3);
    const auto d = find_tag(mosaic.bgr);
    ASSERT_TRUE(d) << "Bayer at 100 px lost the tag";
    EXPECT_LT(corner_error(*d, mosaic), 1.5);
}

TEST(Simulate, JpegIsFourTwoZero) {
    Capture c = capture(100);
    const SimFrame raw = simulate_capture(print().img, print().corners, c, 1);
    const std::vector<std::uint8_t> bytes = encode_jpeg(raw.bgr, 80);
    // Walk the markers to the frame header; baseline (SOF0) expected.
    std::size_t i = 2;
    ASSERT_TRUE(bytes.size() > 4 && bytes[0] == 0xFF && bytes[1] == 0xD8);
    while (i + 4 < bytes.size() && bytes[i] == 0xFF && bytes[i + 1] != 0xC0) {
        ASSERT_FALSE(bytes[i + 1] >= 0xC1 && bytes[i + 1] <= 0xCF && bytes[i + 1] != 0xC4 && bytes[i + 1] != 0xC8 &&
                     bytes[i + 1] != 0xCC)
            << "not baseline: SOF" << (bytes[i + 1] - 0xC0);
        i += 2 + (bytes[i + 2] << 8 | bytes[i + 3]);
    }
    ASSERT_TRUE(i + 19 <= bytes.size() && bytes[i] == 0xFF && bytes[i + 1] == 0xC0) << "no SOF0";
    const std::uint8_t* sof = &bytes[i + 4];
    EXPECT_EQ(sof[0], 8);  // precision
    EXPECT_EQ(sof[1] << 8 | sof[2], raw.bgr.rows);
    EXPECT_EQ(sof[3] << 8 | sof[4], raw.bgr.cols);
    ASSERT_EQ(sof[5], 3);
    EXPECT_EQ(sof[6 + 1], 0x22) << "Y 2x2";
    EXPECT_EQ(sof[9 + 1], 0x11) << "Cb 1x1";
    EXPECT_EQ(sof[12 + 1], 0x11) << "Cr 1x1";
    // And the capture decodes exactly these bytes.
    c.jpeg_quality = 80;
    const SimFrame jpeg = simulate_capture(print().img, print().corners, c, 1);
    EXPECT_EQ(cv::norm(jpeg.bgr, cv::imdecode(bytes, cv::IMREAD_COLOR), cv::NORM_INF), 0);
    EXPECT_GT(cv::norm(jpeg.bgr, raw.bgr, cv::NORM_INF), 0);
}

TEST(Simulate, BlurRemovesHighFrequencies) {
    Capture c = capture(100);
    const double sharp = high_frequency_energy(simulate_capture(print().img, print().corners, c, 1).bgr);
    c.blur_sigma_px = 2.5;
    const double blurred = high_frequency_energy(simulate_capture(print().img, print().corners, c, 1).bgr);
    std::printf("Laplacian energy at 100 px: sharp %.1f, blur 2.5 px %.1f\n", sharp, blurred);
    EXPECT_LT(blurred, 0.2 * sharp);
}

TEST(Simulate, PresetsByName) {
    try {
        simulation_preset("sunset");
        FAIL() << "an unknown preset must throw";
    } catch (const std::invalid_argument& e) {
        const std::string what = e.what();
        EXPECT_NE(what.find("sunset"), std::string::npos) << what;
        EXPECT_NE(what.find("clean"), std::string::npos) << what;
        EXPECT_NE(what.find("default"), std::string::npos) << what;
    }
    std::set<std::string> presets;
    for (const SimPreset& p : simulation_presets()) {
        EXPECT_TRUE(presets.insert(p.name).second) << "two presets named " << p.name;
        EXPECT_FALSE(p.description.empty()) << p.name;
        ASSERT_FALSE(p.captures.empty()) << p.name;
        std::set<std::string> names;
        for (const Capture& c : p.captures) {
            EXPECT_FALSE(c.name.empty()) << p.name;
            EXPECT_TRUE(names.insert(c.name).second) << p.name << " has two captures named " << c.name;
        }
        EXPECT_EQ(&simulation_preset(p.name), &p);
    }
    for (const char* name : {"clean", "illuminants", "exposure", "tilt", "distance", "blur", "noise", "bayer", "jpeg", "phone", "default"})
        EXPECT_TRUE(presets.count(name)) << name;
    EXPECT_EQ(simulation_preset("illuminants").captures.size(), 6u);
    EXPECT_EQ(simulation_preset("exposure").captures.size(), 8u);
    EXPECT_EQ(simulation_preset("distance").captures.size(), 10u);
    const auto& ci = simulation_preset("default").captures;
    EXPECT_GE(ci.size(), 2u);
    EXPECT_LE(ci.size(), 3u);
    for (const Capture& c : ci) EXPECT_LE(c.edge_px, 100) << "CI runs these on every tag of a family: small frames";
}

TEST(Simulate, RejectsWhatItCannotSimulate) {
    const Print& p = print();
    EXPECT_TRUE(throws<std::invalid_argument>([&] { simulate_capture(cv::Mat(), p.corners, capture(), 1); }, "the print must be"));
    cv::Mat grey;
    cv::cvtColor(p.img, grey, cv::COLOR_BGR2GRAY);
    EXPECT_TRUE(throws<std::invalid_argument>([&] { simulate_capture(grey, p.corners, capture(), 1); }, "the print must be"));
    auto flipped = p.corners;
    std::swap(flipped[0], flipped[1]);
    EXPECT_TRUE(throws<std::invalid_argument>([&] { simulate_capture(p.img, flipped, capture(), 1); },
                                              "tag corners must be a convex quadrilateral"));
    Capture c = capture();
    c.tilt_deg = 85;
    EXPECT_TRUE(throws<std::invalid_argument>([&] { simulate_capture(p.img, p.corners, c, 1); }, "tilt_deg must be"));
    c = capture(2);
    EXPECT_TRUE(throws<std::invalid_argument>([&] { simulate_capture(p.img, p.corners, c, 1); }, "edge_px must be"));
    c = capture();
    c.jpeg_quality = 101;
    EXPECT_TRUE(throws<std::invalid_argument>([&] { simulate_capture(p.img, p.corners, c, 1); }, "jpeg_quality must be"));
}

// How many captures of each preset tag 12:40 survives (decoded with both
// ids, corners within 1.5 px), against a floor for each: every capture but
// the two smallest of distance (13 and 10 px) and two of hard (24 px with
// blur and JPEG 70; 20 px with Bayer and JPEG 80), which are beyond the
// detector today. Seeded, so the same every run; a preset added must be
// given its floor here.
TEST(Simulate, SurvivalPerPreset) {
    const std::map<std::string, int> lost_at_most = {{"clean", 0}, {"illuminants", 0}, {"exposure", 0}, {"tilt", 0},
                                                      {"distance", 2}, {"blur", 0}, {"noise", 0}, {"bayer", 0},
                                                      {"jpeg", 0}, {"phone", 0}, {"hard", 2}, {"default", 0}};
    std::printf("ChromaTag tag36h11 12:40, sRGB palette, seed 1: captures decoded per preset\n");
    std::set<std::string> seen;
    for (const SimPreset& preset : simulation_presets()) {
        int ok = 0;
        std::string lost;
        for (std::size_t i = 0; i < preset.captures.size(); ++i) {
            const SimFrame f = simulate_capture(print().img, print().corners, preset.captures[i], 1 + i);
            const auto d = find_tag(f.bgr);
            if (d && corner_error(*d, f) < 1.5)
                ++ok;
            else
                lost += (lost.empty() ? "  lost: " : ", ") + preset.captures[i].name;
        }
        std::printf("  %-12s %2d/%-2zu%s\n", preset.name.c_str(), ok, preset.captures.size(), lost.c_str());
        const auto floor = lost_at_most.find(preset.name);
        ASSERT_NE(floor, lost_at_most.end()) << "preset " << preset.name << " has no floor";
        seen.insert(preset.name);
        EXPECT_GE(ok, static_cast<int>(preset.captures.size()) - floor->second) << preset.name << lost;
    }
    EXPECT_EQ(seen.size(), lost_at_most.size()) << "a floor for a preset that is gone";
}

// Roll and shift move the image of the tag, and the corners returned with it.
TEST(Simulate, RollAndShiftMoveTheTagAndItsCorners) {
    const Capture plain = capture(100);
    const SimFrame f0 = simulate_capture(print().img, print().corners, plain, 3);
    const auto d0 = find_tag(f0.bgr);
    ASSERT_TRUE(d0);
    const cv::Point2d mid(f0.bgr.cols / 2.0 - 0.5, f0.bgr.rows / 2.0 - 0.5);  // the tag centre, unmoved (OpenCV's convention)
    struct Case { double roll, tilt; cv::Point2d shift; };
    for (const Case k : {Case{0, 0, {0.37, -0.81}}, Case{0, 0, {-3.5, 1.25}}, Case{30, 0, {2.25, -1.5}}, Case{180, 0, {0.5, 0.5}},
                         Case{-120, 40, {-2.6, 2.0}}}) {
        Capture c = plain;
        c.roll_deg = k.roll, c.tilt_deg = k.tilt, c.shift_px = k.shift;
        const SimFrame f = simulate_capture(print().img, print().corners, c, 3);
        const std::string what = "roll " + std::to_string(static_cast<int>(k.roll)) + ", tilt " + std::to_string(static_cast<int>(k.tilt));
        ASSERT_EQ(f.bgr.size(), f0.bgr.size()) << what;
        const auto d = find_tag(f.bgr);
        ASSERT_TRUE(d) << what;
        EXPECT_LT(corner_error(*d, f), 1.5) << what;
        if (k.tilt != 0) continue;
        // Face on: the corners turned about the centre and moved, exactly...
        const double r = k.roll * CV_PI / 180;
        for (std::size_t i = 0; i < 4; ++i) {
            const cv::Point2d v = f0.corners[i] - mid;
            const cv::Point2d want = mid + k.shift + cv::Point2d(v.x * std::cos(r) - v.y * std::sin(r), v.x * std::sin(r) + v.y * std::cos(r));
            EXPECT_LT(cv::norm(f.corners[i] - want), 1e-6) << what << ", corner " << i;
        }
        // ...and the tag with them, to a fraction of a pixel.
        EXPECT_LT(cv::norm(d->centre - d0->centre - k.shift), 0.15) << what << ": detected centre moved by " << d->centre - d0->centre;
    }
    // Turned half round, the tag's top-left corner is at the bottom right.
    Capture c = plain;
    c.roll_deg = 180;
    const SimFrame f = simulate_capture(print().img, print().corners, c, 3);
    EXPECT_GT(f.corners[0].x, mid.x);
    EXPECT_GT(f.corners[0].y, mid.y);
}

TEST(Simulate, RejectsRollAndShiftOutOfRange) {
    const Print& p = print();
    Capture c = capture();
    c.roll_deg = 181;
    EXPECT_TRUE(throws<std::invalid_argument>([&] { simulate_capture(p.img, p.corners, c, 1); }, "roll_deg must be"));
    c = capture();
    c.shift_px = {3, 3};  // 4.2 px long
    EXPECT_TRUE(throws<std::invalid_argument>([&] { simulate_capture(p.img, p.corners, c, 1); }, "shift_px must be"));
    c.shift_px = {std::nan(""), 0};
    EXPECT_TRUE(throws<std::invalid_argument>([&] { simulate_capture(p.img, p.corners, c, 1); }, "shift_px must be"));
    c.shift_px = {-4, 0};
    c.roll_deg = -180;
    EXPECT_NO_THROW(simulate_capture(p.img, p.corners, c, 1));
}

// The camera alone, on a frame that already holds a scene: here the clean
// capture of the print, so the paper is its brightest neutral.
TEST(Simulate, CameraOnAFrame) {
    const Print& p = print();
    const SimFrame scene = simulate_capture(p.img, p.corners, simulation_preset("clean").captures.at(0), 1);
    const Capture phone = simulation_preset("phone").captures.at(0);  // noise, Bayer and JPEG
    const cv::Mat a = simulate_camera(scene.bgr, phone, 5), b = simulate_camera(scene.bgr, phone, 5);
    const cv::Mat other = simulate_camera(scene.bgr, phone, 6);
    ASSERT_EQ(a.size(), scene.bgr.size());
    ASSERT_EQ(a.type(), CV_8UC3);
    EXPECT_EQ(cv::norm(a, b, cv::NORM_INF), 0) << "same seed, same bytes";
    EXPECT_GT(cv::norm(a, other, cv::NORM_INF), 0) << "another seed, other noise";
    const auto d = find_tag(a);
    ASSERT_TRUE(d) << "the phone's camera lost the tag of a clean 120 px frame";
    EXPECT_LT(corner_error(*d, scene), 1.5);

    // D65, white balanced, nothing else: the frame as it is; geometry ignored.
    Capture c = capture();
    c.edge_px = 2, c.tilt_deg = 85, c.roll_deg = 400, c.shift_px = {9, 9};
    EXPECT_EQ(cv::norm(simulate_camera(scene.bgr, c, 1), scene.bgr, cv::NORM_INF), 0);

    // JPEG: other bytes, exactly the codec's.
    c = capture();
    c.blur_sigma_px = 0.5;
    const cv::Mat raw = simulate_camera(scene.bgr, c, 1);
    c.jpeg_quality = 80;
    const cv::Mat jpeg = simulate_camera(scene.bgr, c, 1);
    EXPECT_GT(cv::norm(jpeg, raw, cv::NORM_INF), 0);
    EXPECT_EQ(cv::norm(jpeg, cv::imdecode(encode_jpeg(raw, 80), cv::IMREAD_COLOR), cv::NORM_INF), 0);

    // Tungsten tints the paper unless white balanced on it.
    const cv::Point2d paper = to_frame(p, scene, paper_point(p));
    for (bool wb : {false, true}) {
        c = capture();
        c.illuminant = Illuminant::a;
        c.white_balance = wb;
        const cv::Vec3f lab = lab_at(simulate_camera(scene.bgr, c, 1), paper);
        std::printf("camera on a frame, paper under A, %s white balance: L* %.1f a* %.1f b* %.1f\n", wb ? "with" : "no", lab[0], lab[1],
                    lab[2]);
        if (wb) {
            EXPECT_LT(std::abs(lab[1]), 3);
            EXPECT_LT(std::abs(lab[2]), 3);
        } else {
            EXPECT_GT(lab[2], 15);
        }
    }
}

TEST(Simulate, CameraRejectsWhatItCannotSimulate) {
    const cv::Mat frame(64, 80, CV_8UC3, cv::Scalar(90, 120, 150));
    EXPECT_TRUE(throws<std::invalid_argument>([&] { simulate_camera(cv::Mat(), capture(), 1); }, "the frame must be"));
    cv::Mat grey;
    cv::cvtColor(frame, grey, cv::COLOR_BGR2GRAY);
    EXPECT_TRUE(throws<std::invalid_argument>([&] { simulate_camera(grey, capture(), 1); }, "the frame must be"));
    cv::Mat wide;
    frame.convertTo(wide, CV_16UC3);
    EXPECT_TRUE(throws<std::invalid_argument>([&] { simulate_camera(wide, capture(), 1); }, "the frame must be"));
    Capture c = capture();
    c.noise = 2;
    EXPECT_TRUE(throws<std::invalid_argument>([&] { simulate_camera(frame, c, 1); }, "noise must be"));
    c = capture();
    c.jpeg_quality = 101;
    EXPECT_TRUE(throws<std::invalid_argument>([&] { simulate_camera(frame, c, 1); }, "jpeg_quality must be"));
    c = capture();
    c.exposure_ev = 11;
    EXPECT_TRUE(throws<std::invalid_argument>([&] { simulate_camera(frame, c, 1); }, "exposure_ev must be"));
    c = capture();
    c.blur_sigma_px = -1;
    EXPECT_TRUE(throws<std::invalid_argument>([&] { simulate_camera(frame, c, 1); }, "blur_sigma_px must be"));
}

namespace {

// A camera with the kind of distortion a wide phone or webcam lens has.
Camera view_camera() {
    Camera c;
    c.matrix = cv::Matx33d(420, 0, 166.3, 0, 415, 118.7, 0, 0, 1);
    c.distortion = {-0.22, 0.05, 0.001, -0.0008, 0};
    c.image_size = {320, 240};
    return c;
}

// A checkerboard print at 10 px a millimetre: `n` x `n` squares of 10 mm
// on a 10 mm white margin.
cv::Mat checker(int n = 6) {
    constexpr int sq = 100, margin = 100;
    cv::Mat img(n * sq + 2 * margin, n * sq + 2 * margin, CV_8UC3, cv::Scalar::all(255));
    for (int y = 0; y < n; ++y)
        for (int x = 0; x < n; ++x)
            if ((x + y) % 2 == 0) img(cv::Rect(margin + x * sq, margin + y * sq, sq, sq)).setTo(cv::Scalar::all(0));
    return img;
}

const cv::Vec3d kRvec(0.45, -0.3, 0.2), kTvec(-0.045, -0.035, 0.19);

double srgb_to_linear(double v) { return v <= 0.04045 ? v / 12.92 : std::pow((v + 0.055) / 1.055, 2.4); }

// Where the projected line from `a` to `b` (metres, the print's frame)
// crosses image row (or column, `along_x` false) `at`, by projectPoints
// at every hundredth of a millimetre.
std::optional<double> crossing(const Camera& cam, const cv::Vec3d& rvec, const cv::Vec3d& tvec, cv::Point3d a, cv::Point3d b,
                               double at, bool along_x) {
    std::vector<cv::Point3d> line;
    const int steps = static_cast<int>(cv::norm(b - a) * 1e5);
    for (int i = 0; i <= steps; ++i) line.push_back(a + (b - a) * (static_cast<double>(i) / steps));
    std::vector<cv::Point2d> img;
    cv::projectPoints(line, rvec, tvec, cam.matrix, cam.distortion, img);
    for (std::size_t i = 0; i + 1 < img.size(); ++i) {
        const double p = along_x ? img[i].y : img[i].x, q = along_x ? img[i + 1].y : img[i + 1].x;
        if ((p - at) * (q - at) <= 0 && p != q) {
            const double f = (at - p) / (q - p);
            const cv::Point2d c = img[i] + (img[i + 1] - img[i]) * f;
            return along_x ? c.x : c.y;
        }
    }
    return std::nullopt;
}

}  // namespace

TEST(SimulateView, EdgesLandWhereProjectPointsPutsThem) {
    // A black square 40 mm wide on white, its centre 40 mm into the print.
    cv::Mat print(800, 800, CV_8UC3, cv::Scalar::all(255));
    print(cv::Rect(200, 200, 400, 400)).setTo(cv::Scalar::all(0));
    const Camera cam = view_camera();
    // Tilted, turned, off the frame's centre, where the distortion bends it.
    const cv::Vec3d rvec(0.35, -0.3, 0.15);
    cv::Matx33d r;
    cv::Rodrigues(rvec, r);
    const cv::Vec3d tvec = cv::Vec3d(0.028, 0.018, 0.15) - r * cv::Vec3d(0.04, 0.04, 0);
    const cv::Mat view = simulate_view(print, 10, cam, rvec, tvec, capture(), 1);
    ASSERT_EQ(view.size(), cam.image_size);
    ASSERT_EQ(view.type(), CV_8UC3);

    // A box-filtered edge from paper to ink puts the edge at the paper it
    // leaves: the sum of the linear values across it, from the window's start.
    cv::Mat grey;
    cv::cvtColor(view, grey, cv::COLOR_BGR2GRAY);
    const double lo = 0.02, hi = 0.06;  // the square's sides, in metres
    struct Side { cv::Point3d a, b; bool along_x; };  // along_x: scanned along rows
    const std::vector<Side> sides = {{{lo, lo, 0}, {lo, hi, 0}, true}, {{hi, lo, 0}, {hi, hi, 0}, true},
                                     {{lo, lo, 0}, {hi, lo, 0}, false}, {{lo, hi, 0}, {hi, hi, 0}, false}};
    std::vector<cv::Point2d> straight, bent;
    cv::projectPoints(std::vector<cv::Point3d>{{lo, lo, 0}, {hi, hi, 0}}, rvec, tvec, cam.matrix, cv::noArray(), straight);
    cv::projectPoints(std::vector<cv::Point3d>{{lo, lo, 0}, {hi, hi, 0}}, rvec, tvec, cam.matrix, cam.distortion, bent);
    const double moved = std::max(cv::norm(straight[0] - bent[0]), cv::norm(straight[1] - bent[1]));
    std::vector<cv::Point2d> ends;
    cv::projectPoints(std::vector<cv::Point3d>{{lo, lo, 0}, {hi, lo, 0}, {hi, hi, 0}, {lo, hi, 0}}, rvec, tvec, cam.matrix, cam.distortion, ends);
    for (const cv::Point2d& e : ends)
        ASSERT_TRUE(cv::Rect(10, 10, cam.image_size.width - 20, cam.image_size.height - 20).contains(e)) << "the square leaves the frame";
    double worst = 0;
    int scans = 0;
    for (const Side& side : sides) {
        const cv::Point2d centre = [&] {
            std::vector<cv::Point2d> m;
            cv::projectPoints(std::vector<cv::Point3d>{(side.a + side.b) * 0.5}, rvec, tvec, cam.matrix, cam.distortion, m);
            return m[0];
        }();
        for (int k = -12; k <= 12; k += 3) {
            const int at = static_cast<int>(std::lround(side.along_x ? centre.y : centre.x)) + k;
            const auto truth = crossing(cam, rvec, tvec, side.a, side.b, at, side.along_x);
            ASSERT_TRUE(truth);
            const int c = static_cast<int>(std::lround(*truth)), from = c - 5, to = c + 5;
            auto value = [&](int i) {
                return srgb_to_linear((side.along_x ? grey.at<std::uint8_t>(at, i) : grey.at<std::uint8_t>(i, at)) / 255.0);
            };
            const bool paper_first = value(from) > value(to);
            double paper = 0;
            for (int i = from; i <= to; ++i) paper += value(i);
            // Pixel i covers [i - 0.5, i + 0.5): the paper's share ends at the edge.
            const double found = paper_first ? from - 0.5 + paper : to + 0.5 - paper;
            worst = std::max(worst, std::abs(found - *truth));
            ++scans;
        }
    }
    std::printf("view: %d edge crossings, worst %.3f px from projectPoints; distortion moves the corners %.1f px\n", scans, worst, moved);
    EXPECT_LT(worst, 0.05);
    EXPECT_GT(moved, 3) << "the pose should put the square where the distortion matters";

    // Off the print: the neutral background, darker than the paper, grey.
    const cv::Vec3b corner = view.at<cv::Vec3b>(2, 2);
    EXPECT_LT(corner[1], 200);
    EXPECT_LE(std::abs(corner[0] - corner[2]), 2);
}

TEST(SimulateView, SameSeedSameBytes) {
    const cv::Mat board = checker(4);
    const ViewRenderer renderer(view_camera(), 2);
    Capture c = capture();
    c.blur_sigma_px = 0.8, c.noise = 0.01, c.bayer = true, c.jpeg_quality = 90;
    const cv::Mat a = renderer.render(board, 10, kRvec, kTvec, c, 7);
    const cv::Mat b = renderer.render(board, 10, kRvec, kTvec, c, 7);
    const cv::Mat other = renderer.render(board, 10, kRvec, kTvec, c, 8);
    EXPECT_EQ(cv::norm(a, b, cv::NORM_INF), 0);
    EXPECT_EQ(cv::norm(a, simulate_view(board, 10, renderer.camera(), kRvec, kTvec, c, 7), cv::NORM_INF) == 0,
              renderer.supersample() == 3)
        << "simulate_view supersamples 3x3";
    EXPECT_GT(cv::norm(a, other, cv::NORM_INF), 0) << "another seed, other noise";
}

TEST(SimulateView, TheTagIsFoundWhereTheCameraPutsIt) {
    // The test print at 26 px a cell, taken as 10 px a millimetre.
    const Print& p = print();
    const Camera cam = view_camera();
    const cv::Vec3d rvec(0.3, 0.25, 0.1), tvec(-0.03, -0.025, 0.12);
    const cv::Mat view = simulate_view(p.img, 10, cam, rvec, tvec, capture(), 3);
    const auto d = find_tag(view);
    ASSERT_TRUE(d);
    std::vector<cv::Point3d> corners;
    // The print's frame is continuous (pixel i spans [i, i + 1)); its corners, OpenCV's.
    for (const cv::Point2d& c : p.corners) corners.emplace_back((c.x + 0.5) / 10 / 1000, (c.y + 0.5) / 10 / 1000, 0);
    std::vector<cv::Point2d> truth;
    cv::projectPoints(corners, rvec, tvec, cam.matrix, cam.distortion, truth);
    double worst = 0;
    // Both in OpenCV's pixel convention.
    for (std::size_t i = 0; i < 4; ++i) worst = std::max(worst, cv::norm(d->corners[3 - i] - truth[i]));
    std::printf("view: the detector's corners within %.3f px of projectPoints\n", worst);
    EXPECT_LT(worst, 0.5);
}

TEST(SimulateView, RejectsWhatItCannotRender) {
    const cv::Mat board = checker(2);
    Camera cam = view_camera();
    const ViewRenderer renderer(cam, 1);
    EXPECT_TRUE(throws<std::invalid_argument>([&] { renderer.render(cv::Mat(), 10, kRvec, kTvec, capture(), 1); }, "the print must be"));
    cv::Mat grey;
    cv::cvtColor(board, grey, cv::COLOR_BGR2GRAY);
    EXPECT_TRUE(throws<std::invalid_argument>([&] { renderer.render(grey, 10, kRvec, kTvec, capture(), 1); }, "the print must be"));
    EXPECT_TRUE(throws<std::invalid_argument>([&] { renderer.render(board, 0, kRvec, kTvec, capture(), 1); }, "px_per_mm must be"));
    EXPECT_TRUE(throws<std::invalid_argument>([&] { renderer.render(board, std::nan(""), kRvec, kTvec, capture(), 1); },
                                              "px_per_mm must be"));
    EXPECT_TRUE(throws<std::invalid_argument>([&] { renderer.render(board, 10, kRvec, cv::Vec3d(0, 0, std::nan("")), capture(), 1); },
                                              "the pose must be finite"));
    // Looking along the plane: the camera on it.
    EXPECT_TRUE(throws<std::invalid_argument>([&] { renderer.render(board, 10, cv::Vec3d(CV_PI / 2, 0, 0), cv::Vec3d(0, 0, 0), capture(), 1); },
                                              "the camera lies on the target's plane"));
    Capture c = capture();
    c.blur_sigma_px = 60;
    EXPECT_TRUE(throws<std::invalid_argument>([&] { renderer.render(board, 10, kRvec, kTvec, c, 1); }, "blur_sigma_px must be"));
    c = capture();
    c.jpeg_quality = -1;
    EXPECT_TRUE(throws<std::invalid_argument>([&] { renderer.render(board, 10, kRvec, kTvec, c, 1); }, "jpeg_quality must be"));

    EXPECT_TRUE(throws<std::invalid_argument>([&] { ViewRenderer(cam, 0); }, "supersample must be"));
    EXPECT_TRUE(throws<std::invalid_argument>([&] { ViewRenderer(cam, 9); }, "supersample must be"));
    cam.distortion = {0.1, 0.2, 0.3};
    EXPECT_TRUE(throws<std::invalid_argument>([&] { ViewRenderer{cam}; }, "distortion must have 0, 4, 5, 8, 12 or 14"));
    cam = view_camera();
    cam.matrix(0, 0) = -400;
    EXPECT_TRUE(throws<std::invalid_argument>([&] { ViewRenderer{cam}; }, "camera matrix must be"));
    cam = view_camera();
    cam.matrix(0, 1) = 0.5;
    EXPECT_TRUE(throws<std::invalid_argument>([&] { ViewRenderer{cam}; }, "camera matrix must be"));
    cam = view_camera();
    cam.image_size = {8, 240};
    EXPECT_TRUE(throws<std::invalid_argument>([&] { ViewRenderer{cam}; }, "image size must be"));
    cam = view_camera();
    cam.distortion[0] = std::numeric_limits<double>::infinity();
    EXPECT_TRUE(throws<std::invalid_argument>([&] { ViewRenderer{cam}; }, "distortion coefficients must be finite"));
}
