#pragma once
// The fuzz input as a file, for the readers that take a path: one folder a
// process, made on first use and removed at exit (a crash leaves it in the
// temporary folder, with the input that caused it).
#include <stdlib.h>

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>

namespace fuzz {

class Scratch {
public:
    Scratch() {
        std::string t = (std::filesystem::temp_directory_path() / "chromatag-fuzz-XXXXXX").string();
        if (!::mkdtemp(t.data())) fatal("cannot make a scratch folder");
        path_ = t;
    }
    ~Scratch() {
        std::error_code ec;
        std::filesystem::remove_all(path_, ec);
    }
    Scratch(const Scratch&) = delete;
    Scratch& operator=(const Scratch&) = delete;

    const std::filesystem::path& path() const { return path_; }

    // `name` in the folder, holding exactly these bytes.
    std::filesystem::path write(const std::string& name, const std::uint8_t* data, std::size_t size) const {
        const std::filesystem::path file = path_ / name;
        std::FILE* f = std::fopen(file.c_str(), "wb");
        if (!f || std::fwrite(data, 1, size, f) != size || std::fclose(f) != 0) fatal("cannot write the input file");
        return file;
    }

private:
    // The machine, not the input, failed: stop rather than report a finding.
    [[noreturn]] static void fatal(const char* what) {
        std::perror(what);
        std::_Exit(2);
    }
    std::filesystem::path path_;
};

inline const Scratch& scratch() {
    static const Scratch folder;
    return folder;
}

}  // namespace fuzz
