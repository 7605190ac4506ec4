#include "chromatag/tag.hpp"

namespace chromatag {

CellGrid compose(const Family& family, TagSpec spec) {
    const CellGrid a = family.render(spec.a);
    const CellGrid b = family.render(spec.b);
    const int w = a.width;
    CellGrid tag{w, std::vector<std::uint8_t>(a.cells.size())};
    for (int y = 0; y < w; ++y)
        for (int x = 0; x < w; ++x) {
            const bool abit = a.at(x, y) != 0;
            const bool bbit = b.at(w - 1 - x, w - 1 - y) != 0;  // code B turned 180 degrees
            tag.at(x, y) = static_cast<std::uint8_t>((abit ? kBitA : 0) | (bbit ? kBitB : 0));
        }
    return tag;
}

}  // namespace chromatag
