// Every cell of a tag against the code it should carry, and the tag's own
// colours against the palette: decoding alone proves neither, since
// libapriltag reads through a damaged border and a tag in wrong colours
// can still decode.
#include <cmath>
#include <utility>

#include "chromatag/units.hpp"
#include "verify/page_check.hpp"

namespace chromatag::verify {
namespace {

// Farther than this from every palette colour, a pixel shows none of them.
constexpr double kMaxCellDeltaE = 30;
double delta_e(const Lab& x, const Lab& y) { return std::sqrt((x.L - y.L) * (x.L - y.L) + (x.a - y.a) * (x.a - y.a) + (x.b - y.b) * (x.b - y.b)); }

std::string bits_name(std::size_t bits, TagMode mode) {
    if (mode == TagMode::april) return bits & kBitA ? "white" : "black";
    return std::string(bits & kBitA ? "a1" : "a0") + (bits & kBitB ? " b1" : " b0");
}

// The palette colour nearest `lab`, or -1 if none is near.
int nearest_bits(const Lab& lab, const Manifest& m) {
    int best = -1;
    double best_d = kMaxCellDeltaE;
    for (std::size_t bits = 0; bits < 4; ++bits)
        if (const double d = delta_e(lab, m.palette[bits]); d < best_d) best_d = d, best = static_cast<int>(bits);
    return best;
}

}  // namespace

PagePixels::PagePixels(const OutputFile& file, std::size_t index, const cv::Mat& rendered, double rendered_ppm)
    : file_(file), index_(index), rendered_(rendered), native_(file.native_ppm() > 0), camera_(Profile::srgb()) {
    ppm_ = native_ ? file.native_ppm() : rendered_ppm;
}

bool PagePixels::pixel(int x, int y, cv::Vec3b& bgr) const {
    if (native_) return file_.native_pixel(index_, x, y, bgr);
    if (x < 0 || y < 0 || x >= rendered_.cols || y >= rendered_.rows) return false;
    bgr = rendered_.at<cv::Vec3b>(y, x);
    return true;
}

const Lab& PagePixels::lab(const cv::Vec3b& bgr) {
    const std::uint32_t key = bgr[0] | bgr[1] << 8 | bgr[2] << 16;
    auto it = labs_.find(key);
    if (it == labs_.end()) {
        const double rgb[3] = {bgr[2] / 255.0, bgr[1] / 255.0, bgr[0] / 255.0};
        it = labs_.emplace(key, camera_.lab_of(rgb)).first;
    }
    return it->second;
}

namespace {

// The pixels [first, last] whose whole footprint lies `inset` pixels inside
// the span [a, b] mm; a cell too small for any gets its middle pixel.
std::pair<int, int> pixel_span(double a_mm, double b_mm, double ppm, double inset) {
    const double a = a_mm * ppm + inset, b = b_mm * ppm - inset;
    const int first = static_cast<int>(std::ceil(a - 1e-6)), last = static_cast<int>(std::floor(b + 1e-6)) - 1;
    if (first <= last) return {first, last};
    const int middle = static_cast<int>(std::floor((a + b) / 2));
    return {middle, middle};
}

// One pixel of a cell that should show `want`: what is wrong with it
// (empty if nothing), and its distance to the palette colour it shows.
struct PixelVerdict {
    std::string fault;
    double delta_e = 0;
};
PixelVerdict judge(const Lab& lab, std::size_t want, std::size_t drawn, const Manifest& m) {
    const int got = nearest_bits(lab, m);
    if (got < 0) return {text::format("shows Lab (%.0f, %.0f, %.0f), no palette colour", lab.L, lab.a, lab.b)};
    const auto bits = static_cast<std::size_t>(got);
    if ((bits & drawn) != (want & drawn)) return {"is " + bits_name(bits, m.mode)};
    return {{}, delta_e(lab, m.palette[bits])};
}

}  // namespace

// Every pixel of every cell, not a few samples: a repaint that spares the
// sample points, or only a cell's rim, would pass a sampler.
CellCheck check_cells(PagePixels& pixels, const ChromaFamily& family, const Manifest& m, const ManifestTag& t) {
    CellCheck out;
    const CellGrid grid = compose(family, t.spec);
    const double cell = t.size_mm / family.width_at_border();
    const double x0 = t.centre_x_mm - cell * grid.width / 2, y0 = t.centre_y_mm - cell * grid.width / 2;
    // In AprilTag mode a cell is black or white: only its a-bit is drawn.
    const std::size_t drawn = m.mode == TagMode::april ? kBitA : kBitA | kBitB;
    std::array<Lab, 4> sum{};
    std::array<double, 4> n{};
    for (int y = 0; y < grid.width; ++y)
        for (int x = 0; x < grid.width; ++x) {
            const std::size_t want = grid.at(x, y);
            const auto [px0, px1] = pixel_span(x0 + x * cell, x0 + (x + 1) * cell, pixels.ppm(), pixels.inset());
            const auto [py0, py1] = pixel_span(y0 + y * cell, y0 + (y + 1) * cell, pixels.ppm(), pixels.inset());
            std::string wrong;
            int bad = 0;
            cv::Point first_bad;
            cv::Vec3b last;
            const Lab* lab = nullptr;  // last's, in the page's table (which never moves an entry)
            bool seen = false;
            PixelVerdict verdict;
            for (int py = py0; py <= py1; ++py)
                for (int px = px0; px <= px1; ++px) {
                    cv::Vec3b bgr;
                    if (!pixels.pixel(px, py, bgr)) {
                        wrong = "lies off the page";
                        continue;
                    }
                    // A cell is mostly one colour: look it up, and judge it, once a run of it.
                    if (!seen || bgr != last) lab = &pixels.lab(bgr), verdict = judge(*lab, want, drawn, m), last = bgr, seen = true;
                    sum[want].L += lab->L, sum[want].a += lab->a, sum[want].b += lab->b;
                    ++n[want];
                    if (verdict.fault.empty()) {
                        if (verdict.delta_e > out.worst_delta_e[want])
                            out.worst_delta_e[want] = verdict.delta_e, out.worst_lab[want] = *lab, out.worst_at[want] = {px, py};
                        continue;
                    }
                    if (bad++ == 0) first_bad = {px, py}, wrong = verdict.fault;
                }
            if (wrong.empty()) continue;
            const int total = (px1 - px0 + 1) * (py1 - py0 + 1);
            if (++out.wrong <= 3)
                out.wrong_cells.push_back("column " + std::to_string(x) + ", row " + std::to_string(y) + " " + wrong +
                                          (bad > 0 ? text::format(" at pixel (%.0f, %.0f)", first_bad.x, first_bad.y) + text::format(", %.0f of its %.0f", bad, total) : "") +
                                          ", should be " + bits_name(want, m.mode));
        }
    for (std::size_t bits = 0; bits < 4 && m.mode != TagMode::april; ++bits)
        if (n[bits] > 0) {
            const Lab mean{sum[bits].L / n[bits], sum[bits].a / n[bits], sum[bits].b / n[bits]};
            out.measured[bits] = mean;
            out.delta_e[bits] = delta_e(mean, m.palette[bits]);
        }
    return out;
}

}  // namespace chromatag::verify
