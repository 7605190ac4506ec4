// Boards: geometry, and the description as JSON and FileStorage YAML.
#include <gtest/gtest.h>

#include <fstream>

#include <opencv2/core/persistence.hpp>

#include "chromatag/board.hpp"
#include "chromatag/manifest.hpp"
#include "chromatag/palette.hpp"
#include "chromatag/sheet.hpp"
#include "chromatag/verify.hpp"
#include "temp_dir.hpp"
#include "throws.hpp"

using namespace chromatag;

namespace {

std::vector<TagSpec> ids(std::uint32_t first, int n) {
    std::vector<TagSpec> v;
    for (int i = 0; i < n; ++i) v.push_back({first + static_cast<std::uint32_t>(i), first + static_cast<std::uint32_t>(i)});
    return v;
}

const ChromaFamily& f36() { return ChromaFamily::get("tag36h11"); }

Board board_4x6() { return make_board(f36(), {4, 6}, 0.03, 0.3, ids(0, 24)); }

std::string expect_read_error(const std::string& text) {
    try {
        parse_board(text, "b.json");
    } catch (const ReadError& e) {
        return e.what();
    }
    ADD_FAILURE() << "accepted: " << text.substr(0, 200);
    return "";
}

}  // namespace

TEST(Board, GridParses) {
    EXPECT_EQ(parse_board_grid("4x6").cols, 4);
    EXPECT_EQ(parse_board_grid("4x6").rows, 6);
    EXPECT_EQ(parse_board_grid("1X1").tags(), 1);
    for (const char* bad : {"", "4", "4x", "x6", "0x3", "4x6x2", "-1x3", "101x1", "4.5x2", "4 x 6"})
        EXPECT_TRUE(throws<std::invalid_argument>([&] { parse_board_grid(bad); }, "bad board '" + std::string(bad) + "'")) << bad;
}

TEST(Board, CornersAreOnAGridInDetectionOrder) {
    const Board b = board_4x6();
    ASSERT_EQ(b.tags.size(), 24u);
    EXPECT_NEAR(b.pitch_m(), 0.039, 1e-12);
    EXPECT_NEAR(b.size_m().width, 4 * 0.03 + 3 * 0.009, 1e-12);
    EXPECT_NEAR(b.size_m().height, 6 * 0.03 + 5 * 0.009, 1e-12);
    // Tag 5 is column 1 of row 1; its corners bottom-left, bottom-right, top-right, top-left.
    const BoardTag& t = b.tags[5];
    EXPECT_EQ(t.spec.a, 5u);
    EXPECT_EQ(t.col, 1);
    EXPECT_EQ(t.row, 1);
    EXPECT_DOUBLE_EQ(t.corners[3].x, 0.039);
    EXPECT_DOUBLE_EQ(t.corners[3].y, 0.039);
    EXPECT_DOUBLE_EQ(t.corners[0].x, 0.039);
    EXPECT_DOUBLE_EQ(t.corners[0].y, 0.069);
    EXPECT_DOUBLE_EQ(t.corners[1].x, 0.069);
    EXPECT_DOUBLE_EQ(t.corners[2].y, 0.039);
    for (const auto& c : t.corners) EXPECT_EQ(c.z, 0);
    EXPECT_EQ(b.find(23), &b.tags[23]);
    EXPECT_EQ(b.find(24), nullptr);
}

TEST(Board, RefusesWhatCannotBeABoard) {
    EXPECT_NEAR(min_board_spacing(f36()), 0.25, 1e-12);
    EXPECT_TRUE(throws<std::invalid_argument>([&] { make_board(f36(), {4, 6}, 0.03, 0.2, ids(0, 24)); },
                                              "board spacing 0.2 is out of range"));  // quiet zones overlap
    EXPECT_NO_THROW(make_board(f36(), {4, 6}, 0.03, 0.25, ids(0, 24)));
    EXPECT_TRUE(throws<std::invalid_argument>([&] { make_board(f36(), {4, 6}, 0.03, 0.3, ids(0, 23)); },
                                              "a 4x6 board holds 24 tags, but 23 are listed"));  // count
    EXPECT_TRUE(throws<std::invalid_argument>([&] { make_board(f36(), {4, 6}, 0, 0.3, ids(0, 24)); }, "the tag size must be positive"));
    auto dup = ids(0, 24);
    dup[7] = {3, 9};  // code A 3 twice
    EXPECT_TRUE(throws<std::invalid_argument>([&] { make_board(f36(), {4, 6}, 0.03, 0.3, dup); },
                                              "code 3 is on code A of two tags of the board"));
}

TEST(Board, JsonRoundTripsByteForByte) {
    const Board b = board_4x6();
    const std::string text = board_json(b);
    EXPECT_NE(text.find("\"format\": \"chromatag-board\""), std::string::npos);
    EXPECT_NE(text.find("0.039"), std::string::npos);
    EXPECT_EQ(text.find("0.039000000"), std::string::npos);
    const Board back = parse_board(text, "b.json");
    EXPECT_EQ(back.family, "tag36h11");
    EXPECT_EQ(back.grid.cols, 4);
    EXPECT_EQ(back.grid.rows, 6);
    ASSERT_EQ(back.tags.size(), b.tags.size());
    for (std::size_t i = 0; i < b.tags.size(); ++i) {
        EXPECT_EQ(back.tags[i].spec, b.tags[i].spec);
        for (int k = 0; k < 4; ++k) EXPECT_EQ(back.tags[i].corners[static_cast<std::size_t>(k)], b.tags[i].corners[static_cast<std::size_t>(k)]);
    }
    EXPECT_EQ(board_json(back), text);
}

TEST(Board, YamlIsReadByFileStorageAloneAndByUs) {
    const Board b = board_4x6();
    const std::string text = board_yaml(b);
    ASSERT_EQ(text.rfind("%YAML:1.0", 0), 0u);
    // What OpenCV code would do with it.
    cv::FileStorage fs(text, cv::FileStorage::READ | cv::FileStorage::MEMORY);
    ASSERT_TRUE(fs.isOpened());
    std::vector<int> a;
    cv::Mat corners;
    fs["ids_a"] >> a;
    fs["corners"] >> corners;
    EXPECT_EQ(static_cast<std::string>(fs["family"]), "tag36h11");
    EXPECT_DOUBLE_EQ(static_cast<double>(fs["tag_size"]), 0.03);
    ASSERT_EQ(a.size(), 24u);
    EXPECT_EQ(a[5], 5);
    ASSERT_EQ(corners.rows, 96);
    ASSERT_EQ(corners.cols, 3);
    EXPECT_DOUBLE_EQ(corners.at<double>(5 * 4 + 1, 0), 0.069);  // tag 5, bottom-right, x
    // And ours: the same board as from the JSON.
    const Board back = parse_board(text, "b.yml");
    EXPECT_EQ(board_json(back), board_json(b));
    EXPECT_EQ(board_yaml(back), text);
}

TEST(Board, MalformedDescriptionsNameTheField) {
    const std::string good = board_json(board_4x6());
    EXPECT_NE(expect_read_error("").find("not a ChromaTag board description"), std::string::npos);
    EXPECT_NE(expect_read_error("{\"format\": \"chromatag-manifest\"}").find("not a ChromaTag board"), std::string::npos);
    const auto with = [&](const std::string& from, const std::string& to) {
        std::string t = good;
        const auto at = t.find(from);
        EXPECT_NE(at, std::string::npos) << from;
        return t.replace(at, from.size(), to);
    };
    EXPECT_NE(expect_read_error(with("\"version\": 1", "\"version\": 2")).find("newer than this release"), std::string::npos);
    EXPECT_NE(expect_read_error(with("\"cols\": 4", "\"cols\": 5")).find("board field tags must have 30 items"), std::string::npos);
    EXPECT_NE(expect_read_error(with("\"tag_size\": 0.03", "\"tag_size\": -1")).find("tag_size"), std::string::npos);
    EXPECT_NE(expect_read_error(with("[0.069,0.069,0.0]", "[0.07,0.069,0.0]")).find("tags[5].corners has an edge"), std::string::npos);
    EXPECT_NE(expect_read_error(with("{\"a\":1,", "{\"a\":0,")).find("tags[1].a repeats code 0"), std::string::npos);
    EXPECT_NE(expect_read_error(with("\"col\":1,", "\"col\":9,")).find("tags[1].col is 9, out of range 0-3"), std::string::npos);
    EXPECT_NE(expect_read_error(with("\"family\": \"tag36h11\"", "\"family\": 7")).find("family is not a string"), std::string::npos);
    // A name that YAML would not read back alike (found by the board fuzz target), or that names no file.
    for (const char* name : {"tag36h11 ", "", "../tag36h11", "tag 36", "tag36h11\\u00e9"})
        EXPECT_NE(expect_read_error(with("\"family\": \"tag36h11\"", std::string("\"family\": \"") + name + "\""))
                      .find("family is not a family name"),
                  std::string::npos)
            << name;
    // A YAML with its matrix cut short.
    std::string yaml = board_yaml(board_4x6());
    const auto rows = yaml.find("rows: 96");
    ASSERT_NE(rows, std::string::npos);
    yaml.replace(rows, 8, "rows: 95");
    try {
        parse_board(yaml, "b.yml");
        ADD_FAILURE() << "accepted a short corner matrix";
    } catch (const ReadError& e) {
        EXPECT_NE(std::string(e.what()).find("corners.rows"), std::string::npos) << e.what();
    } catch (const std::exception& e) {
        ADD_FAILURE() << "not a ReadError: " << e.what();
    }
    EXPECT_TRUE(throws<ReadError>([&] { parse_board("%YAML:1.0\n---\nfoo: [1, 2\n", "b.yml"); },
                                  "b.yml: not a FileStorage YAML board description"));
    EXPECT_TRUE(throws<ReadError>([&] { read_board("/nonexistent/board.json"); }, "/nonexistent/board.json: no such file"));
}

TEST(Board, FamilyIsChecked) {
    const Board b = board_4x6();
    EXPECT_NO_THROW(check_board_family(b, f36(), "b.json"));
    try {
        check_board_family(b, ChromaFamily::get("tag16h5"), "b.json");
        ADD_FAILURE() << "a tag36h11 board accepted as tag16h5";
    } catch (const ReadError& e) {
        EXPECT_NE(std::string(e.what()).find("of family tag36h11, not tag16h5"), std::string::npos) << e.what();
    }
}

namespace {

Sheet board_sheet(BoardGrid grid, double size_mm, double spacing, const std::string& paper = "A4") {
    SheetOptions o;
    o.paper = paper_by_name(paper);
    o.tag_size_mm = size_mm;
    return layout_board(f36(), ids(0, grid.tags()), choose_palette(Profile::srgb()), o, grid, spacing);
}

}  // namespace

TEST(BoardSheet, TagsSitAtTheBoardsPlacesOnThePage) {
    const Sheet s = board_sheet({4, 6}, 30, 0.3);
    ASSERT_TRUE(s.board);
    ASSERT_EQ(s.pages.size(), 1u);
    ASSERT_EQ(s.pages[0].tags.size(), 24u);
    const Board b = board_of(s);
    // Centred in the usable area above the footer.
    const double block_w = b.size_m().width * 1000 + 2 * 3.75, block_h = b.size_m().height * 1000 + 2 * 3.75;
    EXPECT_NEAR(s.board->origin_x_mm - 3.75, (210 - block_w) / 2, 1e-9);
    EXPECT_NEAR(s.board->origin_y_mm - 3.75, 10 + (297 - 20 - s.footer_mm - block_h) / 2, 1e-9);
    for (std::size_t i = 0; i < b.tags.size(); ++i) {
        const PlacedTag& t = s.pages[0].tags[i];
        EXPECT_EQ(t.spec, b.tags[i].spec);
        EXPECT_TRUE(t.label.empty());  // the footer names a board; no labels between its tags
        // The size square's top-left corner (the last corner) in page millimetres.
        EXPECT_NEAR(t.x_mm + t.cell_mm, s.board->origin_x_mm + b.tags[i].corners[3].x * 1000, 1e-9);
        EXPECT_NEAR(t.y_mm + t.cell_mm, s.board->origin_y_mm + b.tags[i].corners[3].y * 1000, 1e-9);
    }
}

TEST(BoardSheet, ABoardThatDoesNotFitSaysByHowMuch) {
    try {
        board_sheet({4, 6}, 40, 0.3);
        ADD_FAILURE() << "a 206 x 310 mm board laid out on A4";
    } catch (const LayoutError& e) {
        EXPECT_EQ(e.reason(), LayoutError::Reason::does_not_fit);
        EXPECT_NE(std::string(e.what()).find("16 mm too wide and 57 mm too tall"), std::string::npos) << e.what();
    }
    try {
        board_sheet({6, 4}, 30, 0.3);  // 220.5 mm wide: fits A4 turned
        ADD_FAILURE() << "a 220.5 mm wide board laid out on portrait A4";
    } catch (const LayoutError& e) {
        EXPECT_NE(std::string(e.what()).find("it fits in the other orientation"), std::string::npos) << e.what();
    }
    EXPECT_NO_THROW(board_sheet({4, 6}, 40, 0.3, "A3"));
}

TEST(BoardSheet, TheManifestCarriesTheBoardAndIsCheckedOnReading) {
    const Sheet s = board_sheet({2, 3}, 20, 0.5);
    const std::string json = manifest_json(s);
    const Manifest m = parse_manifest(json, "m.json");
    ASSERT_TRUE(m.board);
    EXPECT_EQ(m.board->cols, 2);
    EXPECT_EQ(m.board->rows, 3);
    EXPECT_DOUBLE_EQ(m.board->spacing, 0.5);
    EXPECT_DOUBLE_EQ(m.board->origin_x_mm, s.board->origin_x_mm);
    EXPECT_EQ(to_json(m), json);
    const auto lie = [&](const std::string& from, const std::string& to) {
        std::string t = json;
        const auto at = t.find(from);
        EXPECT_NE(at, std::string::npos) << from;
        t.replace(at, from.size(), to);
        try {
            parse_manifest(t, "m.json");
        } catch (const ReadError& e) {
            return std::string(e.what());
        }
        return std::string("accepted");
    };
    EXPECT_NE(lie("\"cols\":2", "\"cols\":3").find("board is 3x3 but its page has 6 tags"), std::string::npos);
    EXPECT_NE(lie("\"spacing\":0.5", "\"spacing\":-1").find("board.spacing"), std::string::npos);
    EXPECT_NE(lie("\"origin_mm\":[", "\"origin_mm\":[1e6,").find("board.origin_mm"), std::string::npos);
    // A sheet's manifest has no board.
    EXPECT_FALSE(parse_manifest(manifest_json(layout_sheet(f36(), ids(0, 2), s.palette, {})), "s.json").board);
}

TEST(BoardDescription, TellsDescriptionsFromOtherInputs) {
    const TempDir dir;
    const auto write = [&](const std::string& name, const std::string& text) {
        std::ofstream(dir / name) << text;
        return dir / name;
    };
    const Board b = board_4x6();
    EXPECT_TRUE(is_board_description(write("board.json", board_json(b))));
    EXPECT_TRUE(is_board_description(write("board.yml", board_yaml(b))));
    EXPECT_TRUE(is_board_description(write("compact.JSON", "{\"tags\":[],\"format\":\"chromatag-board\"}")));
    EXPECT_TRUE(is_board_description(write("spaced.yaml", "%YAML:1.0\n---\nformat :  chromatag-board\n")));
    EXPECT_FALSE(is_board_description(write("manifest.json", "{\"format\": \"chromatag-manifest\"}")));
    EXPECT_FALSE(is_board_description(write("words.json", "{\"note\": \"the format chromatag-board\"}")));
    EXPECT_FALSE(is_board_description(write("board.png", board_json(b))));  // a description only by its extension too
    EXPECT_FALSE(is_board_description(dir / "missing.json"));
}

// Found by fuzzing: OpenCV's YAML parser threw std::length_error (not a
// cv::Exception) on this text, which escaped the reader.
// Text on which OpenCV 4.6's YAML parser loops for ever (found by the board
// and camera fuzz targets: a dash run into a word, a bare word after a
// scalar, an indented second header), and nesting on which it overflows
// the stack: all refused before it sees them.
TEST(Board, YamlTheParserCannotTakeIsAReadError) {
    std::ifstream in("tests/fuzz/corpus/board/regress-filestorage-hang.yml", std::ios::binary);
    ASSERT_TRUE(in);
    const std::string hang((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    const std::pair<std::string, std::string> bad[] = {
        {hang, "b.yml: not a FileStorage YAML board description (line 2: text after a document marker)"},
        {"%YAML:1.0\n---\nformat: chromatag-board\nx: -Q--\n", "b.yml: not a FileStorage YAML board description (line 4: a dash that starts no number)"},
        {"%YAML:1.0\n---\nformat: chromatag-board\n-Q--\n", "b.yml: not a FileStorage YAML board description (line 4: not a \"key: value\" line)"},
        {"%YAML:1.0\n L:0\nr---\n,", "b.yml: not a FileStorage YAML board description (line 2: not a \"key: value\" line)"},
        {"%YAML:1.0\n---\nformat: chromatag-board\n  %YAML:1.0\n", "b.yml: not a FileStorage YAML board description (line 4: not a \"key: value\" line)"},
        {"%YAML:1.0\n---\nids_a: " + std::string(100000, '[') + "\n", "b.yml: not a FileStorage YAML board description (nested more than 32 deep)"},
        {"%YAML:1.0\n---\na:\n" + std::string(200, ' ') + "b: 1\n", "b.yml: not a FileStorage YAML board description (line 4: nested more than 32 deep)"},
        // A double quote in single quotes once hid this nesting from the count.
        {"%YAML:1.0\n---\nids_a: [ '\"', " + std::string(100000, '[') + std::string(100000, ']') + ", '\"' ]\n",
         "b.yml: not a FileStorage YAML board description (nested more than 32 deep)"},
        // JSON too: 30 MB of brackets took gigabytes before it failed.
        {std::string(1000000, '['), "b.yml: not a ChromaTag board description (nested more than 32 deep)"},
        {"{\"format\": \"chromatag-board\", \"x\": " + std::string(100000, '[') + std::string(100000, ']') + "}",
         "b.yml: not a ChromaTag board description (nested more than 32 deep)"},
    };
    for (const auto& [text, message] : bad) {
        try {
            parse_board(text, "b.yml");
            ADD_FAILURE() << "accepted: " << text.substr(0, 40);
        } catch (const ReadError& e) {
            EXPECT_EQ(std::string(e.what()), message);
        }
    }
}

TEST(Board, BrokenYamlIsAReadErrorWhateverTheParserThrows) {
    std::ifstream in("tests/fuzz/corpus/board/regress-filestorage-length-error.yml", std::ios::binary);
    ASSERT_TRUE(in);
    const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    EXPECT_THROW(parse_board(text, "b.yml"), ReadError);
}
