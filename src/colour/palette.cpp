#include "chromatag/palette.hpp"

#include <algorithm>
#include <numeric>
#include <stdexcept>

#include "chromatag/tag.hpp"

namespace chromatag {

Contrast contrast_of(const std::array<Lab, 4>& c) {
    const Lab &c00 = c[0], &c10 = c[kBitA], &c01 = c[kBitB], &c11 = c[kBitA | kBitB];
    return {std::min(c11.a, c10.a) - std::max(c01.a, c00.a), std::min(c11.b, c01.b) - std::max(c10.b, c00.b)};
}

Contrast Palette::contrast() const {
    return contrast_of({swatches[0].lab, swatches[1].lab, swatches[2].lab, swatches[3].lab});
}

std::vector<GamutSample> sample_gamut_surface(const Profile& profile, int levels) {
    if (levels < 2) throw std::invalid_argument("gamut sampling needs at least 2 levels");
    const int n = profile.channels();
    std::vector<GamutSample> samples;
    std::vector<double> device;
    // Every grid point with at least one channel at 0 or 1.
    std::vector<int> idx(static_cast<std::size_t>(n), 0);
    const auto step = [&](int i) { return static_cast<double>(i) / (levels - 1); };
    for (;;) {
        bool on_surface = false;
        for (int v : idx) on_surface |= (v == 0 || v == levels - 1);
        if (on_surface) {
            GamutSample s;
            for (int c = 0; c < n; ++c) {
                s.device[static_cast<std::size_t>(c)] = step(idx[static_cast<std::size_t>(c)]);
                device.push_back(s.device[static_cast<std::size_t>(c)]);
            }
            samples.push_back(s);
        }
        int c = 0;
        while (c < n && ++idx[static_cast<std::size_t>(c)] == levels) idx[static_cast<std::size_t>(c++)] = 0;
        if (c == n) break;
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

Palette choose_palette(const Profile& profile, int levels) {
    return choose_palette(profile, sample_gamut_surface(profile, levels));
}

std::vector<GamutSample> sample_gamut(const Profile& profile, const GamutOptions& options) {
    if (profile.space() != DeviceSpace::cmyk) return sample_gamut_surface(profile, 256);
    if (!(options.ink_limit > 0) || options.ink_limit > 4)
        throw std::invalid_argument("ink limit must be above 0% and at most 400%");
    constexpr int kCmy = 33, kK = 9;
    std::vector<GamutSample> samples;
    std::vector<double> device;
    for (int k = 0; k < kK; ++k)
        for (int c = 0; c < kCmy; ++c)
            for (int m = 0; m < kCmy; ++m)
                for (int y = 0; y < kCmy; ++y) {
                    const std::array<double, 4> v{c / (kCmy - 1.0), m / (kCmy - 1.0), y / (kCmy - 1.0), k / (kK - 1.0)};
                    if (v[0] + v[1] + v[2] + v[3] > options.ink_limit + 1e-9) continue;
                    samples.push_back({v, {}});
                    device.insert(device.end(), v.begin(), v.end());
                }
    const std::vector<Lab> labs = CameraView(profile).lab(device);
    for (std::size_t i = 0; i < samples.size(); ++i) samples[i].lab = labs[i];
    return samples;
}

Palette choose_palette(const Profile& profile, const GamutOptions& options) {
    return choose_palette(profile, sample_gamut(profile, options));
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
