#pragma once
// A family is libapriltag's own data: its codes and its cell layout.
#include <cstdint>
#include <mutex>
#include <string>
#include <string_view>
#include <vector>

#include "chromatag/export.hpp"

struct apriltag_family;

namespace chromatag {

// A square of cells, row-major, one byte a cell.
struct CellGrid {
    int width = 0;
    std::vector<std::uint8_t> cells;

    std::uint8_t at(int x, int y) const { return cells[static_cast<std::size_t>(y * width + x)]; }
    std::uint8_t& at(int x, int y) { return cells[static_cast<std::size_t>(y * width + x)]; }
};

class CHROMATAG_EXPORT Family {
public:
    // Every family libapriltag ships; throws std::invalid_argument naming the
    // known families when `name` is not one of them.
    static const Family& get(std::string_view name);
    static std::vector<std::string> names();

    const std::string& name() const { return name_; }
    std::uint32_t size() const;           // number of codes; ids are 0..size()-1
    int total_width() const;              // cells across, quiet zone included
    int width_at_border() const;          // cells across the square used for pose ("size")
    bool reversed_border() const;
    int bits() const;
    int hamming() const;                  // minimum hamming distance of the family
    std::uint64_t code(std::uint32_t id) const;
    // Cell position of data bit i, relative to the width_at_border square
    // (negative or >= width_at_border for bits outside the border).
    int bit_x(int i) const;
    int bit_y(int i) const;
    // Offset of the width_at_border square inside the total_width grid.
    int border_offset() const { return (total_width() - width_at_border()) / 2; }

    // libapriltag's own rendering of one code (apriltag_to_image):
    // total_width x total_width cells, 1 = white, 0 = black.
    CellGrid render(std::uint32_t id) const;

    // The grid every code shares: the cells libapriltag draws alike in all
    // of them (border, quiet zone) as 1 white or 0 black, and kDataCell where
    // a data bit goes. Computed once.
    static constexpr std::uint8_t kDataCell = 2;
    const CellGrid& layout() const;

    Family(const Family&) = delete;
    Family& operator=(const Family&) = delete;
    ~Family();

private:
    friend struct FamilyData;  // libapriltag's struct, for the detector (src/tags/family_data.hpp)
    Family(std::string name, apriltag_family* (*create)(), void (*destroy)(apriltag_family*));
    std::string name_;
    apriltag_family* (*create_)();
    void (*destroy_)(apriltag_family*);
    apriltag_family* raw_;
    mutable std::once_flag layout_once_;
    mutable CellGrid layout_;
};

}  // namespace chromatag
