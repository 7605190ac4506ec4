#pragma once
// The plumbing of the toolkit's own programs and writers: file sets that
// appear whole or not at all, cancellation by a signal, output folders.
// Not a stable API: it may change in any release, a patch release too. It
// is exported for chromatag-gen, -verify and -calibrate, which link the
// shared library as any user does.
//
// Files appear whole or not at all: each is written into a hidden staging
// folder in its folder (.chromatag-staging-XXXXXX, one a set and folder)
// and renamed into place only when every file of the set is ready. A run
// cancelled by a signal leaves neither files nor temporaries behind; one
// killed outright (SIGKILL) leaves its staging folder, which the next set
// staging in that folder removes (its lock, held while the run lived, is
// free: io/temp_folder.hpp).
#include <atomic>
#include <cstdint>
#include <filesystem>
#include <map>
#include <memory>
#include <set>
#include <span>
#include <string>
#include <thread>
#include <vector>

#include "chromatag/export.hpp"
#include "chromatag/io.hpp"

namespace chromatag {
namespace io {
class TempFolder;
}

class CHROMATAG_EXPORT AtomicFileSet {
public:
    explicit AtomicFileSet(bool force);
    ~AtomicFileSet();  // removes whatever was not committed
    AtomicFileSet(const AtomicFileSet&) = delete;
    AtomicFileSet& operator=(const AtomicFileSet&) = delete;

    // Claims a path before anything is rendered for it: throws OutputError
    // when it exists (without force), is claimed twice, however spelt, or
    // is anything but a regular file (a FIFO, a symbolic link, a folder, a
    // device: with force too, since replacing one is never what was meant).
    void reserve(const std::filesystem::path& path);
    // A file the run reads: reserve() and add() refuse to write over it,
    // with force too, whatever path names it (a link, another spelling:
    // std::filesystem::equivalent).
    void protect(const std::filesystem::path& input) { inputs_.push_back(input); }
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
    void check_not_input(const std::filesystem::path& path) const;
    bool force_;
    std::vector<Staged> staged_;
    std::vector<std::filesystem::path> inputs_;
    std::map<std::filesystem::path, std::unique_ptr<io::TempFolder>> staging_folders_;  // by the folder they are in
    std::set<std::filesystem::path> claimed_;  // canonical forms of the final paths
    std::set<std::filesystem::path> written_;  // of those, the ones staged
};

// Cancels the run (async-signal-safe, from a signal handler say): every
// file set being written throws OutputError at its next file and commits
// nothing, and the helper programs the library runs (Ghostscript, for the
// verifier) are stopped, none starting after.
CHROMATAG_EXPORT void request_cancel() noexcept;
CHROMATAG_EXPORT bool cancel_requested() noexcept;

// What SIGINT, SIGTERM, SIGHUP and SIGQUIT do to a program: made once, in
// main, before any thread starts. A thread of its own takes the signals (every other thread
// blocks them). When it ends the program it stops the helper programs,
// removes the temporary folders and staged files the library made, and
// lets the signal end the program as it would have (the shell sees 128 +
// its number).
class CHROMATAG_EXPORT CancelGuard {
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
CHROMATAG_EXPORT void ensure_directory(const std::filesystem::path& dir);

}  // namespace chromatag
