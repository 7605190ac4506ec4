// The simulation presets, built once from their table.
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "chromatag/simulate.hpp"
#include "simulate/preset_table.hpp"

namespace chromatag {
namespace {

Capture capture_of(const simulate::table::CaptureRow& row) {
    Capture c;
    c.name = std::string(row.name);
    c.illuminant = row.illuminant;
    c.white_balance = row.white_balance;
    c.exposure_ev = row.exposure_ev;
    c.tilt_deg = row.tilt_deg;
    c.edge_px = row.edge_px;
    c.blur_sigma_px = row.blur_sigma_px;
    c.noise = row.noise;
    c.bayer = row.bayer;
    c.jpeg_quality = row.jpeg_quality;
    return c;
}

std::vector<SimPreset> make_presets() {
    std::vector<SimPreset> out;
    for (const auto& p : simulate::table::kPresets) {
        SimPreset preset{std::string(p.name), std::string(p.description), {}};
        for (const auto& row : simulate::table::kCaptures)
            if (row.preset == p.name) preset.captures.push_back(capture_of(row));
        out.push_back(std::move(preset));
    }
    return out;
}

}  // namespace

const std::vector<SimPreset>& simulation_presets() {
    static const std::vector<SimPreset> presets = make_presets();
    return presets;
}

const SimPreset& simulation_preset(std::string_view name) {
    for (const SimPreset& p : simulation_presets())
        if (p.name == name) return p;
    std::string known;
    for (const SimPreset& p : simulation_presets()) known += (known.empty() ? "" : ", ") + p.name;
    throw std::invalid_argument("unknown simulation preset '" + std::string(name) + "' (presets: " + known + ")");
}

}  // namespace chromatag
