#include "chromatag/sheet.hpp"
#include "chromatag/units.hpp"

namespace chromatag {

SheetColours request_colours(const SheetRequest& request) {
    SheetColours c{Profile::load(request.profile), {}};
    c.palette = request.mode == TagMode::april ? black_and_white_palette(c.profile) : choose_palette(c.profile, request.gamut);
    if (request.mode == TagMode::chroma) check_chroma_contrast(c.palette);
    return c;
}

Sheet make_sheet(const SheetRequest& request) {
    const ChromaFamily& family = ChromaFamily::get(request.family);
    const SheetColours colours = request_colours(request);
    const std::vector<TagSpec> specs = parse_tag_specs(request.ids, family, request.copies);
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
