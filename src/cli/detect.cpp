// chromatag-detect: find ChromaTags (or plain AprilTags) in images.
#include <CLI/CLI.hpp>

#include <cstdio>
#include <filesystem>
#include <iostream>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>

#include "chromatag/detect.hpp"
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
    j["b"] = d.b ? read_json(*d.b) : nlohmann::ordered_json(nullptr);
    for (const auto& c : d.corners) j["corners"].push_back({c.x, c.y});
    j["centre"] = {d.centre.x, d.centre.y};
    return j;
}

void print_detection(const Detection& d) {
    const std::string ids = d.b ? std::to_string(d.a.id) + ":" + std::to_string(d.b->id) : std::to_string(d.a.id);
    std::printf("  %-9s a: id %d, hamming %d, margin %.1f", ids.c_str(), d.a.id, d.a.hamming, d.a.margin);
    if (d.b) std::printf("   b: id %d, hamming %d, margin %.1f", d.b->id, d.b->hamming, d.b->margin);
    std::printf("\n            corners");
    for (const auto& c : d.corners) std::printf(" (%.2f, %.2f)", c.x, c.y);
    std::printf("\n");
}

}  // namespace

int main(int argc, char** argv) {
    CLI::App app{"Find ChromaTags in images: libapriltag on the a* channel, then the b* code\n"
                 "read inside each quad found there, 180 degrees from the a* code.",
                 kProgram};
    app.footer("Examples:\n"
               "  chromatag-detect photo.jpg\n"
               "  chromatag-detect --json chromatag-out/sheet.png\n"
               "  chromatag-detect --mode april --family tag36h11 bw.png   plain AprilTags, same output\n"
               "\nPrints per tag the id pair (A:B), per channel the hamming distance and decision\n"
               "margin, and the four corners in pixels (libapriltag's order).\n"
               "Exit codes: 0 done, 2 bad usage, 3 an image could not be read.");
    std::vector<std::string> images;
    std::string family_name = "tag36h11", mode = "chroma";
    DetectorOptions options;
    bool json = false;
    app.add_option("images", images, "Image files")->required();
    app.add_option("--family", family_name, "AprilTag family")->capture_default_str();
    app.add_option("--mode", mode, "chroma: ChromaTags; april: black-and-white AprilTags")
        ->check(CLI::IsMember({"chroma", "april"}))
        ->capture_default_str();
    app.add_option("--threads", options.threads, "Detector threads")->check(CLI::Range(1, 64))->capture_default_str();
    app.add_option("--decimate", options.quad_decimate, "libapriltag quad_decimate")
        ->check(CLI::Range(1.0, 8.0))
        ->capture_default_str();
    app.add_option("--max-hamming", options.max_hamming, "Bits corrected per channel")
        ->check(CLI::Range(0, 3))
        ->capture_default_str();
    app.add_flag("--json", json, "JSON on stdout");
    app.set_version_flag("--version", std::string(kProgram) + " " + kVersion);
    if (const int code = cli::parse(app, argc, argv, kProgram); code >= 0) return code;
    options.mode = mode == "april" ? DetectMode::april : DetectMode::chroma;

    std::unique_ptr<Detector> detector;
    try {
        detector = std::make_unique<Detector>(ChromaFamily::get(family_name), options);
    } catch (const std::exception& e) {
        cli::error(kProgram, e.what());
        return cli::kUsage;
    }

    int exit_code = cli::kOk;
    nlohmann::ordered_json report = nlohmann::ordered_json::array();
    for (const std::string& path : images) {
        cv::Mat frame;
        std::string problem;
        if (!std::filesystem::is_regular_file(path)) problem = "no such file";
        else {
            frame = cv::imread(path, options.mode == DetectMode::april ? cv::IMREAD_GRAYSCALE : cv::IMREAD_COLOR);
            if (frame.empty()) problem = "not a readable image";
        }
        if (!problem.empty()) {
            cli::error(kProgram, path + ": " + problem);
            exit_code = cli::kInput;
            continue;
        }
        DetectStats stats;
        const std::vector<Detection> found = detector->detect(frame, &stats);
        if (json) {
            nlohmann::ordered_json j;
            j["file"] = path;
            j["width"] = frame.cols;
            j["height"] = frame.rows;
            j["detections"] = nlohmann::ordered_json::array();
            for (const Detection& d : found) j["detections"].push_back(detection_json(d));
            j["stats"] = {{"quads_a", stats.quads_a}, {"rejected_b", stats.rejected_b},
                          {"rejected_rotation", stats.rejected_rotation}};
            report.push_back(j);
        } else {
            std::printf("%s: %zu tag%s\n", path.c_str(), found.size(), found.size() == 1 ? "" : "s");
            for (const Detection& d : found) print_detection(d);
        }
    }
    if (json) std::cout << report.dump(2) << "\n";
    return exit_code;
}
