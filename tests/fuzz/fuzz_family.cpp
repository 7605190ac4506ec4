// The ChromaTag family reader (families/*.json, checked against
// libapriltag) on any bytes: std::invalid_argument naming the file, or a
// family whose two codes share one grid. The file is fuzz.json, so a
// definition that gets past the JSON must be named "fuzz".
#include <cstddef>
#include <cstdint>

#include "chromatag/chroma_family.hpp"
#include "scratch.hpp"

using namespace chromatag;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    const auto path = fuzz::scratch().write("fuzz.json", data, size);
    try {
        const ChromaFamily f = ChromaFamily::load(path);
        if (f.name() != "fuzz" || f.a().total_width() != f.b().total_width() || f.b_quarter_turns() % 4 == 0)
            __builtin_trap();
    } catch (const std::invalid_argument&) {
    }
    return 0;
}
