#pragma once
// Files appear whole or not at all: each is written to a temporary name in
// its folder and renamed into place only when every file of the set is ready.
#include <cstdint>
#include <filesystem>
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

    // Stages one file; throws OutputError when it exists (without force) or
    // cannot be written.
    void add(const std::filesystem::path& path, std::span<const std::uint8_t> bytes);
    void add(const std::filesystem::path& path, const std::string& text);
    // Renames every staged file into place.
    std::vector<std::filesystem::path> commit();

private:
    struct Staged {
        std::filesystem::path temp, final;
    };
    bool force_;
    std::vector<Staged> staged_;
};

// Asks every file set being written to stop (from a signal handler, say):
// the next file staged throws OutputError and nothing is committed.
void request_cancel() noexcept;
bool cancel_requested() noexcept;

// Creates `dir` (and its parents) or throws OutputError saying why not.
void ensure_directory(const std::filesystem::path& dir);

}  // namespace chromatag
