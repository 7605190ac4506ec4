#include "chromatag/palette.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numeric>
#include <set>
#include <stdexcept>

#include "chromatag/tag.hpp"
#include "colour/surface.hpp"

namespace chromatag {

Contrast contrast_of(const std::array<Lab, 4>& c) {
    const Lab &c00 = c[0], &c10 = c[kBitA], &c01 = c[kBitB], &c11 = c[kBitA | kBitB];
    return {std::min(c11.a, c10.a) - std::max(c01.a, c00.a), std::min(c11.b, c01.b) - std::max(c10.b, c00.b)};
}

Contrast Palette::contrast() const {
    return contrast_of({swatches[0].lab, swatches[1].lab, swatches[2].lab, swatches[3].lab});
}

void check_chroma_contrast(const Palette& palette) {
    const Contrast c = palette.contrast();
    if (!(c.min() < kMinChromaContrast)) return;
    char msg[256];
    std::snprintf(msg, sizeof msg,
                  "profile %s cannot print ChromaTags: its best palette reaches a* %.1f, b* %.1f "
                  "(at least %.0f on both axes is needed)",
                  palette.profile.name().c_str(), c.a, c.b, kMinChromaContrast);
    throw PaletteError(msg);
}

std::vector<GamutSample> sample_gamut_surface(const Profile& profile, int levels) {
    if (levels < 2) throw std::invalid_argument("gamut sampling needs at least 2 levels");
    const std::size_t n = static_cast<std::size_t>(profile.channels());
    const auto step = [&](int i) { return static_cast<double>(i) / (levels - 1); };
    std::vector<GamutSample> samples;
    std::vector<double> device;
    // Each face of the cube: one channel pinned at 0 or 1, the others free.
    // A point on several faces is taken on the first only.
    std::vector<int> idx(n);
    for (std::size_t pinned = 0; pinned < n; ++pinned)
        for (int end : {0, levels - 1}) {
            std::fill(idx.begin(), idx.end(), 0);
            idx[pinned] = end;
            for (;;) {
                bool earlier = false;  // also on a face of a lower channel
                for (std::size_t c = 0; c < pinned; ++c) earlier |= idx[c] == 0 || idx[c] == levels - 1;
                if (!earlier) {
                    GamutSample s;
                    for (std::size_t c = 0; c < n; ++c) s.device[c] = step(idx[c]);
                    device.insert(device.end(), s.device.begin(), s.device.begin() + static_cast<std::ptrdiff_t>(n));
                    samples.push_back(s);
                }
                std::size_t c = 0;
                for (; c < n; ++c) {
                    if (c == pinned) continue;
                    if (++idx[c] < levels) break;
                    idx[c] = 0;
                }
                if (c == n) break;
            }
        }
    const std::vector<Lab> labs = CameraView(profile).lab(device);
    for (std::size_t i = 0; i < samples.size(); ++i) samples[i].lab = labs[i];
    return samples;
}

Palette choose_palette(const Profile& profile, const std::vector<GamutSample>& samples) {
    const std::size_t n = samples.size();
    if (n < 4) throw std::invalid_argument("too few gamut samples to choose a palette");
    std::vector<std::size_t> order(n);
    std::iota(order.begin(), order.end(), 0);
    std::sort(order.begin(), order.end(), [&](std::size_t x, std::size_t y) {
        return samples[x].lab.a < samples[y].lab.a || (samples[x].lab.a == samples[y].lab.a && x < y);
    });
    const auto a_at = [&](std::size_t k) { return samples[order[k]].lab.a; };
    const auto b_at = [&](std::size_t k) { return samples[order[k]].lab.b; };

    // hi set = sorted positions i..n-1, lo set = 0..j: extremes of b* in each.
    std::vector<std::size_t> hi_max(n), hi_min(n), lo_max(n), lo_min(n);
    hi_max[n - 1] = hi_min[n - 1] = n - 1;
    for (std::size_t k = n - 1; k-- > 0;) {
        hi_max[k] = b_at(k) > b_at(hi_max[k + 1]) ? k : hi_max[k + 1];
        hi_min[k] = b_at(k) < b_at(hi_min[k + 1]) ? k : hi_min[k + 1];
    }
    lo_max[0] = lo_min[0] = 0;
    for (std::size_t k = 1; k < n; ++k) {
        lo_max[k] = b_at(k) > b_at(lo_max[k - 1]) ? k : lo_max[k - 1];
        lo_min[k] = b_at(k) < b_at(lo_min[k - 1]) ? k : lo_min[k - 1];
    }
    const auto b_gap = [&](std::size_t i, std::size_t j) {
        return std::min(b_at(hi_max[i]), b_at(lo_max[j])) - std::max(b_at(hi_min[i]), b_at(lo_min[j]));
    };

    // For a fixed lo end j the a* gap grows with i and the b* gap shrinks, so
    // the best i sits where they cross: binary search for it.
    double best = -1e300;
    std::size_t best_i = 1, best_j = 0;
    for (std::size_t j = 0; j + 1 < n; ++j) {
        std::size_t lo = j + 1, hi = n - 1;
        while (lo < hi) {
            const std::size_t mid = (lo + hi) / 2;
            if (a_at(mid) - a_at(j) >= b_gap(mid, j)) hi = mid;
            else lo = mid + 1;
        }
        for (std::size_t i : {lo, lo > j + 1 ? lo - 1 : lo}) {
            const double score = std::min(a_at(i) - a_at(j), b_gap(i, j));
            if (score > best) best = score, best_i = i, best_j = j;
        }
    }

    Palette p;
    p.profile = profile;
    const std::size_t pick[4] = {lo_min[best_j], hi_min[best_i], lo_max[best_j], hi_max[best_i]};
    const CameraView camera(profile);
    for (int bits = 0; bits < 4; ++bits) {
        const GamutSample& s = samples[order[pick[bits]]];
        Swatch& w = p.swatches[static_cast<std::size_t>(bits)];
        w.device.assign(s.device.begin(), s.device.begin() + profile.channels());
        w.lab = s.lab;
        const std::vector<double> rgb = camera.srgb(w.device);
        w.srgb = {rgb[0], rgb[1], rgb[2]};
    }
    return p;
}

double parse_ink_limit(const std::string& text) {
    std::string t = text;
    if (!t.empty() && t.back() == '%') t.pop_back();
    std::size_t used = 0;
    double v = 0;
    try {
        v = std::stod(t, &used);
    } catch (const std::exception&) {
        used = 0;
    }
    if (used == 0 || used != t.size() || !(v > 0) || v > 400)
        throw std::invalid_argument("bad ink limit '" + text + "' (a percentage above 0 and at most 400, e.g. 300%)");
    return v / 100;
}

Palette choose_palette(const Profile& profile, int levels) {
    return choose_palette(profile, sample_gamut_surface(profile, levels));
}

namespace {

// A device grid: `steps[c]` intervals on channel c; RGB and grey keep only
// the cube's surface, CMYK the points within the ink limit.
struct Grid {
    std::vector<int> steps;
    bool surface_only;
    double ink_limit;
};

void convert(const Profile& profile, std::vector<GamutSample>& samples) {
    const std::size_t n = static_cast<std::size_t>(profile.channels());
    std::vector<double> device;
    device.reserve(samples.size() * n);
    for (const GamutSample& s : samples) device.insert(device.end(), s.device.begin(), s.device.begin() + static_cast<std::ptrdiff_t>(n));
    const std::vector<Lab> labs = CameraView(profile).lab(device);
    for (std::size_t i = 0; i < samples.size(); ++i) samples[i].lab = labs[i];
}

// Grid points with every channel c within [lo[c], hi[c]] (in grid steps).
void enumerate(const Grid& g, const std::vector<int>& lo, const std::vector<int>& hi, std::vector<GamutSample>& out) {
    const std::size_t n = g.steps.size();
    std::vector<int> idx(lo);
    for (;;) {
        GamutSample s;
        double ink = 0;
        bool on_surface = false;
        for (std::size_t c = 0; c < n; ++c) {
            s.device[c] = static_cast<double>(idx[c]) / g.steps[c];
            ink += s.device[c];
            on_surface |= idx[c] == 0 || idx[c] == g.steps[c];
        }
        if ((!g.surface_only || on_surface) && ink <= g.ink_limit + 1e-9) out.push_back(s);
        std::size_t c = 0;
        while (c < n && ++idx[c] > hi[c]) idx[c] = lo[c], ++c;
        if (c == n) break;
    }
}

Grid coarse_grid(const Profile& profile, const GamutOptions& options) {
    if (profile.space() == DeviceSpace::cmyk) {
        if (!(options.ink_limit > 0) || options.ink_limit > 4)
            throw std::invalid_argument("ink limit must be above 0% and at most 400%");
        return {{16, 16, 16, 8}, false, options.ink_limit};
    }
    // 51 steps: every fifth 8-bit value, so refinement lands on 8-bit values.
    // A grey device's "surface" would be black and white alone: take it all.
    return {std::vector<int>(static_cast<std::size_t>(profile.channels()), 51), profile.channels() > 1, 4.0};
}

}  // namespace

std::vector<GamutSample> sample_gamut(const Profile& profile, const GamutOptions& options) {
    const Grid g = coarse_grid(profile, options);
    std::vector<GamutSample> samples;
    enumerate(g, std::vector<int>(g.steps.size(), 0), g.steps, samples);
    convert(profile, samples);
    return samples;
}

Palette choose_palette(const Profile& profile, const GamutOptions& options) {
    // Coarse to fine: the best palette on the coarse grid, then the sweep
    // again with every finer grid point around each of its four colours
    // added (8-bit steps for RGB, 1/64 for CMYK), until the palette settles.
    std::vector<GamutSample> samples = sample_gamut(profile, options);
    Palette best = choose_palette(profile, samples);
    const Grid coarse = coarse_grid(profile, options);
    Grid fine = coarse;
    for (int& st : fine.steps) st = profile.space() == DeviceSpace::cmyk ? 64 : 255;
    std::set<std::vector<long>> refined;  // neighbourhoods already added
    for (int round = 0; round < 8; ++round) {
        std::vector<GamutSample> extra;
        for (const Swatch& w : best.swatches) {
            std::vector<int> lo, hi;
            std::vector<long> key;
            for (std::size_t c = 0; c < fine.steps.size(); ++c) {
                const int centre = static_cast<int>(std::lround(w.device[c] * fine.steps[c]));
                const int reach = 2 * fine.steps[c] / coarse.steps[c];  // two coarse steps either side
                lo.push_back(std::max(0, centre - reach));
                hi.push_back(std::min(fine.steps[c], centre + reach));
                key.push_back(centre);
            }
            if (refined.insert(key).second) enumerate(fine, lo, hi, extra);
        }
        if (extra.empty()) break;  // every colour already refined around: settled
        convert(profile, extra);
        samples.insert(samples.end(), extra.begin(), extra.end());
        best = choose_palette(profile, samples);
    }
    return best;
}

Palette black_and_white_palette(const Profile& profile) {
    const int n = profile.channels();
    std::vector<double> white(static_cast<std::size_t>(n), profile.space() == DeviceSpace::cmyk ? 0.0 : 1.0);
    std::vector<double> black(static_cast<std::size_t>(n), 0.0);
    if (profile.space() == DeviceSpace::cmyk) black[3] = 1;
    const CameraView camera(profile);
    Palette p;
    p.profile = profile;
    for (int bits = 0; bits < 4; ++bits) {
        Swatch& w = p.swatches[static_cast<std::size_t>(bits)];
        w.device = (bits & kBitA) ? white : black;
        w.lab = camera.lab_of(w.device);
        const std::vector<double> rgb = camera.srgb(w.device);
        w.srgb = {rgb[0], rgb[1], rgb[2]};
    }
    return p;
}

Palette seed_palette() {
    // (a-,b-), (a+,b-), (a-,b+), (a+,b+) in the paper's sRGB, indexed by bits.
    const double rgb[4][3] = {{25, 255, 255}, {200, 114, 239}, {82, 255, 0}, {255, 125, 42}};
    const Profile srgb = Profile::srgb();
    const CameraView camera(srgb);
    Palette p;
    p.profile = srgb;
    for (std::size_t bits = 0; bits < 4; ++bits) {
        std::vector<double> d{rgb[bits][0] / 255, rgb[bits][1] / 255, rgb[bits][2] / 255};
        p.swatches[bits] = {d, camera.lab_of(d), {d[0], d[1], d[2]}};
    }
    return p;
}

}  // namespace chromatag
