#pragma once
// What the verifier's file readers share.
#include <filesystem>
#include <string>

namespace chromatag::verify {

std::string png_manifest(const std::filesystem::path& path);
std::string svg_manifest(const std::string& svg, const std::filesystem::path& path);
std::string read_all(const std::filesystem::path& path);

}  // namespace chromatag::verify
