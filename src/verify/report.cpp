// The verifier's results as JSON: one writer for the program's --json and
// the Python module.
#include <nlohmann/json.hpp>

#include "chromatag/verify.hpp"

namespace chromatag {
namespace {

using json = nlohmann::ordered_json;

std::string text_of(const json& j) { return j.dump(-1, ' ', false, json::error_handler_t::replace); }

json tag_json(const TagResult& t) {
    json j;
    j["page"] = t.page + 1;
    j["a"] = t.expected.spec.a;
    j["b"] = t.expected.spec.b;
    j["ok"] = t.ok();
    j["found"] = t.found;
    j["centre_mm"] = {t.expected.centre_x_mm, t.expected.centre_y_mm};
    j["size_mm"] = t.expected.size_mm;
    if (t.found) {
        j["centre_error_mm"] = t.centre_error_mm;
        j["size_error_mm"] = t.size_error_mm;
        j["hamming"] = {t.hamming_a, t.hamming_b};
        j["margin"] = {t.margin_a, t.margin_b};
        j["wrong_cells"] = t.wrong_cells;
        j["palette_delta_e"] = t.palette_delta_e;
    }
    for (const SimulationResult& s : t.simulations)
        j["simulations"].push_back({{"preset", s.preset}, {"capture", s.capture}, {"decoded", s.decoded}});
    j["problems"] = t.problems;
    return j;
}

json file_json(const FileResult& r) {
    json j;
    j["file"] = r.path.string();
    j["readable"] = r.readable();
    j["ok"] = r.ok();
    if (!r.readable()) {
        j["error"] = r.read_error;
        return j;
    }
    j["kind"] = to_string(r.kind);
    j["dpi"] = r.dpi;
    j["set"] = r.manifest.set.id;
    j["pages"] = r.manifest.page_numbers;
    j["seconds"] = r.seconds;
    j["palette_delta_e"] = r.palette_delta_e;
    j["problems"] = r.problems;
    j["tags"] = json::array();
    for (const TagResult& t : r.tags) j["tags"].push_back(tag_json(t));
    return j;
}

}  // namespace

std::string to_json(const FileResult& result) { return text_of(file_json(result)); }

std::string to_json(const SetResult& s, const std::filesystem::path& manifest) {
    return text_of({{"manifest", manifest.string()}, {"id", s.id},           {"ok", s.ok()},          {"pages", s.pages},
                    {"tags", s.tags},                {"formats", s.formats}, {"problems", s.problems}});
}

std::string to_json(const BoardResult& r) {
    json j;
    j["board"] = r.path.string();
    j["readable"] = r.readable();
    j["ok"] = r.ok();
    if (!r.readable()) {
        j["error"] = r.read_error;
        return text_of(j);
    }
    j["tags"] = r.tags;
    j["files"] = json::array();
    for (const auto& f : r.files) j["files"].push_back(f.string());
    j["worst_corner_error_mm"] = r.worst_corner_error_mm;
    j["problems"] = r.problems;
    return text_of(j);
}

}  // namespace chromatag
