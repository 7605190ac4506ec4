// A manifest read back. A file is input like any other: every field is
// checked for its type and range before anything uses it, and an error
// names the field by its path in the JSON ("pages[2].tags[0].a").
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>

#include <nlohmann/json.hpp>

#include "chromatag/manifest.hpp"
#include "common/text.hpp"
#include "layout/json_fields.hpp"

namespace chromatag {
namespace {

using nlohmann::json;
using text::format;
using layout::item;

// Errors name the manifest's fields.
struct Fields : layout::JsonFields {
    explicit Fields(const std::string& where) : JsonFields(where, "manifest field") {}
};

bool is_hex(const std::string& s, std::size_t length) {
    return s.size() == length && std::all_of(s.begin(), s.end(), [](char c) { return (c >= '0' && c <= '9') || (c >= 'a' && c <= 'f'); });
}

std::size_t channels_of(const std::string& space) { return space == "cmyk" ? 4 : space == "grey" ? 1 : 3; }

void read_profile(const Fields& f, const json& j, Manifest& m) {
    const json& p = f.object(j, "profile");
    m.profile_name = f.text(p, "profile.name");
    f.optional(p, "profile.source", m.profile_source);
    m.profile_md5 = f.text(p, "profile.md5");
    if (!is_hex(m.profile_md5, 32)) f.fail("profile.md5", "'" + m.profile_md5 + "' is not 32 lowercase hex digits");
    m.profile_space = f.text(p, "profile.space");
    if (m.profile_space != "rgb" && m.profile_space != "cmyk" && m.profile_space != "grey")
        f.fail("profile.space", "'" + m.profile_space + "' is not rgb, cmyk or grey");
}

// Four swatches, one for each pair of bits; device values as many as the
// profile's space has channels (an RGB file's manifest cannot say CMYK).
void read_palette(const Fields& f, const json& j, int version, Manifest& m) {
    const json& palette = f.object(j, "palette");
    const json& swatches = f.array(palette, "palette.swatches", 4, 4);
    std::array<bool, 4> seen{};
    for (std::size_t i = 0; i < swatches.size(); ++i) {
        const std::string at = item("palette.swatches", i);
        const json& s = swatches[i];
        if (!s.is_object()) f.fail(at, "is not an object");
        const std::size_t bits = f.whole(s, at + ".a_bit", 0, 1) | (f.whole(s, at + ".b_bit", 0, 1) << 1);
        if (seen[bits]) f.fail(at, "repeats the bits of an earlier swatch");
        seen[bits] = true;
        const json& lab = f.array(s, at + ".lab", 3, 3);
        m.palette[bits] = {f.number_of(lab[0], at + ".lab[0]", -1, 101), f.number_of(lab[1], at + ".lab[1]", -200, 200),
                           f.number_of(lab[2], at + ".lab[2]", -200, 200)};
        if (version < 2 && !s.contains("device")) continue;
        const std::size_t n = channels_of(m.profile_space);
        const json& device = f.array(s, at + ".device", 0, 4);
        if (device.size() != n)
            f.fail(at + ".device", "has " + std::to_string(device.size()) + " values, but profile.space " + m.profile_space +
                                       " has " + std::to_string(n) + " channels");
        for (std::size_t c = 0; c < n; ++c) m.device[bits].push_back(f.number_of(device[c], item(at + ".device", c), -1e-6, 1 + 1e-6));
    }
    f.optional(palette, "palette.contrast_a", m.contrast_a);
    f.optional(palette, "palette.contrast_b", m.contrast_b);
}

void read_set(const Fields& f, const json& j, Manifest& m) {
    const json& set = f.object(j, "set");
    m.set.id = f.text(set, "set.id");
    if (!is_hex(m.set.id, 16)) f.fail("set.id", "'" + m.set.id + "' is not 16 lowercase hex digits");
    m.set.pages = f.whole(set, "set.pages", 1, 1000000);
    m.set.tags = f.text(set, "set.tags");
    if (!j.contains("formats")) return;
    const json& formats = f.array(j, "formats", 1, 3);
    for (std::size_t i = 0; i < formats.size(); ++i) {
        const std::string name = formats[i].is_string() ? formats[i].get<std::string>() : "";
        if (name != "pdf" && name != "svg" && name != "png") f.fail(item("formats", i), "is not pdf, svg or png");
        if (std::find(m.formats.begin(), m.formats.end(), name) != m.formats.end()) f.fail(item("formats", i), "repeats " + name);
        m.formats.push_back(name);
    }
    // Older runs' manifests have no png_dpi: their PNGs are then held to their own resolution.
    if (!j.contains("png_dpi")) return;
    if (std::find(m.formats.begin(), m.formats.end(), "png") == m.formats.end()) f.fail("png_dpi", "is given, though the run wrote no PNG");
    m.png_dpi = f.number(j, "png_dpi", 1, 100000, true);
}

// Each page: its number in the set (rising, none twice) and its tags,
// each on the paper.
void read_pages(const Fields& f, const json& j, Manifest& m) {
    const std::size_t most = m.set.pages ? m.set.pages : 1000000;
    const json& pages = f.array(j, "pages", 1, most);
    for (std::size_t i = 0; i < pages.size(); ++i) {
        const std::string at = item("pages", i);
        const json& page = pages[i];
        if (!page.is_object()) f.fail(at, "is not an object");
        const std::size_t number = f.whole(page, at + ".page", m.page_numbers.empty() ? 1 : m.page_numbers.back() + 1, most);
        const json& tags = f.array(page, at + ".tags", 0, 1000000);
        std::vector<ManifestTag> out;
        for (std::size_t k = 0; k < tags.size(); ++k) {
            const std::string tag = item(at + ".tags", k);
            const json& t = tags[k];
            if (!t.is_object()) f.fail(tag, "is not an object");
            constexpr std::uint64_t kMaxCode = std::numeric_limits<std::uint32_t>::max();
            ManifestTag e;
            e.spec = {static_cast<std::uint32_t>(f.whole(t, tag + ".a", 0, kMaxCode)),
                      static_cast<std::uint32_t>(f.whole(t, tag + ".b", 0, kMaxCode))};
            const json& centre = f.array(t, tag + ".centre_mm", 2, 2);
            e.centre_x_mm = f.number_of(centre[0], tag + ".centre_mm[0]", 0, m.paper_width_mm);
            e.centre_y_mm = f.number_of(centre[1], tag + ".centre_mm[1]", 0, m.paper_height_mm);
            e.size_mm = f.number(t, tag + ".size_mm", 0, kMaxManifestMm, true);
            out.push_back(e);
        }
        m.pages.push_back(std::move(out));
        m.page_numbers.push_back(number);
    }
}

// A board's geometry: one page of cols x rows tags, its origin on the paper.
void read_board(const Fields& f, const json& j, Manifest& m) {
    if (!j.contains("board")) return;
    const json& b = f.object(j, "board");
    BoardGeometry g;
    g.cols = static_cast<int>(f.whole(b, "board.cols", 1, 100));
    g.rows = static_cast<int>(f.whole(b, "board.rows", 1, 100));
    g.spacing = f.number(b, "board.spacing", 0, 10);
    const json& origin = f.array(b, "board.origin_mm", 2, 2);
    g.origin_x_mm = f.number_of(origin[0], "board.origin_mm[0]", 0, m.paper_width_mm);
    g.origin_y_mm = f.number_of(origin[1], "board.origin_mm[1]", 0, m.paper_height_mm);
    if (m.pages.size() != 1) f.fail("board", "is on " + std::to_string(m.pages.size()) + " pages, not one");
    if (m.pages.front().size() != static_cast<std::size_t>(g.cols * g.rows))
        f.fail("board", "is " + std::to_string(g.cols) + "x" + std::to_string(g.rows) + " but its page has " +
                            std::to_string(m.pages.front().size()) + " tags");
    m.board = g;
}

Manifest read(const Fields& f, const json& j) {
    Manifest m;
    // Not value("format", ""): it throws json's own type_error when the field is not a string.
    const auto format = j.is_object() ? j.find("format") : j.end();
    if (format == j.end() || !format->is_string() || *format != kManifestKey) throw ReadError("not a ChromaTag manifest");
    const int version = static_cast<int>(f.whole(j, "version", 1, kManifestVersion));
    f.optional(j, "tool", m.tool);
    m.family = f.text(j, "family");
    if (m.family.empty()) f.fail("family", "is empty");
    if (j.contains("mode") || version >= 2) {
        const std::string mode = f.text(j, "mode");
        const std::optional<TagMode> parsed = parse_tag_mode(mode);
        if (!parsed) f.fail("mode", "'" + mode + "' is not one of " + text::joined(tag_mode_names(), ", "));
        m.mode = *parsed;
    }
    m.tag_size_mm = f.number(j, "tag_size_mm", 0, kMaxManifestMm, true);
    const json& paper = f.object(j, "paper");
    f.optional(paper, "paper.name", m.paper_name);
    m.paper_width_mm = f.number(paper, "paper.width_mm", 0, kMaxManifestMm, true);
    m.paper_height_mm = f.number(paper, "paper.height_mm", 0, kMaxManifestMm, true);
    f.optional(j, "per_tag", m.per_tag);
    read_profile(f, j, m);
    read_palette(f, j, version, m);
    if (version >= 2) read_set(f, j, m);
    read_pages(f, j, m);
    read_board(f, j, m);
    return m;
}

}  // namespace

Manifest parse_manifest(const std::string& text, const std::string& where) {
    // A manifest nests 5 deep; far deeper text is refused as it is read (30 MB
    // of brackets took 2.3 GB before the parser failed).
    constexpr int kMaxDepth = 16;
    const auto shallow = [&](int depth, json::parse_event_t, json&) {
        if (depth > kMaxDepth) throw ReadError(where + ": not a ChromaTag manifest (nested more than " + std::to_string(kMaxDepth) + " deep)");
        return true;
    };
    json j;
    try {
        j = json::parse(text, shallow);
    } catch (const json::exception& e) {
        throw ReadError(where + ": malformed ChromaTag manifest (" + e.what() + ")");
    }
    try {
        return read(Fields(where), j);
    } catch (const ReadError& e) {
        // The reader's own errors name the file already; the first says only what the text is not.
        const std::string what = e.what();
        if (what.rfind(where + ": ", 0) == 0) throw;
        throw ReadError(where + ": " + what);
    }
}

std::vector<TagSpec> check_manifest_family(const Manifest& m, const ChromaFamily& family, const std::string& where) {
    const Fields f(where);
    for (std::size_t i = 0; i < m.pages.size(); ++i)
        for (std::size_t k = 0; k < m.pages[i].size(); ++k) {
            const TagSpec& s = m.pages[i][k].spec;
            const std::string tag = item(item("pages", i) + ".tags", k);
            const auto check = [&](std::uint32_t code, std::uint32_t codes, const char* axis) {
                if (code >= codes)
                    f.fail(tag + "." + axis, "is " + std::to_string(code) + ", not a code of " + family.name() + " (0-" +
                                                 std::to_string(codes - 1) + ")");
            };
            check(s.a, family.a().size(), "a");
            check(s.b, family.b().size(), "b");
        }
    if (m.set.id.empty() || m.set.tags.empty()) return {};
    try {
        return parse_tag_specs(m.set.tags, family, Copies::allow);  // a run may print copies
    } catch (const SpecError& e) {
        f.fail("set.tags", std::string("is not an id list of ") + family.name() + " (" + e.what() + ")");
    }
}

}  // namespace chromatag
