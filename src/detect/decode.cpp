#include "detect/decode.hpp"

#include "chromatag/chroma_family.hpp"

#include <bit>
#include <cmath>
#include <limits>
#include <vector>

#include <opencv2/core.hpp>

namespace chromatag::detect {
namespace {

// The pixel under (x, y), pixel i spanning [i, i+1) as in libapriltag; NaN
// outside the frame. Nearest, not interpolated: a cell's value is already
// the mean of nine, and the few thousand reads a tag are most of b*'s cost.
double sample(const PixelChannel& ch, double x, double y) {
    if (!(x >= 0 && y >= 0 && x < ch.size.width && y < ch.size.height)) return std::numeric_limits<double>::quiet_NaN();
    return ch.at(static_cast<int>(x), static_cast<int>(y));  // truncation is floor here
}

// A plane v = c0 + c1 u + c2 w fitted to samples, so lighting that varies
// across the tag does not move the threshold (libapriltag's grey model).
struct Plane {
    cv::Vec3d c{0, 0, 0};
    double at(const cv::Point2d& p) const { return c[0] + c[1] * p.x + c[2] * p.y; }
};

Plane fit(const std::vector<cv::Point2d>& at, const std::vector<double>& value) {
    double mean = 0;
    for (double v : value) mean += v;
    mean /= static_cast<double>(value.size());
    Plane flat{{mean, 0, 0}};
    if (value.size() < 6) return flat;
    // Least squares by the normal equations: three unknowns, a few dozen samples.
    cv::Matx33d AtA = cv::Matx33d::zeros();
    cv::Vec3d Atb(0, 0, 0);
    for (std::size_t i = 0; i < value.size(); ++i) {
        const cv::Vec3d r(1, at[i].x, at[i].y);
        AtA += r * r.t();
        Atb += r * value[i];
    }
    if (std::abs(cv::determinant(AtA)) < 1e-12) return flat;
    return {AtA.solve(Atb, cv::DECOMP_LU)};
}

// A position of the code's own image turned `r` quarter turns clockwise.
cv::Point turn(cv::Point p, int w, int r) {
    const auto [x, y] = turn_cell(p.x, p.y, w, r);
    return {x, y};
}

// Rethresholds `level` (value minus threshold, per cell) within each group
// of cells the other code's bit puts together: two means per group, one
// held by the group's fixed cells of this code, the other found among its
// data cells. A group whose two means are closer than `min_contrast` keeps
// the common threshold.
void split_by(const CellGrid& other, const CellGrid& fixed, int quarter_turns, std::vector<double>& level, double min_contrast) {
    const int w = other.width;
    for (int g = 0; g < 2; ++g) {
        std::vector<std::size_t> known[2], data;
        for (int y = 0; y < w; ++y)
            for (int x = 0; x < w; ++x) {
                if ((other.at(x, y) ? 1 : 0) != g) continue;
                const std::size_t i = static_cast<std::size_t>(y * w + x);
                const auto [fx, fy] = turn_cell(x, y, w, 4 - quarter_turns);
                const std::uint8_t f = fixed.at(fx, fy);
                if (f == Family::kDataCell) data.push_back(i);
                else known[f].push_back(i);
            }
        if (data.empty()) continue;
        const auto mean = [&](const std::vector<std::size_t>& cells) {
            double sum = 0;
            for (std::size_t i : cells) sum += level[i];
            return sum / static_cast<double>(cells.size());
        };
        double m[2];
        bool have[2] = {!known[0].empty(), !known[1].empty()};
        for (int v = 0; v < 2; ++v) m[v] = have[v] ? mean(known[v]) : 0;
        if (!have[0] && !have[1]) continue;
        // The missing mean starts at the data cell farthest from the other.
        for (int v = 0; v < 2; ++v)
            if (!have[v]) {
                m[v] = level[data[0]];
                for (std::size_t i : data)
                    if (std::abs(level[i] - m[1 - v]) > std::abs(m[v] - m[1 - v])) m[v] = level[i];
            }
        for (int iter = 0; iter < 8; ++iter) {
            std::vector<std::size_t> side[2] = {known[0], known[1]};
            for (std::size_t i : data) side[std::abs(level[i] - m[1]) < std::abs(level[i] - m[0]) ? 1 : 0].push_back(i);
            for (int v = 0; v < 2; ++v)
                if (!side[v].empty()) m[v] = mean(side[v]);
        }
        if (m[1] - m[0] < min_contrast) continue;
        const double mid = (m[0] + m[1]) / 2;
        for (std::size_t i : data) level[i] -= mid;
        for (int v = 0; v < 2; ++v)
            for (std::size_t i : known[v]) level[i] -= mid;
    }
}

// The mean of a 3x3 patch in the middle half of each cell, row-major:
// robust to blur and noise, and clear of the neighbouring cells. Nothing
// when a cell lies wholly off the frame.
std::optional<std::vector<double>> cell_values(const Family& family, const PixelChannel& channel, const cv::Matx33d& H) {
    const int w = family.total_width();
    std::vector<double> value(static_cast<std::size_t>(w * w));
    const double step = 0.5 / family.width_at_border();  // a quarter cell, in tag units
    for (int y = 0; y < w; ++y)
        for (int x = 0; x < w; ++x) {
            double sum = 0;
            int n = 0;
            const cv::Point2d c = cell_centre(family, x, y);
            for (int dy = -1; dy <= 1; ++dy)
                for (int dx = -1; dx <= 1; ++dx) {
                    const cv::Point2d p = project(H, c.x + dx * step, c.y + dy * step);
                    const double s = sample(channel, p.x, p.y);
                    if (!std::isnan(s)) sum += s, ++n;
                }
            if (n == 0) return std::nullopt;
            value[static_cast<std::size_t>(y * w + x)] = sum / n;
        }
    return value;
}

// What light and dark look like across the tag: planes fitted to the cells
// that are the same in every code (border, quiet zone), found where the
// turned code puts them (fixed cells map onto fixed cells).
std::optional<std::pair<Plane, Plane>> light_and_dark(const Family& family, const std::vector<double>& value, int quarter_turns) {
    const int w = family.total_width();
    const CellGrid& fixed = family.layout();
    std::vector<cv::Point2d> light_at, dark_at;
    std::vector<double> light, dark;
    for (int y = 0; y < w; ++y)
        for (int x = 0; x < w; ++x) {
            if (fixed.at(x, y) == Family::kDataCell) continue;
            const auto [fx, fy] = turn_cell(x, y, w, 4 - quarter_turns);
            const bool is_light = fixed.at(fx, fy) == 1;
            (is_light ? light_at : dark_at).push_back(cell_centre(family, x, y));
            (is_light ? light : dark).push_back(value[static_cast<std::size_t>(y * w + x)]);
        }
    if (light.empty() || dark.empty()) return std::nullopt;
    return std::pair{fit(light_at, light), fit(dark_at, dark)};
}

// The nearest code to the cells' bits in each of the four orientations of
// its own image, the expected one first. A code within max_hamming is the
// only one when twice that is below the family's distance (rotations
// included), and the search stops there.
ChannelDecode nearest_code(const Family& family, const std::vector<double>& level, int max_hamming, int quarter_turns) {
    const int w = family.total_width(), off = family.border_offset();
    ChannelDecode best;
    best.read.hamming = std::numeric_limits<int>::max();
    const bool unique = 2 * max_hamming < family.hamming();
    for (int k = 0; k < 4 && !(unique && best.read.hamming <= max_hamming); ++k) {
        const int r = (quarter_turns + k) % 4;
        std::uint64_t word = 0;
        for (int i = 0; i < family.bits(); ++i) {
            const cv::Point cell = turn({family.bit_x(i) + off, family.bit_y(i) + off}, w, r);
            word = (word << 1) | (level[static_cast<std::size_t>(cell.y * w + cell.x)] > 0 ? 1u : 0u);
        }
        for (std::uint32_t id = 0; id < family.size(); ++id) {
            const int h = std::popcount(word ^ family.code(id));
            if (h < best.read.hamming) best = {{static_cast<int>(id), h, 0}, r};
            if (unique && h <= max_hamming) break;
        }
    }
    return best;
}

// libapriltag's decision margin: the weaker of the mean distances of the
// light and the dark data cells from their threshold.
double decision_margin(const Family& family, const std::vector<double>& level, int rotation) {
    const int w = family.total_width(), off = family.border_offset();
    double light_sum = 0, dark_sum = 0;
    int light_n = 0, dark_n = 0;
    for (int i = 0; i < family.bits(); ++i) {
        const cv::Point cell = turn({family.bit_x(i) + off, family.bit_y(i) + off}, w, rotation);
        const double d = level[static_cast<std::size_t>(cell.y * w + cell.x)];
        if (d > 0) light_sum += d, ++light_n;
        else dark_sum -= d, ++dark_n;
    }
    return std::min(light_n ? light_sum / light_n : 0.0, dark_n ? dark_sum / dark_n : 0.0);
}

}  // namespace

cv::Point2d cell_centre(const Family& family, int x, int y) {
    const double wab = family.width_at_border();
    const int off = family.border_offset();
    return {2 * (x - off + 0.5) / wab - 1, 2 * (y - off + 0.5) / wab - 1};
}

std::optional<ChannelDecode> decode_channel(const Family& family, const PixelChannel& channel, const cv::Matx33d& H,
                                            int max_hamming, int quarter_turns, const CellGrid* other, double* contrast) {
    if (contrast) *contrast = std::numeric_limits<double>::quiet_NaN();
    const std::optional<std::vector<double>> value = cell_values(family, channel, H);
    if (!value) return std::nullopt;  // the quad runs off the frame
    const auto planes = light_and_dark(family, *value, quarter_turns);
    if (!planes) return std::nullopt;
    const auto& [lp, dp] = *planes;
    constexpr double kMinContrast = 8;  // Lab units; below this the channel carries no code
    if (contrast) *contrast = lp.at({0, 0}) - dp.at({0, 0});
    if (lp.at({0, 0}) - dp.at({0, 0}) < kMinContrast) return std::nullopt;

    // Each cell's value against its threshold. With the other code's cells
    // known, the two groups they split the cells into are thresholded
    // apart: a colour cast moves the other axis's colours unequally along
    // this one (docs/method.md).
    const int w = family.total_width();
    std::vector<double> level(value->size());
    for (int y = 0; y < w; ++y)
        for (int x = 0; x < w; ++x) {
            const cv::Point2d t = cell_centre(family, x, y);
            const std::size_t i = static_cast<std::size_t>(y * w + x);
            level[i] = (*value)[i] - (lp.at(t) + dp.at(t)) / 2;
        }
    if (other) split_by(*other, family.layout(), quarter_turns, level, kMinContrast);

    ChannelDecode best = nearest_code(family, level, max_hamming, quarter_turns);
    if (best.read.hamming > max_hamming) return std::nullopt;
    best.read.margin = decision_margin(family, level, best.rotation);
    return best;
}

}  // namespace chromatag::detect
