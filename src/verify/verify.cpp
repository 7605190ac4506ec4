// One file: open, render, detect, check against its manifest.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <map>
#include <memory>
#include <utility>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "chromatag/manifest.hpp"
#include "chromatag/simulate.hpp"
#include "chromatag/units.hpp"
#include "chromatag/verify.hpp"
#include "io/workers.hpp"
#include "verify/files.hpp"

namespace chromatag {
namespace {

std::string fmt(const char* format, double a, double b = 0, double c = 0) {
    char buf[160];
    std::snprintf(buf, sizeof buf, format, a, b, c);
    return buf;
}

// Sums of the colour of every cell, by its bits, to compare with the palette.
struct CellColours {
    std::array<cv::Vec3d, 4> sum{};
    std::array<long, 4> n{};
    void add(const CellColours& o) {
        for (int i = 0; i < 4; ++i) sum[static_cast<std::size_t>(i)] += o.sum[static_cast<std::size_t>(i)], n[static_cast<std::size_t>(i)] += o.n[static_cast<std::size_t>(i)];
    }
};

struct PageOutcome {
    std::vector<TagResult> tags;
    std::vector<std::string> problems;
    CellColours colours;
};

void sample_cells(const cv::Mat& page, const ChromaFamily& family, const ManifestTag& t, double ppm, CellColours& out) {
    const CellGrid grid = compose(family, t.spec);
    const double cell = t.size_mm / family.width_at_border();
    const double x0 = t.centre_x_mm - cell * grid.width / 2, y0 = t.centre_y_mm - cell * grid.width / 2;
    for (int y = 0; y < grid.width; ++y)
        for (int x = 0; x < grid.width; ++x) {
            const int px = static_cast<int>(std::floor((x0 + (x + 0.5) * cell) * ppm));
            const int py = static_cast<int>(std::floor((y0 + (y + 0.5) * cell) * ppm));
            if (px < 1 || py < 1 || px + 1 >= page.cols || py + 1 >= page.rows) continue;
            const cv::Scalar m = cv::mean(page(cv::Rect(px - 1, py - 1, 3, 3)));
            const std::size_t bits = grid.at(x, y);
            out.sum[bits] += cv::Vec3d(m[0], m[1], m[2]);
            ++out.n[bits];
        }
}

// The tag with paper around it, and its size-square corners, for simulation.
cv::Mat crop_for_capture(const cv::Mat& page, const ChromaFamily& family, const ManifestTag& t, double ppm,
                         std::array<cv::Point2d, 4>& corners) {
    // The whole grid and a ring of paper (the camera white-balances on it).
    const double half = t.size_mm * ppm / 2;
    const double reach = half * (static_cast<double>(family.total_width()) / family.width_at_border() + 0.35);
    const double cx = t.centre_x_mm * ppm, cy = t.centre_y_mm * ppm;  // continuous, as libapriltag
    const cv::Rect r = cv::Rect(cv::Point(static_cast<int>(cx - reach), static_cast<int>(cy - reach)),
                                cv::Point(static_cast<int>(cx + reach) + 1, static_cast<int>(cy + reach) + 1)) &
                       cv::Rect(0, 0, page.cols, page.rows);
    const double ox = cx - r.x, oy = cy - r.y;
    corners = {cv::Point2d(ox - half, oy - half), {ox + half, oy - half}, {ox + half, oy + half}, {ox - half, oy + half}};
    return page(r).clone();
}

// The file's whole path as one name, so a/sheet.pdf and b/sheet.pdf do not
// write over each other's pictures.
std::string annotation_name(const std::filesystem::path& path) {
    std::string name = std::filesystem::absolute(path).lexically_normal().relative_path().string();
    for (char& c : name)
        if (c == '/' || c == '\\' || c == ' ') c = '_';
    return name;
}

void annotate_page(const cv::Mat& page, const std::vector<Detection>& found, const PageOutcome& outcome, double ppm,
                   const std::filesystem::path& file) {
    cv::Mat img = page.clone();
    for (const Detection& d : found) {
        std::vector<cv::Point> quad;
        for (const auto& c : d.corners) quad.emplace_back(static_cast<int>(std::lround(c.x)), static_cast<int>(std::lround(c.y)));
        cv::polylines(img, quad, true, cv::Scalar(0, 160, 0), 2, cv::LINE_AA);
        cv::circle(img, quad[0], 4, cv::Scalar(255, 0, 0), -1, cv::LINE_AA);  // libapriltag's first corner
        const std::string label = std::to_string(d.a.id) + ":" + (d.b ? std::to_string(d.b->id) : "-");
        cv::putText(img, label, cv::Point(static_cast<int>(d.centre.x) - 20, static_cast<int>(d.centre.y)),
                    cv::FONT_HERSHEY_SIMPLEX, 0.6, cv::Scalar(0, 0, 0), 3, cv::LINE_AA);
        cv::putText(img, label, cv::Point(static_cast<int>(d.centre.x) - 20, static_cast<int>(d.centre.y)),
                    cv::FONT_HERSHEY_SIMPLEX, 0.6, cv::Scalar(255, 255, 255), 1, cv::LINE_AA);
    }
    for (const TagResult& t : outcome.tags) {
        if (t.ok()) continue;
        const double half = t.expected.size_mm * ppm / 2;
        const cv::Point c(static_cast<int>(t.expected.centre_x_mm * ppm), static_cast<int>(t.expected.centre_y_mm * ppm));
        cv::rectangle(img, c - cv::Point(static_cast<int>(half), static_cast<int>(half)),
                      c + cv::Point(static_cast<int>(half), static_cast<int>(half)), cv::Scalar(0, 0, 255), 3);
        cv::putText(img, t.problems.front().substr(0, 40), c + cv::Point(static_cast<int>(-half), static_cast<int>(half + 18)),
                    cv::FONT_HERSHEY_SIMPLEX, 0.45, cv::Scalar(0, 0, 255), 1, cv::LINE_AA);
    }
    cv::imwrite(file.string(), img);
}

PageOutcome check_page(const OutputFile& file, std::size_t index, const ChromaFamily& family, Detector& detector,
                       const VerifyOptions& o) {
    PageOutcome out;
    const cv::Mat page = file.page(index);
    const double ppm = file.dpi() / kMmPerInch;
    const Manifest& m = file.manifest();
    const std::vector<Detection> found = detector.detect(page);
    const double size_tol = std::max(o.size_tolerance_mm, 1.0 / ppm);
    std::vector<bool> used(found.size(), false);
    for (const ManifestTag& e : m.pages[index]) {
        TagResult r;
        r.page = index;
        r.expected = e;
        // The nearest unused detection with these ids.
        int best = -1;
        double best_d = 1e300;
        for (std::size_t i = 0; i < found.size(); ++i) {
            const Detection& d = found[i];
            if (used[i] || d.a.id != static_cast<int>(e.spec.a)) continue;
            if (m.mode != TagMode::april && (!d.b || d.b->id != static_cast<int>(e.spec.b))) continue;
            const double dist = std::hypot(d.centre.x / ppm - e.centre_x_mm, d.centre.y / ppm - e.centre_y_mm);
            if (dist < best_d) best_d = dist, best = static_cast<int>(i);
        }
        const std::string name = "page " + std::to_string(index + 1) + " tag " + to_string(e.spec);
        if (best < 0) {
            r.problems.push_back(name + ": not found");
        } else {
            used[static_cast<std::size_t>(best)] = true;
            const Detection& d = found[static_cast<std::size_t>(best)];
            r.found = 1;
            r.centre_error_mm = best_d;
            double edge = 0;
            for (int k = 0; k < 4; ++k) edge += cv::norm(d.corners[static_cast<std::size_t>(k)] - d.corners[static_cast<std::size_t>((k + 1) % 4)]);
            r.size_error_mm = edge / 4 / ppm - e.size_mm;
            r.hamming_a = d.a.hamming;
            r.margin_a = d.a.margin;
            if (d.b) r.hamming_b = d.b->hamming, r.margin_b = d.b->margin;
            if (r.centre_error_mm > o.centre_tolerance_mm)
                r.problems.push_back(name + fmt(": centre %.2f mm from its stated place (allowed %.2f)", r.centre_error_mm, o.centre_tolerance_mm));
            if (std::abs(r.size_error_mm) > size_tol)
                r.problems.push_back(name + fmt(": edge %.2f mm, stated %.2f mm (allowed +-%.2f)", e.size_mm + r.size_error_mm, e.size_mm, size_tol));
            if (r.hamming_a > o.max_hamming || r.hamming_b > o.max_hamming)
                r.problems.push_back(name + fmt(": decoded with %.0f+%.0f bits corrected (a*+b*); a file should need none",
                                                r.hamming_a, std::max(0, r.hamming_b)));
            if (m.mode != TagMode::april) sample_cells(page, family, e, ppm, out.colours);
            for (const std::string& preset_name : o.simulate) {
                const SimPreset& preset = simulation_preset(preset_name);
                std::array<cv::Point2d, 4> corners;
                const cv::Mat crop = crop_for_capture(page, family, e, ppm, corners);
                for (std::size_t c = 0; c < preset.captures.size(); ++c) {
                    const Capture& capture = preset.captures[c];
                    const std::uint64_t seed = o.seed ^ (static_cast<std::uint64_t>(e.spec.a) << 32) ^
                                               (static_cast<std::uint64_t>(e.spec.b) << 16) ^ (index << 48) ^ c;
                    const SimFrame frame = simulate_capture(crop, corners, capture, seed);
                    bool decoded = false;
                    for (const Detection& sd : detector.detect(frame.bgr))
                        decoded |= sd.a.id == static_cast<int>(e.spec.a) &&
                                   (m.mode == TagMode::april || (sd.b && sd.b->id == static_cast<int>(e.spec.b)));
                    r.simulations.push_back({preset.name, capture.name, decoded});
                    if (!decoded) r.problems.push_back(name + ": lost under simulation " + preset.name + " / " + capture.name);
                }
            }
        }
        out.tags.push_back(std::move(r));
    }
    for (std::size_t i = 0; i < found.size(); ++i)
        if (!used[i]) {
            const Detection& d = found[i];
            out.problems.push_back("page " + std::to_string(index + 1) + ": unexpected tag " + std::to_string(d.a.id) +
                                   (d.b ? ":" + std::to_string(d.b->id) : "") +
                                   fmt(" at (%.1f, %.1f) mm", d.centre.x / ppm, d.centre.y / ppm));
        }
    if (!o.annotate.empty()) {
        // A picture that cannot be written is a problem of the run, not of the file.
        const auto picture = o.annotate / (annotation_name(file.path()) + "-p" + std::to_string(index + 1) + ".png");
        std::string why;
        try {
            std::filesystem::create_directories(o.annotate);
            annotate_page(page, found, out, ppm, picture);
            if (!std::filesystem::exists(picture)) why = "not written";
        } catch (const std::exception& e) {
            why = e.what();
        }
        if (!why.empty()) out.problems.push_back("cannot write the annotated page " + picture.string() + ": " + why);
    }
    return out;
}

}  // namespace

bool FileResult::ok() const {
    if (!readable() || !problems.empty()) return false;
    for (const TagResult& t : tags)
        if (!t.ok()) return false;
    return true;
}

namespace {

// This thread's detector for a family and mode, built once: building one
// builds libapriltag's decode table, which cost a third of verifying a
// 20-tag page when each file built its own.
Detector& thread_detector(const ChromaFamily& family, const DetectorOptions& options) {
    // Families live as long as the program (ChromaFamily::get), so their
    // addresses are keys.
    thread_local std::map<std::pair<const ChromaFamily*, DetectMode>, std::unique_ptr<Detector>> detectors;
    auto& d = detectors[{&family, options.mode}];
    if (!d) d = std::make_unique<Detector>(family, options);
    return *d;
}

}  // namespace

FileResult verify_file(const std::filesystem::path& path, const VerifyOptions& o) {
    const auto t0 = std::chrono::steady_clock::now();
    FileResult result;
    result.path = path;
    std::unique_ptr<OutputFile> file;
    try {
        file = OutputFile::open(path, o.dpi);
        result.kind = file->kind();
    } catch (const ReadError& e) {
        result.read_error = e.what();
        return result;
    } catch (const std::exception& e) {
        result.read_error = path.string() + ": " + e.what();
        return result;
    }
    const Manifest& m = file->manifest();
    const ChromaFamily* family = nullptr;
    try {
        family = &ChromaFamily::get(m.family);
        for (const std::string& p : o.simulate) simulation_preset(p);
    } catch (const std::invalid_argument& e) {
        result.read_error = path.string() + ": " + e.what();
        return result;
    }

    // The page must be the size its manifest states: a file scaled for
    // printing ("fit to page") is not the sheet it says it is.
    if (file->declared_width_mm() <= 0)
        result.problems.push_back("declares no page size of its own (PNG without pHYs, SVG without width and height)");
    else if (std::abs(file->declared_width_mm() - m.paper_width_mm) > 0.1 ||
             std::abs(file->declared_height_mm() - m.paper_height_mm) > 0.1)
        result.problems.push_back(fmt("page is %.2f x %.2f mm", file->declared_width_mm(), file->declared_height_mm()) +
                                  fmt(" but its manifest says %.2f x %.2f mm", m.paper_width_mm, m.paper_height_mm));

    // The profile the file embeds must be the one its manifest names (PNG
    // and SVG of a non-RGB device carry the sRGB proof).
    const std::string& want = file->kind() == FileKind::pdf || m.profile_space == "rgb" ? m.profile_md5 : verify::srgb_md5();
    if (file->kind() != FileKind::svg && file->embedded_profile_md5() != want)
        result.problems.push_back("embeds profile " + (file->embedded_profile_md5().empty() ? "none" : file->embedded_profile_md5()) +
                                  " but its manifest calls for " + want + " (" + m.profile_name + ")");

    // Pages on every core, one detector each.
    std::vector<PageOutcome> pages(file->pages());
    DetectorOptions dopt;
    dopt.mode = m.mode == TagMode::april ? DetectMode::april : DetectMode::chroma;
    try {
        io::on_workers(pages.size(), o.threads, [&] {
            return [&, detector = &thread_detector(*family, dopt)](std::size_t i) {
                pages[i] = check_page(*file, i, *family, *detector, o);
            };
        });
    } catch (const std::exception& e) {
        result.read_error = e.what();
        return result;
    }

    CellColours colours;
    const CameraView camera(Profile::srgb());
    for (PageOutcome& p : pages) {
        result.tags.insert(result.tags.end(), p.tags.begin(), p.tags.end());
        result.problems.insert(result.problems.end(), p.problems.begin(), p.problems.end());
        colours.add(p.colours);
    }
    // The cells as rendered against the palette the manifest states.
    for (std::size_t bits = 0; bits < 4 && m.mode != TagMode::april; ++bits) {
        if (colours.n[bits] == 0) continue;
        // The mean colour as the camera's Lab, as the targets were computed.
        const cv::Vec3d bgr = colours.sum[bits] / static_cast<double>(colours.n[bits]) / 255.0;
        const double rgb[3] = {bgr[2], bgr[1], bgr[0]};
        const Lab lab = camera.lab_of(rgb);
        const cv::Vec3d L(lab.L, lab.a, lab.b);
        const Lab& t = m.palette[bits];
        result.palette_delta_e[bits] = std::sqrt((L[0] - t.L) * (L[0] - t.L) + (L[1] - t.a) * (L[1] - t.a) + (L[2] - t.b) * (L[2] - t.b));
        if (result.palette_delta_e[bits] > o.palette_tolerance)
            result.problems.push_back(fmt("cells a%.0f b%.0f", static_cast<double>(bits & 1), static_cast<double>(bits >> 1)) +
                                      fmt(" measure Lab (%.1f, %.1f, %.1f)", L[0], L[1], L[2]) +
                                      fmt(" but the manifest's palette says (%.1f, %.1f, %.1f)", t.L, t.a, t.b) +
                                      fmt(": off by %.1f", result.palette_delta_e[bits]));
    }
    result.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    return result;
}

}  // namespace chromatag
