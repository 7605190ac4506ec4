// A board description written and read: JSON, and OpenCV FileStorage YAML
// (so that OpenCV code can read a board with cv::FileStorage alone). Both
// carry the same fields; the YAML is read by turning it into the JSON's
// layout, so that one set of checks applies to both.
#include <algorithm>
#include <cctype>
#include <cmath>
#include <set>

#include <opencv2/core/persistence.hpp>

#include "chromatag/board.hpp"
#include "chromatag/version.hpp"
#include "io/filestorage_text.hpp"
#include "layout/json_fields.hpp"

namespace chromatag {
namespace {

using layout::item;
using layout::json;
using ojson = nlohmann::ordered_json;

constexpr const char* kFrame =
    "metres; origin at the top-left corner of the top-left tag's size square, x right along a row, y down the page, "
    "z into the board";
constexpr const char* kCornerOrder = "bottom-left, bottom-right, top-right, top-left of each tag as printed";
constexpr double kMaxBoardM = 100;     // the largest coordinate a description may state
constexpr double kEdgeTolerance = 1e-6;  // a micrometre

struct Fields : layout::JsonFields {
    explicit Fields(const std::string& where) : JsonFields(where, "board field") {}
};

ojson header(const Board& b) {
    ojson j;
    j["format"] = kBoardFormat;
    j["version"] = kBoardVersion;
    j["tool"] = std::string("chromatag ") + kVersion;
    j["family"] = b.family;
    j["cols"] = b.grid.cols;
    j["rows"] = b.grid.rows;
    j["tag_size"] = b.tag_size_m;
    j["spacing"] = b.spacing;
    j["frame"] = kFrame;
    j["corner_order"] = kCornerOrder;
    return j;
}

ojson tag_json(const BoardTag& t) {
    ojson j;
    j["a"] = t.spec.a;
    j["b"] = t.spec.b;
    j["col"] = t.col;
    j["row"] = t.row;
    j["corners"] = ojson::array();
    for (const cv::Point3d& p : t.corners) j["corners"].push_back({p.x, p.y, p.z});
    return j;
}

// A FileStorage node as JSON: maps, sequences, numbers and strings.
json node_json(const cv::FileNode& n) {
    if (n.isMap()) {
        json j = json::object();
        for (const cv::FileNode& child : n) j[child.name()] = node_json(child);
        return j;
    }
    if (n.isSeq()) {
        json j = json::array();
        for (const cv::FileNode& child : n) j.push_back(node_json(child));
        return j;
    }
    if (n.isInt()) return static_cast<int>(n);
    if (n.isReal()) return static_cast<double>(n);
    if (n.isString()) return static_cast<std::string>(n);
    return nullptr;
}

// The YAML's fields in the JSON's layout: per-tag lists and the corner
// matrix gathered into one object a tag.
json yaml_as_json(const std::string& text, const std::string& where) {
    json top;
    if (const std::string problem = io::filestorage_text_problem(text); !problem.empty())
        throw ReadError(where + ": not a FileStorage YAML board description (" + problem + ")");
    try {
        cv::FileStorage fs(text, cv::FileStorage::READ | cv::FileStorage::MEMORY | cv::FileStorage::FORMAT_YAML);
        if (!fs.isOpened()) throw ReadError(where + ": not a FileStorage YAML board description");
        top = node_json(fs.root());
    } catch (const cv::Exception& e) {
        throw ReadError(where + ": not a FileStorage YAML board description (" + e.err + ")");
    } catch (const ReadError&) {
        throw;
    } catch (const std::exception& e) {  // OpenCV's parser lets std::length_error out on some broken text
        throw ReadError(where + ": not a FileStorage YAML board description (" + e.what() + ")");
    }
    const Fields f(where);
    if (!top.is_object()) throw ReadError(where + ": not a ChromaTag board description");
    const json& corners = f.object(top, "corners");
    if (f.text(corners, "corners.dt") != "d") f.fail("corners.dt", "must be \"d\" (64-bit floating point)");
    const std::size_t tags = f.array(top, "ids_a", 1, kMaxBoardSide * kMaxBoardSide).size();
    for (const char* list : {"ids_b", "tag_cols", "tag_rows"}) f.array(top, list, tags, tags);
    f.whole(corners, "corners.rows", tags * 4, tags * 4);
    f.whole(corners, "corners.cols", 3, 3);
    const json& data = f.array(corners, "corners.data", tags * 12, tags * 12);
    json out = top;
    for (const char* key : {"ids_a", "ids_b", "tag_cols", "tag_rows", "corners"}) out.erase(key);
    out["tags"] = json::array();
    for (std::size_t i = 0; i < tags; ++i) {
        json t = {{"a", top["ids_a"][i]}, {"b", top["ids_b"][i]}, {"col", top["tag_cols"][i]}, {"row", top["tag_rows"][i]}};
        for (std::size_t k = 0; k < 4; ++k)
            t["corners"].push_back({data[i * 12 + k * 3], data[i * 12 + k * 3 + 1], data[i * 12 + k * 3 + 2]});
        out["tags"].push_back(t);
    }
    return out;
}

// Four corners, each three finite coordinates; the edges and diagonals
// those of a square of the tag size.
std::array<cv::Point3d, 4> read_corners(const Fields& f, const json& t, const std::string& at, double size) {
    const json& c = f.array(t, at + ".corners", 4, 4);
    std::array<cv::Point3d, 4> p;
    for (std::size_t k = 0; k < 4; ++k) {
        const std::string ck = item(at + ".corners", k);
        if (!c[k].is_array() || c[k].size() != 3) f.fail(ck, "is not three coordinates");
        // + 0.0: a coordinate of -0 is 0 (FileStorage writes both as 0., so a board reads back the same either way).
        p[k] = {f.number_of(c[k][0], ck + "[0]", -kMaxBoardM, kMaxBoardM) + 0.0,
                f.number_of(c[k][1], ck + "[1]", -kMaxBoardM, kMaxBoardM) + 0.0,
                f.number_of(c[k][2], ck + "[2]", -kMaxBoardM, kMaxBoardM) + 0.0};
    }
    for (std::size_t k = 0; k < 4; ++k) {
        const double edge = cv::norm(p[(k + 1) % 4] - p[k]);
        if (std::abs(edge - size) > kEdgeTolerance)
            f.fail(at + ".corners", layout::format("has an edge of %.9g m, not the tag size %.9g m", edge, size));
    }
    for (std::size_t k = 0; k < 2; ++k)
        if (std::abs(cv::norm(p[k + 2] - p[k]) - size * std::sqrt(2.0)) > kEdgeTolerance)
            f.fail(at + ".corners", "are not the corners of a square");
    return p;
}

Board board_of_json(const json& j, const std::string& where) {
    const Fields f(where);
    if (!j.is_object() || !j.contains("format") || !j["format"].is_string() || j["format"] != kBoardFormat)
        throw ReadError(where + ": not a ChromaTag board description (no \"format\": \"" + kBoardFormat + "\")");
    const auto version = f.whole(j, "version", 1, 1000000);
    if (version > static_cast<std::uint64_t>(kBoardVersion))
        f.fail("version", "is " + std::to_string(version) + ", newer than this release reads (" +
                              std::to_string(kBoardVersion) + ")");
    Board b;
    b.family = f.text(j, "family");
    // A family's name names its file (families/NAME.json): letters, digits,
    // '_' and '-', which read back alike from JSON and from unquoted YAML.
    const auto name_char = [](char c) { return std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-'; };
    if (b.family.empty() || b.family.size() > 64 || !std::all_of(b.family.begin(), b.family.end(), name_char))
        f.fail("family", "is not a family name (1-64 letters, digits, '_' or '-')");
    b.grid.cols = static_cast<int>(f.whole(j, "cols", 1, kMaxBoardSide));
    b.grid.rows = static_cast<int>(f.whole(j, "rows", 1, kMaxBoardSide));
    b.tag_size_m = f.number(j, "tag_size", 0, kMaxBoardM, /*positive=*/true);
    b.spacing = f.number(j, "spacing", 0, 10);
    const auto n = static_cast<std::size_t>(b.grid.tags());
    const json& tags = f.array(j, "tags", n, n);
    std::set<std::uint32_t> codes;
    std::set<std::pair<int, int>> places;
    for (std::size_t i = 0; i < tags.size(); ++i) {
        const std::string at = item("tags", i);
        if (!tags[i].is_object()) f.fail(at, "is not an object");
        BoardTag t;
        t.spec.a = static_cast<std::uint32_t>(f.whole(tags[i], at + ".a", 0, 0xffffffffu));
        t.spec.b = static_cast<std::uint32_t>(f.whole(tags[i], at + ".b", 0, 0xffffffffu));
        t.col = static_cast<int>(f.whole(tags[i], at + ".col", 0, static_cast<std::uint64_t>(b.grid.cols - 1)));
        t.row = static_cast<int>(f.whole(tags[i], at + ".row", 0, static_cast<std::uint64_t>(b.grid.rows - 1)));
        if (!codes.insert(t.spec.a).second) f.fail(at + ".a", "repeats code " + std::to_string(t.spec.a) + " of an earlier tag");
        if (!places.insert({t.col, t.row}).second) f.fail(at, "is at the place of an earlier tag");
        t.corners = read_corners(f, tags[i], at, b.tag_size_m);
        b.tags.push_back(t);
    }
    return b;
}

}  // namespace

std::string board_json(const Board& b) {
    // One field a line, one tag a line: a description reads and diffs well.
    std::string out = "{\n";
    const ojson head = header(b);
    // Any board's text is UTF-8 (a family name is checked on reading), but a
    // Board built in code need not be: replaced, not thrown on.
    const auto text = [](const ojson& j) { return j.dump(-1, ' ', false, ojson::error_handler_t::replace); };
    for (const auto& [key, value] : head.items()) out += "  " + ojson(key).dump() + ": " + text(value) + ",\n";
    out += "  \"tags\": [\n";
    for (std::size_t i = 0; i < b.tags.size(); ++i)
        out += "    " + text(tag_json(b.tags[i])) + (i + 1 < b.tags.size() ? ",\n" : "\n");
    out += "  ]\n}\n";
    return out;
}

std::string board_yaml(const Board& b) {
    cv::FileStorage fs(".yml", cv::FileStorage::WRITE | cv::FileStorage::MEMORY | cv::FileStorage::FORMAT_YAML);
    const ojson h = header(b);
    fs << "format" << kBoardFormat << "version" << kBoardVersion << "tool" << h["tool"].get<std::string>();
    fs << "family" << b.family << "cols" << b.grid.cols << "rows" << b.grid.rows;
    fs << "tag_size" << b.tag_size_m << "spacing" << b.spacing << "frame" << kFrame << "corner_order" << kCornerOrder;
    std::vector<int> ids_a, ids_b, cols, rows;
    cv::Mat corners(static_cast<int>(b.tags.size() * 4), 3, CV_64F);
    for (std::size_t i = 0; i < b.tags.size(); ++i) {
        const BoardTag& t = b.tags[i];
        ids_a.push_back(static_cast<int>(t.spec.a));
        ids_b.push_back(static_cast<int>(t.spec.b));
        cols.push_back(t.col);
        rows.push_back(t.row);
        for (int k = 0; k < 4; ++k) {
            const cv::Point3d& p = t.corners[static_cast<std::size_t>(k)];
            double* row = corners.ptr<double>(static_cast<int>(i) * 4 + k);
            row[0] = p.x, row[1] = p.y, row[2] = p.z;
        }
    }
    fs << "ids_a" << ids_a << "ids_b" << ids_b << "tag_cols" << cols << "tag_rows" << rows << "corners" << corners;
    return fs.releaseAndGetString();
}

Board parse_board(const std::string& text, const std::string& where) {
    if (text.rfind("%YAML", 0) == 0) return board_of_json(yaml_as_json(text, where), where);
    // A board nests 5 deep; far deeper text is refused as it is read (a
    // file of brackets took gigabytes before it failed).
    constexpr int kMaxDepth = 32;
    const auto shallow = [&](int depth, json::parse_event_t, json&) {
        if (depth > kMaxDepth)
            throw ReadError(where + ": not a ChromaTag board description (nested more than " + std::to_string(kMaxDepth) + " deep)");
        return true;
    };
    json j;
    try {
        j = json::parse(text, shallow);
    } catch (const json::exception&) {
        throw ReadError(where + ": not a ChromaTag board description (neither JSON nor FileStorage YAML)");
    }
    return board_of_json(j, where);
}

Board read_board(const std::filesystem::path& path) {
    return parse_board(read_input_text(path, "board description"), path.string());
}

void check_board_family(const Board& board, const ChromaFamily& family, const std::string& where) {
    if (board.family != family.name())
        throw ReadError(where + ": the board is of family " + board.family + ", not " + family.name());
    for (const BoardTag& t : board.tags)
        if (t.spec.a >= family.a().size() || t.spec.b >= family.b().size())
            throw ReadError(where + ": tag " + to_string(t.spec) + " at column " + std::to_string(t.col) + ", row " +
                            std::to_string(t.row) + " is not in " + family.name());
}

}  // namespace chromatag
