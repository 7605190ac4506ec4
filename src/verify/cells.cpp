// Every cell of a tag against the code it should carry, and the tag's own
// colours against the palette: decoding alone proves neither, since
// libapriltag reads through a damaged border and a tag in wrong colours
// can still decode.
#include <cmath>

#include "chromatag/units.hpp"
#include "verify/page_check.hpp"

namespace chromatag::verify {
namespace {

// Where in a cell its colour is read, as fractions of its edge: inside,
// clear of the edges a renderer blends with the neighbours.
constexpr double kSamples[] = {0.3, 0.5, 0.7};
// Farther than this from every palette colour, a cell shows none of them.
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
    : file_(file), index_(index), rendered_(rendered), camera_(Profile::srgb()) {
    ppm_ = file.native_ppm() > 0 ? file.native_ppm() : rendered_ppm;
}

bool PagePixels::at(double x_mm, double y_mm, Lab& lab) {
    const int x = static_cast<int>(std::floor(x_mm * ppm_)), y = static_cast<int>(std::floor(y_mm * ppm_));
    cv::Vec3b bgr;
    if (file_.native_ppm() > 0) {
        if (!file_.native_pixel(index_, x, y, bgr)) return false;
    } else {
        if (x < 0 || y < 0 || x >= rendered_.cols || y >= rendered_.rows) return false;
        bgr = rendered_.at<cv::Vec3b>(y, x);
    }
    const std::uint32_t key = bgr[0] | bgr[1] << 8 | bgr[2] << 16;
    auto it = labs_.find(key);
    if (it == labs_.end()) {
        const double rgb[3] = {bgr[2] / 255.0, bgr[1] / 255.0, bgr[0] / 255.0};
        it = labs_.emplace(key, camera_.lab_of(rgb)).first;
    }
    lab = it->second;
    return true;
}

CellCheck check_cells(PagePixels& pixels, const ChromaFamily& family, const Manifest& m, const ManifestTag& t) {
    CellCheck out;
    const CellGrid grid = compose(family, t.spec);
    const double cell = t.size_mm / family.width_at_border();
    const double x0 = t.centre_x_mm - cell * grid.width / 2, y0 = t.centre_y_mm - cell * grid.width / 2;
    // In AprilTag mode a cell is black or white: only its a-bit is drawn.
    const std::size_t drawn = m.mode == TagMode::april ? kBitA : kBitA | kBitB;
    std::array<Lab, 4> sum{};
    std::array<int, 4> n{};
    for (int y = 0; y < grid.width; ++y)
        for (int x = 0; x < grid.width; ++x) {
            const std::size_t want = grid.at(x, y);
            std::string wrong;
            for (const double fy : kSamples)
                for (const double fx : kSamples) {
                    Lab lab;
                    if (!pixels.at(x0 + (x + fx) * cell, y0 + (y + fy) * cell, lab)) {
                        wrong = "lies off the page";
                        continue;
                    }
                    const int got = nearest_bits(lab, m);
                    if (got < 0) wrong = text::format("shows Lab (%.0f, %.0f, %.0f), no palette colour", lab.L, lab.a, lab.b);
                    else if ((static_cast<std::size_t>(got) & drawn) != (want & drawn))
                        wrong = "is " + bits_name(static_cast<std::size_t>(got), m.mode);
                    sum[want].L += lab.L, sum[want].a += lab.a, sum[want].b += lab.b;
                    ++n[want];
                }
            if (wrong.empty()) continue;
            if (++out.wrong <= 3)
                out.wrong_cells.push_back("column " + std::to_string(x) + ", row " + std::to_string(y) + " " + wrong +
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
