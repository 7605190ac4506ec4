// The profile preset reader (profiles/*.json: an ICC file's path or the
// built-in sRGB) on any bytes, as the preset "fuzz" in a presets folder of
// its own: a ProfileError, or a profile the camera view can use.
#include <cstddef>
#include <cstdint>
#include <cstdlib>

#include "chromatag/colour.hpp"
#include "scratch.hpp"

using namespace chromatag;

extern "C" int LLVMFuzzerInitialize(int*, char***) {
    ::setenv("CHROMATAG_PROFILES", fuzz::scratch().path().c_str(), 1);
    return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    fuzz::scratch().write("fuzz.json", data, size);
    try {
        const Profile p = Profile::load("fuzz");
        if (p.name() != "fuzz" || p.md5().size() != 32) __builtin_trap();
        const CameraView camera(p);
        const std::vector<double> paper(static_cast<std::size_t>(p.channels()), p.space() == DeviceSpace::cmyk ? 0.0 : 1.0);
        if (camera.lab(paper).size() != 1) __builtin_trap();
    } catch (const ProfileError&) {
    }
    return 0;
}
