// Board pose and camera calibration against views rendered with a known
// camera (intrinsics and distortion) and pose.
#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>

#include "board_views.hpp"
#include "chromatag/calibrate.hpp"
#include "chromatag/detect.hpp"
#include "chromatag/manifest.hpp"
#include "throws.hpp"

using namespace chromatag;

namespace {

const ChromaFamily& f36() { return ChromaFamily::get("tag36h11"); }

std::vector<TagSpec> ids(std::uint32_t first, int n) { return scene::ids(first, n); }
const Board& board() { return scene::board(); }
const Camera& camera() { return scene::camera(); }
using scene::Placement;
using scene::place;

const BoardViews& views() {
    static const Palette palette = choose_palette(Profile::srgb());
    static const BoardViews v(board(), f36(), palette, camera());
    return v;
}

std::vector<Detection> detect(const cv::Mat& frame) {
    static Detector detector(f36());
    return detector.detect(frame);
}

double rotation_error_deg(const cv::Matx33d& a, const cv::Matx33d& b) {
    const cv::Matx33d d = a.t() * b;
    return std::acos(std::clamp((d(0, 0) + d(1, 1) + d(2, 2) - 1) / 2, -1.0, 1.0)) * 180 / CV_PI;
}

Detection fake(int a, std::optional<int> b, float x = 0) {
    Detection d;
    d.a.id = a;
    if (b) d.b = CodeRead{*b, 0, 50};
    for (std::size_t k = 0; k < 4; ++k) d.corners[k] = {x + 10.0 * static_cast<double>(k), 20.0 + static_cast<double>(k)};
    return d;
}

}  // namespace

TEST(BoardMatch, ByCodeAWithCodeBAgreeing) {
    const Board b = make_board(f36(), {2, 2}, 0.03, 0.5, {{0, 0}, {1, 1}, {2, 5}, {3, 3}});
    const std::vector<Detection> found = {fake(0, 0), fake(1, 7), fake(2, std::nullopt, 100), fake(99, 99),
                                          fake(3, 3), fake(3, 3, 200), fake(2, 9)};
    const BoardView v = match_board(b, found);
    // Tag 0 (both codes), tag 2 on code A alone; tag 1's code B disagrees,
    // tag 3 is seen twice, 99 is not on the board, the second tag 2 has a wrong code B.
    ASSERT_EQ(v.tags, (std::vector<int>{0, 2}));
    EXPECT_EQ(v.not_on_board, 1);
    EXPECT_EQ(v.code_b_mismatch, 2);
    EXPECT_EQ(v.repeated, 2);
    ASSERT_EQ(v.object_points.size(), 8u);
    ASSERT_EQ(v.image_points.size(), 8u);
    for (std::size_t k = 0; k < 4; ++k) {
        EXPECT_FLOAT_EQ(v.object_points[4 + k].x, static_cast<float>(b.tags[2].corners[k].x));
        EXPECT_FLOAT_EQ(v.object_points[4 + k].y, static_cast<float>(b.tags[2].corners[k].y));
        // As the detection has them: both are in OpenCV's pixel convention.
        EXPECT_FLOAT_EQ(v.image_points[4 + k].x, static_cast<float>(100 + 10.0 * static_cast<double>(k)));
    }
    EXPECT_EQ(match_board(b, {}).tag_count(), 0);
    EXPECT_FALSE(estimate_board_pose(match_board(b, {}), camera()));
}

TEST(BoardPose, RecoveredFromEveryTagAndFromFewer) {
    struct Case {
        Placement at;
        std::set<int> hidden;
        double max_rotation_deg, max_translation;
    };
    std::set<int> all_but_one, all_but_six;
    for (int i = 0; i < 24; ++i) {
        if (i != 9) all_but_one.insert(i);
        if (i % 4 != 1 || i < 4) all_but_six.insert(i);
    }
    const Case cases[] = {
        {place(20, -25, 10, 0.45), {}, 0.05, 0.002},
        {place(-30, 15, 60, 0.40, 0.02, -0.01), {}, 0.05, 0.002},
        {place(15, 30, -20, 0.45), {0, 1, 2, 5, 6, 7, 12, 13, 20, 21, 22, 23}, 0.1, 0.003},  // half the board covered
        {place(-20, -20, 0, 0.42), all_but_six, 0.1, 0.003},                                 // one column of five tags
        {place(25, 20, 0, 0.40), all_but_one, 0.3, 0.005},                                   // one tag
    };
    for (const Case& c : cases) {
        const cv::Mat frame = views().render(c.at.R, c.at.t, views().picture(c.hidden));
        const BoardView v = match_board(board(), detect(frame));
        EXPECT_EQ(v.tag_count(), 24 - static_cast<int>(c.hidden.size()));
        EXPECT_EQ(v.not_on_board + v.code_b_mismatch + v.repeated, 0);
        const auto pose = estimate_board_pose(v, camera());
        ASSERT_TRUE(pose);
        const double rot = rotation_error_deg(pose->R, c.at.R);
        const double trans = cv::norm(pose->tvec - c.at.t) / cv::norm(c.at.t);
        std::printf("  %d tags: rotation error %.4f deg, translation %.4f%%, RMS %.3f px\n", pose->tags, rot, trans * 100,
                    pose->rms_px);
        EXPECT_EQ(pose->tags, v.tag_count());
        EXPECT_LT(rot, c.max_rotation_deg);
        EXPECT_LT(trans, c.max_translation);
        EXPECT_LT(pose->rms_px, 0.1);
        EXPECT_NEAR(pose->distance_m(), cv::norm(c.at.t), 0.01 * cv::norm(c.at.t));
    }
}

TEST(BoardPose, RefusesABadCamera) {
    BoardView v;
    v.object_points.assign(4, {0, 0, 0});
    v.image_points.assign(4, {0, 0});
    Camera c = camera();
    c.matrix(0, 0) = 0;
    EXPECT_TRUE(throws<std::invalid_argument>([&] { estimate_board_pose(v, c); }, "camera focal lengths fx and fy"));
    c = camera();
    c.distortion = {0.1, 0.2, 0.3};
    EXPECT_TRUE(throws<std::invalid_argument>([&] { estimate_board_pose(v, c); }, "distortion coefficients, not 3"));
}

TEST(Calibrate, RecoversTheCamera) {
    std::vector<BoardView> vs;
    for (const Placement& p : scene::calibration_placements())
        vs.push_back(match_board(board(), detect(views().render(p.R, p.t, views().picture()))));
    const Calibration c = calibrate_camera(vs, camera().image_size);
    ASSERT_EQ(c.used_views(), static_cast<int>(vs.size()));
    const cv::Matx33d& K = c.camera.matrix, &T = camera().matrix;
    const double efx = K(0, 0) / T(0, 0) - 1, efy = K(1, 1) / T(1, 1) - 1;
    const double ecx = (K(0, 2) - T(0, 2)) / T(0, 2), ecy = (K(1, 2) - T(1, 2)) / T(1, 2);
    std::printf("  %d views: RMS %.3f px; fx %.2f (%+.3f%%), fy %.2f (%+.3f%%), cx %.2f (%+.3f%%), cy %.2f (%+.3f%%)\n",
                c.used_views(), c.rms_px, K(0, 0), efx * 100, K(1, 1), efy * 100, K(0, 2), ecx * 100, K(1, 2), ecy * 100);
    std::printf("  distortion");
    for (double d : c.camera.distortion) std::printf(" %.4f", d);
    std::printf(" (true");
    for (double d : camera().distortion) std::printf(" %.4f", d);
    std::printf(")\n");
    EXPECT_LT(std::abs(efx), 0.005);
    EXPECT_LT(std::abs(efy), 0.005);
    EXPECT_LT(std::abs(ecx), 0.005);
    EXPECT_LT(std::abs(ecy), 0.005);
    EXPECT_LE(c.rms_px, 0.3);
    // Every coefficient, and what they do together: each pixel where the
    // views saw the board, taken to its ray by the true camera and back by
    // the calibrated one, lands within 0.4 px (k1, k2 and k3 trade off;
    // the mapping is what a user gets; outside what was seen it is an
    // extrapolation, and off by 2 px in the frame's corners).
    ASSERT_EQ(c.camera.distortion.size(), 5u);
    const double tolerance[5] = {0.005, 0.02, 3e-4, 3e-4, 0.05};  // k1 k2 p1 p2 k3
    for (std::size_t i = 0; i < 5; ++i)
        EXPECT_NEAR(c.camera.distortion[i], camera().distortion[i], tolerance[i]) << "coefficient " << i;
    std::vector<cv::Point2f> seen, hull;
    for (const BoardView& v : vs) seen.insert(seen.end(), v.image_points.begin(), v.image_points.end());
    cv::convexHull(seen, hull);
    std::vector<cv::Point2d> pixels, rays, through;
    for (int y = 0; y <= camera().image_size.height; y += 20)
        for (int x = 0; x <= camera().image_size.width; x += 20)
            if (cv::pointPolygonTest(hull, cv::Point2f(static_cast<float>(x), static_cast<float>(y)), false) >= 0) pixels.emplace_back(x, y);
    ASSERT_GT(pixels.size(), 500u) << "the views cover most of the frame";
    cv::undistortPoints(pixels, rays, cv::Mat(camera().matrix), camera().distortion);
    std::vector<cv::Point3d> rays3;
    for (const cv::Point2d& r : rays) rays3.emplace_back(r.x, r.y, 1);
    cv::projectPoints(rays3, cv::Vec3d(0, 0, 0), cv::Vec3d(0, 0, 0), cv::Mat(c.camera.matrix), c.camera.distortion, through);
    double worst = 0;
    for (std::size_t i = 0; i < pixels.size(); ++i) worst = std::max(worst, cv::norm(through[i] - pixels[i]));
    std::printf("  worst pixel of %zu where the board was seen, through the calibrated camera: %.3f px\n", pixels.size(), worst);
    EXPECT_LT(worst, 0.4);  // 0.31 measured: fx and fy 0.04% low are 0.2 px at the frame's edge
    EXPECT_EQ(c.camera.image_size, camera().image_size);
    // Each view's pose is the board's as placed.
    for (std::size_t i = 0; i < vs.size(); ++i) {
        cv::Matx33d R;
        cv::Rodrigues(c.views[i].rvec, R);
        EXPECT_LT(rotation_error_deg(R, scene::calibration_placements()[i].R), 0.3) << "view " << i;
        EXPECT_LE(c.views[i].rms_px, 0.3) << "view " << i;
    }

    // The camera file: the same calibration, the same bytes; read back as written.
    const std::string yaml = camera_yaml(c, board());
    EXPECT_EQ(yaml, camera_yaml(c, board()));
    EXPECT_EQ(yaml.find("calibration_time"), std::string::npos);
    EXPECT_NE(camera_yaml(c, board(), "2024-01-02 03:04:05").find("calibration_time: \"2024-01-02 03:04:05\""), std::string::npos);
    const Camera back = parse_camera(yaml, "camera.yml");
    EXPECT_EQ(back.image_size, camera().image_size);
    for (int i = 0; i < 9; ++i) EXPECT_DOUBLE_EQ(back.matrix.val[i], K.val[i]);
    EXPECT_EQ(back.distortion, c.camera.distortion);
    for (const char* key : {"nr_of_frames: 14", "image_width: 960", "image_height: 720", "board_width: 4", "board_height: 6",
                            "square_size: 2.9999999999999999e-02", "flags: 0", "camera_matrix: !!opencv-matrix",
                            "distortion_coefficients: !!opencv-matrix", "avg_reprojection_error:",
                            "per_view_reprojection_errors: !!opencv-matrix", "extrinsic_parameters: !!opencv-matrix"})
        EXPECT_NE(yaml.find(key), std::string::npos) << key << "\n" << yaml;
}

TEST(Calibrate, TooFewUsableViews) {
    BoardView full, sparse;
    for (int i = 0; i < 4; ++i) full.tags.push_back(i);
    full.object_points.assign(16, {});
    full.image_points.assign(16, {});
    sparse.tags = {0, 1, 2};
    try {
        calibrate_camera({full, sparse, full, sparse, full}, {960, 720});
        ADD_FAILURE() << "calibrated on 3 usable views";
    } catch (const CalibrationError& e) {
        EXPECT_STREQ(e.what(), "3 usable frames of 5 (a frame needs 4 of the board's tags), calibration needs 4");
        EXPECT_EQ(e.usable(), 3);
        EXPECT_EQ(e.total(), 5);
        EXPECT_EQ(e.needed(), 4);
    }
    EXPECT_TRUE(throws<CalibrationError>([&] { calibrate_camera({}, {960, 720}); }, "0 usable frames of 0"));
    EXPECT_TRUE(throws<std::invalid_argument>([&] { calibrate_camera({full, full, full, full}, {0, 0}); },
                                              "calibration needs the frames' size"));
    CalibrationOptions o;
    o.min_views = 2;
    EXPECT_TRUE(throws<std::invalid_argument>([&] { calibrate_camera({full, full, full, full}, {960, 720}, o); },
                                              "calibration needs at least 3 views"));
}

// Three copies of one frame gave fx 2.7e7, a camera file detection then
// refused: views that cannot give a camera are refused, nothing returned.
TEST(Calibrate, RefusesViewsThatCannotGiveACamera) {
    const Placement& p = scene::calibration_placements().front();
    const BoardView v = match_board(board(), detect(views().render(p.R, p.t, views().picture())));
    ASSERT_GE(v.tag_count(), 4);
    CalibrationOptions o;
    o.min_views = 3;
    try {
        calibrate_camera({v, v, v}, camera().image_size, o);
        ADD_FAILURE() << "calibrated on three copies of one view";
    } catch (const DegenerateCalibration& e) {
        EXPECT_STREQ(e.what(), "the 3 usable frames show the board in one place (a homography moves the first's corners "
                               "onto each frame's within 2 px): calibration needs views from several angles");
    }
    // Noisy copies of it are one view too (they gave fx 1.6e4 and 4.4e4):
    // corners jittered by up to 1 px, more than a detector's on one frame.
    cv::RNG rng(5);
    for (const double sigma : {0.3, 1.0}) {
        std::vector<BoardView> copies(6, v);
        for (BoardView& w : copies)
            for (cv::Point2f& q : w.image_points)
                q += cv::Point2f(static_cast<float>(rng.gaussian(sigma)), static_cast<float>(rng.gaussian(sigma)));
        try {
            const Calibration c = calibrate_camera(copies, camera().image_size, o);
            ADD_FAILURE() << "calibrated on noisy copies of one view (sigma " << sigma << " px): fx " << c.camera.matrix(0, 0);
        } catch (const DegenerateCalibration& e) {
            EXPECT_NE(std::string(e.what()).find("show the board in one place"), std::string::npos) << e.what();
        }
    }
}

TEST(Calibrate, ABoardOfAnotherFamilyIsRefused) {
    const Board b = make_board(ChromaFamily::get("tag25h9"), {2, 2}, 0.03, 0.5, ids(0, 4));
    try {
        check_board_family(b, f36(), "board.json");
        ADD_FAILURE() << "accepted a tag25h9 board for tag36h11";
    } catch (const ReadError& e) {
        EXPECT_STREQ(e.what(), "board.json: the board is of family tag25h9, not tag36h11");
    }
}

TEST(CameraFile, EveryFieldChecked) {
    const std::string good = "%YAML:1.0\n---\nnr_of_frames: 2\nimage_width: 640\nimage_height: 480\nflags: 0\n"
                             "camera_matrix: !!opencv-matrix\n   rows: 3\n   cols: 3\n   dt: d\n"
                             "   data: [ 600., 0., 320., 0., 600., 240., 0., 0., 1. ]\n"
                             "distortion_coefficients: !!opencv-matrix\n   rows: 5\n   cols: 1\n   dt: d\n"
                             "   data: [ -0.1, 0.01, 0., 0., 0. ]\n"
                             "avg_reprojection_error: 0.2\n"
                             "per_view_reprojection_errors: !!opencv-matrix\n   rows: 2\n   cols: 1\n   dt: f\n   data: [ 0.1, 0.3 ]\n";
    const Camera c = parse_camera(good, "c.yml");
    EXPECT_EQ(c.image_size, cv::Size(640, 480));
    EXPECT_EQ(c.intrinsics().fx, 600);
    EXPECT_EQ(c.distortion.size(), 5u);
    const auto replaced = [&](const std::string& from, const std::string& to) {
        std::string s = good;
        s.replace(s.find(from), from.size(), to);
        return s;
    };
    const std::pair<std::string, std::string> bad[] = {
        {"not yaml at all: [", "c.yml: not a camera file"},
        {replaced("image_width: 640\n", ""), "c.yml: camera field image_width is missing"},
        {replaced("image_height: 480", "image_height: 0"), "c.yml: camera field image_height is 0, not 1-1000000"},
        {replaced("image_width: 640", "image_width: wide"), "c.yml: camera field image_width is not a whole number"},
        {replaced("600., 0., 320.", "-600., 0., 320."), "c.yml: camera focal lengths fx and fy must be 1 to 1000000 pixels"},
        {replaced("rows: 3\n   cols: 3", "rows: 1\n   cols: 9"), "c.yml: camera field camera_matrix is 1x9, not 3x3"},
        {replaced("rows: 5\n   cols: 1\n   dt: d\n   data: [ -0.1, 0.01, 0., 0., 0. ]",
                  "rows: 3\n   cols: 1\n   dt: d\n   data: [ -0.1, 0.01, 0. ]"),
         "c.yml: a camera has 0, 4, 5, 8, 12 or 14 distortion coefficients, not 3"},
        {replaced("nr_of_frames: 2", "nr_of_frames: 3"), "c.yml: camera field per_view_reprojection_errors is 2x1, not 3x1"},
        {replaced("avg_reprojection_error: 0.2", "avg_reprojection_error: -1"),
         "c.yml: camera field avg_reprojection_error must be a number, 0 or more"},
        {replaced("flags: 0", "flags: 0\nfisheye_model: 1"), "c.yml: camera field fisheye_model is 1: a fisheye camera is not supported"},
        {replaced("data: [ 0.1, 0.3 ]", "data: [ 0.1, -0.3 ]"), "c.yml: camera field per_view_reprojection_errors has a negative error"},
        {replaced("flags: 0", "flags: 0\nsquare_size: 0"), "c.yml: camera field square_size must be a positive number"},
        // The matrix's size is checked before OpenCV allocates it (the camera fuzz target asked for 51 GB).
        {replaced("rows: 3\n   cols: 3", "rows: 3\n   cols: u"),
         "c.yml: camera field camera_matrix is not an opencv-matrix (rows and cols must be whole numbers)"},
        {replaced("rows: 3\n   cols: 3", "rows: 100000\n   cols: 100000"),
         "c.yml: camera field camera_matrix is 100000x100000, not a camera file's size (at most 1000000 values)"},
        {replaced("data: [ 600., 0., 320., 0., 600., 240., 0., 0., 1. ]", "data: [ 600., 0., 320. ]"),
         "c.yml: camera field camera_matrix has 3 values, not rows x cols = 9"},
    };
    for (const auto& [text, message] : bad) {
        try {
            parse_camera(text, "c.yml");
            ADD_FAILURE() << "accepted: " << text;
        } catch (const ReadError& e) {
            EXPECT_EQ(std::string(e.what()).rfind(message, 0), 0u) << e.what();
        }
    }
    EXPECT_TRUE(throws<ReadError>([&] { read_camera("/nonexistent/camera.yml"); }, "/nonexistent/camera.yml: no such file"));
}

// YAML is read; XML and JSON are refused before OpenCV's parsers see them
// (its XML parser crashes on some broken text): the camera fuzz target's
// seeds.
TEST(CameraFile, YamlReadXmlAndJsonRefused) {
    const Camera c = read_camera("tests/fuzz/corpus/camera/seed-camera.yml");
    EXPECT_EQ(c.image_size, cv::Size(640, 480));
    EXPECT_EQ(c.intrinsics().fx, 600);
    ASSERT_EQ(c.distortion.size(), 5u);
    EXPECT_EQ(c.distortion[1], 0.01);
    for (const char* name : {"seed-camera.xml", "seed-camera.json", "regress-xml-attribute-at-the-end.xml"}) {
        const std::string path = std::string("tests/fuzz/corpus/camera/") + name;
        try {
            read_camera(path);
            ADD_FAILURE() << "read: " << name;
        } catch (const ReadError& e) {
            EXPECT_EQ(std::string(e.what()), path + ": not a camera file (OpenCV FileStorage YAML, which starts with %YAML; XML and "
                                                   "JSON camera files are not read)");
        }
    }
}

// OpenCV's FileStorage parsers recurse a level at a time without a limit: a
// deeply nested camera file is refused before them, not a stack overflow
// (the file this toolkit writes reads back: above).
TEST(CameraFile, NestingTheParserCannotTakeIsAReadError) {
    const std::string deep = std::string(100000, '[') + std::string(100000, ']');
    const std::pair<std::string, std::string> bad[] = {
        {"%YAML:1.0\n---\nimage_width: " + deep + "\n", "c.yml: not a camera file (OpenCV FileStorage YAML: nested more than 32 deep)"},
        {"%YAML:1.0\n----Q.0\n-Q--\n", "c.yml: not a camera file (OpenCV FileStorage YAML: line 2: text after a document marker)"},
        {"%YAML:1.0\n---\na:\n  b: ----x\n", "c.yml: not a camera file (OpenCV FileStorage YAML: line 4: a dash that starts no number)"},
        {"%YAML:1.0\n---\na:\n  ----x\n", "c.yml: not a camera file (OpenCV FileStorage YAML: line 4: not a \"key: value\" line)"},
        {"%YAML:1.0\n---\na:1\n", "c.yml: not a camera file (OpenCV FileStorage YAML: line 3: not a \"key: value\" line)"},
        {"%YAML:1.0framnts: 1\n", "c.yml: not a camera file (OpenCV FileStorage YAML: line 1: not the header %YAML:1.0)"},
        {"%YAML:1.0\n---\na:\n   - -----S-0.\n", "c.yml: not a camera file (OpenCV FileStorage YAML: line 4: a block sequence item (\"- \"), which these files have none of)"},
        {"%YAML:1.0\n---\na: 1\n...\n", "c.yml: not a camera file (OpenCV FileStorage YAML: line 4: a second document or an end marker)"},
        {"%YAML:1.0\n---\na: [ 1, -.x ]\n", "c.yml: not a camera file (OpenCV FileStorage YAML: line 3: a dash that starts no number)"},
        {"%YAML:1.0\n---\na: [ 1, -x ]\n", "c.yml: not a camera file (OpenCV FileStorage YAML: line 3: a dash that starts no number)"},
        {"%YAML:1.0\n---\na: \x08\n", "c.yml: not a camera file (OpenCV FileStorage YAML: line 3: a control character)"},
        {"%YAML:1.0\n---\na: \"b\\\" c\n", "c.yml: not a camera file (OpenCV FileStorage YAML: line 3: a quoted string not closed on its line)"},
        // Nesting between a double quote in single quotes and another: read
        // as one double-quoted string, it overflowed the parser's stack.
        {"%YAML:1.0\n---\nimage_width: [ '\"', " + deep + ", '\"' ]\n", "c.yml: not a camera file (OpenCV FileStorage YAML: nested more than 32 deep)"},
        {"%YAML:1.0\n---\nimage_width: [ 'it''s \"', " + deep + ", '\"' ]\n", "c.yml: not a camera file (OpenCV FileStorage YAML: nested more than 32 deep)"},
        {"%YAML:1.0\n---\nimage_width: [ \"\\\"'\", " + deep + ", \"'\" ]\n", "c.yml: not a camera file (OpenCV FileStorage YAML: nested more than 32 deep)"},
        {"%YAML:1.0\n---\na: '[[['\n", "c.yml: not a camera file (OpenCV FileStorage YAML: line 3: a bracket or brace in a quoted string)"},
        {"%YAML:1.0\n---\na: [ \"]]\", [ 1 ] ]\n", "c.yml: not a camera file (OpenCV FileStorage YAML: line 3: a bracket or brace in a quoted string)"},
    };
    // Indented runs of dashes, on which the parser loops for ever (the camera fuzz target).
    for (const char* name : {"regress-filestorage-hang-dashes.yml", "regress-filestorage-hang.yml", "regress-filestorage-hang-open-quote.yml",
                             "regress-filestorage-hang-item-dashes.yml", "regress-filestorage-hang-block-items.yml",
                             "regress-filestorage-hang-end-markers.yml", "regress-filestorage-hang-bare-word.yml",
                             "regress-filestorage-hang-second-header.yml"}) {
        std::ifstream hang(std::string("tests/fuzz/corpus/camera/") + name, std::ios::binary);
        ASSERT_TRUE(hang) << name;
        EXPECT_THROW(parse_camera(std::string((std::istreambuf_iterator<char>(hang)), std::istreambuf_iterator<char>()), "c.yml"),
                     ReadError)
            << name;
    }
    // Text on which OpenCV's parser throws std::length_error (the camera fuzz target).
    std::ifstream in("tests/fuzz/corpus/camera/regress-filestorage-length-error.yml", std::ios::binary);
    ASSERT_TRUE(in);
    EXPECT_THROW(parse_camera(std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>()), "c.yml"), ReadError);
    for (const auto& [text, message] : bad) {
        try {
            parse_camera(text, "c.yml");
            ADD_FAILURE() << "accepted: " << text.substr(0, 40);
        } catch (const ReadError& e) {
            EXPECT_EQ(std::string(e.what()), message);
        }
    }
}

// apriltag_ros's config/tags.yaml as it is written: no %YAML header, flow
// lists opening on the line below their key, names, bundles.
TEST(TagSizes, ReadAsApriltagRosWritesThem) {
    const std::string ros = "# Definitions of tags to detect\n"
                            "standalone_tags:\n"
                            "  [\n"
                            "    {id: 10, size: 0.15},\n"
                            "    {id: 20, size: 0.1, name: a}\n"
                            "  ]\n"
                            "tag_bundles:\n"
                            "  [\n"
                            "    {\n"
                            "      name: 'my_bundle',\n"
                            "      layout:\n"
                            "        [\n"
                            "          {id: 0, size: 0.05, x: 0.0, y: 0.0, z: 0.0, qw: 1.0, qx: 0.0, qy: 0.0, qz: 0.0},\n"
                            "          {id: 4, size: 0.025, x: -0.08, y: 0.0, z: 0.0, qw: 1.0, qx: 0.0, qy: 0.0, qz: 0.0}\n"
                            "        ]\n"
                            "    }\n"
                            "  ]\n";
    const std::map<int, double> sizes = parse_tag_sizes(ros, "tags.yaml");
    EXPECT_EQ(sizes, (std::map<int, double>{{0, 0.05}, {4, 0.025}, {10, 0.15}, {20, 0.1}}));
    EXPECT_EQ(parse_tag_sizes("%YAML:1.0\nstandalone_tags: [{id: 3, size: 0.2}]\n", "t"), (std::map<int, double>{{3, 0.2}}));
    const auto refused = [](const std::string& text) {
        try {
            parse_tag_sizes(text, "t.yaml");
        } catch (const ReadError& e) {
            return std::string(e.what());
        }
        return std::string("accepted");
    };
    EXPECT_EQ(refused("standalone_tags: [{id: 3, size: 0.2}, {id: 3, size: 0.1}]\n"), "t.yaml: standalone_tags entry 2: id 3 is given twice");
    EXPECT_EQ(refused("standalone_tags: [{id: 3, size: -0.2}]\n"), "t.yaml: standalone_tags entry 1 (id 3): size -0.2 m is not 0.1 mm to 100 m");
    EXPECT_EQ(refused("standalone_tags: [{id: 3, size: 0}]\n"), "t.yaml: standalone_tags entry 1 (id 3): size 0 m is not 0.1 mm to 100 m");
    EXPECT_EQ(refused("standalone_tags: [{id: 1.5, size: 0.1}]\n"), "t.yaml: standalone_tags entry 1: id must be a whole number");
    EXPECT_EQ(refused("standalone_tags: [{id: 3}]\n"), "t.yaml: standalone_tags entry 1 (id 3): size must be a number, in metres");
    EXPECT_EQ(refused("sizes: 3\n"), "t.yaml: no standalone_tags (a list of {id: N, size: S}, as apriltag_ros's tags.yaml)");
    EXPECT_EQ(refused("standalone_tags: 3\n"), "t.yaml: standalone_tags must be a list of {id: N, size: S}");
    EXPECT_NE(refused("a plain text file\n").find("t.yaml: not a tag size file"), std::string::npos);
}
