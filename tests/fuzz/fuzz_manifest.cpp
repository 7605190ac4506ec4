// The manifest reader on any text: a ReadError, or a manifest of at least
// one page that the writer can write again.
#include <cstddef>
#include <cstdint>
#include <string>

#include "chromatag/manifest.hpp"

using namespace chromatag;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    const std::string json(reinterpret_cast<const char*>(data), size);
    try {
        const Manifest m = parse_manifest(json, "input");
        if (m.pages.empty()) __builtin_trap();
        if (to_json(m).empty()) __builtin_trap();
    } catch (const ReadError&) {
    }
    return 0;
}
