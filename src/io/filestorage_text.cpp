#include "io/filestorage_text.hpp"

#include <algorithm>
#include <cstddef>
#include <string_view>

#include <opencv2/core.hpp>

#include "chromatag/io.hpp"

namespace chromatag::io {
namespace {

std::string too_deep() { return "nested more than " + std::to_string(kMaxFileStorageDepth) + " deep"; }

// A FileStorage key (a letter or '_', then letters, digits, '_' or '-'),
// its colon, and then the end of the line or a space.
bool key_line(std::string_view rest) {
    const auto letter = [](char c) { return (c >= 'A' && c <= 'Z') || (c >= 'a' && c <= 'z') || c == '_'; };
    if (rest.empty() || !letter(rest[0])) return false;
    std::size_t i = 1;
    while (i < rest.size() && (letter(rest[i]) || (rest[i] >= '0' && rest[i] <= '9') || rest[i] == '-')) ++i;
    return i < rest.size() && rest[i] == ':' && (i + 1 == rest.size() || rest[i + 1] == ' ');
}

// YAML lines: the header, indentation, document markers, dashes, quotes,
// and the nesting of flow collections ([ ] and { }), which runs on across
// lines.
std::string yaml_problem(std::string_view text) {
    std::size_t line_no = 0;
    int depth = 0;
    bool value_below = false;  // the last key line at depth 0 had its value on the lines below
    for (std::size_t start = 0; start < text.size();) {
        std::size_t end = text.find('\n', start);
        if (end == std::string_view::npos) end = text.size();
        std::string_view line = text.substr(start, end - start);
        start = end + 1;
        ++line_no;
        if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
        const std::string at = "line " + std::to_string(line_no) + ": ";
        for (const char c : line)
            if (static_cast<unsigned char>(c) < 0x20 && c != '\t') return at + "a control character";
        while (!line.empty() && line.back() == ' ') line.remove_suffix(1);
        if (line_no == 1) {
            if (line != "%YAML:1.0" && line != "%YAML 1.0") return at + "not the header %YAML:1.0";
            continue;
        }
        const std::size_t indent = line.find_first_not_of(' ');
        if (indent == std::string_view::npos) continue;
        // A level is at least one column; FileStorage indents by 3.
        if (indent > static_cast<std::size_t>(3 * kMaxFileStorageDepth)) return at + too_deep();
        const std::string_view rest = line.substr(indent);
        if (rest[0] == '#') continue;
        // One document: its start marker on the line after the header, and
        // no end marker (FileStorage writes none).
        if (indent == 0 && (rest.rfind("---", 0) == 0 || rest.rfind("...", 0) == 0)) {
            if (rest.size() > 3) return at + "text after a document marker";
            if (rest[0] == '.' || line_no != 2) return at + "a second document or an end marker";
            continue;
        }
        // The files read here are maps with flow lists ([ ... ]): a block
        // sequence item ("- x") has no place in them, and most of the texts
        // the parser loops on are made of such items.
        if (rest[0] == '-' && (rest.size() == 1 || rest[1] == ' ')) return at + "a block sequence item (\"- \"), which these files have none of";
        // Outside a flow list, every line is a key and its colon, then a
        // space and the value or nothing (the value on the lines below):
        // FileStorage writes nothing else there, and the parser loops on
        // some texts that break this (a bare word after a scalar such as
        // "L:0", or a second "%YAML:1.0" indented).
        // A flow collection may open on the line below its key, as
        // hand-written YAML has it ("standalone_tags:" then "  [").
        const bool opens_value = value_below && (rest[0] == '[' || rest[0] == '{');
        if (depth == 0 && !opens_value && !key_line(rest)) return at + "not a \"key: value\" line";
        if (depth == 0) value_below = !opens_value && rest.back() == ':';
        // Outside strings, a dash that starts a token starts a number, and
        // FileStorage writes a string on one line: the parser loops on
        // dashes in most other places, and on a quote left open. Its
        // recursion is bounded by the depth. Strings are read as the parser
        // reads them: opened by a quote that starts a token, '...' with ''
        // for a quote, "..." with backslash escapes. No bracket may stand in
        // one, so that a quote read otherwise than the parser reads it can
        // never hide nesting from the count.
        char quoted = 0;
        for (std::size_t i = 0; i < rest.size(); ++i) {
            const char c = rest[i];
            const bool token_start = i == 0 || std::string_view(" \t[{,:").find(rest[i - 1]) != std::string_view::npos;
            if (quoted && (c == '[' || c == '{' || c == ']' || c == '}')) {
                return at + "a bracket or brace in a quoted string";
            } else if (quoted == '"') {
                if (c == '\\') ++i;
                else if (c == '"') quoted = 0;
            } else if (quoted == '\'') {
                if (c == '\'' && i + 1 < rest.size() && rest[i + 1] == '\'') ++i;
                else if (c == '\'') quoted = 0;
            } else if ((c == '"' || c == '\'') && token_start) {
                quoted = c;
            } else if (c == '[' || c == '{') {
                if (++depth > kMaxFileStorageDepth) return too_deep();
            } else if (c == ']' || c == '}') {
                depth = std::max(0, depth - 1);
            } else if (c == '-' && (i == 0 || std::string_view(" [,:").find(rest[i - 1]) != std::string_view::npos)) {
                const auto digit = [&](std::size_t k) { return k < rest.size() && rest[k] >= '0' && rest[k] <= '9'; };
                if (!digit(i + 1) && !(i + 1 < rest.size() && rest[i + 1] == '.' && digit(i + 2))) return at + "a dash that starts no number";
            }
        }
        if (quoted) return at + "a quoted string not closed on its line";
    }
    return {};
}

}  // namespace

std::string filestorage_text_problem(const std::string& text) {
    if (text.rfind("%YAML", 0) != 0) return "no %YAML header";
    return yaml_problem(text);
}

void open_filestorage_yaml(cv::FileStorage& fs, const std::string& text, const std::string& where, const std::string& what,
                           const std::string& format) {
    const std::string not_a = where + ": not a " + what + " (" + format;
    if (const std::string problem = filestorage_text_problem(text); !problem.empty()) throw ReadError(not_a + ": " + problem + ")");
    try {
        if (!fs.open(text, cv::FileStorage::READ | cv::FileStorage::MEMORY | cv::FileStorage::FORMAT_YAML) || !fs.root().isMap())
            throw ReadError(not_a + ")");
    } catch (const cv::Exception& e) {
        throw ReadError(not_a + ": " + e.err + ")");
    } catch (const ReadError&) {
        throw;
    } catch (const std::exception& e) {  // OpenCV's parser lets std::length_error out on some broken text
        throw ReadError(not_a + ": " + e.what() + ")");
    }
}

}  // namespace chromatag::io
