#pragma once
// Lengths as users write them ("3cm", "1.5in"), always with a unit, to the
// millimetres every stage works in.
#include <stdexcept>
#include <string_view>

#include "chromatag/export.hpp"

namespace chromatag {

class CHROMATAG_EXPORT UnitError : public std::invalid_argument {
public:
    using std::invalid_argument::invalid_argument;
};

// "3cm", "30 mm", "1.5in", "72pt" to millimetres; a bare number is refused
// (a length without a unit is a misprint waiting to happen). Throws
// UnitError naming the text when it is unparsable, or not positive (negative,
// when `allow_zero`).
// Lengths above 100 m are refused too (a typo, or an overflow waiting).
CHROMATAG_EXPORT double parse_length_mm(std::string_view text, bool allow_zero = false);

inline constexpr double kMmPerInch = 25.4;
inline constexpr double kPtPerMm = 72.0 / kMmPerInch;

}  // namespace chromatag
