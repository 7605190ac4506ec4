#include "chromatag/sheet.hpp"
#include "chromatag/units.hpp"

namespace chromatag {

SheetColours request_colours(const SheetRequest& request) {
    SheetColours c{Profile::load(request.profile), {}};
    c.palette = request.mode == TagMode::april ? black_and_white_palette(c.profile) : choose_palette(c.profile, request.gamut);
    if (request.mode == TagMode::chroma) check_chroma_contrast(c.palette);
    return c;
}

namespace {

// A board's tags from its first code on: the id list they make.
std::string board_ids(const SheetRequest& r, const ChromaFamily& family) {
    if (r.board.empty() || !r.first_id) return r.ids;
    const BoardGrid grid = parse_board_grid(r.board);
    const long long first = *r.first_id, last = first + grid.tags() - 1;
    if (first < 0) throw std::invalid_argument("first id " + std::to_string(first) + " is negative: codes start at 0");
    if (last >= static_cast<long long>(family.a().size()))
        throw std::invalid_argument("first id " + std::to_string(first) + ": a " + r.board + " board needs codes " +
                                    std::to_string(first) + "-" + std::to_string(last) + ", but " + family.name() +
                                    " has 0-" + std::to_string(family.a().size() - 1));
    return std::to_string(first) + "-" + std::to_string(last);
}

}  // namespace

Sheet make_sheet(const SheetRequest& request) {
    const ChromaFamily& family = ChromaFamily::get(request.family);
    const SheetColours colours = request_colours(request);
    const std::vector<TagSpec> specs = parse_tag_specs(board_ids(request, family), family, request.copies);
    check_codes_for_mode(specs, request.mode);  // layout_sheet checks too; here the ids are reported before the sizes
    SheetOptions so;
    so.paper = paper_by_name(request.paper);
    so.landscape = request.landscape;
    so.per_tag = request.per_tag;
    so.mode = request.mode;
    so.tag_size_mm = parse_length_mm(request.size);
    so.margin_mm = parse_length_mm(request.margin, /*allow_zero=*/true);
    if (!request.board.empty())
        return layout_board(family, specs, colours.palette, so, parse_board_grid(request.board), request.spacing);
    return layout_sheet(family, specs, colours.palette, so);
}

}  // namespace chromatag
