#pragma once
// Inputs are read whole, and what cannot be read is a ReadError naming the
// file. Files appear whole or not at all: each is written to a temporary
// name in its folder and renamed into place only when every file of the set
// is ready. A run cancelled by a signal leaves neither files nor
// temporaries behind.
#include <atomic>
#include <cstdint>
#include <filesystem>
#include <set>
#include <span>
#include <stdexcept>
#include <string>
#include <string_view>
#include <thread>
#include <vector>

namespace chromatag {

// An input that could not be read: missing, truncated, corrupt, not a
// generator output. The message starts with the file. The reason is for a
// caller that knows the options behind the input (a command line names its
// flags).
class ReadError : public std::runtime_error {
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
// folder, not a <what>" or "<path>: cannot read the <what>".
std::string read_input_text(const std::filesystem::path& path, const std::string& what);

// A file that cannot be written. The reason says which remedy applies, for
// a caller that knows the options behind it (a command line names its flags).
class OutputError : public std::runtime_error {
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
// folder in it, no leading dot (hidden, or a way up the tree), and short
// enough that page numbers and extensions still fit a file name (at most
// kMaxOutputName bytes). Throws std::invalid_argument quoting the name.
inline constexpr std::size_t kMaxOutputName = 200;
void check_output_name(std::string_view name);
// An output folder must be named: an empty path is refused
// (std::invalid_argument) rather than read as the current folder.
void check_output_folder(const std::filesystem::path& dir);

class AtomicFileSet {
public:
    explicit AtomicFileSet(bool force) : force_(force) {}
    ~AtomicFileSet();  // removes whatever was not committed
    AtomicFileSet(const AtomicFileSet&) = delete;
    AtomicFileSet& operator=(const AtomicFileSet&) = delete;

    // Claims a path before anything is rendered for it: throws OutputError
    // when it exists (without force), is claimed twice, however spelt, or
    // is anything but a regular file (a FIFO, a symbolic link, a folder, a
    // device: with force too, since replacing one is never what was meant).
    void reserve(const std::filesystem::path& path);
    // Stages one file (reserving it if need be); throws OutputError when it
    // cannot be written.
    void add(const std::filesystem::path& path, std::span<const std::uint8_t> bytes);
    void add(const std::filesystem::path& path, const std::string& text);
    // Renames every staged file into place, after checking again that no
    // path has become anything but a regular file. If one cannot be placed,
    // then without force the files this call already placed are removed
    // again (they were new; with force they stay), and it throws.
    std::vector<std::filesystem::path> commit();

private:
    struct Staged {
        std::filesystem::path temp, final;
    };
    bool force_;
    std::vector<Staged> staged_;
    std::set<std::filesystem::path> claimed_;  // canonical forms of the final paths
    std::set<std::filesystem::path> written_;  // of those, the ones staged
};

// Cancels the run (async-signal-safe, from a signal handler say): every
// file set being written throws OutputError at its next file and commits
// nothing, and the helper programs the library runs (Ghostscript, for the
// verifier) are stopped, none starting after.
void request_cancel() noexcept;
bool cancel_requested() noexcept;

// What SIGINT and SIGTERM do to a program: made once, in main, before any
// thread starts. A thread of its own takes the signals (every other thread
// blocks them). When it ends the program it stops the helper programs,
// removes the temporary folders and staged files the library made, and
// lets the signal end the program as it would have (the shell sees 128 +
// its number).
class CancelGuard {
public:
    enum class Policy {
        // The first signal cancels the run (request_cancel): the program
        // winds down, every temporary going, and exits with exit_status().
        // A second signal ends it at once.
        unwind,
        // The first signal ends the program at once.
        end_now,
    };
    explicit CancelGuard(Policy policy);  // throws std::logic_error if one exists already
    ~CancelGuard();                       // the signals' actions and mask as they were
    CancelGuard(const CancelGuard&) = delete;
    CancelGuard& operator=(const CancelGuard&) = delete;

    // The signal that came, 0 until one has.
    int signal_number() const noexcept { return signal_.load(); }
    // 128 + that signal: the shell's status for a program it ended.
    int exit_status() const noexcept { return 128 + signal_.load(); }

private:
    void watch();
    Policy policy_;
    std::atomic<int> signal_{0};
    std::atomic<bool> retiring_{false};
    std::thread watcher_;
};

// Creates `dir` (and its parents) or throws OutputError saying why not.
void ensure_directory(const std::filesystem::path& dir);

}  // namespace chromatag
