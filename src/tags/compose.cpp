#include "chromatag/tag.hpp"

namespace chromatag {

CellGrid compose(const ChromaFamily& family, TagSpec spec) {
    const CellGrid a = family.a().render(spec.a);
    const CellGrid b = family.b().render(spec.b);
    const int w = a.width;
    CellGrid tag{w, std::vector<std::uint8_t>(a.cells.size())};
    for (int y = 0; y < w; ++y)
        for (int x = 0; x < w; ++x) {
            if (a.at(x, y)) tag.at(x, y) |= kBitA;
            const auto [tx, ty] = turn_cell(x, y, w, family.b_quarter_turns());  // code B, turned
            if (b.at(x, y)) tag.at(tx, ty) |= kBitB;
        }
    return tag;
}

}  // namespace chromatag
