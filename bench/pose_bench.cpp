// chromatag-bench-pose: per-tag pose accuracy of ChromaTag, AprilTag and
// ArUco on the same simulated views. One tag of the same physical size
// (40 mm between the black and the white border) for every system: a
// ChromaTag, and its code A as a black-and-white tag36h11 print, which
// libapriltag and OpenCV's aruco (DICT_APRILTAG_36h11) both read. Each view
// (a tilt, a distance, a seed) is rendered once a print through one known
// camera (with distortion), then through the camera's stages at each blur,
// with the same pose and seed for both prints; every system is given that
// camera and the tag's size, and its pose is compared with the truth.
// Prints markdown tables (and --json FILE); progress on stderr.
#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <functional>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include <apriltag/apriltag_pose.h>
#include <nlohmann/json.hpp>
#include <opencv2/aruco.hpp>
#include <opencv2/calib3d.hpp>
#include <opencv2/core/utility.hpp>
#include <opencv2/imgproc.hpp>

#include "bench_camera.hpp"
#include "chromatag/detect.hpp"
#include "chromatag/palette.hpp"
#include "chromatag/simulate.hpp"
#include "chromatag/tag.hpp"

using namespace chromatag;

namespace {

constexpr double kTagMm = 40;     // the size square's edge (where the black and white borders meet)
constexpr int kPxPerCell = 60;    // print pixels a cell: tag36h11's 8 cells across the border make 40 mm, so 12 px a mm
constexpr int kPaperCells = 2;    // paper round the tag's own quiet zone, in cells

// The systems, in the tables' order.
enum SystemId { kChroma, kAprilRaw, kAprilRawOwnPose, kAprilRefit, kAruco, kSystems };
constexpr const char* kNames[kSystems] = {"ChromaTag", "AprilTag: libapriltag's corners, IPPE+LM",
                                          "AprilTag: libapriltag's corners, estimate_tag_pose", "AprilTag, refitted", "ArUco, subpix"};
constexpr const char* kKeys[kSystems] = {"chromatag", "apriltag_libapriltag_corners", "apriltag_libapriltag_pose", "apriltag_refitted",
                                         "aruco_subpix"};

struct Print {
    cv::Mat img;
    double px_per_mm = 0;
    cv::Point3d centre;  // the tag's centre in the print's frame, metres
};

// The tag face on as a white-balanced camera sees its print (each cell its
// swatch's sRGB), on paper.
Print print_of(const CellGrid& g, const Palette& p, int width_at_border) {
    const int margin = kPaperCells * kPxPerCell, side = g.width * kPxPerCell + 2 * margin;
    Print out{cv::Mat(side, side, CV_8UC3, cv::Scalar(255, 255, 255)), kPxPerCell * width_at_border / kTagMm, {}};
    for (int y = 0; y < g.width; ++y)
        for (int x = 0; x < g.width; ++x) {
            const auto& c = p.swatches[g.at(x, y)].srgb;
            out.img(cv::Rect(margin + x * kPxPerCell, margin + y * kPxPerCell, kPxPerCell, kPxPerCell))
                .setTo(cv::Scalar(std::round(c[2] * 255), std::round(c[1] * 255), std::round(c[0] * 255)));
        }
    const double c = side / 2.0 / out.px_per_mm / 1000;  // the print's frame: its top-left pixel's outer corner, metres
    out.centre = {c, c, 0};
    return out;
}

cv::Matx33d rotation(const cv::Vec3d& axis_angle) {
    cv::Matx33d r;
    cv::Rodrigues(axis_angle, r);
    return r;
}

std::uint64_t mix(std::uint64_t x) {  // splitmix64's finaliser: well-spread seeds from small numbers
    x += 0x9e3779b97f4a7c15ull;
    x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ull;
    x = (x ^ (x >> 27)) * 0x94d049bb133111ebull;
    return x ^ (x >> 31);
}

// One view's geometry: where the tag is, in the camera's frame (the truth),
// and the print's pose for the renderer.
struct View {
    cv::Matx33d R;       // tag frame (x right, y down, z into the tag) to camera
    cv::Vec3d t;         // the tag's centre in the camera's frame
    cv::Vec3d rvec, tvec;  // the print's frame to the camera's
    TagSpec spec;
    std::uint64_t seed = 0;
};

// The tag's centre on the ray through a random pixel of the frame's middle
// 60% (so off the centre, where the distortion is), `distance_m` away; its
// normal `tilt_deg` off the line of sight, about an axis in any direction;
// any roll. Code A and B from the seed too.
View make_view(const Camera& cam, const Print& print, double tilt_deg, double distance_m, std::uint64_t seed, int codes) {
    cv::RNG rng(mix(seed));
    View v;
    v.seed = seed;
    const double u = cam.image_size.width * rng.uniform(0.2, 0.8), w = cam.image_size.height * rng.uniform(0.2, 0.8);
    std::vector<cv::Point2d> px{{u, w}}, ray;
    cv::undistortPoints(px, ray, cam.matrix, cam.distortion);
    cv::Vec3d dir(ray[0].x, ray[0].y, 1);
    dir /= cv::norm(dir);
    const double axis = rng.uniform(0.0, 2 * CV_PI), roll = rng.uniform(-CV_PI, CV_PI), tilt = tilt_deg * CV_PI / 180;
    // Face on to the line of sight first (z, the tag's normal inward, along it).
    const cv::Vec3d z(0, 0, 1), turn = z.cross(dir);
    const double s = cv::norm(turn);
    const cv::Matx33d aim = s > 1e-12 ? rotation(turn * (std::asin(std::min(1.0, s)) / s)) : cv::Matx33d::eye();
    v.R = aim * rotation(cv::Vec3d(std::cos(axis), std::sin(axis), 0) * tilt) * rotation(cv::Vec3d(0, 0, roll));
    v.t = dir * distance_m;
    cv::Rodrigues(v.R, v.rvec);
    v.tvec = v.t - v.R * cv::Vec3d(print.centre.x, print.centre.y, print.centre.z);
    v.spec.a = static_cast<std::uint32_t>(rng.uniform(0, codes));
    v.spec.b = static_cast<std::uint32_t>(rng.uniform(0, codes));
    return v;
}

// One system on one view.
struct Sample {
    bool found = false;
    double rot_deg = 0, trans_pct = 0;
    double corner_sq = 0, outward = 0;  // corners against their true projection: summed squares (px^2), mean outward offset (px)
};

double rotation_error_deg(const cv::Matx33d& a, const cv::Matx33d& b) {
    const cv::Matx33d d = a * b.t();
    const double c = std::clamp((cv::trace(d) - 1) / 2, -1.0, 1.0);
    return std::acos(c) * 180 / CV_PI;
}

// The tag's corners in libapriltag's order (tag coordinates (-1,1), (1,1),
// (1,-1), (-1,-1), y down) where the true camera puts them.
std::array<cv::Point2d, 4> true_corners(const View& v, const Camera& cam) {
    const double h = kTagMm / 2000;
    const std::vector<cv::Point3d> object{{-h, h, 0}, {h, h, 0}, {h, -h, 0}, {-h, -h, 0}};
    std::vector<cv::Point2d> image;
    cv::Vec3d rvec;
    cv::Rodrigues(v.R, rvec);
    cv::projectPoints(object, rvec, v.t, cam.matrix, cam.distortion, image);
    return {image[0], image[1], image[2], image[3]};
}

Sample score(const View& v, const std::array<cv::Point2d, 4>& truth, const std::array<cv::Point2d, 4>& corners, const cv::Matx33d& R,
             const cv::Vec3d& t) {
    Sample s;
    s.found = true;
    s.rot_deg = rotation_error_deg(R, v.R);
    s.trans_pct = 100 * cv::norm(t - v.t) / cv::norm(v.t);
    const cv::Point2d centre = (truth[0] + truth[1] + truth[2] + truth[3]) * 0.25;
    for (std::size_t k = 0; k < 4; ++k) {
        const cv::Point2d e = corners[k] - truth[k], out = truth[k] - centre;
        s.corner_sq += e.dot(e);
        s.outward += e.dot(out) / cv::norm(out) / 4;
    }
    return s;
}

// libapriltag's estimate_tag_pose on the corners it found: undistorted
// first (it knows no lens), in its own pixel convention (OpenCV's + 0.5, the
// principal point likewise), the homography made again from them. Debian's
// libapriltag exports estimate_tag_pose but not matd_create, so the
// matrices are made here as matd_create makes them (calloc) and freed as
// matd_destroy frees them.
std::optional<std::pair<cv::Matx33d, cv::Vec3d>> apriltag_pose(const std::array<cv::Point2d, 4>& corners, const Camera& cam) {
    std::vector<cv::Point2d> in(corners.begin(), corners.end()), ideal;
    cv::undistortPoints(in, ideal, cam.matrix, cam.distortion, cv::noArray(), cam.matrix);
    std::vector<cv::Point2f> unit{{-1, 1}, {1, 1}, {1, -1}, {-1, -1}}, dst;
    apriltag_detection_t det{};
    for (std::size_t k = 0; k < 4; ++k) {
        det.p[k][0] = ideal[k].x + 0.5, det.p[k][1] = ideal[k].y + 0.5;
        dst.emplace_back(static_cast<float>(det.p[k][0]), static_cast<float>(det.p[k][1]));
    }
    const cv::Matx33d H = cv::getPerspectiveTransform(unit, dst);  // tag coordinates to (libapriltag's) pixels
    det.H = static_cast<matd_t*>(std::calloc(1, sizeof(matd_t) + 9 * sizeof(double)));
    if (!det.H) return std::nullopt;
    det.H->nrows = 3, det.H->ncols = 3;
    for (int k = 0; k < 9; ++k) det.H->data[k] = H.val[k];
    det.c[0] = H(0, 2) / H(2, 2), det.c[1] = H(1, 2) / H(2, 2);  // the tag's centre
    apriltag_detection_info_t info{&det, kTagMm / 1000, cam.matrix(0, 0), cam.matrix(1, 1), cam.matrix(0, 2) + 0.5, cam.matrix(1, 2) + 0.5};
    apriltag_pose_t pose{nullptr, nullptr};
    estimate_tag_pose(&info, &pose);
    std::free(det.H);
    if (!pose.R || !pose.t) {
        std::free(pose.R), std::free(pose.t);
        return std::nullopt;
    }
    cv::Matx33d R;
    for (int k = 0; k < 9; ++k) R.val[k] = pose.R->data[k];
    const cv::Vec3d t(pose.t->data[0], pose.t->data[1], pose.t->data[2]);
    std::free(pose.R), std::free(pose.t);
    bool finite = std::isfinite(t[0]) && std::isfinite(t[1]) && std::isfinite(t[2]);
    for (double x : R.val) finite = finite && std::isfinite(x);
    if (!finite) return std::nullopt;
    return std::make_pair(R, t);
}

// Everything that sees a view.
struct Systems {
    Camera cam;
    Detector* chroma;
    Detector* april_raw;
    Detector* april_refit;
    cv::Ptr<cv::aruco::Dictionary> dict;
    cv::Ptr<cv::aruco::DetectorParameters> params;
    double seconds[kSystems] = {};  // detection and pose, summed over the views
};

const Detection* find_code(const std::vector<Detection>& found, std::uint32_t id) {
    for (const Detection& d : found)
        if (d.a.id == static_cast<int>(id)) return &d;
    return nullptr;
}

std::array<Sample, kSystems> measure(Systems& s, const View& v, const cv::Mat& colour, const cv::Mat& grey) {
    std::array<Sample, kSystems> out{};
    const std::array<cv::Point2d, 4> truth = true_corners(v, s.cam);
    using clock = std::chrono::steady_clock;
    const auto since = [](clock::time_point t0) { return std::chrono::duration<double>(clock::now() - t0).count(); };

    auto t0 = clock::now();
    {
        const Detection* d = nullptr;
        const std::vector<Detection> found = s.chroma->detect(colour);
        if ((d = find_code(found, v.spec.a)) && d->pose) out[kChroma] = score(v, truth, d->corners, d->pose->R, d->pose->t);
    }
    s.seconds[kChroma] += since(t0);

    t0 = clock::now();
    const std::vector<Detection> raw = s.april_raw->detect(grey);
    const Detection* r = find_code(raw, v.spec.a);
    if (r && r->pose) out[kAprilRaw] = score(v, truth, r->corners, r->pose->R, r->pose->t);
    s.seconds[kAprilRaw] += since(t0);
    t0 = clock::now();
    if (r)
        if (const auto p = apriltag_pose(r->corners, s.cam)) out[kAprilRawOwnPose] = score(v, truth, r->corners, p->first, p->second);
    s.seconds[kAprilRawOwnPose] += since(t0);  // the pose alone: its detection is kAprilRaw's

    t0 = clock::now();
    {
        const std::vector<Detection> found = s.april_refit->detect(grey);
        if (const Detection* d = find_code(found, v.spec.a); d && d->pose)
            out[kAprilRefit] = score(v, truth, d->corners, d->pose->R, d->pose->t);
    }
    s.seconds[kAprilRefit] += since(t0);

    t0 = clock::now();
    {
        std::vector<std::vector<cv::Point2f>> markers;
        std::vector<int> ids;
        cv::aruco::detectMarkers(grey, s.dict, markers, ids, s.params);
        for (std::size_t i = 0; i < ids.size(); ++i) {
            if (ids[i] != static_cast<int>(v.spec.a)) continue;
            // ArUco's order is top-left, top-right, bottom-right, bottom-left
            // of the marker as OpenCV draws it, and OpenCV's
            // DICT_APRILTAG_36h11 draws libapriltag's codes turned 180
            // degrees: on this print its top-left is the tag's bottom-right.
            // In libapriltag's order (bottom-left, bottom-right, top-right,
            // top-left of the print) they are ArUco's 1, 0, 3, 2, and the
            // pose comes out in the same frame as the others'.
            const std::vector<cv::Point2f>& m = markers[i];
            const std::array<cv::Point2d, 4> corners{cv::Point2d(m[1]), cv::Point2d(m[0]), cv::Point2d(m[3]), cv::Point2d(m[2])};
            const double h = kTagMm / 2000;
            const std::vector<cv::Point3d> object{{-h, h, 0}, {h, h, 0}, {h, -h, 0}, {-h, -h, 0}};
            const std::vector<cv::Point2d> image(corners.begin(), corners.end());
            cv::Vec3d rvec, tvec;
            if (cv::solvePnP(object, image, s.cam.matrix, s.cam.distortion, rvec, tvec, false, cv::SOLVEPNP_IPPE_SQUARE))
                out[kAruco] = score(v, truth, corners, rotation(rvec), tvec);
            break;
        }
    }
    s.seconds[kAruco] += since(t0);
    return out;
}

struct Stats {
    int n = 0, found = 0;
    double median_rot = NAN, p90_rot = NAN, median_trans = NAN;
    double corner_rms = NAN, outward = NAN;
    int over_10deg = 0;  // rotations more than 10 degrees off (the other pose of the planar ambiguity, mostly)
};

// Linear between the two nearest ranks, as numpy's default percentile.
double percentile(std::vector<double> v, double q) {
    if (v.empty()) return NAN;
    std::sort(v.begin(), v.end());
    const double at = q * static_cast<double>(v.size() - 1);
    const std::size_t i = static_cast<std::size_t>(at);
    if (i + 1 >= v.size()) return v.back();
    return v[i] + (at - static_cast<double>(i)) * (v[i + 1] - v[i]);
}

Stats stats_of(const std::vector<const Sample*>& samples) {
    Stats st;
    std::vector<double> rot, trans;
    double sq = 0, outward = 0;
    for (const Sample* s : samples) {
        ++st.n;
        if (!s->found) continue;
        ++st.found;
        rot.push_back(s->rot_deg), trans.push_back(s->trans_pct);
        sq += s->corner_sq, outward += s->outward;
        st.over_10deg += s->rot_deg > 10;
    }
    if (st.found) {
        st.median_rot = percentile(rot, 0.5), st.p90_rot = percentile(rot, 0.9), st.median_trans = percentile(trans, 0.5);
        st.corner_rms = std::sqrt(sq / (4.0 * st.found)), st.outward = outward / st.found;
    }
    return st;
}

// One cell of the sweep: every seed's samples, by system.
struct CellResult {
    double tilt = 0, distance = 0, blur = 0;
    std::vector<std::array<Sample, kSystems>> samples;  // by seed
};

using View5 = const std::array<Sample, kSystems>*;  // one view, every system's sample

std::vector<View5> views_of(const std::vector<CellResult>& cells, const std::function<bool(const CellResult&)>& keep) {
    std::vector<View5> out;
    for (const CellResult& c : cells)
        if (keep(c))
            for (const auto& s : c.samples) out.push_back(&s);
    return out;
}

std::vector<View5> views_of(const CellResult& c) {
    std::vector<View5> out;
    for (const auto& s : c.samples) out.push_back(&s);
    return out;
}

std::vector<View5> found_by_all(const std::vector<View5>& views) {
    std::vector<View5> out;
    for (View5 v : views)
        if (std::all_of(v->begin(), v->end(), [](const Sample& s) { return s.found; })) out.push_back(v);
    return out;
}

std::vector<const Sample*> column(const std::vector<View5>& views, int system) {
    std::vector<const Sample*> out;
    for (View5 v : views) out.push_back(&(*v)[static_cast<std::size_t>(system)]);
    return out;
}

std::string cell_text(const Stats& st) {
    char buf[96];
    if (!st.found) std::snprintf(buf, sizeof buf, "0/%d", st.n);
    else
        std::snprintf(buf, sizeof buf, "%d/%d: %.3f / %.2f deg, %.2f%%", st.found, st.n, st.median_rot, st.p90_rot, st.median_trans);
    return buf;
}

nlohmann::json stats_json(const Stats& st) {
    nlohmann::json j = {{"views", st.n}, {"found", st.found}, {"rotation_over_10_deg", st.over_10deg}};
    if (st.found)
        j.update({{"median_rotation_deg", st.median_rot}, {"p90_rotation_deg", st.p90_rot}, {"median_translation_percent", st.median_trans},
                  {"corner_rms_px", st.corner_rms}, {"corner_mean_outward_px", st.outward}});
    return j;
}

// "0.3,1,2": positive numbers, comma-separated; empty when not.
std::vector<double> parse_list(const std::string& text) {
    std::vector<double> out;
    std::size_t at = 0;
    while (at <= text.size()) {
        const std::size_t comma = std::min(text.find(',', at), text.size());
        const std::string item = text.substr(at, comma - at);
        char* end = nullptr;
        const double x = std::strtod(item.c_str(), &end);
        if (item.empty() || *end || !(x > 0) || !std::isfinite(x)) return {};
        out.push_back(x);
        at = comma + 1;
    }
    return out;
}

std::string join(const std::vector<double>& v, const char* fmt) {
    std::string out;
    for (double x : v) {
        char buf[32];
        std::snprintf(buf, sizeof buf, fmt, x);
        out += (out.empty() ? "" : ", ") + std::string(buf);
    }
    return out;
}

}  // namespace

int main(int argc, char** argv) {
    std::vector<double> tilts{6, 15, 30, 45, 60}, distances{0.3, 1, 2}, blurs{0, 1, 2};
    int seeds = 8, threads = 1;
    bool quick = false;
    std::string json_file;
    // The capture besides the blur: the calibration bench's (noise 0.01,
    // Bayer, JPEG 90).
    Capture capture;
    capture.name = "pose";
    capture.noise = 0.01, capture.bayer = true, capture.jpeg_quality = 90;
    for (int i = 1; i < argc; ++i) {
        const std::string a = argv[i];
        if (a == "--json" && i + 1 < argc) json_file = argv[++i];
        else if (a == "--quick") quick = true;
        else if (a == "--seeds" && i + 1 < argc && (seeds = std::atoi(argv[++i])) >= 1 && seeds <= 1000) continue;
        else if (a == "--threads" && i + 1 < argc && (threads = std::atoi(argv[++i])) >= 1 && threads <= 64) continue;
        else if (a == "--noise" && i + 1 < argc) capture.noise = std::atof(argv[++i]);
        else if (a == "--jpeg" && i + 1 < argc) capture.jpeg_quality = std::atoi(argv[++i]);
        else if (a == "--no-bayer") capture.bayer = false;
        else if (a == "--distances" && i + 1 < argc && !(distances = parse_list(argv[++i])).empty()) continue;
        else {
            std::fprintf(stderr, "usage: chromatag-bench-pose [--quick] [--seeds N] [--json FILE] [--noise SIGMA] [--jpeg QUALITY|0] "
                                 "[--no-bayer] [--distances M,M,...] [--threads N]\n");
            return 2;
        }
    }
    if (quick) seeds = std::min(seeds, 3);
    cv::setNumThreads(threads);  // the renderer's and OpenCV's own loops; the detectors run on one thread
    const auto start = std::chrono::steady_clock::now();
    try {
        const Camera cam = bench_camera();
        const ChromaFamily& family = ChromaFamily::get("tag36h11");
        const Palette colour = choose_palette(Profile::srgb()), bw = black_and_white_palette(Profile::srgb());
        std::fprintf(stderr, "camera: undistorting %dx%d rays, 3x3 a pixel\n", cam.image_size.width, cam.image_size.height);
        const ViewRenderer renderer(cam);

        DetectorOptions co;
        co.camera = cam, co.tag_size_m = kTagMm / 1000;
        DetectorOptions raw = co, refit = co;
        raw.mode = refit.mode = TagMode::april;
        raw.refine_corners = false;
        Detector chroma(family, co), april_raw(family, raw), april_refit(family, refit);
        Systems sys{cam, &chroma, &april_raw, &april_refit, cv::aruco::getPredefinedDictionary(cv::aruco::DICT_APRILTAG_36h11),
                    cv::aruco::DetectorParameters::create(), {}};
        sys.params->cornerRefinementMethod = cv::aruco::CORNER_REFINE_SUBPIX;

        // Prints are made once a code pair; a view's codes come from its seed.
        const int codes = static_cast<int>(family.a().size());
        std::map<TagSpec, Print> chroma_prints, bw_prints;
        const auto print_for = [&](std::map<TagSpec, Print>& prints, TagSpec s, const Palette& p) -> const Print& {
            auto it = prints.find(s);
            if (it == prints.end()) it = prints.emplace(s, print_of(compose(family, s), p, family.width_at_border())).first;
            return it->second;
        };
        // Every print is the same size: the tag's centre is the same in each.
        const Print& any_print = print_for(bw_prints, {0, 0}, bw);

        // Each view is rendered once a print without the camera's stages,
        // then through them (simulate_camera: blur in linear light, noise,
        // Bayer, JPEG) at every blur: the same geometry and seed at every
        // blur, for every system.
        const std::size_t nt = tilts.size(), nd = distances.size(), nb = blurs.size();
        std::vector<CellResult> cells(nb * nt * nd);
        for (std::size_t bi = 0; bi < nb; ++bi)
            for (std::size_t ti = 0; ti < nt; ++ti)
                for (std::size_t di = 0; di < nd; ++di) {
                    CellResult& c = cells[(bi * nt + ti) * nd + di];
                    c.tilt = tilts[ti], c.distance = distances[di], c.blur = blurs[bi];
                }
        double render_seconds = 0;
        const Capture clean;
        std::size_t done = 0;
        for (std::size_t ti = 0; ti < nt; ++ti)
            for (std::size_t di = 0; di < nd; ++di)
                for (int k = 0; k < seeds; ++k) {
                    std::fprintf(stderr, "\rview %zu/%zu: tilt %2.0f deg, %.1f m   ", ++done, nt * nd * static_cast<std::size_t>(seeds), tilts[ti],
                                 distances[di]);
                    const std::uint64_t seed = 1000000 * ti + 1000 * di + static_cast<std::uint64_t>(k);
                    const View v = make_view(cam, any_print, tilts[ti], distances[di], seed, codes);
                    const Print& pc = print_for(chroma_prints, v.spec, colour);
                    const Print& pb = print_for(bw_prints, {v.spec.a, v.spec.a}, bw);
                    const auto t0 = std::chrono::steady_clock::now();
                    const cv::Mat a = renderer.render(pc.img, pc.px_per_mm, v.rvec, v.tvec, clean, seed);
                    const cv::Mat b = renderer.render(pb.img, pb.px_per_mm, v.rvec, v.tvec, clean, seed);
                    render_seconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
                    for (std::size_t bi = 0; bi < nb; ++bi) {
                        Capture cap = capture;
                        cap.blur_sigma_px = blurs[bi];
                        const auto t1 = std::chrono::steady_clock::now();
                        const cv::Mat ca = simulate_camera(a, cap, seed), cb = simulate_camera(b, cap, seed);
                        render_seconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - t1).count();
                        cv::Mat grey;
                        cv::cvtColor(cb, grey, cv::COLOR_BGR2GRAY);
                        cells[(bi * nt + ti) * nd + di].samples.push_back(measure(sys, v, ca, grey));
                    }
                }
        std::fprintf(stderr, "\n");

        const cv::Matx33d& K = cam.matrix;
        std::printf("## Per-tag pose: ChromaTag, AprilTag and ArUco on the same views\n\n");
        std::printf("Camera: %dx%d, fx %.0f fy %.0f cx %.1f cy %.1f, k1 %.3f k2 %.3f p1 %.4f p2 %.4f k3 0; every system given it. "
                    "One tag36h11 tag a view, %.0f mm between the black and the white border, its centre on the ray through a random "
                    "pixel of the frame's middle 60%%, any roll, tilted about an axis in any direction.\n",
                    cam.image_size.width, cam.image_size.height, K(0, 0), K(1, 1), K(0, 2), K(1, 2), cam.distortion[0], cam.distortion[1],
                    cam.distortion[2], cam.distortion[3], kTagMm);
        std::printf("Sweep: tilt %s deg (the normal against the line of sight), distance %s m (to the tag's centre), blur %s px in "
                    "linear light; %d seeds a cell, the same views and seeds for every system; each view rendered once a print (ViewRenderer, 3x3 "
                    "samples a pixel), then through simulate_camera at each blur with noise %.3g, %s, %s.\n",
                    join(tilts, "%.0f").c_str(), join(distances, "%.1f").c_str(), join(blurs, "%.0f").c_str(), seeds, capture.noise,
                    capture.bayer ? "Bayer" : "no Bayer",
                    capture.jpeg_quality ? ("JPEG " + std::to_string(capture.jpeg_quality)).c_str() : "no JPEG");
        const auto header = [](const char* first, int leading) {  // `leading` columns before the systems'
            std::printf("| %s |", first);
            for (const char* n : kNames) std::printf(" %s |", n);
            std::printf("\n|");
            for (int i = 0; i < leading + kSystems; ++i) std::printf(" --- |");
            std::printf("\n");
        };

        // By tilt: the medians over the views every system found (so each
        // row compares the systems on the same views), with each system's own
        // found count over all of them.
        std::printf("\nBy tilt (per blur, the %zu distances together): the views every system found ('common'); in each system's cell, the "
                    "views it found of all, then over the common views the median / 90th-percentile rotation error and the median "
                    "translation error (%% of the distance).\n", nd);
        std::vector<std::string> misses;
        for (double blur : blurs) {
            std::printf("\n### Blur %.0f px, by tilt\n\n", blur);
            header("tilt | common", 2);
            for (double tilt : tilts) {
                const std::vector<View5> all = views_of(cells, [&](const CellResult& c) { return c.blur == blur && c.tilt == tilt; });
                const std::vector<View5> common = found_by_all(all);
                std::printf("| %.0f deg | %zu/%zu |", tilt, common.size(), all.size());
                Stats st[kSystems];
                for (int s = 0; s < kSystems; ++s) {
                    st[s] = stats_of(column(common, s));
                    const int found = stats_of(column(all, s)).found;
                    if (common.empty()) std::printf(" %d/%zu |", found, all.size());
                    else std::printf(" %d/%zu: %.3f / %.2f deg, %.2f%% |", found, all.size(), st[s].median_rot, st[s].p90_rot, st[s].median_trans);
                }
                std::printf("\n");
                // The target: ChromaTag's median at most the best of the
                // others' on the same views.
                int best = -1;
                for (int s = kChroma + 1; s < kSystems; ++s)
                    if (st[s].found && (best < 0 || st[s].median_rot < st[best].median_rot)) best = s;
                char buf[200];
                if (common.empty()) std::snprintf(buf, sizeof buf, "blur %.0f px, tilt %.0f deg (no view every system found)", blur, tilt);
                else if (st[kChroma].median_rot > st[best].median_rot)
                    std::snprintf(buf, sizeof buf, "blur %.0f px, tilt %.0f deg (ChromaTag %.3f deg, %s %.3f)", blur, tilt, st[kChroma].median_rot,
                                  kNames[best], st[best].median_rot);
                else continue;
                misses.push_back(buf);
            }
        }

        std::printf("\n### By distance and blur, the %zu tilts together\n\nEach system over the views it found: found/views: median / "
                    "90th-percentile rotation error, median translation error.\n\n", nt);
        header("distance | blur", 2);
        for (double d : distances)
            for (double blur : blurs) {
                std::printf("| %.1f m | %.0f px |", d, blur);
                const std::vector<View5> all = views_of(cells, [&](const CellResult& c) { return c.blur == blur && c.distance == d; });
                for (int s = 0; s < kSystems; ++s) std::printf(" %s |", cell_text(stats_of(column(all, s))).c_str());
                std::printf("\n");
            }

        std::printf("\n### Corners against their true projection, every view each system found\n\n");
        header("blur", 1);
        for (double blur : blurs) {
            std::printf("| %.0f px |", blur);
            const std::vector<View5> all = views_of(cells, [&](const CellResult& c) { return c.blur == blur; });
            for (int s = 0; s < kSystems; ++s) {
                const Stats st = stats_of(column(all, s));
                if (st.found) std::printf(" RMS %.3f px, outward %+.3f px; %d over 10 deg |", st.corner_rms, st.outward, st.over_10deg);
                else std::printf(" none found |");
            }
            std::printf("\n");
        }

        std::printf("\n### Every cell\n\nEach system over the views it found, as above.\n\n");
        header("blur | tilt | distance", 3);
        for (const CellResult& c : cells) {
            std::printf("| %.0f px | %.0f deg | %.1f m |", c.blur, c.tilt, c.distance);
            const std::vector<View5> all = views_of(c);
            for (int s = 0; s < kSystems; ++s) std::printf(" %s |", cell_text(stats_of(column(all, s))).c_str());
            std::printf("\n");
        }

        std::printf("\nTarget: ChromaTag's median rotation error at most the best of the others' at every tilt (every blur, the distances "
                    "together, on the views every system found) -> %s", misses.empty() ? "met" : "NOT met, where: ");
        for (std::size_t i = 0; i < misses.size(); ++i) std::printf("%s%s", i ? "; " : "", misses[i].c_str());
        std::printf("\n");

        const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
        std::printf("Run: %.0f s in all, %.0f s of it rendering %zu views (two prints each, then %zu blurs).\n", seconds, render_seconds,
                    nt * nd * static_cast<std::size_t>(seeds), nb);

        if (!json_file.empty()) {
            nlohmann::json j;
            j["camera"] = {{"size", {cam.image_size.width, cam.image_size.height}},
                           {"matrix", {K(0, 0), K(1, 1), K(0, 2), K(1, 2)}},
                           {"distortion", cam.distortion}};
            j["tag_size_m"] = kTagMm / 1000;
            j["capture"] = {{"noise", capture.noise}, {"bayer", capture.bayer}, {"jpeg_quality", capture.jpeg_quality}};
            j["seeds"] = seeds;
            j["systems"] = nlohmann::json::array();
            for (int s = 0; s < kSystems; ++s) j["systems"].push_back({{"key", kKeys[s]}, {"name", kNames[s]}});
            for (const CellResult& c : cells) {
                nlohmann::json cj = {{"tilt_deg", c.tilt}, {"distance_m", c.distance}, {"blur_px", c.blur}};
                for (int s = 0; s < kSystems; ++s) {
                    nlohmann::json sj = stats_json(stats_of(column(views_of(c), s)));
                    for (const auto& seed : c.samples) {
                        const Sample& x = seed[static_cast<std::size_t>(s)];
                        sj["rotation_deg"].push_back(x.found ? nlohmann::json(x.rot_deg) : nlohmann::json(nullptr));
                        sj["translation_percent"].push_back(x.found ? nlohmann::json(x.trans_pct) : nlohmann::json(nullptr));
                    }
                    cj[kKeys[s]] = sj;
                }
                j["cells"].push_back(cj);
            }
            for (int s = 0; s < kSystems; ++s)  // not a speed comparison: only the tag has chroma contrast in these frames
                j["detect_and_pose_ms_a_view"][kKeys[s]] = 1000 * sys.seconds[s] / static_cast<double>(cells.size() * static_cast<std::size_t>(seeds));
            j["target_met"] = misses.empty();
            j["target_misses"] = misses;
            j["seconds"] = seconds;
            std::ofstream(json_file) << j.dump(2) << "\n";
        }
    } catch (const std::exception& e) {
        std::fprintf(stderr, "\nchromatag-bench-pose: %s\n", e.what());
        return 1;
    }
    return 0;
}
