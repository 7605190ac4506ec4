// A board's geometry: where each tag's corners are on the board's plane.
#include "chromatag/board.hpp"

#include <charconv>
#include <cmath>
#include <set>
#include <stdexcept>

#include "common/text.hpp"

namespace chromatag {
namespace {

int side_of(std::string_view part, std::string_view text) {
    int n = 0;
    const auto [end, ec] = std::from_chars(part.data(), part.data() + part.size(), n);
    if (ec != std::errc() || end != part.data() + part.size() || n < 1 || n > kMaxBoardSide)
        throw std::invalid_argument("bad board '" + std::string(text) + "': give columns x rows, each 1-" +
                                    std::to_string(kMaxBoardSide) + ", e.g. 4x6");
    return n;
}

// Metres to the nanometre: positions computed as sums of pitches print as
// the lengths they are (0.039, not 0.039000000000000004).
double nm(double m) { return std::round(m * 1e9) / 1e9; }

}  // namespace

BoardGrid parse_board_grid(std::string_view text) {
    const auto x = text.find_first_of("xX");
    if (x == std::string_view::npos) side_of("", text);  // throws
    return {side_of(text.substr(0, x), text), side_of(text.substr(x + 1), text)};
}

const BoardTag* Board::find(std::uint32_t a) const {
    for (const BoardTag& t : tags)
        if (t.spec.a == a) return &t;
    return nullptr;
}

double min_board_spacing(const ChromaFamily& family) {
    return 2.0 * family.quiet_zone_cells() / family.width_at_border();
}

Board make_board(const ChromaFamily& family, BoardGrid grid, double tag_size_m, double spacing,
                 const std::vector<TagSpec>& specs) {
    if (grid.cols < 1 || grid.rows < 1 || grid.cols > kMaxBoardSide || grid.rows > kMaxBoardSide)
        throw std::invalid_argument("a board has 1-" + std::to_string(kMaxBoardSide) + " columns and rows");
    if (!(tag_size_m > 0) || !std::isfinite(tag_size_m)) throw std::invalid_argument("the tag size must be positive");
    const double least = min_board_spacing(family);
    if (!(spacing >= least - 1e-12) || !(spacing <= 10))
        throw std::invalid_argument(text::format("board spacing %g is out of range: %g-10 of the tag size", spacing, least) +
                                    " for " + family.name() + " (its quiet zones, " +
                                    std::to_string(family.quiet_zone_cells()) + " cell a side, must not overlap)");
    if (specs.size() != static_cast<std::size_t>(grid.tags()))
        throw std::invalid_argument("a " + std::to_string(grid.cols) + "x" + std::to_string(grid.rows) + " board holds " +
                                    std::to_string(grid.tags()) + " tags, but " + std::to_string(specs.size()) +
                                    (specs.size() == 1 ? " is" : " are") + " listed");
    std::set<std::uint32_t> seen;
    for (const TagSpec& s : specs)
        if (!seen.insert(s.a).second)
            throw std::invalid_argument("code " + std::to_string(s.a) +
                                        " is on code A of two tags of the board: a board's tags must be told apart by code A");

    Board b;
    b.family = family.name();
    b.grid = grid;
    b.tag_size_m = tag_size_m;
    b.spacing = spacing;
    const double pitch = b.pitch_m(), s = tag_size_m;
    for (int row = 0; row < grid.rows; ++row)
        for (int col = 0; col < grid.cols; ++col) {
            BoardTag t;
            t.spec = specs[static_cast<std::size_t>(row * grid.cols + col)];
            t.col = col;
            t.row = row;
            const double x = col * pitch, y = row * pitch;
            t.corners = {cv::Point3d(nm(x), nm(y + s), 0), {nm(x + s), nm(y + s), 0}, {nm(x + s), nm(y), 0},
                         {nm(x), nm(y), 0}};
            b.tags.push_back(t);
        }
    return b;
}

}  // namespace chromatag
