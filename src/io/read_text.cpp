// An input file's whole text, or a ReadError saying why not.
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "chromatag/io.hpp"

namespace chromatag {

std::string read_input_text(const std::filesystem::path& path, const std::string& what) {
    std::error_code ec;
    if (!std::filesystem::exists(path, ec)) throw ReadError(path.string() + ": no such file");
    if (std::filesystem::is_directory(path, ec)) throw ReadError(path.string() + ": is a folder, not a " + what);
    std::ifstream in(path, std::ios::binary);
    std::ostringstream text;
    if (in) text << in.rdbuf();
    if (!in || in.bad()) throw ReadError(path.string() + ": cannot read the " + what);
    return text.str();
}

}  // namespace chromatag
