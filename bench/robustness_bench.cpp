// chromatag-bench-robustness: ChromaTag and AprilTag through the same
// simulated prints and captures, condition by condition. Both systems get
// the same tags (code A of each ChromaTag is its twin AprilTag's code), the
// same geometry and the same seeds; a capture counts as decoded when the
// detector reports the right ids. Prints markdown tables and writes a plot
// of detection rate against tag edge in pixels.
#include <algorithm>
#include <cstdio>
#include <string>
#include <vector>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "chromatag/detect.hpp"
#include "chromatag/palette.hpp"
#include "chromatag/simulate.hpp"
#include "chromatag/tag.hpp"

using namespace chromatag;

namespace {

constexpr int kPx = 24;  // print pixels a cell

struct Print {
    cv::Mat img;
    std::array<cv::Point2d, 4> corners;
};

// The tag face on with two cells of paper around it.
Print print_of(const CellGrid& g, const Palette& p, int border_offset, int width_at_border) {
    const int margin = 2 * kPx;
    Print out{cv::Mat((g.width) * kPx + 2 * margin, g.width * kPx + 2 * margin, CV_8UC3, cv::Scalar(255, 255, 255)), {}};
    for (int y = 0; y < g.width; ++y)
        for (int x = 0; x < g.width; ++x) {
            const auto& c = p.swatches[g.at(x, y)].srgb;
            out.img(cv::Rect(margin + x * kPx, margin + y * kPx, kPx, kPx))
                .setTo(cv::Scalar(std::round(c[2] * 255), std::round(c[1] * 255), std::round(c[0] * 255)));
        }
    const double a = margin + border_offset * kPx - 0.5, b = a + width_at_border * kPx;  // OpenCV pixel convention
    out.corners = {cv::Point2d(a, a), {b, a}, {b, b}, {a, b}};
    return out;
}

struct System {
    const char* name;
    bool april;
    Detector* detector;
    std::vector<Print> prints;
};

// What a detector made of one capture: code A found (the quad and the id a
// user's pipeline needs first), and the whole pair read.
struct Outcome {
    bool found = false, pair = false;
};

Outcome decoded(System& s, const SimFrame& f, TagSpec spec) {
    cv::Mat frame = f.bgr;
    if (s.april) cv::cvtColor(f.bgr, frame, cv::COLOR_BGR2GRAY);
    Outcome o;
    for (const Detection& d : s.detector->detect(frame)) {
        if (d.a.id != static_cast<int>(spec.a)) continue;
        o.found = true;
        o.pair = o.pair || s.april || (d.b && d.b->id == static_cast<int>(spec.b));
    }
    return o;
}

struct Rate {
    double found = 0, pair = 0;
};

// With `jitter`, each tag turned and moved by its own random amount: small
// tags at every phase against the pixel grid, not only the one the tag
// centre on a pixel corner gives.
Rate rate(System& s, const std::vector<TagSpec>& specs, const Capture& c, std::uint64_t seed, bool jitter = false) {
    int found = 0, pair = 0;
    for (std::size_t i = 0; i < specs.size(); ++i) {
        Capture ci = c;
        if (jitter) {
            cv::RNG rng(seed + i);
            ci.roll_deg = rng.uniform(-180.0, 180.0);
            ci.shift_px = {rng.uniform(-0.5, 0.5), rng.uniform(-0.5, 0.5)};
        }
        const Outcome o = decoded(s, simulate_capture(s.prints[i].img, s.prints[i].corners, ci, seed + i), specs[i]);
        found += o.found, pair += o.pair;
    }
    const double n = static_cast<double>(specs.size());
    return {found / n, pair / n};
}

void plot(const std::vector<double>& edges, const std::vector<std::vector<double>>& rates, const std::vector<std::string>& names,
          const char* file) {
    const int W = 900, H = 560, L = 80, R = 30, T = 50, B = 70;
    cv::Mat img(H, W, CV_8UC3, cv::Scalar(255, 255, 255));
    const double emax = *std::max_element(edges.begin(), edges.end());
    const auto X = [&](double e) { return static_cast<int>(L + e / emax * (W - L - R)); };
    const auto Y = [&](double r) { return static_cast<int>(H - B - r * (H - T - B)); };
    for (int i = 0; i <= 10; ++i) {
        cv::line(img, {L, Y(i / 10.0)}, {W - R, Y(i / 10.0)}, cv::Scalar(225, 225, 225), 1);
        cv::putText(img, std::to_string(i * 10) + "%", {12, Y(i / 10.0) + 5}, cv::FONT_HERSHEY_SIMPLEX, 0.45, cv::Scalar(60, 60, 60), 1, cv::LINE_AA);
    }
    for (double e : edges) {
        cv::line(img, {X(e), H - B}, {X(e), H - B + 6}, cv::Scalar(60, 60, 60), 1);
        if (static_cast<int>(e) % 2 == 1) continue;  // room for the labels
        char t[16];
        std::snprintf(t, sizeof t, "%.0f", e);
        cv::putText(img, t, {X(e) - 8, H - B + 24}, cv::FONT_HERSHEY_SIMPLEX, 0.45, cv::Scalar(60, 60, 60), 1, cv::LINE_AA);
    }
    const cv::Scalar colours[] = {cv::Scalar(40, 90, 220), cv::Scalar(30, 30, 30), cv::Scalar(120, 170, 250), cv::Scalar(150, 150, 150),
                                  cv::Scalar(90, 160, 90)};
    for (std::size_t s = 0; s < rates.size(); ++s) {
        for (std::size_t i = 0; i + 1 < edges.size(); ++i)
            cv::line(img, {X(edges[i]), Y(rates[s][i])}, {X(edges[i + 1]), Y(rates[s][i + 1])}, colours[s % 5], 2, cv::LINE_AA);
        for (std::size_t i = 0; i < edges.size(); ++i) cv::circle(img, {X(edges[i]), Y(rates[s][i])}, 4, colours[s % 5], -1, cv::LINE_AA);
        cv::putText(img, names[s], {W - 330, H - B - 140 + 26 * static_cast<int>(s)}, cv::FONT_HERSHEY_SIMPLEX, 0.6, colours[s % 5], 2,
                    cv::LINE_AA);
    }
    cv::putText(img, "share of tags found against tag edge (px): D65, frontal, any roll and phase, clean", {L, 30}, cv::FONT_HERSHEY_SIMPLEX,
                0.6, cv::Scalar(0, 0, 0), 1, cv::LINE_AA);
    cv::putText(img, "tag edge in pixels (the size square)", {W / 2 - 150, H - 20}, cv::FONT_HERSHEY_SIMPLEX, 0.55,
                cv::Scalar(0, 0, 0), 1, cv::LINE_AA);
    cv::imwrite(file, img);
}

// Both systems' rates for each capture of the `hard` preset, as paired bars.
void plot_hard(const std::vector<std::string>& names, const std::vector<std::array<double, 2>>& rates, const char* file) {
    const int row = 56, L = 20, T = 60, W = 900, H = T + row * static_cast<int>(names.size()) + 30;
    const int bar_l = 20, bar_w = W - bar_l - 90;
    cv::Mat img(H, W, CV_8UC3, cv::Scalar(255, 255, 255));
    const cv::Scalar colours[] = {cv::Scalar(40, 90, 220), cv::Scalar(30, 30, 30)};
    cv::putText(img, "hard preset: share of 40 tags decoded", {L, 30}, cv::FONT_HERSHEY_SIMPLEX, 0.6, cv::Scalar(0, 0, 0), 1, cv::LINE_AA);
    cv::putText(img, "ChromaTag", {W - 260, 30}, cv::FONT_HERSHEY_SIMPLEX, 0.55, colours[0], 2, cv::LINE_AA);
    cv::putText(img, "AprilTag", {W - 130, 30}, cv::FONT_HERSHEY_SIMPLEX, 0.55, colours[1], 2, cv::LINE_AA);
    for (std::size_t i = 0; i < names.size(); ++i) {
        const int y = T + row * static_cast<int>(i);
        cv::putText(img, names[i], {bar_l, y + 10}, cv::FONT_HERSHEY_SIMPLEX, 0.45, cv::Scalar(60, 60, 60), 1, cv::LINE_AA);
        for (int s = 0; s < 2; ++s) {
            const int top = y + 16 + 14 * s, len = static_cast<int>(rates[i][static_cast<std::size_t>(s)] * bar_w);
            cv::rectangle(img, {bar_l, top}, {bar_l + bar_w, top + 11}, cv::Scalar(235, 235, 235), cv::FILLED);
            if (len > 0) cv::rectangle(img, {bar_l, top}, {bar_l + len, top + 11}, colours[s], cv::FILLED);
            char t[16];
            std::snprintf(t, sizeof t, "%.0f%%", 100 * rates[i][static_cast<std::size_t>(s)]);
            cv::putText(img, t, {bar_l + bar_w + 8, top + 10}, cv::FONT_HERSHEY_SIMPLEX, 0.42, colours[s], 1, cv::LINE_AA);
        }
    }
    cv::imwrite(file, img);
}

// One cell of the JPEG sweep: its edge, JPEG quality, blur and both rates.
struct SweepCell {
    double edge;
    int quality;
    double blur;
    double chroma, april;
};

// The JPEG sweep as two grids (any phase; axis-aligned), a row an edge and a
// column a JPEG setting: each cell the rates ChromaTag / AprilTag, green
// where ChromaTag finds as many or more, red where fewer, the deeper the
// larger the difference; grey where both find none.
void plot_jpeg(const std::vector<SweepCell> (&grids)[2], const std::string& palette, const char* file) {
    const int cw = 112, ch = 30, left = 70, top = 80, gap = 60;
    const std::vector<SweepCell>& g0 = grids[0];
    std::vector<double> edges;
    for (const SweepCell& c : g0)
        if (std::find(edges.begin(), edges.end(), c.edge) == edges.end()) edges.push_back(c.edge);
    const int cols = 6, rows = static_cast<int>(edges.size());
    const int gw = cols * cw;
    cv::Mat img(top + rows * ch + 50, left + 2 * gw + gap + 20, CV_8UC3, cv::Scalar(255, 255, 255));
    const std::string title = "JPEG 4:2:0 sweep, " + palette + " palette: ChromaTag found / AprilTag found (40 tags a cell)";
    cv::putText(img, title, {left, 28}, cv::FONT_HERSHEY_SIMPLEX, 0.55, cv::Scalar(0, 0, 0), 1, cv::LINE_AA);
    for (int k = 0; k < 2; ++k) {
        const int x0 = left + k * (gw + gap);
        cv::putText(img, k == 0 ? "any roll and phase" : "axis-aligned, centre on a pixel corner", {x0, top - 34},
                    cv::FONT_HERSHEY_SIMPLEX, 0.5, cv::Scalar(40, 40, 40), 1, cv::LINE_AA);
        for (const SweepCell& c : grids[k]) {
            const int row = static_cast<int>(std::find(edges.begin(), edges.end(), c.edge) - edges.begin());
            const int col = (c.blur > 0 ? 3 : 0) + (c.quality == 60 ? 0 : c.quality == 75 ? 1 : 2);
            const cv::Rect r(x0 + col * cw, top + row * ch, cw - 2, ch - 2);
            const double d = c.chroma - c.april;
            cv::Scalar fill(235, 235, 235);
            if (c.chroma > 0 || c.april > 0) {
                const double t = std::min(1.0, std::abs(d) / 0.5);
                fill = d >= 0 ? cv::Scalar(225 - 120 * t, 245 - 40 * t, 225 - 120 * t) : cv::Scalar(225 - 150 * t, 225 - 150 * t, 250);
            }
            cv::rectangle(img, r, fill, cv::FILLED);
            char t[32];
            std::snprintf(t, sizeof t, "%.0f / %.0f", 100 * c.chroma, 100 * c.april);
            cv::putText(img, t, {r.x + 14, r.y + 19}, cv::FONT_HERSHEY_SIMPLEX, 0.45, cv::Scalar(30, 30, 30), 1, cv::LINE_AA);
            if (row == 0) {
                std::snprintf(t, sizeof t, "Q%d%s", c.quality, c.blur > 0 ? ", blur 1" : "");
                cv::putText(img, t, {r.x + 10, top - 10}, cv::FONT_HERSHEY_SIMPLEX, 0.42, cv::Scalar(60, 60, 60), 1, cv::LINE_AA);
            }
            if (k == 0 && col == 0) {
                std::snprintf(t, sizeof t, "%.0f px", c.edge);
                cv::putText(img, t, {10, r.y + 19}, cv::FONT_HERSHEY_SIMPLEX, 0.45, cv::Scalar(60, 60, 60), 1, cv::LINE_AA);
            }
        }
    }
    cv::putText(img, "green: ChromaTag finds as many or more; red: fewer (deeper: by more); AprilTag tuned alike", {left, top + rows * ch + 30},
                cv::FONT_HERSHEY_SIMPLEX, 0.45, cv::Scalar(60, 60, 60), 1, cv::LINE_AA);
    cv::imwrite(file, img);
}

}  // namespace

// Long, and left so: the benchmark's procedure top to bottom (options, the
// presets' tables, the distance sweep, the JPEG sweep, the plots), each
// step used once.
int main(int argc, char** argv) {
    int n = 40;
    std::string plot_file = "robustness-distance.png", hard_file = "robustness-hard.png", jpeg_file = "robustness-jpeg.png";
    DetectorOptions co;  // the detector's defaults unless asked otherwise
    std::string profile = "srgb";  // the ChromaTags' palette
    std::string only;              // one section: presets, distance or jpeg
    std::string capture_filter;    // presets: only the captures whose name holds this text
    for (int i = 1; i < argc; ++i) {
        const std::string a = argv[i];
        if (a == "--tags" && i + 1 < argc) n = std::max(1, std::atoi(argv[++i]));
        else if (a == "--plot" && i + 1 < argc) plot_file = argv[++i];
        else if (a == "--plot-hard" && i + 1 < argc) hard_file = argv[++i];
        else if (a == "--plot-jpeg" && i + 1 < argc) jpeg_file = argv[++i];
        else if (a == "--channel" && i + 1 < argc) {
            const std::string c = argv[++i];
            if (c == "lab_a") co.channel = ChromaChannel::lab_a;
            else if (c == "opponent") co.channel = ChromaChannel::opponent;
            else if (c == "opponent+lightness") co.channel = ChromaChannel::opponent_and_lightness;
            else {
                std::fprintf(stderr, "chromatag-bench-robustness: unknown --channel '%s' (opponent, lab_a, opponent+lightness)\n", c.c_str());
                return 2;
            }
        }
        else if (a == "--min-diff" && i + 1 < argc) co.min_white_black_diff = std::atoi(argv[++i]);
        else if (a == "--region-diff" && i + 1 < argc) co.region_min_diff = std::atoi(argv[++i]);
        else if (a == "--pairs-only") co.pairs_only = true;
        else if (a == "--no-retry") find_detector_option("retry_undecoded")->set(co, false);
        else if (a == "--no-code-b") co.search_code_b = false;
        else if (a == "--no-average") co.average_noisy = false;
        else if (a == "--profile" && i + 1 < argc) profile = argv[++i];
        else if (a == "--captures" && i + 1 < argc) capture_filter = argv[++i];
        else if (a == "--only" && i + 1 < argc && (only = argv[++i], only == "presets" || only == "distance" || only == "jpeg" || only == "noise")) continue;
        else {
            std::fprintf(stderr, "usage: chromatag-bench-robustness [--tags N] [--plot FILE.png] [--plot-hard FILE.png] [--plot-jpeg FILE.png] [--channel opponent|lab_a|opponent+lightness] [--min-diff LEVELS] [--region-diff LEVELS] [--pairs-only] [--no-retry] [--no-code-b] [--no-average] [--profile P] [--only presets|distance|jpeg|noise] [--captures TEXT]\n");
            return 2;
        }
    }
    const ChromaFamily& family = ChromaFamily::get("tag36h11");
    cv::RNG rng(5);
    std::vector<TagSpec> specs;
    for (int i = 0; i < n; ++i)
        specs.push_back({static_cast<std::uint32_t>(rng.uniform(0, 587)), static_cast<std::uint32_t>(rng.uniform(0, 587))});
    const Palette colour = choose_palette(Profile::load(profile)), bw = black_and_white_palette(Profile::srgb());
    Detector chroma(family, co);
    DetectorOptions ao;
    ao.mode = TagMode::april;
    ao.search_regions = false;  // libapriltag on the whole frame,
    // given the means and the second look as ChromaTag is (--no-average,
    // --no-retry: neither system)
    ao.average_noisy = co.average_noisy;
    find_detector_option("retry_undecoded")->set(ao, find_detector_option("retry_undecoded")->get(co));
    Detector april(family, ao);
    System systems[2] = {{"ChromaTag", false, &chroma, {}}, {"AprilTag", true, &april, {}}};
    for (const TagSpec& s : specs) {
        systems[0].prints.push_back(print_of(compose(family, s), colour, family.border_offset(), family.width_at_border()));
        systems[1].prints.push_back(print_of(compose(family, {s.a, s.a}), bw, family.border_offset(), family.width_at_border()));
    }

    std::printf("chromatag-bench-robustness: %d tags of tag36h11 (the %s palette; the AprilTag twin black and white),\n"
                "each capture seeded alike for both, both with the means for noisy regions %s and the second look at\n"
                "undecoded regions %s; ChromaTag with code B's search %s; rate = share of tags decoded with the right ids\n\n",
                n, profile.c_str(), co.average_noisy ? "on" : "off", option_text(find_detector_option("retry_undecoded")->get(co)).c_str(), co.search_code_b ? "on" : "off");
    const auto section = [&](const char* name) { return only.empty() || only == name; };
    std::vector<std::string> hard_names;
    std::vector<std::array<double, 2>> hard_rates;
    if (section("presets")) std::printf("| preset | capture | ChromaTag found | ChromaTag pair | AprilTag |\n| --- | --- | --- | --- | --- |\n");
    for (const SimPreset& p : section("presets") ? simulation_presets() : std::vector<SimPreset>{}) {
        if (p.name == "default" || p.name == "distance") continue;
        for (std::size_t c = 0; c < p.captures.size(); ++c) {
            if (p.captures[c].name.find(capture_filter) == std::string::npos) continue;
            const Rate rc = rate(systems[0], specs, p.captures[c], 1000 * c), ra = rate(systems[1], specs, p.captures[c], 1000 * c);
            std::printf("| %s | %s | %.0f%% | %.0f%% | %.0f%% |%s\n", p.name.c_str(), p.captures[c].name.c_str(), 100 * rc.found,
                        100 * rc.pair, 100 * ra.found, rc.found < ra.found ? " worse" : "");
            if (p.name == "hard") hard_names.push_back(p.captures[c].name), hard_rates.push_back({rc.found, ra.found});
        }
    }

    if (section("distance")) {
        // Distance: a fine sweep of the edge, clean capture otherwise, each tag
        // at its own roll and sub-pixel phase; the default detectors, and both
        // given the full-resolution pass at twice the size (chromatag-detect --far).
        DetectorOptions cfar = co, afar = ao;
        cfar.quad_decimate = afar.quad_decimate = 1;
        cfar.upsample = afar.upsample = 2;
        Detector chroma_far(family, cfar), april_far(family, afar);
        // And libapriltag as it comes (neither the means nor the second look):
        // the distance target is set against it.
        DetectorOptions adef = ao;
        adef.average_noisy = false;
        find_detector_option("retry_undecoded")->set(adef, false);
        Detector april_def(family, adef);
        System far_systems[3] = {{"ChromaTag --far", false, &chroma_far, systems[0].prints},
                                 {"AprilTag, same pass", true, &april_far, systems[1].prints},
                                 {"AprilTag, defaults", true, &april_def, systems[1].prints}};
        constexpr int kSweep = 5;
        System* sweep[kSweep] = {&systems[0], &systems[1], &far_systems[0], &far_systems[1], &far_systems[2]};
        std::vector<double> edges;
        for (double e = 6; e <= 24; ++e) edges.push_back(e);
        for (double e : {28.0, 32.0, 40.0, 48.0, 60.0}) edges.push_back(e);
        std::vector<std::vector<double>> rates(kSweep);
        std::printf("\n| tag edge (px) | ChromaTag found | ChromaTag pair | AprilTag | ChromaTag --far found | --far pair | AprilTag, same pass | AprilTag, defaults |\n"
                    "| --- | --- | --- | --- | --- | --- | --- | --- |\n");
        std::vector<double> far_pair;
        for (double e : edges) {
            Capture c;
            c.name = "edge";
            c.edge_px = e;
            Rate r[kSweep];
            for (int k = 0; k < kSweep; ++k) r[k] = rate(*sweep[k], specs, c, 77, true), rates[static_cast<std::size_t>(k)].push_back(r[k].found);
            far_pair.push_back(r[2].pair);
            std::printf("| %.0f | %.0f%% | %.0f%% | %.0f%% | %.0f%% | %.0f%% | %.0f%% | %.0f%% |\n", e, 100 * r[0].found, 100 * r[0].pair,
                        100 * r[1].found, 100 * r[2].found, 100 * r[2].pair, 100 * r[3].found, 100 * r[4].found);
        }
        // The smallest edge found in 90% of tags, and the one from which every
        // larger edge is (a dip above it would otherwise hide).
        double smallest[kSweep] = {};
        for (int k = 0; k < kSweep; ++k) {
            double first = 0, from = 0;
            for (std::size_t i = 0; i < edges.size(); ++i)
                if (rates[static_cast<std::size_t>(k)][i] >= 0.9 && first == 0) first = edges[i];
            for (std::size_t i = edges.size(); i-- > 0 && rates[static_cast<std::size_t>(k)][i] >= 0.9;) from = edges[i];
            smallest[k] = first;
            std::printf("\n%-20s smallest edge found in at least 90%% of tags: %.0f px; at least 90%% at every edge from %.0f px",
                        sweep[k]->name, first, from);
        }
        // The headline is against AprilTag given the same pass: the pass is a
        // knob it can be given as much as ChromaTag.
        std::printf("\n\n--far against AprilTag given the same pass: %.2f of its smallest 90%% edge (the headline);"
                    " against libapriltag's defaults: %.2f (the distance target, at most 0.6, was set against these); against AprilTag tuned alike at its usual decimation: %.2f",
                    smallest[2] / smallest[3], smallest[2] / smallest[4], smallest[2] / smallest[1]);
        for (std::size_t i = 0; i < edges.size(); ++i)
            if (edges[i] == smallest[2]) std::printf("; the pair read there in %.0f%% of tags", 100 * far_pair[i]);
        std::printf("\n");

        plot(edges, rates, {"ChromaTag", "AprilTag, tuned alike", "ChromaTag --far", "AprilTag, same pass", "AprilTag, defaults"}, plot_file.c_str());
        std::printf("plot: %s\n", plot_file.c_str());
    }
    if (section("jpeg")) {
        // Small tags through JPEG 4:2:0, with and without a pixel of blur: where
        // webcams (MJPEG) and phones live, and where the codec halves chroma.
        // Each tag at its own roll and phase, then all of them axis-aligned with
        // the centre on a pixel corner (the presets' placement, kind to small tags).
        std::vector<SweepCell> grids[2];
        for (bool jitter : {true, false}) {
            std::printf("\n%s\n| tag edge (px) | JPEG | blur | ChromaTag found | ChromaTag pair | AprilTag |\n| --- | --- | --- | --- | --- | --- |\n",
                        jitter ? "JPEG 4:2:0 sweep, any roll and phase:" : "JPEG 4:2:0 sweep, axis-aligned, centre on a pixel corner:");
            for (double blur : {0.0, 1.0})
                for (int q : {60, 75, 90})
                    for (double e : {12.0, 16.0, 20.0, 24.0, 28.0, 32.0, 40.0, 48.0}) {
                        Capture c;
                        c.name = "jpeg sweep";
                        c.edge_px = e, c.jpeg_quality = q, c.blur_sigma_px = blur;
                        const Rate rc = rate(systems[0], specs, c, 500, jitter), ra = rate(systems[1], specs, c, 500, jitter);
                        std::printf("| %.0f | %d | %.0f | %.0f%% | %.0f%% | %.0f%% |%s\n", e, q, blur, 100 * rc.found, 100 * rc.pair,
                                    100 * ra.found, rc.found < ra.found ? " worse" : "");
                        grids[jitter ? 0 : 1].push_back({e, q, blur, rc.found, ra.found});
                    }
        }
        plot_jpeg(grids, profile, jpeg_file.c_str());
        std::printf("plot: %s\n", jpeg_file.c_str());
    }
    if (only == "noise") {
        // Sensor noise against tag edge, with and without a colour cast the
        // camera does not balance: the cast shrinks the palette's contrast on
        // the channel, so the same noise weighs more. Any roll and phase.
        std::printf("\nNoise sweep, any roll and phase:\n| light | noise | tag edge (px) | ChromaTag found | ChromaTag pair | AprilTag |\n| --- | --- | --- | --- | --- | --- |\n");
        for (Illuminant light : {Illuminant::d65, Illuminant::a, Illuminant::f11})
            for (double noise : {0.0, 0.01, 0.02, 0.03, 0.04})
                for (double e : {20.0, 24.0, 30.0, 40.0, 60.0}) {
                    Capture c;
                    c.name = "noise sweep";
                    c.illuminant = light;
                    c.white_balance = light == Illuminant::d65;
                    c.edge_px = e, c.noise = noise;
                    const Rate rc = rate(systems[0], specs, c, 900, true), ra = rate(systems[1], specs, c, 900, true);
                    std::printf("| %s | %.2f | %.0f | %.0f%% | %.0f%% | %.0f%% |%s\n",
                                light == Illuminant::d65 ? "D65, balanced" : light == Illuminant::a ? "A, not balanced" : "F11, not balanced",
                                noise, e, 100 * rc.found, 100 * rc.pair, 100 * ra.found, rc.found < ra.found ? " worse" : "");
                }
    }
    if (section("presets")) {
        plot_hard(hard_names, hard_rates, hard_file.c_str());
        std::printf("plot: %s\n", hard_file.c_str());
    }
    return 0;
}
