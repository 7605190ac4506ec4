#include <nlohmann/json.hpp>

#include "chromatag/render.hpp"
#include "chromatag/version.hpp"

namespace chromatag {

std::string manifest_json(const Sheet& sheet) { return manifest_json(sheet, 0, sheet.pages.size()); }

std::string manifest_json(const Sheet& sheet, std::size_t first, std::size_t count) {
    using nlohmann::ordered_json;
    ordered_json m;
    m["format"] = "chromatag-manifest";
    m["version"] = 1;
    m["tool"] = std::string("chromatag ") + kVersion;
    m["family"] = sheet.family;
    m["mode"] = sheet.april ? "april" : "chroma";
    m["tag_size_mm"] = sheet.tag_size_mm;
    m["paper"] = {{"name", sheet.paper.name}, {"width_mm", sheet.paper.width_mm}, {"height_mm", sheet.paper.height_mm}};
    m["per_tag"] = sheet.per_tag;
    const Profile& profile = sheet.palette.profile;
    m["profile"] = {{"name", profile.name()}, {"source", profile.source()}, {"md5", profile.md5()},
                    {"space", profile.space() == DeviceSpace::cmyk ? "cmyk" : profile.space() == DeviceSpace::grey ? "grey" : "rgb"}};
    ordered_json swatches = ordered_json::array();
    for (int bits = 0; bits < 4; ++bits) {
        const Swatch& s = sheet.palette.swatches[static_cast<std::size_t>(bits)];
        swatches.push_back({{"a_bit", bits & 1}, {"b_bit", (bits >> 1) & 1},
                            {"lab", {s.lab.L, s.lab.a, s.lab.b}}, {"device", s.device}});
    }
    const Contrast c = sheet.palette.contrast();
    m["palette"] = {{"swatches", swatches}, {"contrast_a", c.a}, {"contrast_b", c.b}};
    ordered_json pages = ordered_json::array();
    for (std::size_t i = first; i < first + count && i < sheet.pages.size(); ++i) {
        ordered_json tags = ordered_json::array();
        for (const PlacedTag& t : sheet.pages[i].tags)
            tags.push_back({{"a", t.spec.a}, {"b", t.spec.b},
                            {"centre_mm", {t.centre_x_mm(), t.centre_y_mm()}}, {"size_mm", t.size_mm}});
        pages.push_back({{"page", i - first + 1}, {"tags", tags}});
    }
    m["pages"] = pages;
    // A profile path need not be UTF-8; the manifest must be.
    return m.dump(-1, ' ', false, nlohmann::ordered_json::error_handler_t::replace);
}

}  // namespace chromatag
