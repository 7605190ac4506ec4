#pragma once
// Layout: where each tag goes on which page, in millimetres. Computed once;
// every writer (PDF, SVG, PNG) draws this same model.
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "chromatag/board.hpp"
#include "chromatag/chroma_family.hpp"
#include "chromatag/manifest.hpp"
#include "chromatag/palette.hpp"
#include "chromatag/tag.hpp"
#include "chromatag/export.hpp"

namespace chromatag {

struct Paper {
    std::string name;
    double width_mm = 0, height_mm = 0;
};

// A3, A4, A5, Letter, Legal (any case), or WxH with a unit, e.g. "100x150mm".
// Throws std::invalid_argument naming the text.
CHROMATAG_EXPORT Paper paper_by_name(std::string_view name);

struct SheetOptions {
    Paper paper = {"A4", 210, 297};
    bool landscape = false;
    double tag_size_mm = 30;  // edge where the black and white borders meet
    double margin_mm = 10;
    bool per_tag = false;  // one page per tag, sized to the tag (one file each)
    TagMode mode = TagMode::chroma;  // april: code A alone, in black and white (with a black-and-white palette)
};

struct PlacedTag {
    TagSpec spec;
    CellGrid cells;          // compose(): quiet zone included
    double x_mm = 0, y_mm = 0;  // top-left corner of the cell grid on the page
    double cell_mm = 0;         // edge of one cell
    double size_mm = 0;         // width_at_border cells: the size used for pose
    std::string label;
    double centre_x_mm() const { return x_mm + cell_mm * cells.width / 2; }
    double centre_y_mm() const { return y_mm + cell_mm * cells.width / 2; }
};

struct Page {
    std::vector<PlacedTag> tags;
};

struct Sheet {
    std::string family;
    Paper paper;  // as oriented
    Palette palette;
    double tag_size_mm = 0;
    double label_pt = 0;   // font size of the tag labels
    double gap_mm = 0;     // paper between tags, at least one quiet zone
    double margin_mm = 0;
    double footer_mm = 0;  // band above the bottom margin: scale bar, palette patches, notes
    bool per_tag = false;
    TagMode mode = TagMode::chroma;
    std::optional<BoardGeometry> board;  // one page, its tags a board's, row by row (layout_board)
    std::vector<Page> pages;
};

// Name of a per-tag file: family and ids, e.g. "tag36h11-12" or "tag36h11-12_40".
CHROMATAG_EXPORT std::string tag_file_stem(const std::string& family, const TagSpec& spec);

// A sheet that cannot be laid out or drawn as asked. The message says what
// is wrong; the reason says which remedy applies, for a caller that knows
// the options behind it (a command line names its flags).
class CHROMATAG_EXPORT LayoutError : public std::invalid_argument {
public:
    enum class Reason {
        other,
        does_not_fit,       // a tag and its quiet zone are larger than the paper's usable area
        cells_too_small,    // cells under two device dots at the output's resolution
        page_too_large,     // the page has too many pixels at the output's resolution
        two_codes_in_april, // an AprilTag sheet asked for a tag with two different codes
    };
    explicit LayoutError(const std::string& what, Reason reason = Reason::other)
        : std::invalid_argument(what), reason_(reason) {}
    Reason reason() const noexcept { return reason_; }

private:
    Reason reason_;
};

// AprilTag mode draws code A alone, so each tag must carry one code (a == b).
// Throws LayoutError (two_codes_in_april) naming the first that does not.
CHROMATAG_EXPORT void check_codes_for_mode(const std::vector<TagSpec>& specs, TagMode mode);

// A sheet as a user asks for one, in words and lengths with units (what
// chromatag-gen's options and the Python module's generate() take);
// make_sheet() turns it into the family, palette and layout. One place for
// the order of the steps, so that both report the same first error.
struct SheetRequest {
    std::string ids = "12,40";   // parse_tag_specs
    std::string family = "tag36h11";
    std::string size = "3cm";    // parse_length_mm
    std::string paper = "A4";    // paper_by_name
    std::string margin = "10mm";
    std::string profile = "srgb";  // Profile::load: a preset or an ICC file
    GamutOptions gamut;          // the ink limit
    TagMode mode = TagMode::chroma;
    bool landscape = false, per_tag = false;
    Copies copies = Copies::refuse;
    // A board ("4x6": columns x rows) instead of a sheet: `ids` are its
    // tags, row by row, or with `first_id` the codes from it on (each on
    // both axes); `spacing` the paper between neighbouring size squares as
    // a fraction of the tag size.
    std::string board;
    double spacing = 0.3;
    std::optional<long long> first_id;
};

// The request's profile and palette: black and white in april mode, else
// the chroma palette, checked for contrast (PaletteError).
struct SheetColours {
    Profile profile;
    Palette palette;
};
CHROMATAG_EXPORT SheetColours request_colours(const SheetRequest& request);

// The family, the colours, the ids, then the layout, in that order; throws
// what each step throws (std::invalid_argument for an unknown family,
// ProfileError, PaletteError, SpecError, LayoutError).
CHROMATAG_EXPORT Sheet make_sheet(const SheetRequest& request);

// Packs the tags in a grid, row by row, as many pages as they need, with
// gaps at least one quiet zone wide. Throws LayoutError when a tag cannot
// fit, or when check_codes_for_mode refuses the specs.
CHROMATAG_EXPORT Sheet layout_sheet(const ChromaFamily& family, const std::vector<TagSpec>& specs, const Palette& palette,
                   const SheetOptions& options);

// One board on one page, centred in the usable area above the footer: the
// tags at the board's pitch, without labels or cut marks (the footer says
// what the board is). Throws LayoutError (does_not_fit) saying by how much
// a board that does not fit overflows, and what make_board throws.
CHROMATAG_EXPORT Sheet layout_board(const ChromaFamily& family, const std::vector<TagSpec>& specs, const Palette& palette,
                   const SheetOptions& options, BoardGrid grid, double spacing);

// The board a board sheet carries, in metres in the board's frame (as its
// description states it). Throws std::invalid_argument for a sheet that is
// not a board's.
CHROMATAG_EXPORT Board board_of(const Sheet& sheet);

}  // namespace chromatag
