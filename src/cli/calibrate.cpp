// chromatag-calibrate: a camera calibrated from frames of a ChromaTag board.
#include <CLI/CLI.hpp>
#include <unistd.h>

#include <cstdio>
#include <ctime>
#include <filesystem>
#include <iostream>
#include <nlohmann/json.hpp>
#include <opencv2/calib3d.hpp>

#include "chromatag/board.hpp"
#include "chromatag/calibrate.hpp"
#include "chromatag/detect.hpp"
#include "chromatag/frames.hpp"
#include "chromatag/io.hpp"
#include "chromatag/tool_support.hpp"
#include "chromatag/manifest.hpp"
#include "chromatag/version.hpp"
#include "cli/common.hpp"

using namespace chromatag;

namespace {

const char* kProgram = "chromatag-calibrate";

struct Args {
    std::string board_path, out_path, family_name = "tag36h11";
    std::vector<std::string> inputs;
    CalibrationOptions calibration;
    int threads = 1, rounds = 2;
    bool force = false, json = false, quiet = false, far = false, timestamp = false;
    bool fix_k3 = false, zero_tangent = false, fix_aspect = false, fix_centre = false, rational = false;
};

void add_options(CLI::App& app, Args& a) {
    app.footer("Examples:\n"
               "  chromatag-calibrate --board board.json shots/ -o camera.yml\n"
               "  chromatag-calibrate --board board.yml sweep.mp4 -o camera.yml --force\n"
               "  chromatag-calibrate --board board.json --fix-k3 --zero-tangent a.png b.png c.png d.png\n"
               "  chromatag-calibrate --board board.json --json shots/ > report.json   no file written without -o\n"
               "  chromatag-detect --board board.json --camera camera.yml photo.jpg    the board's pose with it\n"
               "\nDetects the board's tags in every frame (matched by code A, code B agreeing when\n"
               "read) and runs OpenCV's calibrateCamera on the frames with at least --min-tags of\n"
               "them. The camera file is OpenCV's calibration YAML (docs/calibration.md); the same\n"
               "frames give the same bytes unless --timestamp.\n"
               "Exit codes: 0 done; 2 bad usage: a board description missing, malformed or of\n"
               "another family, frames of more than one size, too few usable frames; 3 an input\n"
               "could not be read; 4 the camera file could not be written (one there already,\n"
               "without --force). Nothing is written unless the calibration succeeds.");
    app.add_option("inputs", a.inputs, "Images, folders of images (in name order) or video files")->required();
    app.add_option("--board", a.board_path, "Board description (chromatag-gen --board's JSON or YAML)")->required();
    app.add_option("-o,--out", a.out_path, "Write the camera file here (OpenCV calibration YAML)")->check(cli::non_empty_path());
    app.add_flag("-f,--force", a.force, "Replace an existing camera file");
    app.add_option("--family", a.family_name, "AprilTag family; the board's must be the same")->capture_default_str();
    app.add_option("--min-tags", a.calibration.min_tags, "Board tags a frame needs to be used")
        ->check(CLI::Range(1, kMaxBoardSide * kMaxBoardSide))
        ->capture_default_str();
    app.add_option("--min-frames", a.calibration.min_views, "Usable frames the calibration needs")
        ->check(CLI::Range(3, 1000000))
        ->capture_default_str();
    app.add_flag("--fix-k3", a.fix_k3, "Keep k3 at 0 (CALIB_FIX_K3): for lenses with little distortion, or few frames");
    app.add_flag("--zero-tangent", a.zero_tangent, "No tangential distortion: p1 = p2 = 0 (CALIB_ZERO_TANGENT_DIST)");
    app.add_flag("--fix-aspect-ratio", a.fix_aspect, "fx = fy (CALIB_FIX_ASPECT_RATIO)");
    app.add_flag("--fix-principal-point", a.fix_centre, "Principal point at the frame's centre (CALIB_FIX_PRINCIPAL_POINT)");
    app.add_flag("--rational", a.rational, "Eight coefficients, k4-k6 too (CALIB_RATIONAL_MODEL): wide-angle lenses");
    app.add_option("--rounds", a.rounds,
                   "Calibrations: each after the first detects the frames again with the camera found, its\n"
                   "distortion taken off every tag edge before the corners are fitted (1: one calibration)")
        ->check(CLI::Range(1, 3))
        ->capture_default_str();
    app.add_flag("--timestamp", a.timestamp, "Write calibration_time (UTC) into the camera file: it then differs run to run");
    app.add_option("--threads", a.threads, "Detector threads")->check(CLI::Range(1, 64))->capture_default_str();
    app.add_flag("--far", a.far, "Find smaller tags: quad_decimate 1, regions searched at twice their size (slower)");
    app.add_flag("--json", a.json, "JSON report on stdout");
    app.add_flag("-q,--quiet", a.quiet, "No progress or summary");
    app.set_version_flag("--version", std::string(kProgram) + " " + kVersion);
}

// Bad usage or input: the message and the exit code.
struct Refusal {
    std::string message;
    int code;
};

std::string size_text(cv::Size s) { return std::to_string(s.width) + "x" + std::to_string(s.height); }

struct Frame {
    std::string name;
    BoardView view;
};

// Every frame of every input, detected and matched to the board.
std::vector<Frame> read_frames(const Args& a, const Board& board, Detector& detector, cv::Size& size) {
    const bool progress = !a.quiet && isatty(STDERR_FILENO);
    std::vector<Frame> frames;
    std::string first;
    for (const std::string& path : a.inputs) {
        std::unique_ptr<FrameSource> source;
        try {
            source = FrameSource::open(path);
        } catch (const std::exception& e) {
            throw Refusal{e.what(), cli::kInput};
        }
        for (;;) {
            cv::Mat image;
            std::string name;
            try {
                if (!source->next(image, name)) break;
            } catch (const std::exception& e) {
                throw Refusal{e.what(), cli::kInput};  // the reader names the file or frame
            }
            if (frames.empty()) {
                size = image.size();
                first = name;
            } else if (image.size() != size) {
                throw Refusal{name + " is " + size_text(image.size()) + ", but " + first + " is " + size_text(size) +
                                  ": one calibration takes frames of one size",
                              cli::kUsage};
            }
            std::vector<Detection> found;
            try {
                found = detector.detect(image);
            } catch (const std::exception& e) {
                throw Refusal{name + ": " + e.what(), cli::kInput};
            }
            frames.push_back({name, match_board(board, found)});
            if (progress)
                std::fprintf(stderr, "\r[%zu] %s: %d of the board's tags\033[K", frames.size(), name.c_str(),
                             frames.back().view.tag_count());
        }
    }
    if (progress && !frames.empty()) std::fputc('\n', stderr);
    return frames;
}

std::vector<std::string> coefficient_names(std::size_t n) {
    static const char* names[] = {"k1", "k2", "p1", "p2", "k3", "k4", "k5", "k6", "s1", "s2", "s3", "s4", "tx", "ty"};
    std::vector<std::string> v;
    for (std::size_t i = 0; i < n && i < std::size(names); ++i) v.push_back(names[i]);
    return v;
}

nlohmann::ordered_json report_json(const Args& a, const Board& board, const Calibration& c, const std::vector<Frame>& frames) {
    nlohmann::ordered_json j;
    j["board"] = a.board_path;
    j["family"] = board.family;
    j["grid"] = std::to_string(board.grid.cols) + "x" + std::to_string(board.grid.rows);
    j["tag_size_m"] = board.tag_size_m;
    j["image_width"] = c.camera.image_size.width;
    j["image_height"] = c.camera.image_size.height;
    j["rms_px"] = c.rms_px;
    const cv::Matx33d& K = c.camera.matrix;
    j["fx"] = K(0, 0);
    j["fy"] = K(1, 1);
    j["cx"] = K(0, 2);
    j["cy"] = K(1, 2);
    j["camera_matrix"] = nlohmann::ordered_json::array();
    for (int r = 0; r < 3; ++r) j["camera_matrix"].push_back({K(r, 0), K(r, 1), K(r, 2)});
    j["distortion"] = c.camera.distortion;
    j["distortion_names"] = coefficient_names(c.camera.distortion.size());
    j["flags"] = c.flags;
    j["rounds"] = a.rounds;
    j["frames_used"] = c.used_views();
    j["frames_skipped"] = static_cast<int>(c.views.size()) - c.used_views();
    j["frames"] = nlohmann::ordered_json::array();
    for (std::size_t i = 0; i < frames.size(); ++i) {
        const CalibrationView& v = c.views[i];
        nlohmann::ordered_json f = {{"frame", frames[i].name}, {"tags", v.tags}, {"used", v.used}};
        if (v.used) f["rms_px"] = v.rms_px;
        else f["skipped"] = v.skipped;
        j["frames"].push_back(f);
    }
    j["output"] = a.out_path.empty() ? nlohmann::ordered_json(nullptr) : nlohmann::ordered_json(a.out_path);
    return j;
}

void print_report(const Args& a, const Calibration& c, const std::vector<Frame>& frames) {
    const cv::Matx33d& K = c.camera.matrix;
    std::printf("calibrated on %d of %zu frames (%s): RMS reprojection error %.3f px\n", c.used_views(), frames.size(),
                size_text(c.camera.image_size).c_str(), c.rms_px);
    std::printf("  fx %.3f  fy %.3f  cx %.3f  cy %.3f (px)\n", K(0, 0), K(1, 1), K(0, 2), K(1, 2));
    std::printf("  distortion");
    const auto names = coefficient_names(c.camera.distortion.size());
    for (std::size_t i = 0; i < names.size(); ++i) std::printf(" %s %.6g", names[i].c_str(), c.camera.distortion[i]);
    std::printf("\n  frames used %d, skipped %zu\n", c.used_views(), frames.size() - static_cast<std::size_t>(c.used_views()));
    for (std::size_t i = 0; i < frames.size(); ++i)
        if (!c.views[i].used) std::printf("    skipped %s: %s\n", frames[i].name.c_str(), c.views[i].skipped.c_str());
    if (a.out_path.empty()) std::printf("no camera file written (give -o FILE)\n");
    else std::printf("wrote %s\n", a.out_path.c_str());
}

std::string utc_now() {
    const std::time_t now = std::time(nullptr);
    std::tm tm{};
    gmtime_r(&now, &tm);
    char text[32];
    std::strftime(text, sizeof text, "%Y-%m-%d %H:%M:%S UTC", &tm);
    return text;
}

int run(const Args& a) {
    Board board;
    std::unique_ptr<Detector> detector;
    DetectorOptions o;
    const ChromaFamily* family = nullptr;
    try {
        family = &ChromaFamily::get(a.family_name);
        board = read_board(a.board_path);
        check_board_family(board, *family, a.board_path);
        o.threads = a.threads;
        if (a.far) o.quad_decimate = 1.0f, o.upsample = 2;
        detector = std::make_unique<Detector>(*family, o);
    } catch (const std::exception& e) {
        throw Refusal{e.what(), cli::kUsage};
    }
    // The output claimed before the long part: an existing file is refused up front.
    AtomicFileSet out(a.force);
    out.protect(a.board_path);
    for (const std::string& input : a.inputs) {
        out.protect(input);
        std::error_code ec;
        if (std::filesystem::is_directory(input, ec))
            for (const std::filesystem::path& image : FrameSource::folder_images(input)) out.protect(image);
    }
    if (!a.out_path.empty()) out.reserve(a.out_path);

    CalibrationOptions options = a.calibration;
    options.flags = (a.fix_k3 ? cv::CALIB_FIX_K3 : 0) | (a.zero_tangent ? cv::CALIB_ZERO_TANGENT_DIST : 0) |
                    (a.fix_aspect ? cv::CALIB_FIX_ASPECT_RATIO : 0) | (a.fix_centre ? cv::CALIB_FIX_PRINCIPAL_POINT : 0) |
                    (a.rational ? cv::CALIB_RATIONAL_MODEL : 0);
    cv::Size size;
    std::vector<Frame> frames;
    Calibration c;
    // A lens bends a tag's edges; the first round fits straight lines to
    // them, each later one takes the camera it found off the edges first.
    for (int round = 1; round <= a.rounds; ++round) {
        if (round > 1) {
            if (!a.quiet && !a.json) std::fprintf(stderr, "round %d: the frames again, the distortion taken off each edge\n", round);
            o.camera = c.camera;
            detector = std::make_unique<Detector>(*family, o);
        }
        frames = read_frames(a, board, *detector, size);
        std::vector<BoardView> views;
        for (const Frame& f : frames) views.push_back(f.view);
        try {
            c = calibrate_camera(views, size.area() > 0 ? size : cv::Size(1, 1), options);
        } catch (const CalibrationError& e) {
            throw Refusal{e.what() + std::string(" (--min-frames, --min-tags)"), cli::kUsage};
        } catch (const DegenerateCalibration& e) {
            throw Refusal{e.what(), cli::kInput};
        }
    }
    if (!a.out_path.empty()) {
        out.add(a.out_path, camera_yaml(c, board, a.timestamp ? utc_now() : ""));
        out.commit();
    }
    if (a.json) std::cout << cli::json_text(report_json(a, board, c, frames)) << "\n";
    else if (!a.quiet) print_report(a, c, frames);
    return cli::kOk;
}

std::string hint(const OutputError& e) {
    return e.reason() == OutputError::Reason::exists ? " (use --force to replace it)" : "";
}

}  // namespace

int main(int argc, char** argv) {
    CLI::App app{"Calibrate a camera from frames of a ChromaTag board: the board's tags found in\n"
                 "every frame, then OpenCV's calibrateCamera; writes the camera as OpenCV's\n"
                 "calibration YAML. docs/calibration.md describes the method.",
                 kProgram};
    Args args;
    add_options(app, args);
    if (const int code = cli::parse(app, argc, argv, kProgram); code >= 0) return code;
    // A signal ends the run at once; the staged camera file goes with it.
    const CancelGuard guard(CancelGuard::Policy::end_now);
    return cli::guarded(kProgram, [&]() -> int {
        try {
            return run(args);
        } catch (const Refusal& r) {
            cli::error(kProgram, r.message);
            return r.code;
        } catch (const OutputError& e) {
            cli::error(kProgram, e.what() + hint(e));
            return cli::kOutput;
        } catch (const std::filesystem::filesystem_error& e) {
            cli::error(kProgram, e.what());
            return cli::kOutput;
        }
    });
}
