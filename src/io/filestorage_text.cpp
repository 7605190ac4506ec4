#include "io/filestorage_text.hpp"

#include <algorithm>
#include <cstddef>
#include <string_view>

namespace chromatag::io {
namespace {

std::string too_deep() { return "nested more than " + std::to_string(kMaxFileStorageDepth) + " deep"; }

// Brackets and braces (YAML flow collections) outside double-quoted strings.
std::string bracket_problem(std::string_view text) {
    int depth = 0;
    bool quoted = false;
    for (std::size_t i = 0; i < text.size(); ++i) {
        const char c = text[i];
        if (quoted) {
            if (c == '\\') ++i;
            else if (c == '"') quoted = false;
        } else if (c == '"') {
            quoted = true;
        } else if (c == '[' || c == '{') {
            if (++depth > kMaxFileStorageDepth) return too_deep();
        } else if (c == ']' || c == '}') {
            depth = std::max(0, depth - 1);
        }
    }
    return {};
}

// YAML lines: indentation, document markers, top-level sequence items.
std::string yaml_problem(std::string_view text) {
    std::size_t line_no = 0;
    for (std::size_t start = 0; start < text.size();) {
        std::size_t end = text.find('\n', start);
        if (end == std::string_view::npos) end = text.size();
        std::string_view line = text.substr(start, end - start);
        start = end + 1;
        ++line_no;
        if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
        const std::size_t indent = line.find_first_not_of(' ');
        if (indent == std::string_view::npos) continue;
        // A level is at least one column; FileStorage indents by 3.
        if (indent > static_cast<std::size_t>(3 * kMaxFileStorageDepth)) return "line " + std::to_string(line_no) + ": " + too_deep();
        if (indent > 0 || line[0] == '#' || line[0] == '%') continue;
        if (line.rfind("---", 0) == 0 || line.rfind("...", 0) == 0) {
            if (line.find_first_not_of(' ', 3) != std::string_view::npos)
                return "line " + std::to_string(line_no) + ": text after a document marker";
        } else if (line[0] == '-') {
            return "line " + std::to_string(line_no) + ": a sequence item at the top level";
        }
    }
    return {};
}

}  // namespace

std::string filestorage_text_problem(const std::string& text) {
    if (text.rfind("%YAML", 0) != 0) return "no %YAML header";
    if (std::string p = bracket_problem(text); !p.empty()) return p;
    return yaml_problem(text);
}

}  // namespace chromatag::io
