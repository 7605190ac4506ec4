#include "chromatag/chroma_family.hpp"
#include "io/data_dir.hpp"
#include "common/text.hpp"

#include <cstdint>
#include <cstdlib>
#include <fstream>
#include <map>
#include <memory>
#include <mutex>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <utility>

namespace chromatag {
namespace {

std::filesystem::path families_dir() { return data_dir("families").dir; }

// Cells libapriltag draws the same in every code: not a data bit.
std::vector<bool> fixed_cells(const Family& f) {
    std::vector<bool> fixed;
    for (std::uint8_t c : f.layout().cells) fixed.push_back(c != Family::kDataCell);
    return fixed;
}

// Rings from the outside in that are white and free of data bits.
int white_rings(const Family& f) {
    const int w = f.total_width();
    const std::vector<bool> fixed = fixed_cells(f);
    const CellGrid img = f.render(0);
    int rings = 0;
    for (; rings < w / 2; ++rings) {
        bool white = true;
        for (int i = rings; i < w - rings; ++i)
            for (auto [x, y] : {std::pair{i, rings}, {i, w - 1 - rings}, {rings, i}, {w - 1 - rings, i}})
                white = white && fixed[static_cast<std::size_t>(y * w + x)] && img.at(x, y);
        if (!white) break;
    }
    return rings;
}

// An int, else std::invalid_argument: get<int>() takes any number, and
// casts a float outside int's range (1e300) with undefined behaviour.
int whole_number(const nlohmann::json& j, const char* key) {
    const nlohmann::json& v = j.at(key);
    if (v.is_number_unsigned() && std::in_range<int>(v.get<std::uint64_t>())) return static_cast<int>(v.get<std::uint64_t>());
    if (v.is_number_integer() && !v.is_number_unsigned() && std::in_range<int>(v.get<std::int64_t>()))
        return static_cast<int>(v.get<std::int64_t>());
    throw std::invalid_argument(std::string(key) + " must be a whole number");
}

}  // namespace

ChromaFamily ChromaFamily::load(const std::filesystem::path& file) {
    const std::string where = file.string();
    std::ifstream in(file);
    if (!in) throw std::invalid_argument(where + ": cannot read family definition");
    nlohmann::json j;
    try {
        j = nlohmann::json::parse(in);
    } catch (const nlohmann::json::exception& e) {
        throw std::invalid_argument(where + ": not valid JSON (" + e.what() + ")");
    }
    ChromaFamily f;
    try {
        f.name_ = j.at("name").get<std::string>();
        f.description_ = j.value("description", "");
        f.a_ = &Family::get(j.at("a_family").get<std::string>());
        f.b_ = &Family::get(j.at("b_family").get<std::string>());
        const int degrees = whole_number(j, "b_rotation_deg");
        if (degrees != 90 && degrees != 180 && degrees != 270)
            throw std::invalid_argument("b_rotation_deg must be 90, 180 or 270 (a turn is what tells the axes apart)");
        f.b_turns_ = degrees / 90;
        f.quiet_zone_ = whole_number(j, "quiet_zone_cells");
    } catch (const nlohmann::json::exception& e) {
        throw std::invalid_argument(where + ": " + e.what());
    } catch (const std::invalid_argument& e) {
        throw std::invalid_argument(where + ": " + e.what());
    }
    if (f.name_ != file.stem().string())
        throw std::invalid_argument(where + ": name '" + f.name_ + "' differs from the file name");
    // The two codes share one grid: same size, border and fixed cells.
    const Family &a = *f.a_, &b = *f.b_;
    if (a.total_width() != b.total_width() || a.width_at_border() != b.width_at_border() ||
        a.reversed_border() != b.reversed_border() || fixed_cells(a) != fixed_cells(b))
        throw std::invalid_argument(where + ": " + a.name() + " and " + b.name() + " do not share one cell layout");
    const CellGrid ra = a.render(0), rb = b.render(0);
    const std::vector<bool> fixed = fixed_cells(a);
    const int w = a.total_width();
    for (int y = 0; y < w; ++y)
        for (int x = 0; x < w; ++x) {
            const auto [tx, ty] = turn_cell(x, y, w, f.b_turns_);
            // Border cells must stay border cells of the same shade when B turns.
            if (fixed[static_cast<std::size_t>(y * w + x)] &&
                (!fixed[static_cast<std::size_t>(ty * w + tx)] || ra.at(x, y) != rb.at(tx, ty)))
                throw std::invalid_argument(where + ": turning " + b.name() + " by " + std::to_string(f.b_turns_ * 90) +
                                            " degrees does not keep its border on " + a.name() + "'s");
        }
    const int rings = std::min(white_rings(a), white_rings(b));
    if (f.quiet_zone_ != rings)
        throw std::invalid_argument(where + ": quiet_zone_cells is " + std::to_string(f.quiet_zone_) + " but libapriltag draws " +
                                    std::to_string(rings) + " white ring(s) around these codes");
    return f;
}

std::vector<std::string> ChromaFamily::names() {
    std::vector<std::string> out;
    std::error_code ec;
    for (const auto& e : std::filesystem::directory_iterator(families_dir(), ec))
        if (e.path().extension() == ".json") out.push_back(e.path().stem().string());
    std::sort(out.begin(), out.end());
    return out;
}

const ChromaFamily& ChromaFamily::get(std::string_view name) {
    static std::mutex mutex;
    static std::map<std::string, std::unique_ptr<ChromaFamily>, std::less<>> loaded;
    std::lock_guard lock(mutex);
    if (auto it = loaded.find(name); it != loaded.end()) return *it->second;
    const bool plain = !name.empty() && name.find('/') == std::string_view::npos && name.find('.') == std::string_view::npos;
    const DataDir dir = data_dir("families");
    const std::filesystem::path file = dir.dir / (std::string(name) + ".json");
    std::error_code ec;  // a name too long for the file system is unknown, not an I/O failure
    if (!plain || !std::filesystem::exists(file, ec)) {
        throw std::invalid_argument("unknown family '" + std::string(name) + "' (known: " + text::joined(names()) + "; definitions in " +
                                    dir.dir.string() + "; " + describe_search(dir) + ")");
    }
    auto f = std::make_unique<ChromaFamily>(load(file));
    return *loaded.emplace(std::string(name), std::move(f)).first->second;
}

}  // namespace chromatag
