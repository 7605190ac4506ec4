// One page: its tags found, measured, and put through the simulations.
#include <algorithm>
#include <cmath>
#include <cstdint>

#include "chromatag/manifest.hpp"
#include "chromatag/simulate.hpp"
#include "chromatag/units.hpp"
#include "verify/page_check.hpp"

namespace chromatag::verify {
namespace {

// A rendered page and what its checks need to know about it.
struct Page {
    cv::Mat image;
    std::size_t index = 0;
    double ppm = 0;  // pixels a millimetre
    const ChromaFamily& family;
    TagMode mode;
};

// A detection's pixel coordinate (OpenCV's: pixel i's centre at i) on the
// page, in mm from its edge.
double mm(const Page& page, double px) { return (px + 0.5) / page.ppm; }

// Whether a detection carries the ids of `spec` (in AprilTag mode a* alone).
bool has_ids(const Detection& d, const TagSpec& spec, TagMode mode) {
    return d.a.id == static_cast<int>(spec.a) && (mode == TagMode::april || (d.b && d.b->id == static_cast<int>(spec.b)));
}

// The nearest unused detection with the tag's ids, -1 if none; its distance
// in mm in `distance`.
int nearest_match(const Page& page, const std::vector<Detection>& found, const std::vector<bool>& used,
                  const ManifestTag& e, double* distance) {
    int best = -1;
    double best_d = 1e300;
    for (std::size_t i = 0; i < found.size(); ++i) {
        const Detection& d = found[i];
        if (used[i] || !has_ids(d, e.spec, page.mode)) continue;
        const double dist = std::hypot(mm(page, d.centre.x) - e.centre_x_mm, mm(page, d.centre.y) - e.centre_y_mm);
        if (dist < best_d) best_d = dist, best = static_cast<int>(i);
    }
    *distance = best_d;
    return best;
}

// A found tag against its manifest entry: place, size and misread cells.
void measure(const Page& page, const Detection& d, double distance, const VerifyOptions& o, const std::string& name,
             TagResult& r) {
    const ManifestTag& e = r.expected;
    const double size_tol = std::max(o.size_tolerance_mm, 1.0 / page.ppm);
    r.found = 1;
    r.centre_error_mm = distance;
    double edge = 0;
    for (std::size_t k = 0; k < 4; ++k) edge += cv::norm(d.corners[k] - d.corners[(k + 1) % 4]);
    r.size_error_mm = edge / 4 / page.ppm - e.size_mm;
    r.hamming_a = d.a.hamming;
    r.margin_a = d.a.margin;
    if (d.b) r.hamming_b = d.b->hamming, r.margin_b = d.b->margin;
    if (r.centre_error_mm > o.centre_tolerance_mm)
        r.problems.push_back(name + format(": centre %.2f mm from its stated place (allowed %.2f)", r.centre_error_mm, o.centre_tolerance_mm));
    if (std::abs(r.size_error_mm) > size_tol)
        r.problems.push_back(name + format(": edge %.2f mm, stated %.2f mm (allowed +-%.2f)", e.size_mm + r.size_error_mm, e.size_mm, size_tol));
    if (r.hamming_a > o.max_hamming || r.hamming_b > o.max_hamming)
        r.problems.push_back(name + format(": decoded with %.0f+%.0f bits corrected (a*+b*); a file should need none",
                                        r.hamming_a, std::max(0, r.hamming_b)));
}

// The tag's cells: each the colour its code gives it, and (ChromaTags)
// its colours within the tolerance of the palette's targets.
void check_tag_cells(const Page& page, PagePixels& pixels, const Manifest& m, const VerifyOptions& o,
                     const std::string& name, TagResult& r) {
    const CellCheck cells = check_cells(pixels, page.family, m, r.expected);
    r.wrong_cells = cells.wrong;
    r.palette_delta_e = cells.delta_e;
    if (cells.wrong > 0) {
        std::string list;
        for (const std::string& c : cells.wrong_cells) list += (list.empty() ? "" : "; ") + c;
        r.problems.push_back(name + ": " + std::to_string(cells.wrong) + (cells.wrong == 1 ? " cell differs" : " cells differ") +
                             " from its code (" + list + (cells.wrong > 3 ? "; ..." : "") + ")");
    }
    // A tint over the whole tag moves the mean; one over a cell's rim moves
    // some pixels only. One line for each colour, the mean's if both.
    for (std::size_t bits = 0; bits < 4; ++bits) {
        const bool mean_off = cells.delta_e[bits] > o.palette_tolerance, pixel_off = cells.worst_delta_e[bits] > o.palette_tolerance;
        if (!mean_off && !pixel_off) continue;
        const Lab& L = mean_off ? cells.measured[bits] : cells.worst_lab[bits];
        const Lab& t = m.palette[bits];
        const std::string what = mean_off ? " measure" : format(" hold a pixel at (%.0f, %.0f) of", cells.worst_at[bits].x, cells.worst_at[bits].y);
        r.problems.push_back(name + format(": cells a%.0f b%.0f", static_cast<double>(bits & 1), static_cast<double>(bits >> 1)) + what +
                             format(" Lab (%.1f, %.1f, %.1f)", L.L, L.a, L.b) +
                             format(" but the manifest's palette says (%.1f, %.1f, %.1f)", t.L, t.a, t.b) +
                             format(": off by %.1f", mean_off ? cells.delta_e[bits] : cells.worst_delta_e[bits]) +
                             format(" (allowed %.1f)", o.palette_tolerance));
    }
}

// The tag with paper around it, and its size-square corners, for simulation.
cv::Mat crop_for_capture(const Page& page, const ManifestTag& t, std::array<cv::Point2d, 4>& corners) {
    // The whole grid and a ring of paper (the camera white-balances on it).
    const double half = t.size_mm * page.ppm / 2;
    const double reach = half * (static_cast<double>(page.family.total_width()) / page.family.width_at_border() + 0.35);
    const double cx = t.centre_x_mm * page.ppm, cy = t.centre_y_mm * page.ppm;  // continuous: pixel i spans [i, i + 1)
    const cv::Rect r = cv::Rect(cv::Point(static_cast<int>(cx - reach), static_cast<int>(cy - reach)),
                                cv::Point(static_cast<int>(cx + reach) + 1, static_cast<int>(cy + reach) + 1)) &
                       cv::Rect(0, 0, page.image.cols, page.image.rows);
    const double ox = cx - r.x, oy = cy - r.y;
    // simulate_capture's corners are in OpenCV's convention, pixel i's centre at i.
    const double x = ox - 0.5, y = oy - 0.5;
    corners = {cv::Point2d(x - half, y - half), {x + half, y - half}, {x + half, y + half}, {x - half, y + half}};
    return page.image(r).clone();
}

// The tag through every capture of every preset asked for: still decoded?
void simulate_tag(const Page& page, Detector& detector, const VerifyOptions& o, const std::string& name, TagResult& r) {
    const ManifestTag& e = r.expected;
    for (const std::string& preset_name : o.simulate) {
        const SimPreset& preset = simulation_preset(preset_name);
        std::array<cv::Point2d, 4> corners;
        const cv::Mat crop = crop_for_capture(page, e, corners);
        for (std::size_t c = 0; c < preset.captures.size(); ++c) {
            const Capture& capture = preset.captures[c];
            const std::uint64_t seed = o.seed ^ (static_cast<std::uint64_t>(e.spec.a) << 32) ^
                                       (static_cast<std::uint64_t>(e.spec.b) << 16) ^ (page.index << 48) ^ c;
            const SimFrame frame = simulate_capture(crop, corners, capture, seed);
            bool decoded = false;
            for (const Detection& sd : detector.detect(frame.bgr)) decoded |= has_ids(sd, e.spec, page.mode);
            r.simulations.push_back({preset.name, capture.name, decoded});
            if (!decoded) r.problems.push_back(name + ": lost under simulation " + preset.name + " / " + capture.name);
        }
    }
}

// One manifest tag: matched to a detection (marked used), measured, its
// cells checked, and put through the simulations.
TagResult check_tag(const Page& page, const Manifest& m, const ManifestTag& e, const std::vector<Detection>& found,
                    std::vector<bool>& used, Detector& detector, const VerifyOptions& o, PagePixels& pixels) {
    TagResult r;
    r.page = page.index;
    r.expected = e;
    const std::string name = "page " + std::to_string(page.index + 1) + " tag " + to_string(e.spec);
    double distance = 0;
    const int best = nearest_match(page, found, used, e, &distance);
    if (best < 0) {
        r.problems.push_back(name + ": not found");
        return r;
    }
    used[static_cast<std::size_t>(best)] = true;
    measure(page, found[static_cast<std::size_t>(best)], distance, o, name, r);
    check_tag_cells(page, pixels, m, o, name, r);
    simulate_tag(page, detector, o, name, r);
    return r;
}

// Detections no manifest tag claimed.
void report_strangers(const Page& page, const std::vector<Detection>& found, const std::vector<bool>& used,
                      std::vector<std::string>& problems) {
    for (std::size_t i = 0; i < found.size(); ++i)
        if (!used[i]) {
            const Detection& d = found[i];
            problems.push_back("page " + std::to_string(page.index + 1) + ": unexpected tag " + std::to_string(d.a.id) +
                               (d.b ? ":" + std::to_string(d.b->id) : "") +
                               format(" at (%.1f, %.1f) mm", mm(page, d.centre.x), mm(page, d.centre.y)));
        }
}

}  // namespace

PageOutcome check_page(const OutputFile& file, std::size_t index, const ChromaFamily& family, Detector& detector,
                       const VerifyOptions& o) {
    const Manifest& m = file.manifest();
    const Page page{file.page(index), index, file.dpi() / kMmPerInch, family, m.mode};
    const std::vector<Detection> found = detector.detect(page.image);
    std::vector<bool> used(found.size(), false);
    PageOutcome out;
    PagePixels pixels(file, index, page.image, page.ppm);
    for (const ManifestTag& e : m.pages[index]) out.tags.push_back(check_tag(page, m, e, found, used, detector, o, pixels));
    // A page with nothing to check proves nothing, unless its set is meant to be empty.
    if (m.pages[index].empty() && (m.set.id.empty() || !m.set.tags.empty()))
        out.problems.push_back("page " + std::to_string(index + 1) + ": its manifest lists no tags");
    report_strangers(page, found, used, out.problems);
    if (!o.annotate.empty()) annotate_page(page.image, index, found, page.ppm, file.path(), o.annotate, out);
    return out;
}

}  // namespace chromatag::verify
