#include "io/data_dir.hpp"

#include <dlfcn.h>

#include <cstdlib>
#include <stdexcept>
#include <system_error>

// Set by CMake: the data folders of the source tree, and the path from the
// install's library and program folders to its data.
#ifndef CHROMATAG_SOURCE_DATA_DIR
#define CHROMATAG_SOURCE_DATA_DIR "."
#endif
#ifndef CHROMATAG_LIB_TO_DATA
#define CHROMATAG_LIB_TO_DATA "../share/chromatag"
#endif
#ifndef CHROMATAG_BIN_TO_DATA
#define CHROMATAG_BIN_TO_DATA "../share/chromatag"
#endif

namespace fs = std::filesystem;

namespace chromatag {
namespace {

// The installed data folder next to the binary that holds this code: the
// shared library, or the program when it is linked statically.
fs::path installed_data() {
    Dl_info info{};
    std::error_code ec;
    if (dladdr(reinterpret_cast<void*>(&data_dir), &info) == 0 || !info.dli_fname) return {};
    fs::path self = fs::canonical("/proc/self/exe", ec);
    if (ec) return {};
    fs::path holder = fs::canonical(info.dli_fname, ec);
    const bool in_program = ec || holder == self;  // a relative dli_fname is the program's argv[0]
    if (in_program) holder = self;
    return (holder.parent_path() / (in_program ? CHROMATAG_BIN_TO_DATA : CHROMATAG_LIB_TO_DATA)).lexically_normal();
}

// A folder from the environment as messages should name it: absolute, without
// "..", symbolic links resolved where they exist.
fs::path real(const char* env) {
    std::error_code ec;
    fs::path p = fs::weakly_canonical(env, ec);
    return ec ? fs::path(env) : p;
}

std::string upper(std::string_view s) {
    std::string out(s);
    for (char& c : out) c = static_cast<char>(c >= 'a' && c <= 'z' ? c - 'a' + 'A' : c);
    return out;
}

}  // namespace

DataDir data_dir(std::string_view kind) {
    if (kind != "families" && kind != "profiles") throw std::invalid_argument("unknown kind of data '" + std::string(kind) + "'");
    DataDir d;
    const std::string own = "CHROMATAG_" + upper(kind);
    if (const char* env = std::getenv(own.c_str()); env && *env) {
        d.dir = real(env);
        d.searched.push_back("$" + own + " (" + d.dir.string() + ")");
        return d;
    }
    std::vector<std::pair<std::string, fs::path>> places;
    if (const char* env = std::getenv("CHROMATAG_DATA"); env && *env) places.push_back({"$CHROMATAG_DATA", real(env) / kind});
    if (fs::path p = installed_data(); !p.empty()) places.push_back({"", p / kind});
    places.push_back({"", fs::path(CHROMATAG_SOURCE_DATA_DIR) / kind});
    for (const auto& [label, dir] : places) {
        d.searched.push_back(label.empty() ? dir.string() : label + "/" + std::string(kind) + " (" + dir.string() + ")");
        std::error_code ec;
        d.dir = dir;
        if (fs::is_directory(dir, ec)) return d;
    }
    return d;
}

std::string describe_search(const DataDir& d) {
    std::string s = "searched ";
    for (std::size_t i = 0; i < d.searched.size(); ++i) s += (i ? ", " : "") + d.searched[i];
    return s + "; CHROMATAG_DATA names another folder";
}

}  // namespace chromatag
