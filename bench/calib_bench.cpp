// chromatag-bench-calibrate: a camera calibrated from a ChromaTag board and
// from an OpenCV ChArUco board of the same size, printed and captured
// alike: both pages at the same resolution, the same simulated camera (a
// known lens, with distortion), the same poses, the same capture stages and
// seeds. Each system calibrates OpenCV's 5-coefficient model with
// cv::calibrateCamera's default flags; the recovered intrinsics are
// compared with the truth. Then with fewer views, and with a third of each
// board hidden. Prints tables (and --json FILE); progress on stderr.
#include <algorithm>
#include <array>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>
#include <opencv2/aruco/charuco.hpp>
#include <opencv2/calib3d.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "bench_camera.hpp"
#include "chromatag/board.hpp"
#include "chromatag/calibrate.hpp"
#include "chromatag/detect.hpp"
#include "chromatag/render.hpp"
#include "chromatag/sheet.hpp"
#include "chromatag/simulate.hpp"
#include "chromatag/verify.hpp"

using namespace chromatag;
namespace fs = std::filesystem;

namespace {

constexpr int kViews = 20;
constexpr double kDpi = 600;
// ChArUco: 6 x 9 squares of 25 mm (150 x 225 mm, the ChromaTag board's
// 147 x 225 mm between its outer size-square corners), markers 3/4 of a
// square, from DICT_5X5_100: the smallest predefined 5x5 dictionary that
// holds the board's 27 markers (5x5 bits, nearer tag36h11's 6x6 than 4x4
// and with cells large enough to read at this distance).
constexpr int kSquaresX = 6, kSquaresY = 9;
constexpr double kSquareMm = 25, kMarkerShare = 0.75;
// Below this, a view is left out of a calibration, by either system.
constexpr std::size_t kMinPoints = 8;

struct ViewPose {
    cv::Vec3d rvec, tvec;  // the print's frame to the camera's
    double tilt_deg = 0, roll_deg = 0;
};

// One view's points: in the board's own frame (what calibration gets) and
// in the print's (for the error against the true projection).
struct ViewPoints {
    std::vector<cv::Point3f> object;
    std::vector<cv::Point2f> image;
    std::vector<cv::Point3d> in_print;
    // ChArUco only: the corners and their ids, as calibrateCameraCharuco takes them.
    std::vector<cv::Point2f> charuco;
    std::vector<int> ids;
};

struct Solved {
    bool ok = false;
    std::string error;
    cv::Matx33d matrix;
    std::vector<double> distortion;
    double rms = 0;
    int views = 0;
};

struct CornerTruth {
    double rms = -1;
    cv::Point2d mean;
    double outward = 0;  // ChromaTag: the mean offset away from its tag's centre (a tag seen larger or smaller)
};

struct SystemRun {
    std::string name;
    std::vector<std::vector<Detection>> detections;  // ChromaTag's, by pose
    std::vector<ViewPoints> views;  // by pose
    CornerTruth corners;            // detected corners against the true projection
    Solved all;
    std::map<int, Solved> first;  // calibrated on the first N poses' views
};

// Detections matched to the board by code A (code B, when read, must be
// the board's too), four corners a tag, in OpenCV's pixel convention as
// the detector reports them.
ViewPoints chromatag_points(const std::vector<Detection>& found, const Board& board, const cv::Point3d& board_in_print) {
    ViewPoints v;
    std::vector<std::uint32_t> seen;
    for (const Detection& d : found) {
        const BoardTag* tag = board.find(static_cast<std::uint32_t>(d.a.id));
        if (!tag || (d.b && static_cast<std::uint32_t>(d.b->id) != tag->spec.b)) continue;
        if (std::find(seen.begin(), seen.end(), tag->spec.a) != seen.end()) continue;  // a code twice: keep the first
        seen.push_back(tag->spec.a);
        for (std::size_t i = 0; i < 4; ++i) {
            const cv::Point3d& p = tag->corners[i];
            v.object.emplace_back(static_cast<float>(p.x), static_cast<float>(p.y), 0.0f);
            v.image.emplace_back(static_cast<float>(d.corners[i].x), static_cast<float>(d.corners[i].y));
            v.in_print.push_back(p + board_in_print);
        }
    }
    return v;
}

// The ChromaTag side's calibration: the library's, as chromatag-calibrate
// runs it (match_board, then calibrate_camera), over views of at least the
// 8 points a ChArUco view needs.
Solved calibrate_chromatag(const std::vector<std::vector<Detection>>& detections, const Board& board, cv::Size size) {
    std::vector<BoardView> views;
    for (const std::vector<Detection>& found : detections) views.push_back(match_board(board, found));
    CalibrationOptions options;
    options.min_tags = static_cast<int>(kMinPoints / 4);  // the same 8 points a view as ChArUco's
    options.min_views = 3;
    Solved c;
    try {
        const chromatag::Calibration cal = calibrate_camera(views, size, options);
        c.views = cal.used_views();
        c.rms = cal.rms_px;
        c.matrix = cal.camera.matrix;
        c.distortion = cal.camera.distortion;
        c.ok = true;
    } catch (const CalibrationError& e) {
        c.views = e.usable();
        c.error = e.what();
    }
    return c;
}

// ChArUco as its documentation has it: markers with the default
// parameters, then the chessboard corners interpolated between them and
// refined (interpolateCornersCharuco runs cornerSubPix on them). With
// `refine`, a second look for the board's markers missed first
// (refineDetectedMarkers, the analogue of ChromaTag's second look).
ViewPoints charuco_points(const cv::Mat& frame, const cv::Ptr<cv::aruco::CharucoBoard>& board, const cv::Point3d& board_in_print,
                          bool refine) {
    ViewPoints v;
    std::vector<std::vector<cv::Point2f>> markers, rejected;
    std::vector<int> ids;
    const cv::Ptr<cv::aruco::DetectorParameters> parameters = cv::aruco::DetectorParameters::create();
    cv::aruco::detectMarkers(frame, board->dictionary, markers, ids, parameters, rejected);
    if (refine) cv::aruco::refineDetectedMarkers(frame, board, markers, ids, rejected);
    if (ids.empty()) return v;
    cv::aruco::interpolateCornersCharuco(markers, ids, frame, board, v.charuco, v.ids);
    for (std::size_t i = 0; i < v.ids.size(); ++i) {
        const cv::Point3f& p = board->chessboardCorners[static_cast<std::size_t>(v.ids[i])];
        v.object.push_back(p);
        v.image.push_back(v.charuco[i]);
        v.in_print.push_back(cv::Point3d(p.x, p.y, p.z) + board_in_print);
    }
    return v;
}

Solved calibrate_charuco(const std::vector<ViewPoints>& views, const cv::Ptr<cv::aruco::CharucoBoard>& board, cv::Size size) {
    std::vector<std::vector<cv::Point2f>> corners;
    std::vector<std::vector<int>> ids;
    for (const ViewPoints& v : views)
        if (v.ids.size() >= kMinPoints) corners.push_back(v.charuco), ids.push_back(v.ids);
    Solved c;
    c.views = static_cast<int>(corners.size());
    if (corners.size() < 3) {
        c.error = "fewer than 3 usable views";
        return c;
    }
    try {
        cv::Mat k, d;
        // The same termination criteria as chromatag-calibrate's (src/calibrate/calibrate.cpp).
        c.rms = cv::aruco::calibrateCameraCharuco(corners, ids, board, size, k, d, cv::noArray(), cv::noArray(), 0,
                                                  chromatag::kCalibrationCriteria);
        c.matrix = cv::Matx33d(k);
        c.distortion.assign(d.begin<double>(), d.end<double>());
        c.ok = true;
    } catch (const cv::Exception& e) {
        c.error = e.what();
    }
    return c;
}

// The detected corners against where the true camera puts them: the RMS
// distance, and the mean offset (what a pose absorbs and a principal point
// may take up).
CornerTruth corner_truth(const std::vector<ViewPoints>& views, const std::vector<ViewPose>& poses, const Camera& cam, bool by_tag) {
    double sum = 0, outward = 0;
    cv::Point2d mean;
    std::size_t n = 0;
    for (std::size_t i = 0; i < views.size(); ++i) {
        if (views[i].in_print.empty()) continue;
        std::vector<cv::Point2d> truth;
        cv::projectPoints(views[i].in_print, poses[i].rvec, poses[i].tvec, cam.matrix, cam.distortion, truth);
        for (std::size_t j = 0; j < truth.size(); ++j) {
            const cv::Point2d e = cv::Point2d(views[i].image[j]) - truth[j];
            sum += e.dot(e), mean += e, ++n;
            if (by_tag) {
                const std::size_t t = j / 4 * 4;
                const cv::Point2d centre = (truth[t] + truth[t + 1] + truth[t + 2] + truth[t + 3]) * 0.25, out = truth[j] - centre;
                outward += e.dot(out) / cv::norm(out);
            }
        }
    }
    if (!n) return {};
    const double k = 1.0 / static_cast<double>(n);
    return {std::sqrt(sum * k), mean * k, outward * k};
}

cv::Matx33d rotation(const cv::Vec3d& axis_angle) {
    cv::Matx33d r;
    cv::Rodrigues(axis_angle, r);
    return r;
}

// Twenty poses from one seed: the board's centre 0.33-0.5 m away, tilted
// 5-45 degrees about an axis in any direction, rolled within +-60 degrees,
// off the frame's centre; every fifth pushed so that about a quarter of the
// board leaves the frame.
std::vector<ViewPose> make_poses(const Camera& cam, const cv::Point3d& centre_in_print) {
    cv::RNG rng(20240611);
    std::vector<ViewPose> poses;
    const double fx = cam.matrix(0, 0), fy = cam.matrix(1, 1);
    for (int i = 0; i < kViews; ++i) {
        ViewPose p;
        p.tilt_deg = rng.uniform(5.0, 45.0);
        const double dir = rng.uniform(0.0, 2 * CV_PI);
        p.roll_deg = rng.uniform(-60.0, 60.0);
        const double z = rng.uniform(0.33, 0.5);
        double ox = rng.uniform(-0.12, 0.12) * cam.image_size.width, oy = rng.uniform(-0.1, 0.1) * cam.image_size.height;
        if (i % 5 == 4) {  // partly out of the frame
            const double side = rng.uniform(0.0, 2 * CV_PI);
            ox = 0.38 * cam.image_size.width * std::cos(side), oy = 0.36 * cam.image_size.height * std::sin(side);
        }
        const double t = p.tilt_deg * CV_PI / 180;
        const cv::Matx33d r = rotation(cv::Vec3d(0, 0, p.roll_deg * CV_PI / 180)) *
                              rotation(cv::Vec3d(std::cos(dir) * t, std::sin(dir) * t, 0));
        cv::Rodrigues(r, p.rvec);
        const cv::Vec3d at(ox * z / fx, oy * z / fy, z);
        p.tvec = at - r * cv::Vec3d(centre_in_print.x, centre_in_print.y, 0);
        poses.push_back(p);
    }
    return poses;
}

struct Setting {
    std::string name;
    Capture capture;
};

struct Prints {
    cv::Mat chroma, charuco;
    double ppm = 0;
    Board board;
    cv::Point3d chroma_origin, charuco_origin;  // each board's frame origin in the print's frame, metres
    cv::Point3d centre;                         // the boards' shared centre, in the print's frame
    cv::Rect occluder;                          // print pixels
};

// The ChromaTag board as a user makes it: chromatag-gen's sheet, its PNG
// written and read back as the verifier reads it, its description written
// and read back; the ChArUco board drawn on a page of the same size at the
// same resolution, centred where the ChromaTag board is.
Prints make_prints(const fs::path& dir, const cv::Ptr<cv::aruco::CharucoBoard>& charuco) {
    SheetRequest request;
    request.board = "4x6", request.size = "3cm", request.spacing = 0.3, request.ids = "0-23";
    const Sheet sheet = make_sheet(request);
    PngReport report;
    const std::vector<std::uint8_t> png = render_png(sheet, 0, kDpi, &report);
    const fs::path png_path = dir / "board.png", json_path = dir / "board.json";
    std::ofstream(png_path, std::ios::binary).write(reinterpret_cast<const char*>(png.data()), static_cast<std::streamsize>(png.size()));
    std::ofstream(json_path) << board_json(board_of(sheet));
    Prints p;
    p.board = read_board(json_path);
    const auto file = OutputFile::open(png_path, report.dpi);
    p.chroma = file->page(0);
    p.ppm = report.dpi / 25.4;
    const BoardGeometry& g = *file->manifest().board;
    p.chroma_origin = {g.origin_x_mm / 1000, g.origin_y_mm / 1000, 0};
    const cv::Size2d size = p.board.size_m();
    p.centre = p.chroma_origin + cv::Point3d(size.width / 2, size.height / 2, 0);

    // Whole pixels a square, so that every square is the same size; the
    // board's square length is then what the pixels make it.
    const int sq = static_cast<int>(std::lround(kSquareMm * p.ppm));
    cv::Mat drawn;
    charuco->draw(cv::Size(kSquaresX * sq, kSquaresY * sq), drawn, 0, 1);
    p.charuco = cv::Mat(p.chroma.size(), CV_8UC3, cv::Scalar::all(255));
    const int x0 = static_cast<int>(std::lround(p.centre.x * 1000 * p.ppm - kSquaresX * sq / 2.0));
    const int y0 = static_cast<int>(std::lround(p.centre.y * 1000 * p.ppm - kSquaresY * sq / 2.0));
    cv::cvtColor(drawn, p.charuco(cv::Rect(x0, y0, drawn.cols, drawn.rows)), cv::COLOR_GRAY2BGR);
    p.charuco_origin = {x0 / p.ppm / 1000, y0 / p.ppm / 1000, 0};

    // A third of the board hidden, as an object laid on it would: the right
    // half, over the middle three fifths of the height (mid grey).
    const double bw = 150 * p.ppm, bh = 225 * p.ppm, cx = p.centre.x * 1000 * p.ppm, cy = p.centre.y * 1000 * p.ppm;
    p.occluder = cv::Rect(static_cast<int>(cx), static_cast<int>(cy - 0.3 * bh), static_cast<int>(0.56 * bw), static_cast<int>(0.6 * bh));
    return p;
}

double square_length_m(const Prints& p) { return static_cast<double>(std::lround(kSquareMm * p.ppm)) / p.ppm / 1000; }

struct RunResult {
    std::string setting;
    bool occluded = false;
    // charuco_fixed: ChArUco's corners with OpenCV 4.6's half pixel taken
    // off (interpolateCornersCharuco returns them +0.5 px in x and y).
    // chroma: two rounds, as chromatag-calibrate (the second's corners
    // straightened through the first's camera); chroma_once: the first alone.
    // charuco_refined: with refineDetectedMarkers, half pixel off too.
    SystemRun chroma, chroma_once, charuco, charuco_fixed, charuco_refined;
};

RunResult run(const Setting& s, bool occluded, const Prints& prints, const std::vector<ViewPose>& poses, const ViewRenderer& renderer,
              Detector& detector, const cv::Ptr<cv::aruco::CharucoBoard>& charuco, double* render_seconds) {
    RunResult r;
    r.setting = s.name, r.occluded = occluded;
    r.chroma.name = "ChromaTag", r.chroma_once.name = "ChromaTag, one round", r.charuco.name = "ChArUco",
    r.charuco_fixed.name = "ChArUco, half pixel off", r.charuco_refined.name = "ChArUco + refineDetectedMarkers, half pixel off";
    cv::Mat chroma_print = prints.chroma, charuco_print = prints.charuco;
    if (occluded) {
        chroma_print = prints.chroma.clone(), charuco_print = prints.charuco.clone();
        chroma_print(prints.occluder).setTo(cv::Scalar::all(128));
        charuco_print(prints.occluder).setTo(cv::Scalar::all(128));
    }
    const cv::Size size = renderer.camera().image_size;
    std::vector<cv::Mat> frames;
    for (std::size_t i = 0; i < poses.size(); ++i) {
        std::fprintf(stderr, "\r%s%s: view %zu/%zu", s.name.c_str(), occluded ? ", occluded" : "", i + 1, poses.size());
        const std::uint64_t seed = 1000 + i;
        const auto t0 = std::chrono::steady_clock::now();
        const cv::Mat a = renderer.render(chroma_print, prints.ppm, poses[i].rvec, poses[i].tvec, s.capture, seed);
        const cv::Mat b = renderer.render(charuco_print, prints.ppm, poses[i].rvec, poses[i].tvec, s.capture, seed);
        *render_seconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        if (const char* dump = std::getenv("CHROMATAG_CALIB_DUMP")) {
            cv::imwrite(std::string(dump) + "/chroma-" + std::to_string(i) + ".png", a);
            cv::imwrite(std::string(dump) + "/charuco-" + std::to_string(i) + ".png", b);
        }
        r.chroma.detections.push_back(detector.detect(a));
        r.chroma.views.push_back(chromatag_points(r.chroma.detections.back(), prints.board, prints.chroma_origin));
        frames.push_back(a);
        r.charuco.views.push_back(charuco_points(b, charuco, prints.charuco_origin, false));
        r.charuco_refined.views.push_back(charuco_points(b, charuco, prints.charuco_origin, true));
    }
    std::fprintf(stderr, "\n");
    r.charuco_fixed.views = r.charuco.views;
    for (SystemRun* c : {&r.charuco_fixed, &r.charuco_refined})
        for (ViewPoints& v : c->views) {
            for (cv::Point2f& p : v.charuco) p -= cv::Point2f(0.5f, 0.5f);
            for (cv::Point2f& p : v.image) p -= cv::Point2f(0.5f, 0.5f);
        }
    const Camera& cam = renderer.camera();
    r.chroma.corners = corner_truth(r.chroma.views, poses, cam, true);
    // As chromatag-calibrate does: a first calibration, then the frames
    // detected again with its camera (the refit takes the distortion off
    // each edge) and calibrated again, on the same frames.
    const auto two_rounds = [&](std::size_t n, SystemRun* second) {
        const std::vector<std::vector<Detection>> a(r.chroma.detections.begin(), r.chroma.detections.begin() + static_cast<long>(n));
        const Solved first = calibrate_chromatag(a, prints.board, size);
        if (!first.ok) return first;
        DetectorOptions o = detector.options();
        o.camera = Camera{first.matrix, first.distortion, size};
        Detector again(detector.family(), o);
        std::vector<std::vector<Detection>> b;
        for (std::size_t i = 0; i < n; ++i) b.push_back(again.detect(frames[i]));
        if (second) {
            for (const std::vector<Detection>& found : b) second->views.push_back(chromatag_points(found, prints.board, prints.chroma_origin));
            second->detections = b;
        }
        return calibrate_chromatag(b, prints.board, size);
    };
    r.chroma_once.all = calibrate_chromatag(r.chroma.detections, prints.board, size);
    r.chroma_once.views = r.chroma.views;
    r.chroma_once.corners = r.chroma.corners;
    SystemRun second;
    r.chroma.all = two_rounds(poses.size(), &second);
    r.chroma.views = second.views;
    r.chroma.corners = corner_truth(r.chroma.views, poses, cam, true);
    for (int n : {5, 10, 15}) {
        r.chroma.first[n] = two_rounds(static_cast<std::size_t>(n), nullptr);
        const std::vector<std::vector<Detection>> a(r.chroma.detections.begin(), r.chroma.detections.begin() + n);
        r.chroma_once.first[n] = calibrate_chromatag(a, prints.board, size);
    }
    r.chroma.first[kViews] = r.chroma.all;
    r.chroma_once.first[kViews] = r.chroma_once.all;
    for (SystemRun* c : {&r.charuco, &r.charuco_fixed, &r.charuco_refined}) {
        c->corners = corner_truth(c->views, poses, cam, false);
        c->all = calibrate_charuco(c->views, charuco, size);
        for (int n : {5, 10, 15}) c->first[n] = calibrate_charuco({c->views.begin(), c->views.begin() + n}, charuco, size);
        c->first[kViews] = c->all;
    }
    return r;
}

// Relative errors of fx, fy, cx, cy, in percent.
std::array<double, 4> errors(const Solved& c, const Camera& truth) {
    const cv::Matx33d& k = c.matrix;
    const cv::Matx33d& t = truth.matrix;
    return {100 * (k(0, 0) - t(0, 0)) / t(0, 0), 100 * (k(1, 1) - t(1, 1)) / t(1, 1), 100 * (k(0, 2) - t(0, 2)) / t(0, 2),
            100 * (k(1, 2) - t(1, 2)) / t(1, 2)};
}

double worst(const std::array<double, 4>& e) {
    double w = 0;
    for (double v : e) w = std::max(w, std::abs(v));
    return w;
}

double points_per_view(const SystemRun& s) {
    std::size_t n = 0, v = 0;
    for (const ViewPoints& p : s.views)
        if (p.object.size() >= kMinPoints) n += p.object.size(), ++v;
    return v ? static_cast<double>(n) / static_cast<double>(v) : 0;
}

void print_run(const RunResult& r, const Camera& truth) {
    std::printf("\n### %s%s\n\n", r.setting.c_str(), r.occluded ? ", a third of each board hidden" : "");
    std::printf("| system | views used | corners a view | fx | fy | cx | cy | RMS reprojection px | corners against truth: RMS px | mean offset px |\n");
    std::printf("| --- | --- | --- | --- | --- | --- | --- | --- | --- | --- |\n");
    for (const SystemRun* s : {&r.chroma, &r.chroma_once, &r.charuco, &r.charuco_fixed, &r.charuco_refined}) {
        const Solved& c = s->all;
        if (!c.ok) {
            std::printf("| %s | %d/%d | %.1f | failed: %s | | | | | %.3f | %+.2f %+.2f |\n", s->name.c_str(), c.views, kViews,
                        points_per_view(*s), c.error.c_str(), s->corners.rms, s->corners.mean.x, s->corners.mean.y);
            continue;
        }
        const auto e = errors(c, truth);
        std::printf("| %s | %d/%d | %.1f | %.2f (%+.3f%%) | %.2f (%+.3f%%) | %.2f (%+.3f%%) | %.2f (%+.3f%%) | %.3f | %.3f | %+.2f %+.2f |\n",
                    s->name.c_str(), c.views, kViews, points_per_view(*s), c.matrix(0, 0), e[0], c.matrix(1, 1), e[1], c.matrix(0, 2),
                    e[2], c.matrix(1, 2), e[3], c.rms, s->corners.rms, s->corners.mean.x, s->corners.mean.y);
    }
    std::printf("\nChromaTag's corners sit %+.3f px outward of their tags' true corners on average (negative: inward); "
                "%+.3f px in the first round.\n",
                r.chroma.corners.outward, r.chroma_once.corners.outward);
    std::printf("\n| system | k1 | k2 | p1 | p2 | k3 |\n| --- | --- | --- | --- | --- | --- |\n");
    std::printf("| truth | %.4f | %.4f | %.5f | %.5f | %.4f |\n", truth.distortion[0], truth.distortion[1], truth.distortion[2],
                truth.distortion[3], truth.distortion[4]);
    for (const SystemRun* s : {&r.chroma, &r.chroma_once, &r.charuco, &r.charuco_fixed, &r.charuco_refined})
        if (s->all.ok && s->all.distortion.size() >= 5) {
            const std::vector<double>& d = s->all.distortion;
            std::printf("| %s | %.4f | %.4f | %.5f | %.5f | %.4f |\n", s->name.c_str(), d[0], d[1], d[2], d[3], d[4]);
        }
    std::printf("\nFrames needed: calibrated on the first N poses' views; the worst of the four relative errors, and RMS.\n\n");
    std::printf("| N | ChromaTag views | ChromaTag worst error | ChromaTag RMS px | one round: worst error | ChArUco views | ChArUco worst error "
                "| ChArUco RMS px | ChArUco, half pixel off: views | worst error | RMS px |\n");
    std::printf("| --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- |\n");
    for (const auto& [n, c] : r.chroma.first) {
        const Solved& d = r.charuco.first.at(n);
        const Solved& f = r.charuco_fixed.first.at(n);
        auto cell = [&](const Solved& x) {
            char buf[96];
            if (x.ok) std::snprintf(buf, sizeof buf, "%d | %.3f%% | %.3f", x.views, worst(errors(x, truth)), x.rms);
            else std::snprintf(buf, sizeof buf, "%d | failed | -", x.views);
            return std::string(buf);
        };
        const Solved& once = r.chroma_once.first.at(n);
        char one[32] = "failed";
        if (once.ok) std::snprintf(one, sizeof one, "%.3f%%", worst(errors(once, truth)));
        std::printf("| %d | %s | %s | %s | %s |\n", n, cell(c).c_str(), one, cell(d).c_str(), cell(f).c_str());
    }
}

nlohmann::json to_json(const Solved& c, const Camera& truth) {
    nlohmann::json j = {{"ok", c.ok}, {"views", c.views}};
    if (!c.ok) {
        j["error"] = c.error;
        return j;
    }
    const auto e = errors(c, truth);
    j["fx"] = c.matrix(0, 0), j["fy"] = c.matrix(1, 1), j["cx"] = c.matrix(0, 2), j["cy"] = c.matrix(1, 2);
    j["error_percent"] = {{"fx", e[0]}, {"fy", e[1]}, {"cx", e[2]}, {"cy", e[3]}};
    j["distortion"] = c.distortion;
    j["rms_px"] = c.rms;
    return j;
}

}  // namespace

int main(int argc, char** argv) {
    std::string json_file;
    bool hard = false;
    std::vector<double> blurred;
    // The default capture: optics blur, noise, Bayer, JPEG.
    Capture first;
    first.name = "calibration";
    first.blur_sigma_px = 0.8, first.noise = 0.01, first.bayer = true, first.jpeg_quality = 90;
    for (int i = 1; i < argc; ++i) {
        const std::string a = argv[i];
        if (a == "--json" && i + 1 < argc) json_file = argv[++i];
        else if (a == "--hard") hard = true;
        else if (a == "--blurred") blurred = {1.5, 2.0};
        else if (a == "--blur" && i + 1 < argc) first.blur_sigma_px = std::atof(argv[++i]);
        else if (a == "--noise" && i + 1 < argc) first.noise = std::atof(argv[++i]);
        else if (a == "--jpeg" && i + 1 < argc) first.jpeg_quality = std::atoi(argv[++i]);
        else if (a == "--no-bayer") first.bayer = false;
        else {
            std::fprintf(stderr, "usage: chromatag-bench-calibrate [--hard] [--blurred] [--json FILE] [--blur SIGMA_PX] [--noise SIGMA] [--jpeg QUALITY|0] [--no-bayer]\n");
            return 2;
        }
    }
    const auto start = std::chrono::steady_clock::now();
    std::string tmpl = (fs::temp_directory_path() / "chromatag-calib-XXXXXX").string();
    if (!mkdtemp(tmpl.data())) {
        std::fprintf(stderr, "cannot create a temp dir: %s\n", std::strerror(errno));
        return 1;
    }
    const fs::path dir = tmpl;
    try {
        const Camera truth = bench_camera();
        std::fprintf(stderr, "boards: writing and reading back the ChromaTag board, drawing the ChArUco board\n");
        // The ChArUco board's square length is fixed once the pixels are:
        // make it from a first guess, then again at the printed size.
        const cv::Ptr<cv::aruco::Dictionary> dict = cv::aruco::getPredefinedDictionary(cv::aruco::DICT_5X5_100);
        cv::Ptr<cv::aruco::CharucoBoard> charuco = cv::aruco::CharucoBoard::create(
            kSquaresX, kSquaresY, static_cast<float>(kSquareMm / 1000), static_cast<float>(kSquareMm * kMarkerShare / 1000), dict);
        const Prints prints = make_prints(dir, charuco);
        const double sq = square_length_m(prints);
        charuco = cv::aruco::CharucoBoard::create(kSquaresX, kSquaresY, static_cast<float>(sq), static_cast<float>(sq * kMarkerShare), dict);
        const std::vector<ViewPose> poses = make_poses(truth, prints.centre);

        std::fprintf(stderr, "camera: undistorting %dx%d rays, 3x3 a pixel\n", truth.image_size.width, truth.image_size.height);
        const ViewRenderer renderer(truth);
        Detector detector(ChromaFamily::get(prints.board.family));

        std::vector<Setting> settings;
        auto describe = [](const Capture& c) {
            char buf[160];
            std::snprintf(buf, sizeof buf, "blur %.2g px, noise %.2g, %s, %s", c.blur_sigma_px, c.noise, c.bayer ? "Bayer" : "no Bayer",
                          c.jpeg_quality ? ("JPEG " + std::to_string(c.jpeg_quality)).c_str() : "no JPEG");
            return std::string(buf);
        };
        settings.push_back({describe(first), first});
        if (hard) {
            Capture h;
            h.name = "calibration, hard";
            h.blur_sigma_px = 1.5, h.noise = 0.02, h.bayer = true, h.jpeg_quality = 75;
            settings.push_back({describe(h), h});
        }
        for (const double b : blurred) {  // the default capture, more defocused
            Capture c = first;
            c.blur_sigma_px = b;
            settings.push_back({describe(c), c});
        }

        double render_seconds = 0;
        std::vector<RunResult> results;
        for (const Setting& s : settings)
            for (bool occluded : {false, true}) results.push_back(run(s, occluded, prints, poses, renderer, detector, charuco, &render_seconds));

        const cv::Matx33d& k = truth.matrix;
        std::printf("## Camera calibration: a ChromaTag board against ChArUco\n\n");
        std::printf("Truth: %dx%d, fx %.2f fy %.2f cx %.2f cy %.2f, k1 %.3f k2 %.3f p1 %.4f p2 %.4f k3 0. %d poses, tilt 5-45 deg, "
                    "roll within +-60 deg, 0.33-0.5 m; poses 5, 10, 15, 20 partly out of the frame.\n",
                    truth.image_size.width, truth.image_size.height, k(0, 0), k(1, 1), k(0, 2), k(1, 2), truth.distortion[0],
                    truth.distortion[1], truth.distortion[2], truth.distortion[3], kViews);
        std::printf("ChromaTag: 4x6 tag36h11 board, 30 mm tags, spacing 0.3 (%.0f x %.0f mm), %zu corners. ChArUco: %dx%d squares of "
                    "%.3f mm, DICT_5X5_100 markers of %.3f mm, %d corners. Both printed at %.1f dpi.\n",
                    prints.board.size_m().width * 1000, prints.board.size_m().height * 1000, prints.board.tags.size() * 4, kSquaresX,
                    kSquaresY, sq * 1000, sq * kMarkerShare * 1000, (kSquaresX - 1) * (kSquaresY - 1), prints.ppm * 25.4);
        for (const RunResult& r : results) print_run(r, truth);

        // The targets: in the default capture, corners unbiased (within
        // +-0.03 px) and 0.15 px RMS from the truth, the worst of fx, fy, cx,
        // cy within 0.05%; in every setting, at most ChArUco's (half pixel off).
        const RunResult& d = results[0];
        const Solved& c = d.chroma.all;
        const bool met = c.ok && std::abs(d.chroma_once.corners.outward) <= 0.03 && d.chroma_once.corners.rms <= 0.15 &&
                         worst(errors(c, truth)) <= 0.05;
        std::printf("\nTargets (default capture, ChromaTag): corners within +-0.03 px on average and 0.15 px RMS of the truth, "
                    "fx, fy, cx, cy within 0.05%% -> %s\n", met ? "met" : "NOT met");
        for (const RunResult& r : results) {
            // ChArUco at its best: with or without refineDetectedMarkers, whichever is better here.
            const Solved& x = r.chroma.all;
            const Solved& plain = r.charuco_fixed.all, &refined = r.charuco_refined.all;
            const double wp = plain.ok ? worst(errors(plain, truth)) : 1e9, wr = refined.ok ? worst(errors(refined, truth)) : 1e9;
            const Solved& y = wr < wp ? refined : plain;
            const double wx = x.ok ? worst(errors(x, truth)) : 1e9, wy = std::min(wp, wr);
            char cx[32] = "failed", cy[32] = "failed";
            if (x.ok) std::snprintf(cx, sizeof cx, "%.3f%%", wx);
            if (y.ok) std::snprintf(cy, sizeof cy, "%.3f%%", wy);
            std::printf("  %s%s: ChromaTag's worst %s, ChArUco's best (half pixel off, %s) %s -> %s\n", r.setting.c_str(),
                        r.occluded ? ", a third hidden" : "", cx, wr < wp ? "refined" : "as documented", cy,
                        wx <= wy ? "ChromaTag at most ChArUco's" : "ChArUco better");
        }
        const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
        std::printf("Run: %.0f s in all, %.0f s of it rendering %zu views.\n", seconds, render_seconds, results.size() * poses.size() * 2);

        if (!json_file.empty()) {
            nlohmann::json j;
            j["truth"] = {{"fx", k(0, 0)}, {"fy", k(1, 1)}, {"cx", k(0, 2)}, {"cy", k(1, 2)}, {"distortion", truth.distortion}};
            for (const RunResult& r : results) {
                nlohmann::json run_json = {{"setting", r.setting}, {"occluded", r.occluded}};
                for (const SystemRun* s : {&r.chroma, &r.chroma_once, &r.charuco, &r.charuco_fixed, &r.charuco_refined}) {
                    nlohmann::json sj = to_json(s->all, truth);
                    sj["corner_rms_px"] = s->corners.rms;
                    sj["corner_mean_offset_px"] = {s->corners.mean.x, s->corners.mean.y};
                    if (s == &r.chroma || s == &r.chroma_once) sj["corner_outward_px"] = s->corners.outward;
                    sj["points_per_view"] = points_per_view(*s);
                    for (const auto& [n, cal] : s->first) sj["first"][std::to_string(n)] = to_json(cal, truth);
                    run_json[s->name] = sj;
                }
                j["runs"].push_back(run_json);
            }
            std::ofstream(json_file) << j.dump(2) << "\n";
        }
    } catch (const std::exception& e) {
        std::fprintf(stderr, "chromatag-bench-calibrate: %s\n", e.what());
        fs::remove_all(dir);
        return 1;
    }
    fs::remove_all(dir);
    return 0;
}
