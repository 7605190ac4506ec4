#pragma once
// What stands at an input's path when it is not a file that can be read
// whole: a FIFO blocks the reader for ever and a device (/dev/zero) never
// ends, so an input is refused as one before anything opens it.
#include <filesystem>
#include <string>

namespace chromatag::io {

// "a FIFO", "a socket" or "a device" when that is what `path` names (a
// symbolic link followed); empty otherwise: a regular file, a folder,
// nothing at all (the caller says which of those it takes).
std::string special_file(const std::filesystem::path& path);

}  // namespace chromatag::io
