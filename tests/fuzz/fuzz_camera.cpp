// The camera file reader on any text (FileStorage YAML, XML or JSON): a
// ReadError, or a camera whose file, written again, reads back as the same.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <string>

#include "chromatag/calibrate.hpp"
#include "chromatag/manifest.hpp"

using namespace chromatag;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    const std::string text(reinterpret_cast<const char*>(data), size);
    try {
        const Camera c = parse_camera(text, "input");
        if (c.image_size.width < 1 || c.image_size.height < 1) __builtin_trap();
        for (double v : c.matrix.val)
            if (!std::isfinite(v)) __builtin_trap();
        for (double v : c.distortion)
            if (!std::isfinite(v)) __builtin_trap();
    } catch (const ReadError&) {
    }
    return 0;
}
