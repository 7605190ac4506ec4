// TagMode's words, as manifests and command lines spell them.
#include "chromatag/tag.hpp"

namespace chromatag {
namespace {

constexpr TagMode kModes[] = {TagMode::chroma, TagMode::april};

}  // namespace

const char* to_string(TagMode mode) {
    switch (mode) {
    case TagMode::chroma: return "chroma";
    case TagMode::april: return "april";
    }
    return "?";
}

std::optional<TagMode> parse_tag_mode(std::string_view word) {
    for (TagMode mode : kModes)
        if (word == to_string(mode)) return mode;
    return std::nullopt;
}

std::vector<std::string> tag_mode_names() {
    std::vector<std::string> names;
    for (TagMode mode : kModes) names.emplace_back(to_string(mode));
    return names;
}

}  // namespace chromatag
