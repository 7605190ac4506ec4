// Board and BoardTag: a board description made, read (read_board,
// parse_board) and written (board_json, board_yaml) as board.hpp does.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>

#include <cstdio>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "bindings.hpp"
#include "chromatag/board.hpp"
#include "chromatag/chroma_family.hpp"
#include "chromatag/tag.hpp"

namespace chromatag::python {
namespace {

// Every tag's corners, as the description has them: (4, 3) a tag.
py::array_t<double> corners_array(const BoardTag* tags, std::size_t count) {
    std::vector<double> xyz;
    xyz.reserve(count * 12);
    for (std::size_t i = 0; i < count; ++i)
        for (const cv::Point3d& p : tags[i].corners) xyz.insert(xyz.end(), {p.x, p.y, p.z});
    if (count == 1) return float64_array(xyz.data(), {4, 3});
    return float64_array(xyz.data(), {static_cast<py::ssize_t>(count), 4, 3});
}

// Read or parsed, a description is checked against its own family as the
// programs check it against theirs: the family known, its codes in it.
Board checked(Board board, const std::string& where) {
    check_board_family(board, ChromaFamily::get(board.family), where);
    return board;
}

Board make(const std::string& grid_text, py::handle tag_size_m, const std::optional<std::string>& ids, py::handle first_id,
           py::handle spacing, const std::string& family_name) {
    const ChromaFamily& family = ChromaFamily::get(family_name);
    const BoardGrid grid = parse_board_grid(grid_text);
    const double size = finite_number(tag_size_m, "tag_size_m");
    if (!(size > 0)) throw py::value_error("tag_size_m must be positive (got " + py::repr(tag_size_m).cast<std::string>() + ")");
    std::string list;
    if (ids) {
        if (!first_id.is_none()) throw py::value_error("give a board's tags by ids or by first_id, not both");
        list = *ids;
    } else {
        const long long first = first_id.is_none() ? 0 : whole_number(first_id, "first_id", 0, 1LL << 31);
        const long long last = first + grid.tags() - 1;
        if (last >= static_cast<long long>(family.a().size()))
            throw py::value_error("first_id " + std::to_string(first) + ": a " + grid_text + " board needs codes " + std::to_string(first) +
                                  "-" + std::to_string(last) + ", but " + family.name() + " has 0-" + std::to_string(family.a().size() - 1));
        list = std::to_string(first) + "-" + std::to_string(last);
    }
    const std::vector<TagSpec> specs = parse_tag_specs(list, family);
    return make_board(family, grid, size, finite_number(spacing, "spacing"), specs);
}

std::string number(double v) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%g", v);
    return buf;
}

}  // namespace

void bind_board(py::module_& m) {
    py::class_<BoardTag>(m, "BoardTag", "One tag of a board: its codes, its place in the grid and its corners in the board's frame.")
        .def_property_readonly("a", [](const BoardTag& t) { return t.spec.a; }, "code A (on a*)")
        .def_property_readonly("b", [](const BoardTag& t) { return t.spec.b; }, "code B (on b*)")
        .def_readonly("col", &BoardTag::col, "column, from the left")
        .def_readonly("row", &BoardTag::row, "row, from the top")
        .def_property_readonly(
            "corners", [](const BoardTag& t) { return corners_array(&t, 1); },
            "numpy float64 (4, 3), metres in the board's frame: the size square's corners in Detection.corners' order\n"
            "(the tag's bottom-left, bottom-right, top-right, top-left as printed)")
        .def("__repr__", [](const BoardTag& t) {
            return "BoardTag(a=" + std::to_string(t.spec.a) + ", b=" + std::to_string(t.spec.b) + ", col=" + std::to_string(t.col) +
                   ", row=" + std::to_string(t.row) + ")";
        });

    py::class_<Board>(m, "Board",
                      "A board: a grid of tags on one plane, every tag's corners at a known place (docs/boards.md).\n"
                      "Its frame: origin at the top-left tag's top-left corner, x along a row, y down the page, z into the\n"
                      "board, metres. Made by make_board(), read by read_board() or parse_board().")
        .def_readonly("family", &Board::family)
        .def_property_readonly("cols", [](const Board& b) { return b.grid.cols; })
        .def_property_readonly("rows", [](const Board& b) { return b.grid.rows; })
        .def_readonly("tag_size_m", &Board::tag_size_m, "the size square's edge, metres")
        .def_readonly("spacing", &Board::spacing, "paper between neighbouring size squares, a fraction of tag_size_m")
        .def_property_readonly("pitch_m", &Board::pitch_m, "from one tag's corner to its neighbour's, metres")
        .def_property_readonly(
            "size_m", [](const Board& b) { return py::make_tuple(b.size_m().width, b.size_m().height); },
            "(width, height) of the block of size squares, metres")
        .def_readonly("tags", &Board::tags, "list of BoardTag, row by row from the top-left")
        .def_property_readonly(
            "corners", [](const Board& b) { return corners_array(b.tags.data(), b.tags.size()); },
            "numpy float64 (tags, 4, 3): every tag's corners, as BoardTag.corners")
        .def(
            "find", [](const Board& b, std::uint32_t a) -> std::optional<BoardTag> {
                const BoardTag* t = b.find(a);
                return t ? std::optional<BoardTag>(*t) : std::nullopt;
            },
            py::arg("a"), "find(a) -> BoardTag carrying code A `a`, or None")
        .def("__len__", [](const Board& b) { return b.tags.size(); })
        .def("__repr__", [](const Board& b) {
            return "Board(family='" + b.family + "', grid='" + std::to_string(b.grid.cols) + "x" + std::to_string(b.grid.rows) +
                   "', tag_size_m=" + number(b.tag_size_m) + ", spacing=" + number(b.spacing) + ")";
        });

    m.def("make_board", &make, py::arg("grid"), py::kw_only(), py::arg("tag_size_m"), py::arg("ids") = py::none(),
          py::arg("first_id") = py::none(), py::arg("spacing") = 0.3, py::arg("family") = "tag36h11",
          "make_board(grid, *, tag_size_m, ids=None, first_id=None, spacing=0.3, family='tag36h11') -> Board\n\n"
          "The board generate(board=grid, ...) lays out: grid 'COLSxROWS', tags of tag_size_m metres, row by row,\n"
          "ids as generate() takes them ('0-23', '5:9,12,...') or consecutive from first_id (None: 0), spacing\n"
          "a fraction of the tag size. Bad values raise ValueError naming them.");
    m.def(
        "read_board", [](const std::filesystem::path& path) { return checked(read_board(path), path.string()); }, py::arg("path"),
        "read_board(path) -> Board\n\n"
        "A board description, JSON or OpenCV FileStorage YAML (generate(board=...)'s board.json or board.yml), every\n"
        "field checked, and its codes against its family. RuntimeError naming the file and the field otherwise.");
    m.def(
        "parse_board", [](const std::string& text, const std::string& where) { return checked(parse_board(text, where), where); },
        py::arg("text"), py::arg("where") = "<board>",
        "parse_board(text, where='<board>') -> Board\n\nread_board() on text; its messages begin with `where`.");
    m.def("board_json", &board_json, py::arg("board"),
          "board_json(board) -> str: the description as generate() writes board.json (same board, same text)");
    m.def("board_yaml", &board_yaml, py::arg("board"),
          "board_yaml(board) -> str: the description as OpenCV FileStorage YAML, as generate() writes board.yml");
}

}  // namespace chromatag::python
