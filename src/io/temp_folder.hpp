#pragma once
// A folder of its own under the system's temporary folder ($TMPDIR), for
// what a helper program writes, or in an output folder, for the files a set
// stages there (AtomicFileSet). Removed with everything in it when this
// goes, or by CancelGuard if it ends the program first; and, should the run
// die without either (SIGKILL, a crash), by the next run that makes one.
#include <cstddef>
#include <filesystem>
#include <string>

namespace chromatag::io {

// The lock file in each folder: held (flock) by the run that made it for as
// long as the folder lives. The kernel lets go of it when the run dies, so
// a folder whose lock can be taken is a dead run's, whatever pids the
// system has handed out since.
inline constexpr const char* kTempLockName = "chromatag.lock";

class TempFolder {
public:
    TempFolder() = default;  // none until create()
    ~TempFolder();
    TempFolder(const TempFolder&) = delete;
    TempFolder& operator=(const TempFolder&) = delete;

    // Makes PARENT/PREFIX-XXXXXX, locked; false if it cannot (errno says
    // why). The first call for a prefix and parent in a process first
    // removes that prefix's stale folders there.
    bool create(const std::string& prefix, const std::filesystem::path& parent = std::filesystem::temp_directory_path());
    const std::filesystem::path& path() const { return path_; }
    std::filesystem::path operator/(const std::string& name) const { return path_ / name; }

private:
    std::filesystem::path path_;
    int lock_ = -1;
};

// Removes the folders PREFIX-XXXXXX directly under `parent` that a dead run
// left: a folder of this user's (not a link) holding a regular lock file
// no one holds. A folder without its lock file is left alone: it is not
// the toolkit's, or one being made. Returns how many were removed.
std::size_t remove_stale_temp_folders(const std::filesystem::path& parent, const std::string& prefix);

}  // namespace chromatag::io
