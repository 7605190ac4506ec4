#pragma once
// The scenes the detection benchmarks paste tags into, or look at without
// tags: the photographs Debian's opencv-doc ships, cropped to a frame size.
#include <algorithm>
#include <filesystem>
#include <string>
#include <system_error>
#include <vector>

#include <opencv2/imgproc.hpp>

namespace chromatag::bench {

inline const char* kPhotoFolder = "/usr/share/doc/opencv-doc/examples/data";

// The folder's *.jpg, in name order (none if it cannot be read).
inline std::vector<std::filesystem::path> photographs(const std::string& folder) {
    std::vector<std::filesystem::path> photos;
    std::error_code ec;
    for (const auto& e : std::filesystem::directory_iterator(folder, ec))
        if (e.path().extension() == ".jpg") photos.push_back(e.path());
    std::sort(photos.begin(), photos.end());
    return photos;
}

// `photo` scaled to cover `size` and cropped to it about its centre.
inline cv::Mat cover(const cv::Mat& photo, cv::Size size) {
    const double s = std::max(static_cast<double>(size.width) / photo.cols, static_cast<double>(size.height) / photo.rows);
    cv::Mat scaled;
    cv::resize(photo, scaled, cv::Size(), s, s, s < 1 ? cv::INTER_AREA : cv::INTER_CUBIC);
    const cv::Rect crop((scaled.cols - size.width) / 2, (scaled.rows - size.height) / 2, size.width, size.height);
    return scaled(crop).clone();
}

}  // namespace chromatag::bench
