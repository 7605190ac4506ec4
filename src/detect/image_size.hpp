#pragma once
// An image's size from its header alone, so that a small file that decodes
// to billions of pixels is refused before it is decoded (OpenCV 4.6's
// imread has no header-only mode).
#include <filesystem>
#include <optional>

#include <opencv2/core/types.hpp>

namespace chromatag::detect {

// The width and height a PNG, JPEG, BMP, WebP, TIFF or PNM (PBM, PGM, PPM)
// header states; nullopt for any other file or a header cut short (the
// decoder says what is wrong with it).
std::optional<cv::Size_<long long>> header_image_size(const std::filesystem::path& path);

}  // namespace chromatag::detect
