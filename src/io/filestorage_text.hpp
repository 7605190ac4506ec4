#pragma once
// A check of text meant for OpenCV's FileStorage reader (board descriptions,
// camera files) before the reader sees it. OpenCV 4.6's parsers recurse once
// a nesting level without a limit, so a crafted file overflows the stack and
// kills the process (opencv/opencv#29939), and its YAML parser loops for
// ever on a document marker run into text followed by a bad sequence item
// (the board fuzz target found `----Q.0` then `-Q--`). Neither can be caught.
#include <string>

namespace chromatag::io {

// The deepest nesting a FileStorage file of this toolkit's needs (a board
// description or a camera file has 2) and then some.
inline constexpr int kMaxFileStorageDepth = 32;

// Empty when `text` has a shape the parser takes safely: brackets and
// braces (outside quoted strings), XML elements and YAML indentation nested
// at most kMaxFileStorageDepth deep; in YAML, a document marker only on a
// line of its own, and no sequence item at the top level (the files read
// here are maps). Otherwise what is wrong, for the caller's ReadError.
std::string filestorage_text_problem(const std::string& text);

}  // namespace chromatag::io
