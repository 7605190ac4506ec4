#pragma once
// The manifest a PNG written by render_png carries, read from the file's
// header through the PNG reader's libpng path, without its pixels: what
// the tests check a written PNG against. Not part of the public API.
#include <filesystem>
#include <string>
#include <vector>

#include "chromatag/tag.hpp"

namespace chromatag::verify {

// The manifest's JSON text. Throws ReadError.
std::string png_manifest(const std::filesystem::path& path);

// The parts of the manifest a test compares.
struct PageManifest {
    std::string family;
    double tag_size_mm = 0;
    std::vector<TagSpec> tags;
};
// Throws ReadError.
PageManifest read_png_manifest(const std::filesystem::path& png);

}  // namespace chromatag::verify
