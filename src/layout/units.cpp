#include <charconv>
#include <cmath>
#include <string>

#include "chromatag/units.hpp"

namespace chromatag {

double parse_length_mm(std::string_view text, bool allow_zero) {
    const std::string original(text);
    while (!text.empty() && text.front() == ' ') text.remove_prefix(1);
    while (!text.empty() && text.back() == ' ') text.remove_suffix(1);
    double value = 0;
    auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), value);
    if (ec != std::errc() || !std::isfinite(value))
        throw UnitError("unparsable length '" + original + "' (give a number and a unit: mm, cm, in or pt)");
    std::string_view unit(end, static_cast<std::size_t>(text.data() + text.size() - end));
    while (!unit.empty() && unit.front() == ' ') unit.remove_prefix(1);
    double mm = 0;
    if (unit == "mm") mm = value;
    else if (unit == "cm") mm = value * 10.0;
    else if (unit == "in") mm = value * kMmPerInch;
    else if (unit == "pt") mm = value / kPtPerMm;
    else if (unit.empty())
        throw UnitError("length '" + original + "' has no unit (use mm, cm, in or pt, e.g. 3cm)");
    else
        throw UnitError("unknown unit '" + std::string(unit) + "' in length '" + original + "' (use mm, cm, in or pt)");
    if (allow_zero ? !(mm >= 0) : !(mm > 0))
        throw UnitError("length '" + original + "' must be " + (allow_zero ? "zero or more" : "positive"));
    if (mm > 100000) throw UnitError("length '" + original + "' is over 100 m");
    return mm;
}

}  // namespace chromatag
