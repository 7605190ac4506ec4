// chromatag-detect: find ChromaTags (or plain AprilTags) in images.
#include <algorithm>
#include <CLI/CLI.hpp>

#include <cstdio>
#include <filesystem>
#include <iostream>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>

#include <chrono>
#include <opencv2/calib3d.hpp>

#include "chromatag/board.hpp"
#include "chromatag/calibrate.hpp"
#include "chromatag/detect.hpp"
#include "chromatag/frames.hpp"
#include "chromatag/manifest.hpp"
#include "chromatag/track.hpp"
#include "chromatag/units.hpp"
#include "chromatag/version.hpp"
#include "cli/common.hpp"

using namespace chromatag;

namespace {

const char* kProgram = "chromatag-detect";

nlohmann::ordered_json read_json(const CodeRead& r) {
    return {{"id", r.id}, {"hamming", r.hamming}, {"margin", r.margin}};
}

nlohmann::ordered_json detection_json(const Detection& d) {
    nlohmann::ordered_json j;
    j["family"] = d.family;
    j["a"] = read_json(d.a);
    j["b"] = d.b ? read_json(*d.b) : nlohmann::ordered_json(nullptr);  // null: code B not read, or april mode
    for (const auto& c : d.corners) j["corners"].push_back({c.x, c.y});
    j["centre"] = {d.centre.x, d.centre.y};
    const auto solution = [](const PoseSolution& p) {
        nlohmann::ordered_json R = nlohmann::ordered_json::array();
        for (int r = 0; r < 3; ++r) R.push_back({p.R(r, 0), p.R(r, 1), p.R(r, 2)});
        return nlohmann::ordered_json{{"R", R}, {"t_m", {p.t[0], p.t[1], p.t[2]}}, {"error", p.error}};
    };
    if (d.pose) {
        j["pose"] = solution(*d.pose);
        j["pose"]["alternative"] = d.pose->alternative ? solution(*d.pose->alternative) : nlohmann::ordered_json(nullptr);
    } else if (!d.no_pose.empty()) {
        j["pose"] = nullptr;
        j["no_pose"] = d.no_pose;
    }
    return j;
}

void print_detection(const Detection& d, bool chroma) {
    const std::string ids = d.b ? std::to_string(d.a.id) + ":" + std::to_string(d.b->id)
                                : std::to_string(d.a.id) + (chroma ? ":?" : "");
    std::printf("  %-9s a: id %d, hamming %d, margin %.1f", ids.c_str(), d.a.id, d.a.hamming, d.a.margin);
    if (d.b) std::printf("   b: id %d, hamming %d, margin %.1f", d.b->id, d.b->hamming, d.b->margin);
    else if (chroma) std::printf("   b: not read");
    std::printf("\n            corners");
    for (const auto& c : d.corners) std::printf(" (%.2f, %.2f)", c.x, c.y);
    std::printf("\n");
    if (d.pose) {
        const cv::Vec3d& t = d.pose->t;
        // Rotation as an axis and angle, the readable form of R.
        cv::Vec3d axis;
        cv::Rodrigues(cv::Mat(d.pose->R), axis);
        const double angle = cv::norm(axis);
        std::printf("            pose t (%.4f, %.4f, %.4f) m, %.3f m away, rotated %.2f deg about (%.3f, %.3f, %.3f)\n",
                    t[0], t[1], t[2], cv::norm(t), angle * 180 / CV_PI, angle > 0 ? axis[0] / angle : 0,
                    angle > 0 ? axis[1] / angle : 0, angle > 0 ? axis[2] / angle : 1);
        if (d.pose->alternative)
            std::printf("            error %.3g; the other solution of the planar ambiguity: %.3g\n", d.pose->error, d.pose->alternative->error);
    } else if (!d.no_pose.empty()) {
        std::printf("            no pose: %s\n", d.no_pose.c_str());
    }
}

// The value a flag of the detector's options table was given, by type.
struct OptionSlot {
    long long whole = 0;
    double number = 0;
    std::string word;
    bool on = false, off = false;  // flags: --x, --no-x
    CLI::Option* given = nullptr;  // whole, number, word
};

// What the command line asks for.
struct Args {
    std::vector<std::string> images;
    std::string family_name = "tag36h11", size_text;
    std::string board_path, camera_path, sizes_path;
    double fx = 0, fy = 0, cx = 0, cy = 0;
    std::vector<double> distortion;  // with --fx --fy --cx --cy
    bool json = false, far = false, whole_frame = false, libapriltag_corners = false, no_track = false;
    int whole_every = TrackOptions{}.whole_every;
    std::vector<OptionSlot> slots = std::vector<OptionSlot>(detector_options().size());  // one a row of the table
    DetectorOptions options;
};

// The detector's options table as flags: --x for a value; a flag on by
// default as --no-x (and --x, not shown), one off by default as --x.
void add_detector_options(CLI::App& app, Args& a) {
    const auto options = detector_options();
    for (std::size_t i = 0; i < options.size(); ++i) {
        const DetectorOption& o = options[i];
        OptionSlot& slot = a.slots[i];
        const std::string flag = "--" + std::string(o.flag), help = std::string(o.help);
        switch (o.type) {
        case OptionType::whole:
            slot.given = app.add_option(flag, slot.whole, help + " (default: " + std::string(o.default_text) + ")")
                             ->check(CLI::Range(static_cast<long long>(o.min), static_cast<long long>(o.max)));
            break;
        case OptionType::number:
            slot.given = app.add_option(flag, slot.number, help + " (default: " + std::string(o.default_text) + ")")
                             ->check(CLI::Range(o.min, o.max));
            break;
        case OptionType::word:
            slot.given = app.add_option(flag, slot.word, help + " (default: " + std::string(o.default_text) + ")")
                             ->check(CLI::IsMember(std::vector<std::string>(o.words.begin(), o.words.end())));
            break;
        case OptionType::flag: {
            const bool default_on = o.get(DetectorOptions{}) == OptionValue(true);
            const std::string no = "--no-" + std::string(o.flag);
            CLI::Option* on = app.add_flag(flag, slot.on, help + (default_on ? "" : " (off by default)"));
            CLI::Option* off = app.add_flag(no, slot.off, help + " (on by default; " + no + " turns it off)");
            (default_on ? on : off)->group("");  // the one that changes something is shown
            break;
        }
        }
    }
}

void add_options(CLI::App& app, Args& a) {
    app.footer("Examples:\n"
               "  chromatag-detect photo.jpg\n"
               "  chromatag-detect --json chromatag-out/sheet.png\n"
               "  chromatag-detect --mode april --family tag36h11 bw.png   plain AprilTags, same output\n"
               "  chromatag-detect --size 3cm --fx 920 --fy 920 --cx 640 --cy 360 frame.png   with each tag's pose\n"
               "  chromatag-detect capture.avi frames/                   per frame, and the frame rate achieved\n"
               "  chromatag-detect --no-track capture.avi                every frame searched whole\n"
               "  chromatag-detect --far distant.jpg                     small tags: regions searched at twice their size\n"
               "  chromatag-detect --pairs-only webcam.jpg               only tags whose code B was read too\n"
               "  chromatag-detect --no-retry-undecoded frame.png        no second search of undecoded regions\n"
               "  chromatag-detect --board board.json --camera camera.yml frames/   the board's pose in each frame\n"
               "  chromatag-detect --board board.json --fx 920 --fy 920 --cx 640 --cy 360 photo.png\n"
               "\nPrints per tag the id pair (A:B), per channel the hamming distance and decision\n"
               "margin, and the four corners in pixels (libapriltag's order). A tag whose code B\n"
               "could not be read (too small under JPEG's 4:2:0 chroma, say) prints as A:? and\n"
               "has \"b\": null in --json, unless --pairs-only.\n"
               "The search runs in passes (docs/method.md): the regions with contrast; then, each\n"
               "with its flag, the undecoded ones on the opponent channel less the luma\n"
               "(--no-retry-lightness), the small undecoded ones at full resolution\n"
               "(--no-retry-full-resolution), in april mode the undecoded ones grown\n"
               "(--no-retry-grown), the small regions with no tag for code B (--no-search-code-b),\n"
               "and those of them undecoded at full resolution (--no-code-b-full-resolution).\n"
               "In a sequence (a video or a folder) each tag is first confirmed where its motion\n"
               "takes it (its corners refitted, its codes read again), one that is not is\n"
               "searched for round there, and the whole frame is searched every --whole-every\n"
               "frames: a tag that comes into view is found at most that many frames less one\n"
               "late (docs/method.md).\n"
               "With --board, each frame also reports which tags are the board's and, given the\n"
               "camera (--camera, or --fx --fy --cx --cy), the board's pose from all of them and\n"
               "its RMS reprojection error (docs/calibration.md).\n"
               "Exit codes: 0 done, 2 bad usage (a board or camera file missing, malformed or of\n"
               "another family included), 3 an image could not be read.");
    app.add_option("inputs", a.images, "Images, folders of images (in name order) or video files")->required();
    app.add_option("--size", a.size_text, "Tag size with unit (e.g. 3cm): report each tag's pose (needs --fx --fy --cx --cy)");
    app.add_option("--tag-sizes", a.sizes_path,
                   "Sizes by id, as apriltag_ros's tags.yaml (standalone_tags: [{id: 10, size: 0.15}, ...], metres):\n"
                   "each listed tag's pose at its size, the others' at --size (needs the camera)");
    app.add_option("--board", a.board_path,
                   "Board description (chromatag-gen --board's JSON or YAML): report the board's tags in each frame\n"
                   "and, with the camera, the board's pose");
    app.add_option("--camera", a.camera_path,
                   "Camera file (chromatag-calibrate's, or OpenCV's calibration YAML): intrinsics and distortion for\n"
                   "the board's pose (instead of --fx --fy --cx --cy)");
    app.add_option("--fx", a.fx, "Focal length in x, pixels");
    app.add_option("--fy", a.fy, "Focal length in y, pixels");
    app.add_option("--cx", a.cx, "Principal point x, pixels");
    app.add_option("--cy", a.cy, "Principal point y, pixels");
    app.add_option("--distortion", a.distortion,
                   "The lens's distortion with --fx --fy --cx --cy, OpenCV's coefficients k1,k2,p1,p2[,k3...] (4, 5, 8, 12\n"
                   "or 14 of them): the refit and the poses go through it")
        ->delimiter(',');
    app.add_option("--family", a.family_name,
                   "AprilTag family, or several separated by commas (tag36h11,tag25h9): one search, each quad\n"
                   "decoded against every family")
        ->capture_default_str();
    add_detector_options(app, a);
    app.add_flag("--far", a.far, "Find smaller tags: --decimate 1 --upsample 2 (about four times the time)");
    app.add_flag("--whole-frame", a.whole_frame, "Search the whole frame, not only the regions with contrast (--no-search-regions)");
    app.add_flag("--libapriltag-corners", a.libapriltag_corners, "Report libapriltag's corners, not the refitted ones (--no-refine-corners)");
    app.add_flag("--json", a.json, "JSON on stdout");
    CLI::Option* no_track = app.add_flag("--no-track", a.no_track,
                                         "In a sequence, search every frame whole, not first round the tags of the frame before");
    app.add_option("--whole-every", a.whole_every,
                   "In a sequence, search the whole frame at least every N frames (a tag coming into view is found at most N-1 "
                   "frames late)")
        ->check(CLI::Range(1, 1000))
        ->capture_default_str()
        ->excludes(no_track);
    app.set_version_flag("--version", std::string(kProgram) + " " + kVersion);
}

// The detector's options the arguments describe; std::invalid_argument
// names what is wrong with them.
void configure(const CLI::App& app, Args& a) {
    DetectorOptions& o = a.options;
    const auto options = detector_options();
    // Shorthands first, so that a pass's own flag beside one wins.
    for (const bool shorthands : {true, false})
        for (std::size_t i = 0; i < options.size(); ++i) {
            const DetectorOption& option = options[i];
            const OptionSlot& slot = a.slots[i];
            if (option.shorthand != shorthands) continue;
            OptionValue v;
            switch (option.type) {
            case OptionType::whole: if (slot.given->count()) v = slot.whole; break;
            case OptionType::number: if (slot.given->count()) v = slot.number; break;
            case OptionType::word: if (slot.given->count()) v = slot.word; break;
            case OptionType::flag:
                if (slot.on && slot.off)
                    throw std::invalid_argument("give --" + std::string(option.flag) + " or --no-" + std::string(option.flag) + ", not both");
                if (slot.on || slot.off) v = slot.on;
                break;
            }
            if (std::holds_alternative<std::monostate>(v)) continue;
            if (const std::string why = check_option(option, v); !why.empty())
                throw std::invalid_argument("--" + std::string(option.flag) + " " + why + " (got " + option_text(v) + ")");
            option.set(o, v);
        }
    // The shorthands and a flag of the same option they set.
    if (a.whole_frame && (app.count("--search-regions") || app.count("--no-search-regions")))
        throw std::invalid_argument("--whole-frame is --no-search-regions: give one of them");
    if (a.libapriltag_corners && (app.count("--refine-corners") || app.count("--no-refine-corners")))
        throw std::invalid_argument("--libapriltag-corners is --no-refine-corners: give one of them");
    if (a.far) {
        if (app.count("--upsample") && o.upsample != 2)
            throw std::invalid_argument("--far searches regions at twice their size; leave out --upsample or give --upsample 2");
        if (app.count("--decimate") && o.quad_decimate != 1.0f)
            throw std::invalid_argument("--far searches at quad_decimate 1; leave out --decimate or give --decimate 1");
        o.quad_decimate = 1.0f;
        o.upsample = 2;
    }
    if (a.whole_frame) o.search_regions = false;
    if (a.libapriltag_corners) o.refine_corners = false;
    const bool any_intrinsic = a.fx != 0 || a.fy != 0 || a.cx != 0 || a.cy != 0;
    if (!a.distortion.empty() && !any_intrinsic)
        throw std::invalid_argument("--distortion is the lens's, with --fx --fy --cx --cy (a camera file has its own)");
    if (any_intrinsic && !a.camera_path.empty())
        throw std::invalid_argument("give the camera as --camera or as --fx --fy --cx --cy, not both");
    const bool sized = !a.size_text.empty() || !a.sizes_path.empty();
    if (!a.camera_path.empty() && a.board_path.empty() && !sized)
        throw std::invalid_argument("--camera is for a pose: give --board, or --size or --tag-sizes for each tag's");
    if (sized && a.camera_path.empty() && !any_intrinsic)
        throw std::invalid_argument("a tag's pose needs the camera: --camera, or --fx --fy --cx --cy");
    if (sized || any_intrinsic) {
        // A board's pose needs the intrinsics only; a tag's, the size as well.
        if (!sized && a.board_path.empty())
            throw std::invalid_argument("a pose needs --size (or --tag-sizes) as well as --fx --fy --cx --cy");
        if (a.camera_path.empty() && !(a.fx > 0 && a.fy > 0 && a.cx > 0 && a.cy > 0))
            throw std::invalid_argument("a pose needs --fx, --fy, --cx and --cy, all positive");
        if (a.camera_path.empty()) {
            o.camera = Camera::pinhole({a.fx, a.fy, a.cx, a.cy});
            o.camera->distortion = a.distortion;
        }
        if (!a.size_text.empty()) o.tag_size_m = parse_length_mm(a.size_text) / 1000;
    }
}

// --family's list: one name or several, separated by commas. Throws
// std::invalid_argument for an unknown one (ChromaFamily::get names it) or
// one given twice.
std::vector<const ChromaFamily*> families_of(const std::string& list) {
    std::vector<const ChromaFamily*> out;
    std::size_t start = 0;
    for (;;) {
        const std::size_t comma = list.find(',', start);
        const std::string name = list.substr(start, comma == std::string::npos ? std::string::npos : comma - start);
        if (name.empty()) throw std::invalid_argument("--family has an empty name in '" + list + "'");
        const ChromaFamily* f = &ChromaFamily::get(name);
        if (std::find(out.begin(), out.end(), f) != out.end()) throw std::invalid_argument("--family names " + name + " twice");
        out.push_back(f);
        if (comma == std::string::npos) return out;
        start = comma + 1;
    }
}

// The board and camera the arguments name, read and checked before any
// frame is: a file missing, malformed or of another family is bad usage.
struct BoardSetup {
    std::optional<Board> board;
    std::optional<Camera> camera;  // for the board's pose
    std::string camera_name;
    bool size_warned = false;
};

BoardSetup read_board_setup(const Args& a, DetectorOptions& options) {
    BoardSetup s;
    if (!a.board_path.empty()) {
        s.board = read_board(a.board_path);
        const std::vector<const ChromaFamily*> families = families_of(a.family_name);
        const auto same = std::find_if(families.begin(), families.end(), [&](const ChromaFamily* f) { return f->name() == s.board->family; });
        check_board_family(*s.board, same != families.end() ? **same : *families[0], a.board_path);
    }
    if (!a.camera_path.empty()) {
        s.camera = read_camera(a.camera_path);
        s.camera_name = a.camera_path;
        options.camera = *s.camera;  // its distortion straightened out of each edge, and each tag's pose with --size
    } else if (options.camera) {
        s.camera = options.camera;
        check_camera(*s.camera);
    }
    if (!a.sizes_path.empty()) options.tag_sizes_m = read_tag_sizes(a.sizes_path);
    return s;
}

// A frame's view of the board, and its pose when the camera is known.
struct BoardResult {
    BoardView view;
    std::optional<BoardPose> pose;
    const char* no_pose = nullptr;  // why there is none
};

BoardResult board_result(BoardSetup& setup, const std::string& name, const cv::Mat& frame, const std::vector<Detection>& found) {
    BoardResult r;
    r.view = match_board(*setup.board, found);
    if (!setup.camera) {
        r.no_pose = "needs the camera's intrinsics (--camera, or --fx --fy --cx --cy)";
        return r;
    }
    const cv::Size calibrated = setup.camera->image_size;
    if (!setup.size_warned && calibrated.area() > 0 && calibrated != frame.size()) {
        cli::warning(kProgram, setup.camera_name + " is for " + std::to_string(calibrated.width) + "x" +
                                   std::to_string(calibrated.height) + " frames, " + name + " is " +
                                   std::to_string(frame.cols) + "x" + std::to_string(frame.rows) + ": its poses will be off");
        setup.size_warned = true;
    }
    r.pose = estimate_board_pose(r.view, *setup.camera);
    if (!r.pose) r.no_pose = r.view.tag_count() ? "could not be solved" : "no tag of the board found";
    return r;
}

nlohmann::ordered_json board_json(const Board& board, const BoardResult& r) {
    nlohmann::ordered_json j;
    j["tags"] = nlohmann::ordered_json::array();
    for (const int i : r.view.tags) j["tags"].push_back(board.tags[static_cast<std::size_t>(i)].spec.a);
    j["board_tags"] = board.tags.size();
    j["not_on_board"] = r.view.not_on_board;
    j["code_b_mismatch"] = r.view.code_b_mismatch;
    j["repeated"] = r.view.repeated;
    if (r.pose) {
        const BoardPose& p = *r.pose;
        nlohmann::ordered_json R = nlohmann::ordered_json::array();
        for (int row = 0; row < 3; ++row) R.push_back({p.R(row, 0), p.R(row, 1), p.R(row, 2)});
        j["pose"] = {{"rvec", {p.rvec[0], p.rvec[1], p.rvec[2]}},
                     {"tvec_m", {p.tvec[0], p.tvec[1], p.tvec[2]}},
                     {"R", R},
                     {"distance_m", p.distance_m()},
                     {"rms_px", p.rms_px},
                     {"tags", p.tags}};
    } else {
        j["pose"] = nullptr;
        j["no_pose"] = r.no_pose;
    }
    return j;
}

void print_board(const Board& board, const BoardResult& r) {
    std::printf("  board %dx%d: %d of its %zu tags", board.grid.cols, board.grid.rows, r.view.tag_count(), board.tags.size());
    std::vector<std::string> others;
    if (r.view.not_on_board) others.push_back(std::to_string(r.view.not_on_board) + " not on the board");
    if (r.view.code_b_mismatch)
        others.push_back(std::to_string(r.view.code_b_mismatch) + " with code A on the board but another code B (not used)");
    if (r.view.repeated) others.push_back(std::to_string(r.view.repeated) + " of a board tag seen more than once (not used)");
    for (std::size_t i = 0; i < others.size(); ++i) std::printf("%s%s", i ? ", " : "; other detections: ", others[i].c_str());
    std::printf("\n");
    if (!r.pose) {
        std::printf("  board pose %s\n", r.no_pose);
        return;
    }
    const BoardPose& p = *r.pose;
    const double angle = cv::norm(p.rvec);
    const cv::Vec3d axis = angle > 0 ? p.rvec / angle : cv::Vec3d(0, 0, 1);
    std::printf("  board pose t (%.4f, %.4f, %.4f) m, %.3f m away, rotated %.2f deg about (%.3f, %.3f, %.3f), "
                "RMS reprojection error %.3f px over %d tags\n",
                p.tvec[0], p.tvec[1], p.tvec[2], p.distance_m(), angle * 180 / CV_PI, axis[0], axis[1], axis[2], p.rms_px, p.tags);
    std::printf("            rvec (%.6f, %.6f, %.6f)  R [%.6f %.6f %.6f; %.6f %.6f %.6f; %.6f %.6f %.6f]\n", p.rvec[0],
                p.rvec[1], p.rvec[2], p.R(0, 0), p.R(0, 1), p.R(0, 2), p.R(1, 0), p.R(1, 1), p.R(1, 2), p.R(2, 0), p.R(2, 1),
                p.R(2, 2));
}

nlohmann::ordered_json frame_json(const std::string& name, bool sequence, const cv::Mat& frame,
                                  const std::vector<Detection>& found, const DetectStats& stats, std::optional<Searched> searched) {
    nlohmann::ordered_json j;
    j[sequence ? "frame" : "file"] = name;
    if (searched) j["search"] = to_string(*searched);
    j["width"] = frame.cols;
    j["height"] = frame.rows;
    j["detections"] = nlohmann::ordered_json::array();
    for (const Detection& d : found) j["detections"].push_back(detection_json(d));
    j["stats"] = {{"quads_a", stats.quads_a}, {"rejected_b", stats.rejected_b}, {"a_only", stats.a_only},
                  {"rejected_rotation", stats.rejected_rotation}, {"regions", stats.regions}, {"searched", stats.searched},
                  {"averaged", stats.averaged}, {"retried", stats.retried}, {"code_b_regions", stats.code_b_regions},
                  {"found_by_code_b", stats.found_by_code_b}};
    nlohmann::ordered_json passes = nlohmann::ordered_json::array();
    for (const PassStats& p : stats.passes)
        passes.push_back({{"pass", p.pass}, {"channel", p.channel}, {"regions", p.regions}, {"searched", p.searched},
                          {"averaged", p.averaged}, {"undecoded", p.undecoded}, {"found", p.found}});
    j["stats"]["passes"] = passes;
    return j;
}

// Every frame of one input: printed, or added to `report` (--json). A bad
// frame is reported and the others go on; the exit code says so.
void detect_input(Detector& detector, const Args& a, BoardSetup& setup, const std::string& path, nlohmann::ordered_json& report,
                  int& exit_code) {
    std::unique_ptr<FrameSource> source;
    try {
        source = FrameSource::open(path, a.options.mode == TagMode::april);
    } catch (const std::exception& e) {
        cli::error(kProgram, e.what());
        exit_code = cli::kInput;
        return;
    }
    // A sequence's frames seed each other's search unless --no-track.
    std::optional<Tracker> tracker;
    if (source->is_sequence() && !a.no_track) tracker.emplace(detector, TrackOptions{a.whole_every});
    nlohmann::ordered_json frames = nlohmann::ordered_json::array();
    std::size_t count = 0;
    double seconds = 0;
    for (;;) {
        cv::Mat frame;
        std::string name;
        DetectStats stats;
        std::vector<Detection> found;
        std::optional<Searched> searched;
        try {
            if (!source->next(frame, name)) break;
        } catch (const std::exception& e) {
            cli::error(kProgram, e.what());  // the reader names the file or frame
            exit_code = cli::kInput;
            continue;
        }
        try {
            const auto t0 = std::chrono::steady_clock::now();
            if (tracker) {
                Searched how{};
                found = tracker->detect(frame, &stats, &how);
                searched = how;
            } else {
                found = detector.detect(frame, &stats);
            }
            seconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        } catch (const std::exception& e) {
            cli::error(kProgram, name + ": " + e.what());
            exit_code = cli::kInput;
            continue;
        }
        ++count;
        std::optional<BoardResult> on_board;
        if (setup.board) on_board = board_result(setup, name, frame, found);
        if (a.json) {
            frames.push_back(frame_json(name, source->is_sequence(), frame, found, stats, searched));
            if (on_board) frames.back()["board"] = board_json(*setup.board, *on_board);
        } else {
            std::printf("%s: %zu tag%s\n", name.c_str(), found.size(), found.size() == 1 ? "" : "s");
            for (const Detection& d : found) print_detection(d, a.options.mode == TagMode::chroma);
            if (on_board) print_board(*setup.board, *on_board);
        }
    }
    const double fps = seconds > 0 ? static_cast<double>(count) / seconds : 0;
    if (a.json) {
        if (source->is_sequence()) report.push_back({{"input", path}, {"frames", frames}, {"frames_per_second", fps}});
        else if (!frames.empty()) report.push_back(frames.front());
    } else if (source->is_sequence()) {
        std::printf("%s: %zu frames, %.1f frames/s (detection time only; %s)\n", path.c_str(), count, fps,
                    tracker ? ("tracked, the whole frame every " + std::to_string(a.whole_every)).c_str() : "every frame whole");
    }
}

}  // namespace

int main(int argc, char** argv) {
    CLI::App app{"Find ChromaTags in images: libapriltag on the opponent channel (a* to first\n"
                 "order), then the b* code read inside each quad found there, 180 degrees from\n"
                 "the a* code. docs/method.md describes each stage.",
                 kProgram};
    Args args;
    add_options(app, args);
    if (const int code = cli::parse(app, argc, argv, kProgram); code >= 0) return code;
    std::unique_ptr<Detector> detector;
    BoardSetup setup;
    try {
        configure(app, args);
        const std::vector<const ChromaFamily*> families = families_of(args.family_name);  // an unknown family first
        setup = read_board_setup(args, args.options);
        detector = std::make_unique<Detector>(families, args.options);
    } catch (const std::exception& e) {
        cli::error(kProgram, e.what());
        return cli::kUsage;
    }
    return cli::guarded(kProgram, [&] {
        int exit_code = cli::kOk;
        nlohmann::ordered_json report = nlohmann::ordered_json::array();
        for (const std::string& path : args.images) detect_input(*detector, args, setup, path, report, exit_code);
        if (args.json) std::cout << cli::json_text(report) << "\n";
        return exit_code;
    });
}
