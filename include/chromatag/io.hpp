#pragma once
// Files appear whole or not at all: each is written to a temporary name in
// its folder and renamed into place only when every file of the set is ready.
#include <cstdint>
#include <filesystem>
#include <set>
#include <span>
#include <string>
#include <vector>

namespace chromatag {

class OutputError : public std::runtime_error {
public:
    using std::runtime_error::runtime_error;
};

class AtomicFileSet {
public:
    explicit AtomicFileSet(bool force) : force_(force) {}
    ~AtomicFileSet();  // removes whatever was not committed
    AtomicFileSet(const AtomicFileSet&) = delete;
    AtomicFileSet& operator=(const AtomicFileSet&) = delete;

    // Claims a path before anything is rendered for it: throws OutputError
    // when it exists (without force) or is claimed twice, however spelt.
    void reserve(const std::filesystem::path& path);
    // Stages one file (reserving it if need be); throws OutputError when it
    // cannot be written.
    void add(const std::filesystem::path& path, std::span<const std::uint8_t> bytes);
    void add(const std::filesystem::path& path, const std::string& text);
    // Renames every staged file into place. If one cannot be, the files this
    // call already placed are removed again (without force they were new),
    // and it throws.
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

// Asks every file set being written to stop (from a signal handler, say):
// the next file staged throws OutputError and nothing is committed.
void request_cancel() noexcept;
bool cancel_requested() noexcept;

// Creates `dir` (and its parents) or throws OutputError saying why not.
void ensure_directory(const std::filesystem::path& dir);

}  // namespace chromatag
