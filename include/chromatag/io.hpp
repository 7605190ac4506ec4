#pragma once
// Inputs are read whole, and what cannot be read is a ReadError naming the
// file; what cannot be written is an OutputError. (How files are written,
// whole or not at all, is the tools' support: tool_support.hpp.)
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <stdexcept>
#include <string>
#include <string_view>

#include "chromatag/export.hpp"

namespace chromatag {

// An input that could not be read: missing, truncated, corrupt, not a
// generator output. The message starts with the file. The reason is for a
// caller that knows the options behind the input (a command line names its
// flags).
class CHROMATAG_EXPORT ReadError : public std::runtime_error {
public:
    enum class Reason {
        other,
        not_a_run,  // a file's manifest where a run's was asked for (read_run_manifest)
    };
    explicit ReadError(const std::string& what, Reason reason = Reason::other)
        : std::runtime_error(what), reason_(reason) {}
    Reason reason() const noexcept { return reason_; }

private:
    Reason reason_;
};

// The whole text of an input file (`what` names it in messages: "board
// description"). Throws ReadError "<path>: no such file", "<path>: is a
// folder, not a <what>", "<path>: is a FIFO, not a regular file" (or a
// device, a socket: never opened), "<path>: N bytes, too large for a
// <what>" past kMaxInputTextBytes, or "<path>: cannot read the <what>".
// 16 MB: a board of 100x100 tags takes about 3 MB; camera and tag size
// files a few KB.
inline constexpr std::uintmax_t kMaxInputTextBytes = 16u << 20;
CHROMATAG_EXPORT std::string read_input_text(const std::filesystem::path& path, const std::string& what);

// A file that cannot be written. The reason says which remedy applies, for
// a caller that knows the options behind it (a command line names its flags).
class CHROMATAG_EXPORT OutputError : public std::runtime_error {
public:
    enum class Reason {
        other,
        exists,       // the file is there already and the set may not replace it
        not_regular,  // something other than a regular file is there (a FIFO, a link, a folder): never replaced
    };
    explicit OutputError(const std::string& what, Reason reason = Reason::other)
        : std::runtime_error(what), reason_(reason) {}
    Reason reason() const noexcept { return reason_; }

private:
    Reason reason_;
};

// A base name for output files must be a plain file name: not empty, no
// folder in it, no leading dot (hidden, or a way up the tree), no control
// character (a newline, an escape), and short
// enough that page numbers and extensions still fit a file name (at most
// kMaxOutputName bytes). Throws std::invalid_argument quoting the name.
inline constexpr std::size_t kMaxOutputName = 200;
CHROMATAG_EXPORT void check_output_name(std::string_view name);
// An output folder must be named: an empty path is refused
// (std::invalid_argument) rather than read as the current folder.
CHROMATAG_EXPORT void check_output_folder(const std::filesystem::path& dir);

}  // namespace chromatag
