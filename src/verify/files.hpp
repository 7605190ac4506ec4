#pragma once
// What the verifier's file readers share.
#include <filesystem>
#include <string>

namespace chromatag::verify {

// MD5 of the built-in sRGB profile (what a PNG proof of a non-RGB device embeds), once.
const std::string& srgb_md5();
std::string svg_manifest(const std::string& svg, const std::filesystem::path& path);
// Throws ReadError unless the SVG's markup is of what the generator writes
// (svg_markup.cpp says what and why).
void check_svg_markup(const std::string& svg, const std::filesystem::path& path);
std::string read_all(const std::filesystem::path& path);

}  // namespace chromatag::verify
