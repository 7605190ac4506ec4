// chromatag-bench-track: detection in a sequence, the Tracker against the
// whole-frame search of every frame, on simulated video. A camera at 30
// frames/s pans past a page (a board, or a sheet of single tags) laid on a
// photograph, so that tags come into view and leave it; each frame is the
// mean, in linear light, of sub-frames over the exposure (motion blur),
// then the camera's noise and JPEG. Prints the time of the frames after the
// first against the whole-frame search's, the tags each found, and how many
// frames late the tracker finds a tag the whole-frame search finds.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <map>
#include <set>
#include <string>
#include <vector>

#include <opencv2/calib3d.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "bench_camera.hpp"
#include "chromatag/render.hpp"
#include "chromatag/sheet.hpp"
#include "chromatag/simulate.hpp"
#include "chromatag/track.hpp"
#include "scenes.hpp"

using namespace chromatag;

namespace {

constexpr double kDpi = 100;
constexpr double kPpm = kDpi / 25.4;
constexpr double kPosterMm[2] = {900, 600};
constexpr int kSubFrames = 4;

struct Sequence {
    std::string name;
    std::set<int> printed;  // code A ids on the page
    std::vector<cv::Mat> frames;
};

// The page as printed (sRGB), on a photograph: the poster the camera pans over.
cv::Mat poster(const SheetRequest& request, const cv::Mat& photo) {
    const Sheet sheet = make_sheet(request);
    const std::vector<std::uint8_t> png = render_png(sheet, 0, kDpi);
    const cv::Mat page = cv::imdecode(png, cv::IMREAD_COLOR);
    cv::Mat p = bench::cover(photo, cv::Size(static_cast<int>(kPosterMm[0] * kPpm), static_cast<int>(kPosterMm[1] * kPpm)));
    page.copyTo(p(cv::Rect((p.cols - page.cols) / 2, (p.rows - page.rows) / 2, page.cols, page.rows)));
    return p;
}

// Frame i of n: the camera 0.6 m from the poster, panning 0.9 m across it
// left to right (10 mm a frame at 90 frames, 3 s: the page comes into view
// from the right and leaves on the left) with a slight bob and yaw; the
// shutter open a quarter of the frame interval.
void pose_at(double i, int n, cv::Vec3d& rvec, cv::Vec3d& tvec) {
    const double s = i / (n - 1);
    const double cx = kPosterMm[0] / 2000 + (s - 0.5) * 0.9, cy = kPosterMm[1] / 2000 + 0.02 * std::sin(6 * s);
    const double yaw = 0.08 * std::sin(4 * s);
    cv::Matx33d R;
    cv::Rodrigues(cv::Vec3d(0, yaw, 0), R);
    rvec = cv::Vec3d(0, yaw, 0);
    tvec = -(R * cv::Vec3d(cx, cy, -0.6));
}

Sequence render_sequence(const std::string& name, const SheetRequest& request, const cv::Mat& photo, const ViewRenderer& renderer,
                         int n, std::uint64_t seed) {
    Sequence q;
    q.name = name;
    const Sheet sheet = make_sheet(request);
    for (const auto& page : sheet.pages)
        for (const auto& t : page.tags) q.printed.insert(static_cast<int>(t.spec.a));
    const cv::Mat print = poster(request, photo);
    Capture clean, camera;
    camera.noise = 0.01;
    camera.jpeg_quality = 90;
    for (int i = 0; i < n; ++i) {
        std::fprintf(stderr, "\r%s: frame %d/%d", name.c_str(), i + 1, n);
        cv::Mat sum;
        for (int k = 0; k < kSubFrames; ++k) {
            cv::Vec3d rvec, tvec;
            pose_at(i + 0.25 * (k + 0.5) / kSubFrames, n, rvec, tvec);
            cv::Mat sub = renderer.render(print, kPpm, rvec, tvec, clean, seed + static_cast<std::uint64_t>(i));
            sub.convertTo(sub, CV_32F, 1.0 / 255);
            // sRGB to linear, summed.
            cv::Mat lin(sub.size(), CV_32FC3);
            sub.forEach<cv::Vec3f>([&](const cv::Vec3f& v, const int* at) {
                cv::Vec3f& o = lin.at<cv::Vec3f>(at[0], at[1]);
                for (int c = 0; c < 3; ++c) o[c] = v[c] <= 0.04045f ? v[c] / 12.92f : std::pow((v[c] + 0.055f) / 1.055f, 2.4f);
            });
            if (sum.empty()) sum = lin;
            else sum += lin;
        }
        sum /= kSubFrames;
        sum.forEach<cv::Vec3f>([](cv::Vec3f& v, const int*) {
            for (int c = 0; c < 3; ++c) v[c] = v[c] <= 0.0031308f ? 12.92f * v[c] : 1.055f * std::pow(v[c], 1 / 2.4f) - 0.055f;
        });
        cv::Mat frame;
        sum.convertTo(frame, CV_8UC3, 255);
        q.frames.push_back(simulate_camera(frame, camera, seed + 1000 + static_cast<std::uint64_t>(i)));
    }
    std::fprintf(stderr, "\n");
    return q;
}

std::set<int> ids_of(const std::vector<Detection>& found) {
    std::set<int> s;
    for (const Detection& d : found) s.insert(d.a.id);
    return s;
}

struct Run {
    std::vector<double> seconds;           // each frame's
    std::vector<std::set<int>> found;       // each frame's code A ids
    std::vector<Searched> searched;
};

// Wall time; with CHROMATAG_BENCH_CPU set, the process's CPU time instead
// (steadier on a busy machine, the same on one thread).
double now() {
    if (std::getenv("CHROMATAG_BENCH_CPU")) {
        timespec t{};
        clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
        return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
    }
    return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

template <typename Detect>
Run run(const Sequence& q, int repeat, Detect detect_one) {
    Run r;
    r.seconds.assign(q.frames.size(), 1e9);
    for (int k = 0; k < repeat; ++k) {
        r.found.clear(), r.searched.clear();
        for (std::size_t i = 0; i < q.frames.size(); ++i) {
            Searched how = Searched::whole;
            const double t0 = now();
            const std::vector<Detection> found = detect_one(q.frames[i], i, how);
            r.seconds[i] = std::min(r.seconds[i], now() - t0);
            r.found.push_back(ids_of(found));
            r.searched.push_back(how);
        }
    }
    return r;
}

}  // namespace

int main(int argc, char** argv) {
    int frames = 90, repeat = 3, whole_every = TrackOptions{}.whole_every;
    std::string data = bench::kPhotoFolder, save;
    for (int i = 1; i < argc; ++i) {
        const std::string a = argv[i];
        if (a == "--frames" && i + 1 < argc) frames = std::atoi(argv[++i]);
        else if (a == "--repeat" && i + 1 < argc) repeat = std::atoi(argv[++i]);
        else if (a == "--whole-every" && i + 1 < argc) whole_every = std::atoi(argv[++i]);
        else if (a == "--data" && i + 1 < argc) data = argv[++i];
        else if (a == "--save" && i + 1 < argc) save = argv[++i];
        else {
            std::fprintf(stderr, "usage: chromatag-bench-track [--frames N] [--repeat N] [--whole-every N] [--data DIR] [--save FRAME.png]\n");
            return 2;
        }
    }
    if (frames < 2 || repeat < 1) {
        std::fprintf(stderr, "chromatag-bench-track: --frames must be at least 2 and --repeat at least 1\n");
        return 2;
    }
    const cv::Mat photo = cv::imread(data + "/fruits.jpg", cv::IMREAD_COLOR);
    if (photo.empty()) {
        std::fprintf(stderr, "chromatag-bench-track: no %s/fruits.jpg (Debian package opencv-doc)\n", data.c_str());
        return 1;
    }
    const ViewRenderer renderer(bench_camera(), 2);
    SheetRequest board;
    board.board = "4x6", board.size = "3cm", board.ids = "0-23";
    SheetRequest single;
    single.size = "4cm", single.ids = "30-35";
    std::vector<Sequence> sequences;
    sequences.push_back(render_sequence("board 4x6, 3 cm tags", board, photo, renderer, frames, 11));
    sequences.push_back(render_sequence("single tags, 4 cm", single, photo, renderer, frames, 12));
    if (!save.empty()) cv::imwrite(save, sequences[0].frames[static_cast<std::size_t>(frames / 2)]);

    std::printf("chromatag-bench-track: %d frames a sequence at 30 frames/s, %dx%d (the bench camera), the camera 0.6 m from a\n"
                "page on a photograph (fruits.jpg), panning 0.9 m past it; motion blur over a quarter of the frame interval,\n"
                "then noise 0.01 and JPEG 90 (4:2:0). The tracker searches the whole frame every %d frames and when a tag is\n"
                "lost; times are the best of %d runs, of the frames after the first.\n\n",
                frames, bench_camera().image_size.width, bench_camera().image_size.height, whole_every, repeat);
    std::printf("| sequence | threads | whole frame, ms | tracked, ms | ratio | frames searched whole | tag-frames found, whole / tracked | "
                "missed by tracking | frames late, mean / worst | false |\n| --- | --- | --- | --- | --- | --- | --- | --- | --- | --- |\n");
    for (const Sequence& q : sequences)
        for (const int threads : {1, 2}) {
            DetectorOptions o;
            o.threads = threads;
            Detector whole(ChromaFamily::get("tag36h11"), o), seeded(ChromaFamily::get("tag36h11"), o);
            TrackOptions to;
            to.whole_every = whole_every;
            const Run a = run(q, repeat, [&](const cv::Mat& f, std::size_t, Searched&) { return whole.detect(f); });
            Tracker tracker(seeded, to);
            const Run b = run(q, repeat, [&](const cv::Mat& f, std::size_t i, Searched& how) {
                if (i == 0) tracker.reset();
                return tracker.detect(f, nullptr, &how);
            });
            double ta = 0, tb = 0, t_tracked = 0;
            int found_a = 0, found_b = 0, missed = 0, whole_frames = 0, false_ids = 0, tracked = 0;
            for (std::size_t i = 1; i < q.frames.size(); ++i) {
                ta += a.seconds[i], tb += b.seconds[i];
                if (b.searched[i] == Searched::tracked) t_tracked += b.seconds[i], ++tracked;
            }
            std::fprintf(stderr, "%s, %d threads: the tracked frames alone %.2f ms\n", q.name.c_str(), threads,
                         tracked ? 1000 * t_tracked / tracked : 0.0);
            // A tag's delay: from the first frame of a run of frames the
            // whole search finds it in to the first the tracker does.
            std::vector<int> late;
            std::map<int, int> since;  // id -> first frame of its current run in a
            for (std::size_t i = 0; i < q.frames.size(); ++i) {
                found_a += static_cast<int>(a.found[i].size()), found_b += static_cast<int>(b.found[i].size());
                whole_frames += b.searched[i] != Searched::tracked;
                for (int id : b.found[i]) false_ids += !q.printed.count(id);
                for (int id : a.found[i]) {
                    missed += !b.found[i].count(id);
                    if (!since.count(id)) since[id] = static_cast<int>(i);
                    if (b.found[i].count(id) && since[id] >= 0) late.push_back(static_cast<int>(i) - since[id]), since[id] = -1;
                }
                for (auto it = since.begin(); it != since.end();)  // a run ended: the tag left the view
                    it = a.found[i].count(it->first) ? std::next(it) : since.erase(it);
            }
            double mean_late = 0;
            int worst_late = 0;
            for (int l : late) mean_late += l, worst_late = std::max(worst_late, l);
            if (!late.empty()) mean_late /= static_cast<double>(late.size());
            const double n = static_cast<double>(q.frames.size() - 1);
            std::printf("| %s | %d | %.2f | %.2f | %.2f | %d of %zu | %d / %d | %d | %.2f / %d | %d |\n", q.name.c_str(), threads,
                        1000 * ta / n, 1000 * tb / n, tb / ta, whole_frames, q.frames.size(), found_a, found_b, missed, mean_late,
                        worst_late, false_ids);
        }
    std::printf("\nmissed by tracking: tag-frames the whole-frame search found and the tracker did not (a tag new to the view,\n"
                "before the next whole search); frames late: for each time a tag comes into the whole search's view, the frames\n"
                "until the tracker finds it too (at most whole_every - 1 = %d by construction).\n",
                whole_every - 1);
    return 0;
}
