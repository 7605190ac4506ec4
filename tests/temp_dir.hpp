#pragma once
#include <cstdlib>
#include <filesystem>
#include <string>

// A fresh folder, removed with everything in it when the test ends.
class TempDir {
public:
    TempDir() {
        std::string t = (std::filesystem::temp_directory_path() / "chromatag-test-XXXXXX").string();
        path_ = ::mkdtemp(t.data());
    }
    ~TempDir() {
        std::error_code ec;
        std::filesystem::remove_all(path_, ec);
    }
    const std::filesystem::path& path() const { return path_; }
    std::filesystem::path operator/(const std::string& name) const { return path_ / name; }

private:
    std::filesystem::path path_;
};
