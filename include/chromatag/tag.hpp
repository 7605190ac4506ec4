#pragma once
// A ChromaTag: code A on the a* axis, code B (turned as its family says:
// 180 degrees in every shipped family) on b*.
#include <cstdint>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "chromatag/chroma_family.hpp"

namespace chromatag {

struct TagSpec {
    std::uint32_t a = 0;  // code drawn on a*
    std::uint32_t b = 0;  // code drawn on b*, turned as the family says
    friend bool operator==(const TagSpec&, const TagSpec&) = default;
    friend auto operator<=>(const TagSpec&, const TagSpec&) = default;
};

std::string to_string(const TagSpec& spec);  // "12" when a == b, else "12:40"

// A malformed or out-of-range item of an id list.
class SpecError : public std::invalid_argument {
public:
    using std::invalid_argument::invalid_argument;
};

// Parses a comma list of items: N (code N on both axes), A:B, ranges N-M
// (each code on both axes) and `all`. Throws SpecError naming the item and
// the valid range. Duplicates are kept in order: a sheet prints what it is
// told to print.
std::vector<TagSpec> parse_tag_specs(std::string_view text, const ChromaFamily& family);

// `specs` as an id list in its shortest usual form ("0-586", "5:9,12"):
// parse_tag_specs gives the same list back.
std::string compact_id_list(const std::vector<TagSpec>& specs);

// Bits of one cell of a composed tag.
enum CellBits : std::uint8_t { kBitA = 1, kBitB = 2 };

// The tag as a total_width grid of cells, each carrying (a-bit, b-bit):
// a-bit from code A as libapriltag draws it, b-bit from code B turned as the
// family says (180 degrees). The family's quiet zone is part of the grid.
CellGrid compose(const ChromaFamily& family, TagSpec spec);

}  // namespace chromatag
