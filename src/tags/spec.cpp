#include <algorithm>
#include <charconv>
#include <map>
#include <string>

#include "chromatag/tag.hpp"
#include "common/text.hpp"

namespace chromatag {
namespace {

std::string_view trim(std::string_view s) { return text::trim(s, " \t"); }

std::string id_range(const ChromaFamily& family) {
    const std::uint32_t a = family.a().size(), b = family.b().size();
    if (a == b) return family.name() + " has ids 0-" + std::to_string(a - 1);
    return family.name() + " has ids 0-" + std::to_string(a - 1) + " on a* and 0-" + std::to_string(b - 1) + " on b*";
}

[[noreturn]] void fail(std::string_view item, const ChromaFamily& family, std::string_view why) {
    throw SpecError("bad id item '" + std::string(item) + "': " + std::string(why) + " (" + id_range(family) +
                    "; items are N, A:B, N-M or all)");
}

// An id valid for the axis whose family has `size` codes.
std::uint32_t parse_id(std::string_view text, std::string_view item, const ChromaFamily& family, std::uint32_t size) {
    text = trim(text);
    if (text.empty()) fail(item, family, "missing number");
    std::uint64_t value = 0;
    auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), value);
    if (ec == std::errc::result_out_of_range) fail(item, family, "id out of range");
    if (ec != std::errc() || end != text.data() + text.size()) fail(item, family, "not a whole number");
    if (value >= size) fail(item, family, "id out of range");
    return static_cast<std::uint32_t>(value);
}

// "id 12" (the same code on both axes) or "tag 5:9".
std::string tag_words(const TagSpec& spec) { return (spec.a == spec.b ? "id " : "tag ") + to_string(spec); }

[[noreturn]] void fail_duplicate(const TagSpec& spec, std::string_view first, std::string_view second) {
    std::string what = tag_words(spec) + " is listed twice";
    if (first != to_string(spec) || second != to_string(spec))
        what += " (in '" + std::string(first) + "' and in '" + std::string(second) + "')";
    throw SpecError(what, SpecError::Reason::duplicate);
}

}  // namespace

std::string to_string(const TagSpec& spec) {
    return spec.a == spec.b ? std::to_string(spec.a) : std::to_string(spec.a) + ":" + std::to_string(spec.b);
}

std::vector<TagSpec> parse_tag_specs(std::string_view text, const ChromaFamily& family, Copies copies) {
    // An id alone goes on both axes, so it must be valid on both.
    const std::uint32_t both = std::min(family.a().size(), family.b().size());
    std::vector<TagSpec> specs;
    std::vector<std::string_view> items;  // the item each spec came from, to name a duplicate's
    if (trim(text).empty()) throw SpecError("empty id list (items are N, A:B, N-M or all)");
    std::size_t start = 0;
    while (start <= text.size()) {
        std::size_t comma = text.find(',', start);
        if (comma == std::string_view::npos) comma = text.size();
        std::string_view item = trim(text.substr(start, comma - start));
        start = comma + 1;
        if (item.empty()) fail(item, family, "empty item");
        if (item == "all") {
            for (std::uint32_t id = 0; id < both; ++id) specs.push_back({id, id});
        } else if (auto colon = item.find(':'); colon != std::string_view::npos) {
            specs.push_back({parse_id(item.substr(0, colon), item, family, family.a().size()),
                             parse_id(item.substr(colon + 1), item, family, family.b().size())});
        } else if (auto dash = item.find('-'); dash != std::string_view::npos) {
            std::uint32_t lo = parse_id(item.substr(0, dash), item, family, both);
            std::uint32_t hi = parse_id(item.substr(dash + 1), item, family, both);
            if (hi < lo) fail(item, family, "range runs backwards");
            for (std::uint32_t id = lo; id <= hi; ++id) specs.push_back({id, id});
        } else {
            std::uint32_t id = parse_id(item, item, family, both);
            specs.push_back({id, id});
        }
        items.resize(specs.size(), item);
        if (comma == text.size()) break;
    }
    if (copies == Copies::refuse) {
        std::map<TagSpec, std::size_t> first;
        for (std::size_t i = 0; i < specs.size(); ++i)
            if (auto [at, fresh] = first.emplace(specs[i], i); !fresh) fail_duplicate(specs[i], items[at->second], items[i]);
    }
    return specs;
}

std::string compact_id_list(const std::vector<TagSpec>& specs) {
    std::string out;
    for (std::size_t i = 0; i < specs.size();) {
        std::size_t j = i;  // specs[i..j] one code each, counting up by one
        while (specs[i].a == specs[i].b && j + 1 < specs.size() && specs[j + 1].a == specs[j + 1].b &&
               specs[j + 1].a == specs[j].a + 1)
            ++j;
        if (!out.empty()) out += ',';
        out += j > i ? std::to_string(specs[i].a) + "-" + std::to_string(specs[j].a) : to_string(specs[i]);
        i = j + 1;
    }
    return out;
}

void check_unique(const std::vector<TagSpec>& specs) {
    std::map<TagSpec, std::size_t> seen;
    for (const TagSpec& s : specs)
        if (++seen[s] == 2) throw SpecError(tag_words(s) + " is listed twice", SpecError::Reason::duplicate);
}

}  // namespace chromatag
