#pragma once
// Where frames come from: one image, a folder of images (in name order), or
// a video file.
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "chromatag/export.hpp"

namespace chromatag {

// The most pixels an image read as a frame may have (its header is read
// first): 100 million, a 12000x8000 frame and more.
inline constexpr double kMaxFramePixels = 1e8;

class CHROMATAG_EXPORT FrameSource {
public:
    // Throws std::runtime_error naming the path when it is none of these, is
    // not a regular file (a FIFO, a device), is an image of more than
    // kMaxFramePixels or a playlist naming anything but regular files.
    static std::unique_ptr<FrameSource> open(const std::filesystem::path& path, bool grey = false);
    // The images a folder is read as, in name order (its regular files named as images).
    static std::vector<std::filesystem::path> folder_images(const std::filesystem::path& dir);
    virtual ~FrameSource() = default;
    // The next frame, or false at the end. `name` says which (file, or frame number).
    // Throws std::runtime_error naming a frame that cannot be read.
    virtual bool next(cv::Mat& frame, std::string& name) = 0;
    virtual bool is_sequence() const = 0;  // a folder or a video, not one image
};

}  // namespace chromatag
