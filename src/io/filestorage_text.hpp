#pragma once
// A check of FileStorage YAML text (board descriptions, camera files) before
// OpenCV's reader sees it. OpenCV 4.6's parsers recurse once a nesting level
// without a limit, so a crafted file overflows the stack and kills the
// process (opencv/opencv#29939), and its YAML parser loops for ever on a
// document marker run into text followed by a bad sequence item (the board
// fuzz target found `----Q.0` then `-Q--`), on indented runs of dashes, on
// a quote left open, on a bare word after a scalar and on an indented second
// header (the camera target). None of it can be caught. (Its XML
// parser dereferences null on `<?xml version=`: the toolkit reads no XML.)
#include <string>

#include <opencv2/core/persistence.hpp>

namespace chromatag::io {

// The deepest nesting a FileStorage file of this toolkit's needs (a board
// description or a camera file has 2) and then some.
inline constexpr int kMaxFileStorageDepth = 32;

// Empty when `text` is FileStorage YAML of a shape the parser takes safely:
// the header line `%YAML:1.0`; no control character but tab; brackets and
// braces (outside quoted strings) and indentation nested at most
// kMaxFileStorageDepth deep; a quoted string closed on its line; a document
// marker only on a line of its own; no block sequence item ("- ", the files
// read here are maps with flow lists); outside a flow list, every line a key,
// its colon and a space or the end (or a flow collection opening below a key
// with no value on its line); and a dash starting a token only in a number. Otherwise what is wrong, for a ReadError.
std::string filestorage_text_problem(const std::string& text);

// `text` checked (filestorage_text_problem) and opened into `fs` by OpenCV's
// YAML reader, its root a map. Throws ReadError "<where>: not a <what>
// (<format>: why)", whatever the reader throws made one.
void open_filestorage_yaml(cv::FileStorage& fs, const std::string& text, const std::string& where, const std::string& what,
                           const std::string& format);

}  // namespace chromatag::io
