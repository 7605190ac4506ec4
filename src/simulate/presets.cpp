// The simulation presets (docs/simulation.md lists them in this order).
#include <cstdio>
#include <stdexcept>
#include <string>

#include "chromatag/simulate.hpp"

namespace chromatag {
namespace {

Capture named(std::string name, Capture c) {
    c.name = std::move(name);
    return c;
}

std::string ev_name(double ev) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%+g EV", ev);
    return buf;
}

std::string num(double v) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%g", v);
    return buf;
}

Capture phone_capture() {
    Capture c;
    c.illuminant = Illuminant::f11;
    c.exposure_ev = 0.3;
    c.tilt_deg = 35;
    c.edge_px = 80;
    c.blur_sigma_px = 0.7;
    c.noise = 0.01;
    c.bayer = true;
    c.jpeg_quality = 80;
    c.name = "phone: F11, +0.3 EV, 35 degrees, 80 px, blur 0.7, noise 0.01, Bayer, JPEG 80";
    return c;
}

std::vector<SimPreset> make_presets() {
    std::vector<SimPreset> out;
    const Capture base;  // D65, white balanced, 0 EV, frontal, 120 px, nothing else

    out.push_back({"clean", "D65, white balanced, frontal, 120 px, no blur, noise or codec: the print as it is", {named("D65, frontal, 120 px", base)}});

    SimPreset il{"illuminants",
                 "D65, A (tungsten) and F11 (fluorescent), each with and without white balance on the paper; frontal, 120 px",
                 {}};
    for (Illuminant i : {Illuminant::d65, Illuminant::a, Illuminant::f11})
        for (bool wb : {true, false}) {
            Capture c = base;
            c.illuminant = i;
            c.white_balance = wb;
            il.captures.push_back(named(std::string(to_string(i)) + (wb ? ", with white balance" : ", no white balance"), c));
        }
    out.push_back(il);

    SimPreset ex{"exposure", "D65, frontal, 120 px, exposure -2 to +2 EV in linear light, clipped", {}};
    for (double ev : {-2.0, -1.5, -1.0, -0.5, 0.5, 1.0, 1.5, 2.0}) {
        Capture c = base;
        c.exposure_ev = ev;
        ex.captures.push_back(named(ev_name(ev), c));
    }
    out.push_back(ex);

    SimPreset ti{"tilt", "D65, 120 px frontal width, the tag turned 30, 45 and 60 degrees about its horizontal axis", {}};
    for (double deg : {30.0, 45.0, 60.0}) {
        Capture c = base;
        c.tilt_deg = deg;
        ti.captures.push_back(named(num(deg) + " degrees", c));
    }
    out.push_back(ti);

    SimPreset di{"distance", "D65, frontal, tag edge 200 px down to 10 px", {}};
    for (double px : {200.0, 140.0, 100.0, 70.0, 50.0, 35.0, 25.0, 18.0, 13.0, 10.0}) {
        Capture c = base;
        c.edge_px = px;
        di.captures.push_back(named(num(px) + " px", c));
    }
    out.push_back(di);

    SimPreset bl{"blur", "D65, frontal, 100 px, Gaussian defocus sigma 0.5 to 2.5 px", {}};
    for (double s : {0.5, 1.0, 1.5, 2.5}) {
        Capture c = base;
        c.edge_px = 100;
        c.blur_sigma_px = s;
        bl.captures.push_back(named("blur " + num(s) + " px at 100 px", c));
    }
    out.push_back(bl);

    SimPreset no{"noise", "D65, frontal, 120 px, sensor noise sigma 0.01 to 0.04 of full scale plus shot noise", {}};
    for (double s : {0.01, 0.02, 0.04}) {
        Capture c = base;
        c.noise = s;
        no.captures.push_back(named("noise " + num(s), c));
    }
    out.push_back(no);

    SimPreset ba{"bayer", "D65, frontal, RGGB mosaic and OpenCV's edge-aware demosaic at 100 and 40 px", {}};
    for (double px : {100.0, 40.0}) {
        Capture c = base;
        c.edge_px = px;
        c.bayer = true;
        ba.captures.push_back(named("Bayer at " + num(px) + " px", c));
    }
    out.push_back(ba);

    SimPreset jp{"jpeg", "D65, frontal, 100 px, JPEG 4:2:0 at quality 90, 70 and 50", {}};
    for (int q : {90, 70, 50}) {
        Capture c = base;
        c.edge_px = 100;
        c.jpeg_quality = q;
        jp.captures.push_back(named("JPEG " + std::to_string(q) + " at 100 px", c));
    }
    out.push_back(jp);

    out.push_back({"phone", "a phone under office light: F11 white balanced, +0.3 EV, 35 degrees, 80 px, blur 0.7, noise 0.01, Bayer, JPEG 80",
                   {phone_capture()}});

    // Where tags are lost: small, soft, dim, coloured, compressed at once.
    SimPreset ha{"hard", "combinations at the edge of decoding, to tell systems apart: small tags with blur, JPEG, "
                         "underexposure, noise or untreated coloured light", {}};
    const auto hard = [&](const std::string& name, double px, double blur, int jpeg, double ev, double noise, bool bayer,
                          Illuminant light, bool wb, double tilt) {
        Capture c = base;
        c.edge_px = px, c.blur_sigma_px = blur, c.jpeg_quality = jpeg, c.exposure_ev = ev, c.noise = noise;
        c.bayer = bayer, c.illuminant = light, c.white_balance = wb, c.tilt_deg = tilt;
        ha.captures.push_back(named(name, c));
    };
    hard("24 px, blur 1, JPEG 70", 24, 1.0, 70, 0, 0, false, Illuminant::d65, true, 0);
    hard("30 px, A without white balance, noise 0.02", 30, 0, 0, 0, 0.02, false, Illuminant::a, false, 0);
    hard("40 px, -1.5 EV, noise 0.03, Bayer", 40, 0, 0, -1.5, 0.03, true, Illuminant::d65, true, 0);
    hard("60 px, 60 degrees, blur 1.5", 60, 1.5, 0, 0, 0, false, Illuminant::d65, true, 60);
    hard("20 px, Bayer, JPEG 80", 20, 0, 80, 0, 0, true, Illuminant::d65, true, 0);
    hard("32 px, F11 without white balance, blur 1, JPEG 60", 32, 1.0, 60, 0, 0, false, Illuminant::f11, false, 0);
    out.push_back(ha);

    Capture tungsten = base;
    tungsten.illuminant = Illuminant::a;
    tungsten.edge_px = 90;
    tungsten.jpeg_quality = 85;
    out.push_back({"default",
                   "what CI runs on every tag of a family: the phone capture, and A white balanced at 90 px with JPEG 85",
                   {phone_capture(), named("A, with white balance, 90 px, JPEG 85", tungsten)}});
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
