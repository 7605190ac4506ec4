// The id list parser (--ids) on any text, for every shipped family: a
// SpecError, or ids each valid on its axis.
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "chromatag/tag.hpp"

using namespace chromatag;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    // An id list is a command-line argument: longer ones only repeat `all`
    // (tens of thousands of ids each) and measure the allocator.
    if (size < 1 || size > 512) return 0;
    static const std::vector<std::string> names = ChromaFamily::names();
    const ChromaFamily& family = ChromaFamily::get(names[data[0] % names.size()]);
    const std::string_view text(reinterpret_cast<const char*>(data + 1), size - 1);
    try {
        for (const TagSpec& s : parse_tag_specs(text, family))
            if (s.a >= family.a().size() || s.b >= family.b().size()) __builtin_trap();
    } catch (const SpecError&) {
    }
    return 0;
}
