#pragma once
// Where frames come from: one image, a folder of images (in name order), or
// a video file.
#include <filesystem>
#include <memory>
#include <string>

#include <opencv2/core.hpp>

#include "chromatag/export.hpp"

namespace chromatag {

class CHROMATAG_EXPORT FrameSource {
public:
    // Throws std::runtime_error naming the path when it is none of these.
    static std::unique_ptr<FrameSource> open(const std::filesystem::path& path, bool grey = false);
    virtual ~FrameSource() = default;
    // The next frame, or false at the end. `name` says which (file, or frame number).
    // Throws std::runtime_error naming a frame that cannot be read.
    virtual bool next(cv::Mat& frame, std::string& name) = 0;
    virtual bool is_sequence() const = 0;  // a folder or a video, not one image
};

}  // namespace chromatag
