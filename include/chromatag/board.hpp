#pragma once
// Boards: a grid of tags on one plane, every tag's corners at a known place,
// for a board's pose and for camera calibration. A board description is
// plain data, as a family is: the generator lays a board out on a page and
// writes its description beside the files (JSON, and OpenCV FileStorage
// YAML); detection and calibration read the description, never the sheet.
// docs/boards.md documents the format.
#include <array>
#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include <opencv2/core.hpp>

#include "chromatag/chroma_family.hpp"
#include "chromatag/io.hpp"
#include "chromatag/tag.hpp"
#include "chromatag/export.hpp"

namespace chromatag {

// Columns and rows, as "4x6" (4 columns, 6 rows).
struct BoardGrid {
    int cols = 0, rows = 0;
    int tags() const { return cols * rows; }
};
// Throws std::invalid_argument naming the text; each count 1..100.
CHROMATAG_EXPORT BoardGrid parse_board_grid(std::string_view text);

inline constexpr int kMaxBoardSide = 100;
// The description format's name and the newest version this release reads.
inline constexpr const char* kBoardFormat = "chromatag-board";
inline constexpr int kBoardVersion = 1;

struct BoardTag {
    TagSpec spec;
    int col = 0, row = 0;  // its place in the grid, from the top-left
    // The size square's corners (where the black and white borders meet),
    // in metres in the board's frame, in the order Detection::corners gives
    // them: the tag's bottom-left, bottom-right, top-right, top-left as
    // printed (libapriltag's order).
    std::array<cv::Point3d, 4> corners;
};

// The board's frame: the origin at the top-left corner of the top-left
// tag's size square, x to the right along a row, y down the page, z = 0 on
// the board (so z points into it: right-handed, as a camera facing the
// board has its own z).
struct CHROMATAG_EXPORT Board {
    std::string family;
    BoardGrid grid;
    double tag_size_m = 0;  // the size square's edge
    double spacing = 0;     // paper between neighbouring size squares, as a fraction of tag_size_m
    std::vector<BoardTag> tags;  // row by row from the top-left

    // The tag carrying code A `a`, or null.
    const BoardTag* find(std::uint32_t a) const;
    double pitch_m() const { return tag_size_m * (1 + spacing); }
    // The block of size squares, from the first tag's top-left corner to the
    // last one's bottom-right.
    cv::Size2d size_m() const {
        return {grid.cols * tag_size_m + (grid.cols - 1) * tag_size_m * spacing,
                grid.rows * tag_size_m + (grid.rows - 1) * tag_size_m * spacing};
    }
};

// The least spacing a family's boards may have: neighbours' quiet zones
// must not overlap (2 quiet-zone cells over the size square: 0.25 for
// tag36h11).
CHROMATAG_EXPORT double min_board_spacing(const ChromaFamily& family);

// A board of `specs`, grid.tags() of them, row by row. Throws
// std::invalid_argument naming what is wrong: a count that is not the
// grid's, a spacing below min_board_spacing or above 10, a size that is not
// positive, a code listed twice on code A.
CHROMATAG_EXPORT Board make_board(const ChromaFamily& family, BoardGrid grid, double tag_size_m, double spacing,
                 const std::vector<TagSpec>& specs);

// The description as JSON (keys in a fixed order, one tag a line) and as
// OpenCV FileStorage YAML (cv::FileStorage reads it; the corners as a
// tags*4 x 3 matrix). Same board, same bytes.
CHROMATAG_EXPORT std::string board_json(const Board& board);
CHROMATAG_EXPORT std::string board_yaml(const Board& board);

// Parses a description, JSON or FileStorage YAML (told apart by the
// "%YAML" header), and checks every field before anything uses it: the
// format and version, the grid, the size, each tag's codes and corners
// (four finite points whose edges are the tag size, within a micrometre),
// code A not repeated. Throws ReadError (io.hpp) prefixed `where`
// and naming the field.
CHROMATAG_EXPORT Board parse_board(const std::string& text, const std::string& where);
// The file read and parsed; ReadError naming it when it is missing or unreadable.
CHROMATAG_EXPORT Board read_board(const std::filesystem::path& path);
// That the board is of `family` and its codes exist there; ReadError otherwise.
CHROMATAG_EXPORT void check_board_family(const Board& board, const ChromaFamily& family, const std::string& where);

}  // namespace chromatag
