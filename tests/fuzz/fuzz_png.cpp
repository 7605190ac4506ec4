// The verifier's PNG reader (libpng, the embedded profile, resampling) on
// any bytes, through OutputFile::open and verify_file; and the header-only
// path that reads a PNG's manifest.
#include <cstddef>
#include <cstdint>

#include "opened.hpp"
#include "scratch.hpp"
#include "verify/png_manifest.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    const auto path = fuzz::scratch().write("input.png", data, size);
    try {
        chromatag::verify::png_manifest(path);
    } catch (const chromatag::ReadError&) {
    }
    fuzz::open_and_verify(path);
    return 0;
}
