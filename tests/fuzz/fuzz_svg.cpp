// The verifier's SVG reader (the manifest in <metadata>, librsvg, linked
// and run in-process) on any bytes, through OutputFile::open and
// verify_file.
#include <cstddef>
#include <cstdint>

#include "opened.hpp"
#include "scratch.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    fuzz::open_and_verify(fuzz::scratch().write("input.svg", data, size));
    return 0;
}
