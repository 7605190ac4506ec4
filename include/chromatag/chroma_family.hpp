#pragma once
// A ChromaTag family: which AprilTag family feeds each axis, how code B is
// turned, and the quiet zone. Plain data, read at run time from families/.
#include <filesystem>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "chromatag/family.hpp"
#include "chromatag/export.hpp"

namespace chromatag {

class CHROMATAG_EXPORT ChromaFamily {
public:
    // families/NAME.json from the folder in $CHROMATAG_FAMILIES, else the
    // project's own. Throws std::invalid_argument naming the known families,
    // or the file and what is wrong with it.
    static const ChromaFamily& get(std::string_view name);
    static std::vector<std::string> names();
    // One definition file, checked against libapriltag.
    static ChromaFamily load(const std::filesystem::path& file);

    const std::string& name() const { return name_; }
    const std::string& description() const { return description_; }
    const Family& a() const { return *a_; }  // drawn on a*, found by libapriltag
    const Family& b() const { return *b_; }  // drawn on b*, decoded inside the quad
    int b_quarter_turns() const { return b_turns_; }  // clockwise; 2 = 180 degrees
    int quiet_zone_cells() const { return quiet_zone_; }

    // The grid both codes share.
    int total_width() const { return a_->total_width(); }
    int width_at_border() const { return a_->width_at_border(); }
    int border_offset() const { return a_->border_offset(); }

private:
    ChromaFamily() = default;
    std::string name_, description_;
    const Family* a_ = nullptr;
    const Family* b_ = nullptr;
    int b_turns_ = 2;
    int quiet_zone_ = 0;
};

// Cell (x, y) of a width-w grid after `quarter_turns` clockwise turns.
inline std::pair<int, int> turn_cell(int x, int y, int w, int quarter_turns) {
    for (int i = 0; i < ((quarter_turns % 4) + 4) % 4; ++i) std::tie(x, y) = std::pair{w - 1 - y, x};
    return {x, y};
}

}  // namespace chromatag
