// The manifest of a sheet's pages, and its JSON both ways.
#include "chromatag/manifest.hpp"

#include <nlohmann/json.hpp>

#include "chromatag/sheet.hpp"
#include "chromatag/version.hpp"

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

namespace {

// The layout of the JSON; readers accept any version so far.
constexpr int kFormatVersion = 1;

const char* space_name(DeviceSpace space) {
    static constexpr const char* kNames[] = {"rgb", "cmyk", "grey"};  // DeviceSpace's order
    return kNames[static_cast<int>(space)];
}

// A field the checks do not use never makes a manifest unreadable: it is
// taken when present and of its type, else left as it was.
template <class T>
void take(const nlohmann::json& j, const char* key, T& out) {
    const auto it = j.find(key);
    if (it == j.end()) return;
    try {
        out = it->get<T>();
    } catch (const nlohmann::json::type_error&) {
    }
}

}  // namespace

Manifest manifest_of(const Sheet& sheet) { return manifest_of(sheet, 0, sheet.pages.size()); }

Manifest manifest_of(const Sheet& sheet, std::size_t first, std::size_t count) {
    Manifest m;
    m.tool = std::string("chromatag ") + kVersion;
    m.family = sheet.family;
    m.mode = sheet.mode;
    m.tag_size_mm = sheet.tag_size_mm;
    m.paper_name = sheet.paper.name;
    m.paper_width_mm = sheet.paper.width_mm;
    m.paper_height_mm = sheet.paper.height_mm;
    m.per_tag = sheet.per_tag;
    const Profile& profile = sheet.palette.profile;
    m.profile_name = profile.name();
    m.profile_source = profile.source();
    m.profile_md5 = profile.md5();
    m.profile_space = space_name(profile.space());
    for (std::size_t bits = 0; bits < 4; ++bits) {
        m.palette[bits] = sheet.palette.swatches[bits].lab;
        m.device[bits] = sheet.palette.swatches[bits].device;
    }
    const Contrast c = sheet.palette.contrast();
    m.contrast_a = c.a;
    m.contrast_b = c.b;
    for (std::size_t i = first; i < first + count && i < sheet.pages.size(); ++i) {
        std::vector<ManifestTag> tags;
        for (const PlacedTag& t : sheet.pages[i].tags) tags.push_back({t.spec, t.centre_x_mm(), t.centre_y_mm(), t.size_mm});
        m.pages.push_back(std::move(tags));
    }
    return m;
}

std::string to_json(const Manifest& m) {
    using nlohmann::ordered_json;
    ordered_json j;
    j["format"] = kManifestKey;
    j["version"] = kFormatVersion;
    j["tool"] = m.tool;
    j["family"] = m.family;
    j["mode"] = to_string(m.mode);
    j["tag_size_mm"] = m.tag_size_mm;
    j["paper"] = {{"name", m.paper_name}, {"width_mm", m.paper_width_mm}, {"height_mm", m.paper_height_mm}};
    j["per_tag"] = m.per_tag;
    j["profile"] = {{"name", m.profile_name}, {"source", m.profile_source}, {"md5", m.profile_md5}, {"space", m.profile_space}};
    ordered_json swatches = ordered_json::array();
    for (int bits = 0; bits < 4; ++bits) {
        const Lab& lab = m.palette[static_cast<std::size_t>(bits)];
        swatches.push_back({{"a_bit", bits & 1}, {"b_bit", (bits >> 1) & 1},
                            {"lab", {lab.L, lab.a, lab.b}}, {"device", m.device[static_cast<std::size_t>(bits)]}});
    }
    j["palette"] = {{"swatches", swatches}, {"contrast_a", m.contrast_a}, {"contrast_b", m.contrast_b}};
    ordered_json pages = ordered_json::array();
    for (std::size_t i = 0; i < m.pages.size(); ++i) {
        ordered_json tags = ordered_json::array();
        for (const ManifestTag& t : m.pages[i])
            tags.push_back({{"a", t.spec.a}, {"b", t.spec.b}, {"centre_mm", {t.centre_x_mm, t.centre_y_mm}}, {"size_mm", t.size_mm}});
        pages.push_back({{"page", i + 1}, {"tags", tags}});
    }
    j["pages"] = pages;
    // A profile path need not be UTF-8; the manifest must be.
    return j.dump(-1, ' ', false, ordered_json::error_handler_t::replace);
}

std::string manifest_json(const Sheet& sheet, std::size_t first, std::size_t count) {
    return to_json(manifest_of(sheet, first, count));
}

std::string manifest_json(const Sheet& sheet) { return to_json(manifest_of(sheet)); }

Manifest parse_manifest(const std::string& json, const std::string& where) {
    Manifest m;
    try {
        const auto j = nlohmann::json::parse(json);
        if (j.value("format", "") != kManifestKey) throw ReadError(where + ": not a ChromaTag manifest");
        take(j, "tool", m.tool);
        m.family = j.at("family").get<std::string>();
        // A word this reader does not know is read as ChromaTags.
        if (const auto mode = j.find("mode"); mode != j.end())
            m.mode = parse_tag_mode(mode->get<std::string>()).value_or(TagMode::chroma);
        m.tag_size_mm = j.at("tag_size_mm").get<double>();
        const auto& paper = j.at("paper");
        take(paper, "name", m.paper_name);
        m.paper_width_mm = paper.at("width_mm").get<double>();
        m.paper_height_mm = paper.at("height_mm").get<double>();
        take(j, "per_tag", m.per_tag);
        const auto& p = j.at("profile");
        m.profile_name = p.at("name").get<std::string>();
        take(p, "source", m.profile_source);
        m.profile_md5 = p.at("md5").get<std::string>();
        m.profile_space = p.at("space").get<std::string>();
        const auto& palette = j.at("palette");
        for (const auto& s : palette.at("swatches")) {
            const int a_bit = s.at("a_bit").get<int>(), b_bit = s.at("b_bit").get<int>();
            if ((a_bit != 0 && a_bit != 1) || (b_bit != 0 && b_bit != 1))
                throw ReadError(where + ": a palette swatch's a_bit and b_bit must be 0 or 1");
            const int bits = a_bit | (b_bit << 1);
            const auto& lab = s.at("lab");
            m.palette.at(static_cast<std::size_t>(bits)) = {lab.at(0).get<double>(), lab.at(1).get<double>(), lab.at(2).get<double>()};
            take(s, "device", m.device.at(static_cast<std::size_t>(bits)));
        }
        take(palette, "contrast_a", m.contrast_a);
        take(palette, "contrast_b", m.contrast_b);
        for (const auto& page : j.at("pages")) {
            std::vector<ManifestTag> tags;
            for (const auto& t : page.at("tags"))
                tags.push_back({{t.at("a").get<std::uint32_t>(), t.at("b").get<std::uint32_t>()},
                                t.at("centre_mm").at(0).get<double>(), t.at("centre_mm").at(1).get<double>(),
                                t.at("size_mm").get<double>()});
            m.pages.push_back(std::move(tags));
        }
    } catch (const nlohmann::json::exception& e) {
        throw ReadError(where + ": malformed ChromaTag manifest (" + e.what() + ")");
    }
    if (m.pages.empty()) throw ReadError(where + ": its manifest lists no page");
    return m;
}

}  // namespace chromatag
