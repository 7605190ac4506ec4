// chromatag-bench-detect: the ChromaTag detector against libapriltag on the
// same scenes. Into each of the real photographs Debian's opencv-doc ships,
// at 1280x720 and 1920x1080, it pastes ChromaTags, and into a twin of the
// photograph the black-and-white AprilTags of the same ids, at the same
// places, sizes and perspective. It times both detectors frame by frame,
// counts what each found and what it found that is not there, and prints the
// ratio of their times.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "chromatag/detect.hpp"
#include "chromatag/palette.hpp"
#include "chromatag/tag.hpp"
#include "detect/channels.hpp"

#include "scenes.hpp"
#include "tuning.hpp"

using namespace chromatag;
using chromatag::detect::a_channel;
using chromatag::detect::opponent_channel;
namespace fs = std::filesystem;

namespace {

constexpr int kCellPx = 24;  // print resolution of the pasted tags

cv::Mat draw_print(const CellGrid& g, const Palette& p) {
    const int margin = kCellPx;  // a cell of paper around the quiet zone
    cv::Mat img((g.width + 2) * kCellPx, (g.width + 2) * kCellPx, CV_8UC3, cv::Scalar(255, 255, 255));
    for (int y = 0; y < g.width; ++y)
        for (int x = 0; x < g.width; ++x) {
            const auto& c = p.swatches[g.at(x, y)].srgb;
            img(cv::Rect(margin + x * kCellPx, margin + y * kCellPx, kCellPx, kCellPx))
                .setTo(cv::Scalar(std::round(c[2] * 255), std::round(c[1] * 255), std::round(c[0] * 255)));
        }
    return img;
}

struct Placement {
    TagSpec spec;
    cv::Matx33d H;  // print pixels (continuous) to frame pixels
};

// Pastes `print` through H with 4x4 supersampled coverage.
void paste(cv::Mat& frame, const cv::Mat& print, const cv::Matx33d& H) {
    constexpr int S = 4;
    const cv::Matx33d up(S, 0, 0, 0, S, 0, 0, 0, 1), to_cv(1, 0, -0.5, 0, 1, -0.5, 0, 0, 1), from_cv(1, 0, 0.5, 0, 1, 0.5, 0, 0, 1);
    // Only the frame region the tag covers.
    std::vector<cv::Point2f> corners;
    for (auto [x, y] : {std::pair{0, 0}, {print.cols, 0}, {print.cols, print.rows}, {0, print.rows}}) {
        const cv::Vec3d p = H * cv::Vec3d(x, y, 1);
        corners.emplace_back(static_cast<float>(p[0] / p[2]), static_cast<float>(p[1] / p[2]));
    }
    const cv::Rect box = (cv::boundingRect(corners) + cv::Size(2, 2) - cv::Point(1, 1)) & cv::Rect(0, 0, frame.cols, frame.rows);
    const cv::Matx33d shift(1, 0, -box.x, 0, 1, -box.y, 0, 0, 1);
    const cv::Mat M(to_cv * up * shift * H * from_cv);
    cv::Mat big, mask_big, small, mask;
    cv::warpPerspective(print, big, M, box.size() * S, cv::INTER_LINEAR, cv::BORDER_CONSTANT, cv::Scalar(0, 0, 0));
    cv::warpPerspective(cv::Mat(print.size(), CV_8UC1, cv::Scalar(255)), mask_big, M, box.size() * S, cv::INTER_LINEAR);
    cv::resize(big, small, box.size(), 0, 0, cv::INTER_AREA);
    cv::resize(mask_big, mask, box.size(), 0, 0, cv::INTER_AREA);
    cv::Mat roi = frame(box);
    for (int y = 0; y < roi.rows; ++y)
        for (int x = 0; x < roi.cols; ++x) {
            const float a = mask.at<uchar>(y, x) / 255.0f;
            if (a <= 0) continue;
            cv::Vec3b& d = roi.at<cv::Vec3b>(y, x);
            const cv::Vec3b s = small.at<cv::Vec3b>(y, x);
            for (int c = 0; c < 3; ++c) d[c] = static_cast<uchar>(std::lround(d[c] * (1 - a) + s[c] * a));
        }
}

// A tag `edge` px wide (its size square) centred at `centre`, turned and tilted.
cv::Matx33d placement(cv::Point2d centre, double edge, double roll, double tilt_x, double tilt_y, int width_at_border) {
    const double f = 1000, dist = f * 0.1 / edge;  // a 0.1 m tag at that distance
    const double a = tilt_x, b = tilt_y, c = roll;
    const cv::Matx33d Rx(1, 0, 0, 0, std::cos(a), -std::sin(a), 0, std::sin(a), std::cos(a));
    const cv::Matx33d Ry(std::cos(b), 0, std::sin(b), 0, 1, 0, -std::sin(b), 0, std::cos(b));
    const cv::Matx33d Rz(std::cos(c), -std::sin(c), 0, std::sin(c), std::cos(c), 0, 0, 0, 1);
    const cv::Matx33d R = Rz * Ry * Rx;
    const cv::Matx33d K(f, 0, centre.x, 0, f, centre.y, 0, 0, 1);
    const double k = 0.1 / (width_at_border * kCellPx);
    const double half = (width_at_border + 2 + 2.0) * kCellPx / 2;  // centre of the print (grid + paper)
    const cv::Matx33d A(k, 0, -k * half, 0, k, -k * half, 0, 0, 1);
    const cv::Matx33d Rt(R(0, 0), R(0, 1), 0, R(1, 0), R(1, 1), 0, R(2, 0), R(2, 1), dist);
    return K * Rt * A;
}

struct Tally {
    double seconds = 0;
    int frames = 0, expected = 0, found = 0, false_detections = 0;
};

// Counts what one detector found in a frame against what was pasted there.
void score(Tally& t, const std::vector<Detection>& out, const std::vector<Placement>& tags, bool april) {
    t.expected += static_cast<int>(tags.size());
    std::vector<bool> used(tags.size(), false);
    for (const Detection& d : out) {
        bool ok = false;
        for (std::size_t i = 0; i < tags.size() && !ok; ++i)
            if (!used[i] && d.a.id == static_cast<int>(tags[i].spec.a) && (april || (d.b && d.b->id == static_cast<int>(tags[i].spec.b))))
                used[i] = ok = true;
        ok ? ++t.found : ++t.false_detections;
    }
}

// Times each job `repeats` times on one frame, the jobs taking turns so that
// a slow spell of the machine falls on all of them alike; each job's time
// for the frame is the median of its runs.
void time_frame(const std::vector<std::pair<Tally*, std::function<void()>>>& jobs, int repeats) {
    std::vector<std::vector<double>> runs(jobs.size());
    for (int r = 0; r < repeats; ++r)
        for (std::size_t j = 0; j < jobs.size(); ++j) {
            const auto t0 = std::chrono::steady_clock::now();
            jobs[j].second();
            runs[j].push_back(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
        }
    for (std::size_t j = 0; j < jobs.size(); ++j) {
        std::nth_element(runs[j].begin(), runs[j].begin() + repeats / 2, runs[j].end());
        jobs[j].first->seconds += runs[j][static_cast<std::size_t>(repeats / 2)];
        ++jobs[j].first->frames;
    }
}

// Time a frame, per system and frame size, as bars.
struct Bar {
    std::string label;
    std::vector<double> ms;  // one per system, in the order of `names`
};

void plot(const std::vector<Bar>& bars, const std::vector<std::string>& names, int threads, const char* file) {
    const int n = static_cast<int>(names.size());
    const int W = 900, bar_h = 20, row = 20 + (bar_h + 6) * n, T = 60 + 22 * ((n + 2) / 3), L = 120, R = 110;
    const int H = T + row * static_cast<int>(bars.size()) + 20;
    cv::Mat img(H, W, CV_8UC3, cv::Scalar(255, 255, 255));
    // ChromaTag in orange, AprilTag in greys, as in the other plots.
    const cv::Scalar palette[] = {cv::Scalar(40, 90, 220), cv::Scalar(120, 170, 250), cv::Scalar(30, 30, 30),
                                  cv::Scalar(110, 110, 110), cv::Scalar(170, 170, 170), cv::Scalar(30, 140, 60)};
    const auto colour = [&](int s) {
        const std::string& name = names[static_cast<std::size_t>(s)];
        return palette[name == "ChromaTag" ? 0 : name == "ChromaTag --far" ? 1 : name == "AprilTag, defaults" ? 2 : name == "AprilTag, tuned alike" ? 3 : 4];
    };
    double most = 0;
    for (const Bar& b : bars)
        for (double m : b.ms) most = std::max(most, m);
    const std::string title = "time a frame, ms (" + std::to_string(threads) + (threads == 1 ? " thread" : " threads") +
                              " each; opencv-doc photographs, 3 tags each)";
    cv::putText(img, title, {20, 30}, cv::FONT_HERSHEY_SIMPLEX, 0.6, cv::Scalar(0, 0, 0), 1, cv::LINE_AA);
    for (int s = 0; s < n; ++s)
        cv::putText(img, names[static_cast<std::size_t>(s)], {20 + 290 * (s % 3), 55 + 22 * (s / 3)}, cv::FONT_HERSHEY_SIMPLEX, 0.5,
                    colour(s), 2, cv::LINE_AA);
    for (std::size_t i = 0; i < bars.size(); ++i) {
        const int y = T + row * static_cast<int>(i);
        cv::putText(img, bars[i].label, {20, y + row / 2}, cv::FONT_HERSHEY_SIMPLEX, 0.55, cv::Scalar(60, 60, 60), 1, cv::LINE_AA);
        for (int s = 0; s < n; ++s) {
            const double ms = bars[i].ms[static_cast<std::size_t>(s)];
            const int top = y + 8 + (bar_h + 6) * s, len = static_cast<int>(ms / most * (W - L - R));
            cv::rectangle(img, {L, top}, {L + std::max(1, len), top + bar_h}, colour(s), cv::FILLED);
            char t[32];
            std::snprintf(t, sizeof t, "%.2f", ms);
            cv::putText(img, t, {L + len + 8, top + 15}, cv::FONT_HERSHEY_SIMPLEX, 0.5, colour(s), 1, cv::LINE_AA);
        }
    }
    cv::imwrite(file, img);
}

// One detector under test: what it is handed (the colour scene or the grey
// twin), and what it did.
struct System {
    std::string name;
    std::unique_ptr<Detector> detector;
    bool april = false;
    Tally tally;
    double searched = 0, worst = 0;
    std::string worst_photo;
    int retried = 0, retried_frames = 0;  // regions searched again, and the frames they were in
    int code_b = 0, code_b_frames = 0;    // regions searched for code B, and the frames they were in
};

}  // namespace

// Long, and left so: it is the benchmark's procedure read top to bottom
// (options, the systems compared, the frames of each size, the table and
// the plot), each step used once; its pieces live above.
int main(int argc, char** argv) {
    std::string data = bench::kPhotoFolder;
    int repeats = 5, tags_per_frame = 3;
    int min_diff = kChromaMinWhiteBlackDiff;
    std::optional<int> region_diff;
    std::string plot_file;
    int threads = 1;  // the same count for both systems
    float chroma_decimate = 2.0f;  // libapriltag's default; the a* channel may take more
    std::vector<int> floors = {90, 120, 150, 180, 210};  // AprilTag's floors tried for its fastest
    std::vector<int> chroma_floors;                      // ChromaTag's, likewise (none unless asked)
    bool lab = true, far = false, lightness = false, once = false, no_code_b = false;
    for (int i = 1; i < argc; ++i) {
        const std::string a = argv[i];
        if (a == "--data" && i + 1 < argc) data = argv[++i];
        else if (a == "--repeat" && i + 1 < argc) repeats = std::max(1, std::atoi(argv[++i]));
        else if (a == "--tags" && i + 1 < argc) tags_per_frame = std::max(1, std::atoi(argv[++i]));
        else if (a == "--chroma-decimate" && i + 1 < argc) chroma_decimate = static_cast<float>(std::atof(argv[++i]));
        else if (a == "--min-diff" && i + 1 < argc) min_diff = std::atoi(argv[++i]);
        else if (a == "--region-diff" && i + 1 < argc) region_diff = std::atoi(argv[++i]);
        else if (a == "--plot" && i + 1 < argc) plot_file = argv[++i];
        else if (a == "--threads" && i + 1 < argc) threads = std::clamp(std::atoi(argv[++i]), 1, 64);
        else if (a == "--no-lab") lab = false;
        else if (a == "--far") far = true;
        else if (a == "--lightness") lightness = true;
        else if (a == "--no-retry") once = true;
        else if (a == "--no-code-b") no_code_b = true;
        else if ((a == "--april-floors" || a == "--chroma-floors") && i + 1 < argc) {
            std::vector<int>& list_of = a == "--april-floors" ? floors : chroma_floors;
            list_of.clear();
            for (std::string list = argv[++i]; !list.empty();) {
                const std::size_t comma = list.find(',');
                list_of.push_back(std::clamp(std::atoi(list.substr(0, comma).c_str()), 0, 255));
                list = comma == std::string::npos ? "" : list.substr(comma + 1);
            }
        } else {
            std::fprintf(stderr, "usage: chromatag-bench-detect [--data DIR] [--repeat N] [--tags N] [--chroma-decimate D] [--min-diff LEVELS] [--region-diff LEVELS]\n"
                                 "                              [--april-floors F,...] [--chroma-floors F,...] [--no-lab] [--far] [--lightness] [--no-retry] [--no-code-b]\n"
                                 "                              [--plot FILE.png] [--threads N]\n");
            return 2;
        }
    }
    const std::vector<fs::path> photos = bench::photographs(data);
    if (photos.empty()) {
        std::fprintf(stderr, "no photographs in %s (Debian package opencv-doc)\n", data.c_str());
        return 1;
    }
    // The same threads each, OpenCV's own pool included: the detector's
    // small OpenCV calls (morphology, labelling) would otherwise borrow more.
    cv::setNumThreads(threads);
    const ChromaFamily& family = ChromaFamily::get("tag36h11");
    const Palette colour = choose_palette(Profile::srgb());
    const Palette bw = black_and_white_palette(Profile::srgb());

    // The systems: ChromaTag as it ships (and on the paper's Lab a*);
    // AprilTag with libapriltag's defaults, and tuned alike: the same
    // search-region step, at each floor tried.
    const auto make = [&](std::string name, DetectorOptions o, bool april) {
        o.threads = threads;
        System s;
        s.name = std::move(name);
        s.april = april;
        s.detector = std::make_unique<Detector>(family, o);
        return s;
    };
    std::vector<System> systems;
    DetectorOptions co;
    co.quad_decimate = chroma_decimate;
    co.min_white_black_diff = min_diff;
    co.region_min_diff = region_diff;
    systems.push_back(make("ChromaTag", co, false));
    const std::size_t chroma_default = 0;
    for (int f : chroma_floors) {
        DetectorOptions o = co;
        o.min_white_black_diff = f;
        systems.push_back(make("Chroma " + std::to_string(f), o, false));
    }
    if (once) {
        DetectorOptions o = co;
        find_detector_option("retry_undecoded")->set(o, false);  // chromatag-detect --no-retry-undecoded
        systems.push_back(make("no retry", o, false));
    }
    if (no_code_b) {
        DetectorOptions o = co;
        o.search_code_b = false;  // chromatag-detect --no-search-code-b
        systems.push_back(make("no code B", o, false));
    }
    if (lab) {
        co.channel = ChromaChannel::lab_a;  // the paper's channel, otherwise the same detector
        systems.push_back(make("Chroma a*", co, false));
    }
    if (lightness) {
        DetectorOptions lo = co;
        lo.channel = ChromaChannel::opponent_and_lightness;  // chromatag-detect --channel opponent+lightness
        systems.push_back(make("Chroma +L", lo, false));
    }
    const int gap = bench::opponent_gap(colour), alike_floor = bench::april_floor_alike(colour, min_diff);
    if (far) {
        DetectorOptions fo = co;
        fo.channel = ChromaChannel::opponent;
        fo.quad_decimate = 1, fo.upsample = 2;  // chromatag-detect --far
        systems.push_back(make("Chroma far", fo, false));
        // The same pass for AprilTag, tuned alike as well: the search regions
        // and its floor scaled like ChromaTag's.
        DetectorOptions afo;
        afo.mode = TagMode::april;
        afo.refine_corners = false;  // libapriltag's corners, as below
        afo.min_white_black_diff = alike_floor;
        afo.quad_decimate = 1, afo.upsample = 2;
        systems.push_back(make("April far", afo, true));
    }
    DetectorOptions ao;
    ao.mode = TagMode::april;
    // libapriltag's corners: april mode's refit is the toolkit's, extra work
    // no libapriltag user has, and no search speeds up by it.
    ao.refine_corners = false;
    ao.search_regions = false;
    ao.average_noisy = false;  // libapriltag as it comes
    find_detector_option("retry_undecoded")->set(ao, false);
    systems.push_back(make("April def", ao, true));  // libapriltag's defaults, the same threads
    const std::size_t first_tuned = systems.size();
    ao.search_regions = true;
    // Tuned alike: the means for noisy regions and the second look at
    // undecoded regions too.
    ao.average_noisy = co.average_noisy;
    find_detector_option("retry_undecoded")->set(ao, find_detector_option("retry_undecoded")->get(co));
    ao.min_white_black_diff = alike_floor;
    systems.push_back(make("April =" + std::to_string(alike_floor), ao, true));
    for (int f : floors) {
        if (f == alike_floor) continue;
        ao.min_white_black_diff = f;
        systems.push_back(make("April " + std::to_string(f), ao, true));
    }

    std::printf("chromatag-bench-detect: %zu photographs from %s, %d tags pasted in each, %d timed runs a frame\n"
                "(the systems taking turns; a frame's time is the median of its runs), %d thread(s) each\n",
                photos.size(), data.c_str(), tags_per_frame, repeats, threads);
    std::printf("ChromaTag: BGR frame in, id pairs out, quad_decimate %.1f, min_white_black_diff %d%s.\n"
                "AprilTag: libapriltag on the grey twin (grey conversion timed apart): 'April def' with its defaults\n"
                "(min_white_black_diff 5, the whole frame); 'April =F' tuned alike: the same search regions and floor F, the\n"
                "same share of 255 levels as ChromaTag's floor of its palette's gap (%d levels); 'April F': other floors,\n"
                "the fastest of them that keeps recall at 100%% reported as the fastest AprilTag.\n"
                "With --far: 'Chroma far' is chromatag-detect --far (quad_decimate 1, regions at twice their size),\n"
                "'April far' libapriltag given the same pass, tuned alike (quad_decimate 1, its regions at twice their size).\n\n",
                chroma_decimate, min_diff, lab ? "; 'Chroma a*' the same on Lab a*, as the seed paper has it" : "", gap);
    std::vector<Bar> bars;
    std::vector<std::string> plotted;
    for (cv::Size size : {cv::Size(1280, 720), cv::Size(1920, 1080)}) {
        cv::RNG rng(2026);
        for (System& s : systems) s.tally = {}, s.searched = 0, s.worst = 0, s.worst_photo.clear(), s.retried = s.retried_frames = 0, s.code_b = s.code_b_frames = 0;
        Tally ts, tsl, tg;
        std::vector<double> frame_ms(systems.size());
        std::vector<std::vector<double>> per_frame(systems.size());
        for (const fs::path& path : photos) {
            const cv::Mat photo = cv::imread(path.string(), cv::IMREAD_COLOR);
            if (photo.empty()) continue;
            cv::Mat scene = bench::cover(photo, size), twin = scene.clone();
            std::vector<Placement> tags;
            const double scale = size.height / 720.0;
            for (int n = 0, tries = 0; n < tags_per_frame && tries < 200; ++tries) {
                const double edge = rng.uniform(60.0, 180.0) * scale;
                const cv::Point2d c(rng.uniform(edge, size.width - edge), rng.uniform(edge, size.height - edge));
                bool clear = true;
                for (const Placement& p : tags) {
                    const cv::Vec3d q = p.H * cv::Vec3d((family.total_width() + 4) * kCellPx / 2.0, (family.total_width() + 4) * kCellPx / 2.0, 1);
                    clear = clear && cv::norm(cv::Point2d(q[0] / q[2], q[1] / q[2]) - c) > 2.2 * edge + 40 * scale;
                }
                if (!clear) continue;
                const TagSpec spec{static_cast<std::uint32_t>(rng.uniform(0, 587)), static_cast<std::uint32_t>(rng.uniform(0, 587))};
                const cv::Matx33d H = placement(c, edge, rng.uniform(-3.14, 3.14), rng.uniform(-0.6, 0.6), rng.uniform(-0.6, 0.6),
                                                family.width_at_border());
                paste(scene, draw_print(compose(family, spec), colour), H);
                paste(twin, draw_print(compose(family, {spec.a, spec.a}), bw), H);
                tags.push_back({spec, H});
                ++n;
            }
            cv::Mat grey;
            cv::cvtColor(twin, grey, cv::COLOR_BGR2GRAY);
            // The results, from a first run that also warms each detector.
            for (System& s : systems) {
                DetectStats st;
                score(s.tally, s.detector->detect(s.april ? grey : scene, &st), tags, s.april);
                s.searched += st.searched;
                s.retried += st.retried, s.retried_frames += st.retried > 0;
                s.code_b += st.code_b_regions, s.code_b_frames += st.code_b_regions > 0;
            }
            cv::Mat scratch;
            std::vector<std::pair<Tally*, std::function<void()>>> jobs;
            std::vector<double> before;
            for (System& s : systems) {
                jobs.push_back({&s.tally, [&s, &scene, &grey] { (void)s.detector->detect(s.april ? grey : scene); }});
                before.push_back(s.tally.seconds);
            }
            jobs.push_back({&ts, [&] { (void)opponent_channel(scene); }});
            if (lab) jobs.push_back({&tsl, [&] { (void)a_channel(scene); }});
            jobs.push_back({&tg, [&] { cv::cvtColor(twin, scratch, cv::COLOR_BGR2GRAY); }});
            time_frame(jobs, repeats);
            for (std::size_t i = 0; i < systems.size(); ++i) per_frame[i].push_back(systems[i].tally.seconds - before[i]);
        }
        // The baselines: tuned alike, and the fastest floor that keeps recall
        // at 100% with no false detection; ChromaTag's fastest likewise.
        const auto perfect = [&](std::size_t i) {
            const Tally& t = systems[i].tally;
            return t.found == t.expected && t.false_detections == 0;
        };
        std::size_t tuned = first_tuned - 1, fastest_chroma = chroma_default;  // the defaults, if no floor keeps it
        for (std::size_t i = first_tuned; i < systems.size(); ++i)
            if (perfect(i) && systems[i].tally.seconds < systems[tuned].tally.seconds) tuned = i;
        for (std::size_t i = 0; i <= chroma_floors.size(); ++i)
            if (perfect(i) && systems[i].tally.seconds < systems[fastest_chroma].tally.seconds) fastest_chroma = i;
        const double untuned = systems[first_tuned - 1].tally.seconds, alike = systems[first_tuned].tally.seconds,
                     best = systems[tuned].tally.seconds;
        for (std::size_t i = 0; i < systems.size(); ++i) {
            System& s = systems[i];
            for (std::size_t f = 0; f < per_frame[i].size(); ++f) {
                const double r = per_frame[i][f] / per_frame[first_tuned][f];
                if (!s.april && r > s.worst) s.worst = r, s.worst_photo = photos[f].filename().string();
            }
        }
        std::printf("%-10s %-10s %9s %7s %11s %9s %8s %8s %8s\n", "frame", "system", "ms/frame", "recall", "false dets", "searched",
                    "/alike", "/fastest", "/default");
        for (std::size_t i = 0; i < systems.size(); ++i) {
            const System& s = systems[i];
            const Tally& t = s.tally;
            std::printf("%4dx%-5d %-10s %9.2f %6.1f%% %11d %8.0f%% %8.2f %8.2f %8.2f%s\n", size.width, size.height, s.name.c_str(),
                        1000 * t.seconds / t.frames, 100.0 * t.found / t.expected, t.false_detections,
                        100 * s.searched / std::max(1, t.frames), t.seconds / alike, t.seconds / best, t.seconds / untuned,
                        i == tuned ? "   <- the fastest AprilTag with 100% recall" : i == first_tuned ? "   <- AprilTag tuned alike" : "");
        }
        if (!chroma_floors.empty())
            std::printf("%4dx%-5d %-10s %9.2f   fastest ChromaTag with 100%% recall (%s) over the fastest AprilTag (%s)\n", size.width,
                        size.height, "both tuned", systems[fastest_chroma].tally.seconds / best, systems[fastest_chroma].name.c_str(),
                        systems[tuned].name.c_str());
        for (const System& s : systems)
            if (!s.april)
                std::printf("%4dx%-5d %-10s %9.2f   the worst frame's ratio to AprilTag tuned alike (%s)\n", size.width, size.height,
                            s.name.c_str(), s.worst, s.worst_photo.c_str());
        for (const System& s : systems)
            if (s.retried > 0)
                std::printf("%4dx%-5d %-10s %9d   regions searched again (quads, none decoded), in %d of %d frames\n", size.width,
                            size.height, s.name.c_str(), s.retried, s.retried_frames, s.tally.frames);
        for (const System& s : systems)
            if (s.code_b > 0)
                std::printf("%4dx%-5d %-10s %9d   small regions with no tag searched for code B, in %d of %d frames\n", size.width,
                            size.height, s.name.c_str(), s.code_b, s.code_b_frames, s.tally.frames);
        std::printf("%4dx%-5d %-10s %9.2f   the opponent channel alone\n", size.width, size.height, "opponent",
                    1000 * ts.seconds / std::max(1, ts.frames));
        if (lab)
            std::printf("%4dx%-5d %-10s %9.2f   Lab a* alone, the paper's channel\n", size.width, size.height, "a* only",
                        1000 * tsl.seconds / std::max(1, tsl.frames));
        std::printf("%4dx%-5d %-10s %9.2f   (BGR to grey for AprilTag, not counted above)\n\n", size.width, size.height, "grey",
                    1000 * tg.seconds / std::max(1, tg.frames));
        Bar bar{std::to_string(size.width) + "x" + std::to_string(size.height), {}};
        // ChromaTag as it ships (and --far), AprilTag with its defaults, tuned
        // alike and at its fastest floor; libapriltag given --far's pass is
        // off this scale (the table has it).
        plotted.clear();
        for (std::size_t i = 0; i < first_tuned; ++i) {
            const std::string& n = systems[i].name;
            if (i != chroma_default && n != "Chroma far" && i != first_tuned - 1) continue;
            bar.ms.push_back(1000 * systems[i].tally.seconds / systems[i].tally.frames);
            plotted.push_back(i == first_tuned - 1 ? std::string("AprilTag, defaults") : n == "Chroma far" ? "ChromaTag --far" : "ChromaTag");
        }
        bar.ms.push_back(1000 * alike / systems[first_tuned].tally.frames);
        plotted.push_back("AprilTag, tuned alike");
        bar.ms.push_back(1000 * best / systems[tuned].tally.frames);
        plotted.push_back("AprilTag, fastest floor");
        bars.push_back(bar);
    }
    if (!plot_file.empty()) {
        plot(bars, plotted, threads, plot_file.c_str());
        std::printf("plot: %s\n", plot_file.c_str());
    }
    std::printf("/alike: time over AprilTag tuned alike (target for ChromaTag: at most 0.33, with 100%% recall and no false\n"
                "detection); /fastest: over the fastest AprilTag floor with 100%% recall; /default: over libapriltag's defaults\n");
    return 0;
}
