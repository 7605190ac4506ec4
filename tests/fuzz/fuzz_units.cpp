// Lengths (--size, --margin) and paper sizes (--paper) on any text: a
// UnitError (std::invalid_argument for paper), or a length in range.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "chromatag/sheet.hpp"
#include "chromatag/units.hpp"

using namespace chromatag;

namespace {

// What parse_length_mm promises of what it returns.
bool in_range(double mm, bool allow_zero) { return std::isfinite(mm) && (allow_zero ? mm >= 0 : mm > 0) && mm <= 100000; }

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    if (size < 1) return 0;
    const std::string_view text(reinterpret_cast<const char*>(data + 1), size - 1);
    switch (data[0] % 3) {
    case 0:
    case 1:
        try {
            const bool allow_zero = data[0] % 3 == 1;
            if (!in_range(parse_length_mm(text, allow_zero), allow_zero)) __builtin_trap();
        } catch (const UnitError&) {
        }
        break;
    default:
        try {
            const Paper p = paper_by_name(text);
            if (!in_range(p.width_mm, false) || !in_range(p.height_mm, false)) __builtin_trap();
        } catch (const std::invalid_argument&) {
        }
    }
    return 0;
}
