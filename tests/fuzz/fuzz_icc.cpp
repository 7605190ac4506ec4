// An ICC file given as --profile (validated by Little CMS: class, colour
// space, both transforms the toolkit needs) on any bytes: a ProfileError,
// or a profile the camera view can use. And the MD5 of the same bytes as
// the verifier computes it for an embedded profile: a std::runtime_error
// when they are not ICC.
#include <cstddef>
#include <cstdint>
#include <span>
#include <stdexcept>

#include "chromatag/colour.hpp"
#include "scratch.hpp"

using namespace chromatag;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    try {
        if (icc_md5(std::span<const std::uint8_t>(data, size)).size() != 32) __builtin_trap();
    } catch (const std::runtime_error&) {
    }
    const auto path = fuzz::scratch().write("input.icc", data, size);
    try {
        const Profile p = Profile::load(path.string());
        const CameraView camera(p);
        const std::vector<double> paper(static_cast<std::size_t>(p.channels()), p.space() == DeviceSpace::cmyk ? 0.0 : 1.0);
        if (camera.lab(paper).size() != 1) __builtin_trap();
    } catch (const ProfileError&) {
    }
    return 0;
}
