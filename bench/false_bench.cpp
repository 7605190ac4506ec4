// chromatag-bench-false: false detections on scenes without tags. The real
// photographs Debian's opencv-doc ships, at 1280x720 and 1920x1080, each as
// it is and through the camera of every capture of the simulation presets
// (simulate_camera: light, white balance, exposure, blur, noise, Bayer,
// JPEG), go to both detectors: ChromaTag on the colour frame, AprilTag on
// its grey twin, tag36h11 at max_hamming 2. There is no tag in any of
// them, so everything reported is false.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <map>
#include <string>
#include <tuple>
#include <vector>

#if defined(__GLIBC__)
#include <malloc.h>
#endif

#include <opencv2/core/utility.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "chromatag/detect.hpp"
#include "chromatag/palette.hpp"
#include "chromatag/simulate.hpp"

#include "scenes.hpp"
#include "tuning.hpp"

using namespace chromatag;
namespace fs = std::filesystem;

namespace {

// A row of the table: the photographs as they are, or one preset.
struct Row {
    std::string name;
    int frames = 0, chroma = 0, a_only = 0, april = 0, april_alike = 0;
};

// One frame to make of each photograph: as it is (no capture), or a
// preset's capture through the camera.
struct Job {
    std::size_t row;
    const Capture* capture;  // null: as it is
};

// What simulate_camera reads of a capture without noise: two such captures
// that agree on it make the same frame.
using CameraSettings = std::tuple<int, bool, double, double, bool, int>;

CameraSettings camera_of(const Capture& c) {
    return {static_cast<int>(c.illuminant), c.white_balance, c.exposure_ev, c.blur_sigma_px, c.bayer, c.jpeg_quality};
}

struct Found {
    std::vector<Detection> chroma, april, april_alike;
};

bool parse_sizes(std::string list, std::vector<cv::Size>& sizes) {
    sizes.clear();
    while (!list.empty()) {
        const std::size_t comma = list.find(',');
        const std::string s = list.substr(0, comma);
        if (s == "720") sizes.emplace_back(1280, 720);
        else if (s == "1080") sizes.emplace_back(1920, 1080);
        else return false;
        list = comma == std::string::npos ? "" : list.substr(comma + 1);
    }
    return !sizes.empty();
}

}  // namespace

// Long, and left so: the benchmark's procedure top to bottom (options, the
// frames of each size through each preset, the table), each step used once.
int main(int argc, char** argv) {
    std::string data = bench::kPhotoFolder;
    std::vector<cv::Size> sizes = {cv::Size(1280, 720), cv::Size(1920, 1080)};
    bool quick = false, lightness = false, once = false;
    for (int i = 1; i < argc; ++i) {
        const std::string a = argv[i];
        if (a == "--data" && i + 1 < argc) data = argv[++i];
        else if (a == "--sizes" && i + 1 < argc && parse_sizes(argv[++i], sizes)) continue;
        else if (a == "--quick") quick = true;
        else if (a == "--lightness") lightness = true;
        else if (a == "--no-retry") once = true;
        else {
            std::fprintf(stderr, "usage: chromatag-bench-false [--data DIR] [--sizes 720,1080] [--quick] [--lightness] [--no-retry]\n");
            return 2;
        }
    }
    const std::vector<fs::path> photos = bench::photographs(data);
    if (photos.empty()) {
        std::fprintf(stderr, "no photographs in %s (Debian package opencv-doc)\n", data.c_str());
        return 1;
    }
    // One thread, OpenCV's own pool included, as the other benches run.
    cv::setNumThreads(1);
#if defined(__GLIBC__)
    // Each capture allocates and frees float frames of up to 25 MB: keep the
    // freed memory, else page faults take most of the run.
    mallopt(M_MMAP_THRESHOLD, 32 << 20);
    mallopt(M_TRIM_THRESHOLD, 1 << 30);
#endif
    const ChromaFamily& family = ChromaFamily::get("tag36h11");
    DetectorOptions co;  // the defaults: chroma mode, code-A-only tags reported
    if (lightness) co.channel = ChromaChannel::opponent_and_lightness;  // --channel opponent+lightness
    find_detector_option("retry_undecoded")->set(co, !once);  // --no-retry-undecoded
    co.max_hamming = 2;
    DetectorOptions ao;
    ao.mode = TagMode::april;
    ao.max_hamming = 2;
    // And tuned alike, as chromatag-bench-detect tunes it: the floor that is
    // the same share of 255 as ChromaTag's default floor of its palette's gap.
    DetectorOptions alike = ao;
    alike.min_white_black_diff = bench::april_floor_alike(choose_palette(Profile::srgb()), 30);
    Detector chroma(family, co), april(family, ao), april_alike(family, alike);

    std::vector<Row> rows = {{"as is", 0, 0, 0, 0, 0}};
    std::vector<Job> jobs = {{0, nullptr}};
    if (!quick)
        for (const SimPreset& p : simulation_presets()) {
            if (p.name == "distance" || p.name == "default") continue;  // geometry only, or repeats
            rows.push_back({p.name, 0, 0, 0, 0, 0});
            for (const Capture& c : p.captures) jobs.push_back({rows.size() - 1, &c});
        }

    std::printf("chromatag-bench-false: %zu photographs from %s without tags, %s; tag36h11, max_hamming 2.\n"
                "ChromaTag: the detector's defaults%s on the BGR frame (tags with code A alone count too);\n"
                "AprilTag: april mode on the grey frame, at its default floor and tuned alike (floor %d). Every detection is false.\n\n",
                photos.size(), data.c_str(),
                quick ? "as they are" : "as they are and through every capture of the presets but distance and default",
                lightness ? " but the channel, opponent+lightness" : once ? " but --no-retry-undecoded" : "", *alike.min_white_black_diff);
    const auto t0 = std::chrono::steady_clock::now();
    std::vector<std::string> found;
    std::vector<Row> totals;
    int detected = 0;  // frames made and detected, not reused
    for (cv::Size size : sizes) {
        Row total{std::to_string(size.width) + "x" + std::to_string(size.height), 0, 0, 0, 0, 0};
        for (std::size_t p = 0; p < photos.size(); ++p) {
            const cv::Mat photo = cv::imread(photos[p].string(), cv::IMREAD_COLOR);
            if (photo.empty()) continue;
            const cv::Mat scene = bench::cover(photo, size);
            std::map<CameraSettings, Found> seen;  // this photograph's noiseless frames, by camera
            for (std::size_t j = 0; j < jobs.size(); ++j) {
                const Job& job = jobs[j];
                const bool same = job.capture && job.capture->noise == 0 && seen.count(camera_of(*job.capture));
                Found out;
                if (same) {
                    out = seen[camera_of(*job.capture)];
                } else {
                    const cv::Mat frame = job.capture ? simulate_camera(scene, *job.capture, 1000 * p + j) : scene;
                    cv::Mat grey;
                    cv::cvtColor(frame, grey, cv::COLOR_BGR2GRAY);
                    out = {chroma.detect(frame), april.detect(grey), april_alike.detect(grey)};
                    ++detected;
                    if (job.capture && job.capture->noise == 0) seen[camera_of(*job.capture)] = out;
                }
                Row& row = rows[job.row];
                ++row.frames, ++total.frames;
                const std::string where = photos[p].filename().string() + " " + total.name + " " + rows[job.row].name +
                                          (job.capture ? " / " + job.capture->name : "");
                char line[160];
                for (const Detection& d : out.chroma) {
                    ++row.chroma, ++total.chroma;
                    if (!d.b) ++row.a_only, ++total.a_only;
                    if (d.b)
                        std::snprintf(line, sizeof line, "id %d:%d, hamming %d+%d", d.a.id, d.b->id, d.a.hamming, d.b->hamming);
                    else
                        std::snprintf(line, sizeof line, "id %d (code A only), hamming %d", d.a.id, d.a.hamming);
                    found.push_back("ChromaTag | " + where + " | " + line);
                }
                for (const Detection& d : out.april) {
                    ++row.april, ++total.april;
                    std::snprintf(line, sizeof line, "id %d, hamming %d", d.a.id, d.a.hamming);
                    found.push_back("AprilTag | " + where + " | " + line);
                }
                for (const Detection& d : out.april_alike) {
                    ++row.april_alike, ++total.april_alike;
                    std::snprintf(line, sizeof line, "id %d, hamming %d", d.a.id, d.a.hamming);
                    found.push_back("AprilTag tuned alike | " + where + " | " + line);
                }
            }
        }
        totals.push_back(total);
    }
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();

    std::printf("| preset | frames | ChromaTag false | of them code A only | AprilTag false, tuned alike (floor %d) | AprilTag false, default floor |\n"
                "| --- | --- | --- | --- | --- | --- |\n", *alike.min_white_black_diff);
    Row all{"total", 0, 0, 0, 0, 0};
    const auto print = [](const std::string& name, const Row& r) {
        std::printf("| %s | %d | %d | %d | %d | %d |\n", name.c_str(), r.frames, r.chroma, r.a_only, r.april_alike, r.april);
    };
    for (const Row& r : rows) {
        print(r.name, r);
        all.frames += r.frames, all.chroma += r.chroma, all.a_only += r.a_only, all.april += r.april, all.april_alike += r.april_alike;
    }
    if (totals.size() > 1)
        for (const Row& r : totals) print("total " + r.name, r);
    print("**total**", all);
    std::printf("\n%zu false detections%s\n", found.size(), found.empty() ? "." : " (system | photo, frame, preset / capture | ids):");
    for (const std::string& f : found) std::printf("- %s\n", f.c_str());
    std::printf("\n%d frames, %d of them made and detected (the rest repeat a noiseless camera already run on the same\n"
                "photograph: simulate_camera ignores the geometry), in %.0f s, one thread\n", all.frames, detected, seconds);
    return 0;
}
