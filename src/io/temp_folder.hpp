#pragma once
// A folder of its own under the system's temporary folder ($TMPDIR), for
// what a helper program writes. Removed with everything in it when this
// goes, or by CancelGuard if it ends the program first.
#include <filesystem>
#include <string>

namespace chromatag::io {

class TempFolder {
public:
    TempFolder() = default;  // none until create()
    ~TempFolder();
    TempFolder(const TempFolder&) = delete;
    TempFolder& operator=(const TempFolder&) = delete;

    // Makes PREFIX-XXXXXX; false if it cannot.
    bool create(const std::string& prefix);
    const std::filesystem::path& path() const { return path_; }
    std::filesystem::path operator/(const std::string& name) const { return path_ / name; }

private:
    std::filesystem::path path_;
};

}  // namespace chromatag::io
