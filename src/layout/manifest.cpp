// The manifest of a sheet's pages, and its JSON as the writers embed it
// (manifest_read.cpp reads it back).
#include "chromatag/manifest.hpp"

#include <cstdint>
#include <cstdio>

#include <nlohmann/json.hpp>

#include "chromatag/sheet.hpp"
#include "chromatag/version.hpp"

namespace chromatag {
namespace {

const char* space_name(DeviceSpace space) {
    static constexpr const char* kNames[] = {"rgb", "cmyk", "grey"};  // DeviceSpace's order
    return kNames[static_cast<int>(space)];
}

// FNV-1a, 64 bits: tells runs apart; nothing depends on it being secret.
std::string hex_hash(const std::string& text) {
    std::uint64_t h = 14695981039346656037ull;
    for (const unsigned char c : text) h = (h ^ c) * 1099511628211ull;
    char out[17];
    std::snprintf(out, sizeof out, "%016llx", static_cast<unsigned long long>(h));
    return out;
}

// The set of the whole sheet, the same whichever of its pages a file holds.
// Everything that places or draws a tag is in its identity: a run with
// other margins, spacing, labels or footer is another set. Positions are
// the layout's, before a PNG writer snaps them to its pixels (the PNGs'
// resolution is in the run's manifest, png_dpi).
ManifestSet set_of(const Sheet& sheet) {
    std::vector<TagSpec> specs;
    nlohmann::ordered_json run;
    run["version"] = kManifestVersion;
    run["family"] = sheet.family;
    run["mode"] = to_string(sheet.mode);
    run["tag_size_mm"] = sheet.tag_size_mm;
    run["paper"] = {sheet.paper.name, sheet.paper.width_mm, sheet.paper.height_mm};
    run["per_tag"] = sheet.per_tag;
    run["label_pt"] = sheet.label_pt;
    run["footer_mm"] = sheet.footer_mm;
    run["profile"] = sheet.palette.profile.md5();
    if (sheet.board) run["board"] = {sheet.board->cols, sheet.board->rows, sheet.board->spacing};
    for (const Swatch& s : sheet.palette.swatches) run["device"].push_back(s.device);
    for (const Page& page : sheet.pages) {
        run["page_tags"].push_back(page.tags.size());
        for (const PlacedTag& t : page.tags) {
            specs.push_back(t.spec);
            run["places"].push_back({t.centre_x_mm(), t.centre_y_mm(), t.size_mm});
        }
    }
    ManifestSet set;
    set.pages = sheet.pages.size();
    set.tags = compact_id_list(specs);
    run["tags"] = set.tags;
    set.id = hex_hash(run.dump());
    return set;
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
        m.page_numbers.push_back(i + 1);
    }
    m.set = set_of(sheet);
    m.board = sheet.board;
    return m;
}

std::string to_json(const Manifest& m) {
    using nlohmann::ordered_json;
    ordered_json j;
    j["format"] = kManifestKey;
    j["version"] = kManifestVersion;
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
    j["set"] = {{"id", m.set.id}, {"pages", m.set.pages}, {"tags", m.set.tags}};
    if (!m.formats.empty()) j["formats"] = m.formats;
    if (m.png_dpi > 0) j["png_dpi"] = m.png_dpi;
    if (m.board)
        j["board"] = {{"cols", m.board->cols}, {"rows", m.board->rows}, {"spacing", m.board->spacing},
                      {"origin_mm", {m.board->origin_x_mm, m.board->origin_y_mm}}};
    ordered_json pages = ordered_json::array();
    for (std::size_t i = 0; i < m.pages.size(); ++i) {
        ordered_json tags = ordered_json::array();
        for (const ManifestTag& t : m.pages[i])
            tags.push_back({{"a", t.spec.a}, {"b", t.spec.b}, {"centre_mm", {t.centre_x_mm, t.centre_y_mm}}, {"size_mm", t.size_mm}});
        pages.push_back({{"page", i < m.page_numbers.size() ? m.page_numbers[i] : i + 1}, {"tags", tags}});
    }
    j["pages"] = pages;
    // A profile path need not be UTF-8; the manifest must be.
    return j.dump(-1, ' ', false, ordered_json::error_handler_t::replace);
}

std::string manifest_json(const Sheet& sheet, std::size_t first, std::size_t count) {
    return to_json(manifest_of(sheet, first, count));
}

std::string manifest_json(const Sheet& sheet) { return to_json(manifest_of(sheet)); }

}  // namespace chromatag
