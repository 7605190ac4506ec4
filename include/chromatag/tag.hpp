#pragma once
// A ChromaTag: code A on the a* axis, code B (turned as its family says:
// 180 degrees in every shipped family) on b*.
#include <cstdint>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "chromatag/chroma_family.hpp"
#include "chromatag/export.hpp"

namespace chromatag {

// What kind of tag: a sheet's, a manifest's, and what a detector looks for.
enum class TagMode {
    chroma,  // ChromaTags: code A on a*, code B on b*
    april,   // black-and-white AprilTags of code A, to compare with
};

// "chroma" or "april": the word in the manifest and on the command line.
CHROMATAG_EXPORT const char* to_string(TagMode mode);
// The mode a word names; nullopt for any other word.
CHROMATAG_EXPORT std::optional<TagMode> parse_tag_mode(std::string_view word);
// Every mode's word, in declaration order.
CHROMATAG_EXPORT std::vector<std::string> tag_mode_names();

struct TagSpec {
    std::uint32_t a = 0;  // code drawn on a*
    std::uint32_t b = 0;  // code drawn on b*, turned as the family says
    friend bool operator==(const TagSpec&, const TagSpec&) = default;
    friend auto operator<=>(const TagSpec&, const TagSpec&) = default;
};

CHROMATAG_EXPORT std::string to_string(const TagSpec& spec);  // "12" when a == b, else "12:40"

// A malformed or out-of-range item of an id list, or a tag listed twice.
// The reason says which remedy applies, for a caller that knows the options
// behind it (a command line names its flags).
class CHROMATAG_EXPORT SpecError : public std::invalid_argument {
public:
    enum class Reason {
        other,
        duplicate,  // one tag (the same code on a* and on b*) listed twice
    };
    explicit SpecError(const std::string& what, Reason reason = Reason::other)
        : std::invalid_argument(what), reason_(reason) {}
    Reason reason() const noexcept { return reason_; }

private:
    Reason reason_;
};

// Whether an id list may name one tag more than once: copies of it printed.
enum class Copies { refuse, allow };

// Parses a comma list of items: N (code N on both axes, so N is N:N), A:B,
// ranges N-M (each code on both axes) and `all`. Throws SpecError naming
// the item and the valid range. A tag listed twice (12,12; all,all; 0-5,3)
// is refused, naming it and the items it came from, unless copies are
// allowed: then the tags are kept as listed, in order.
CHROMATAG_EXPORT std::vector<TagSpec> parse_tag_specs(std::string_view text, const ChromaFamily& family, Copies copies = Copies::refuse);

// Throws SpecError (duplicate) naming the first tag of `specs` that is
// listed a second time.
CHROMATAG_EXPORT void check_unique(const std::vector<TagSpec>& specs);

// `specs` as an id list in its shortest usual form ("0-586", "5:9,12"):
// parse_tag_specs gives the same list back.
CHROMATAG_EXPORT std::string compact_id_list(const std::vector<TagSpec>& specs);

// Bits of one cell of a composed tag.
enum CellBits : std::uint8_t { kBitA = 1, kBitB = 2 };

// The tag as a total_width grid of cells, each carrying (a-bit, b-bit):
// a-bit from code A as libapriltag draws it, b-bit from code B turned as the
// family says (180 degrees). The family's quiet zone is part of the grid.
CHROMATAG_EXPORT CellGrid compose(const ChromaFamily& family, TagSpec spec);

}  // namespace chromatag
