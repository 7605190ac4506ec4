#pragma once
// What the verifier's file readers share.
#include <png.h>

#include <filesystem>
#include <string>

namespace chromatag::verify {

// libpng prints its errors unless told otherwise; ours report them instead.
[[noreturn]] inline void quiet_png_error(png_structp png, png_const_charp) { png_longjmp(png, 1); }
inline void quiet_png_warning(png_structp, png_const_charp) {}

std::string png_manifest(const std::filesystem::path& path);
// MD5 of the built-in sRGB profile (what PNG and SVG proofs embed), once.
const std::string& srgb_md5();
std::string svg_manifest(const std::string& svg, const std::filesystem::path& path);
std::string read_all(const std::filesystem::path& path);

}  // namespace chromatag::verify
