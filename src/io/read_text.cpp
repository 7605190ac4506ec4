// An input file's whole text, or a ReadError saying why not.
#include <sys/stat.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "chromatag/io.hpp"
#include "io/input_file.hpp"

namespace chromatag {

namespace io {

std::string special_file(const std::filesystem::path& path) {
    struct stat st {};
    if (::stat(path.c_str(), &st) != 0 || S_ISREG(st.st_mode) || S_ISDIR(st.st_mode)) return {};
    if (S_ISFIFO(st.st_mode)) return "a FIFO";
    if (S_ISSOCK(st.st_mode)) return "a socket";
    return "a device";
}

}  // namespace io

std::string read_input_text(const std::filesystem::path& path, const std::string& what) {
    std::error_code ec;
    if (const std::string kind = io::special_file(path); !kind.empty())
        throw ReadError(path.string() + ": is " + kind + ", not a regular file");
    if (!std::filesystem::exists(path, ec)) throw ReadError(path.string() + ": no such file");
    if (std::filesystem::is_directory(path, ec)) throw ReadError(path.string() + ": is a folder, not a " + what);
    if (const std::uintmax_t size = std::filesystem::file_size(path, ec); !ec && size > kMaxInputTextBytes)
        throw ReadError(path.string() + ": " + std::to_string(size) + " bytes, too large for a " + what + " (at most " +
                        std::to_string(kMaxInputTextBytes >> 20) + " MB)");
    std::ifstream in(path, std::ios::binary);
    std::ostringstream text;
    if (in) text << in.rdbuf();
    if (!in || in.bad()) throw ReadError(path.string() + ": cannot read the " + what);
    // The size is looked at again: the file may have grown since.
    if (text.tellp() > static_cast<std::streamoff>(kMaxInputTextBytes))
        throw ReadError(path.string() + ": too large for a " + what);
    return text.str();
}

}  // namespace chromatag
