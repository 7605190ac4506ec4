#include "io/temp_folder.hpp"

#include <stdlib.h>

#include "io/tracking.hpp"

namespace chromatag::io {

bool TempFolder::create(const std::string& prefix) {
    std::string name = (std::filesystem::temp_directory_path() / (prefix + "-XXXXXX")).string();
    if (!::mkdtemp(name.data())) return false;
    path_ = name;
    track_temporary(path_);
    return true;
}

TempFolder::~TempFolder() {
    if (path_.empty()) return;
    std::error_code ec;
    std::filesystem::remove_all(path_, ec);
    forget_temporary(path_);
}

}  // namespace chromatag::io
