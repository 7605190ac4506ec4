// A board description against the board files it describes: the same grid
// and tags, every corner where the file's manifest puts it.
#include <algorithm>
#include <cmath>
#include <fstream>

#include "chromatag/board.hpp"
#include "chromatag/verify.hpp"
#include "common/text.hpp"
#include "io/input_file.hpp"

namespace chromatag {
namespace {

using text::format;

// Where the manifest puts tag i's corners, in metres in the board's frame,
// in the description's order (bottom-left, bottom-right, top-right, top-left).
std::array<cv::Point3d, 4> manifest_corners(const ManifestTag& t, const BoardGeometry& g) {
    const double x = (t.centre_x_mm - g.origin_x_mm) / 1000, y = (t.centre_y_mm - g.origin_y_mm) / 1000;
    const double h = t.size_mm / 2000;
    return {cv::Point3d(x - h, y + h, 0), {x + h, y + h, 0}, {x + h, y - h, 0}, {x - h, y - h, 0}};
}

// Problems of one file against the description; the worst corner error in mm.
std::vector<std::string> compare(const Board& board, const FileResult& file, double tolerance_mm, double& worst_mm) {
    std::vector<std::string> problems;
    const Manifest& m = file.manifest;
    const BoardGeometry& g = *m.board;
    const std::string name = file.path.string();
    if (g.cols != board.grid.cols || g.rows != board.grid.rows)
        problems.push_back(name + format(": the file's board is %gx%g", g.cols, g.rows) +
                           format(", the description's %gx%g", board.grid.cols, board.grid.rows));
    if (std::abs(m.tag_size_mm - board.tag_size_m * 1000) > 1e-6)
        problems.push_back(name + format(": tag size %.6g mm, the description's %.6g mm", m.tag_size_mm, board.tag_size_m * 1000));
    if (std::abs(g.spacing - board.spacing) > 1e-9)
        problems.push_back(name + format(": spacing %g, the description's %g", g.spacing, board.spacing));
    if (!problems.empty()) return problems;
    const std::vector<ManifestTag>& tags = m.pages.front();
    for (const BoardTag& t : board.tags) {
        const std::size_t i = static_cast<std::size_t>(t.row * g.cols + t.col);  // the manifest lists a board row by row
        if (tags[i].spec != t.spec) {
            problems.push_back(name + format(": column %g, row %g", t.col, t.row) + " holds tag " + to_string(tags[i].spec) +
                               ", the description's " + to_string(t.spec));
            continue;
        }
        const auto at = manifest_corners(tags[i], g);
        double worst = 0;
        for (std::size_t k = 0; k < 4; ++k) worst = std::max(worst, cv::norm(at[k] - t.corners[k]) * 1000);
        worst_mm = std::max(worst_mm, worst);
        if (worst > tolerance_mm)
            problems.push_back(name + ": tag " + to_string(t.spec) +
                               format(" has a corner %.3f mm from the description's (tolerance %.3g mm)", worst, tolerance_mm));
    }
    return problems;
}

bool same_tags(const Board& board, const Manifest& m) {
    if (m.family != board.family || !m.board || m.pages.size() != 1 || m.pages.front().size() != board.tags.size()) return false;
    std::vector<TagSpec> a, b;
    for (const BoardTag& t : board.tags) a.push_back(t.spec);
    for (const ManifestTag& t : m.pages.front()) b.push_back(t.spec);
    std::sort(a.begin(), a.end());
    std::sort(b.begin(), b.end());
    return a == b;
}

}  // namespace

bool is_board_description(const std::filesystem::path& path) {
    const std::string ext = text::lower(path.extension().string());
    if (ext != ".json" && ext != ".yml" && ext != ".yaml") return false;
    if (!io::special_file(path).empty()) return false;  // a FIFO would block the read: the file's reader refuses it
    std::ifstream in(path, std::ios::binary);
    std::string head(512, '\0');
    in.read(head.data(), static_cast<std::streamsize>(head.size()));
    head.resize(static_cast<std::size_t>(in.gcount()));
    // `"format"`, then a colon (JSON) or `format:` (YAML), then the name, however spaced.
    for (std::size_t at = head.find("format"); at != std::string::npos; at = head.find("format", at + 1)) {
        std::size_t i = at + 6;
        if (i < head.size() && head[i] == '"') ++i;
        while (i < head.size() && (head[i] == ' ' || head[i] == '\t')) ++i;
        if (i >= head.size() || head[i] != ':') continue;
        ++i;
        while (i < head.size() && (head[i] == ' ' || head[i] == '\t' || head[i] == '"')) ++i;
        if (head.compare(i, std::string(kBoardFormat).size(), kBoardFormat) == 0) return true;
    }
    return false;
}

BoardResult check_board_description(const std::filesystem::path& description, const std::vector<FileResult>& files,
                                    double tolerance_mm) {
    BoardResult r;
    r.path = description;
    Board board;
    try {
        board = read_board(description);
        check_board_family(board, ChromaFamily::get(board.family), description.string());
    } catch (const std::exception& e) {  // ReadError, or a family this release does not have
        r.read_error = e.what();
        return r;
    }
    r.tags = board.tags.size();
    for (const FileResult& f : files) {
        if (!f.readable() || !same_tags(board, f.manifest)) continue;
        r.files.push_back(f.path);
        for (std::string& p : compare(board, f, tolerance_mm, r.worst_corner_error_mm)) r.problems.push_back(std::move(p));
    }
    if (r.files.empty())
        r.problems.push_back(description.string() + ": no board file among the inputs carries its " + board.family + " tags " +
                             compact_id_list([&] {
                                 std::vector<TagSpec> v;
                                 for (const BoardTag& t : board.tags) v.push_back(t.spec);
                                 return v;
                             }()));
    return r;
}

}  // namespace chromatag
