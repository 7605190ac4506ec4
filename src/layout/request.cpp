#include "chromatag/sheet.hpp"
#include "chromatag/units.hpp"
#include "common/text.hpp"

#include <optional>

namespace chromatag {

namespace {

Palette chroma_palette(const Profile& profile, const GamutOptions& gamut) {
    Palette p = choose_palette(profile, gamut);
    check_chroma_contrast(p);
    return p;
}

// A CMYK ink limit too low for any palette: the smallest whole percent that
// prints one, found by bisection (more ink only adds colours), for the
// message; none when even 400% does not.
std::optional<int> smallest_ink_limit(const Profile& profile, GamutOptions gamut) {
    const auto prints = [&](int percent) {
        gamut.ink_limit = percent / 100.0;
        try {
            chroma_palette(profile, gamut);
            return true;
        } catch (const std::invalid_argument&) {
            return false;
        }
    };
    int lo = static_cast<int>(gamut.ink_limit * 100), hi = 400;  // lo does not print, hi does
    if (!prints(hi)) return std::nullopt;
    while (hi - lo > 1) (prints((lo + hi) / 2) ? hi : lo) = (lo + hi) / 2;
    return hi;
}

}  // namespace

SheetColours request_colours(const SheetRequest& request) {
    SheetColours c{Profile::load(request.profile), {}};
    if (request.mode == TagMode::april) {
        c.palette = black_and_white_palette(c.profile);
        return c;
    }
    try {
        c.palette = chroma_palette(c.profile, request.gamut);
    } catch (const std::invalid_argument&) {
        const double limit = request.gamut.ink_limit;
        if (c.profile.space() != DeviceSpace::cmyk || limit >= 4) throw;
        const std::optional<int> smallest = smallest_ink_limit(c.profile, request.gamut);
        if (!smallest) throw;
        throw PaletteError("an ink limit of " + text::format("%g", limit * 100) + "% is too low to print ChromaTags on profile " +
                           c.profile.name() + ": the smallest that prints them is " +
                           std::to_string(*smallest) + "%; raise the ink limit");
    }
    return c;
}

namespace {

// A board's tags from its first code on: the id list they make.
std::string board_ids(const SheetRequest& r, const ChromaFamily& family) {
    if (r.board.empty() || !r.first_id) return r.ids;
    const BoardGrid grid = parse_board_grid(r.board);
    const long long first = *r.first_id, codes = static_cast<long long>(family.a().size());
    if (first < 0) throw std::invalid_argument("first id " + std::to_string(first) + " is negative: codes start at 0");
    // Before the sum: a first id near the largest integer overflowed it.
    if (first >= codes)
        throw std::invalid_argument("first id " + std::to_string(first) + " is out of range: " + family.name() + " has codes 0-" +
                                    std::to_string(codes - 1));
    const long long last = first + grid.tags() - 1;
    if (last >= codes)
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
