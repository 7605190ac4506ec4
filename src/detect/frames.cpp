#include "chromatag/frames.hpp"
#include "common/text.hpp"

#include <algorithm>
#include <stdexcept>
#include <vector>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>

namespace chromatag {
namespace {

bool image_extension(const std::filesystem::path& p) {
    const std::string e = text::lower_extension(p);
    static const char* kImages[] = {".png", ".jpg", ".jpeg", ".bmp", ".tif", ".tiff", ".webp", ".ppm", ".pgm", ".pnm"};
    return std::any_of(std::begin(kImages), std::end(kImages), [&](const char* k) { return e == k; });
}

cv::Mat read_image(const std::filesystem::path& p, bool grey) {
    cv::Mat m = cv::imread(p.string(), grey ? cv::IMREAD_GRAYSCALE : cv::IMREAD_COLOR);
    if (m.empty()) throw std::runtime_error(p.string() + ": not a readable image");
    return m;
}

class ImageSource : public FrameSource {
public:
    ImageSource(std::filesystem::path p, cv::Mat m) : path_(std::move(p)), frame_(std::move(m)) {}
    bool next(cv::Mat& frame, std::string& name) override {
        if (done_) return false;
        done_ = true;
        frame = frame_;
        name = path_.string();
        return true;
    }
    bool is_sequence() const override { return false; }

private:
    std::filesystem::path path_;
    cv::Mat frame_;
    bool done_ = false;
};

class FolderSource : public FrameSource {
public:
    FolderSource(std::vector<std::filesystem::path> files, bool grey) : files_(std::move(files)), grey_(grey) {}
    bool next(cv::Mat& frame, std::string& name) override {
        if (i_ >= files_.size()) return false;
        name = files_[i_].string();
        frame = read_image(files_[i_++], grey_);
        return true;
    }
    bool is_sequence() const override { return true; }

private:
    std::vector<std::filesystem::path> files_;
    bool grey_;
    std::size_t i_ = 0;
};

class VideoSource : public FrameSource {
public:
    VideoSource(cv::VideoCapture v, bool grey) : video_(std::move(v)), grey_(grey) {}
    bool next(cv::Mat& frame, std::string& name) override {
        cv::Mat f;
        if (!video_.read(f) || f.empty()) return false;
        if (grey_ && f.channels() == 3) cv::cvtColor(f, frame, cv::COLOR_BGR2GRAY);
        else frame = f;
        name = "frame " + std::to_string(n_++);
        return true;
    }
    bool is_sequence() const override { return true; }

private:
    cv::VideoCapture video_;
    bool grey_;
    long n_ = 0;
};

}  // namespace

std::unique_ptr<FrameSource> FrameSource::open(const std::filesystem::path& path, bool grey) {
    std::error_code ec;
    if (std::filesystem::is_directory(path, ec)) {
        std::vector<std::filesystem::path> files;
        for (const auto& e : std::filesystem::directory_iterator(path, ec))
            if (e.is_regular_file() && image_extension(e.path())) files.push_back(e.path());
        std::sort(files.begin(), files.end());
        if (files.empty()) throw std::runtime_error(path.string() + ": a folder with no images");
        return std::make_unique<FolderSource>(std::move(files), grey);
    }
    if (!std::filesystem::is_regular_file(path, ec)) throw std::runtime_error(path.string() + ": no such file");
    if (std::filesystem::file_size(path, ec) == 0) throw std::runtime_error(path.string() + ": empty file");
    if (image_extension(path)) return std::make_unique<ImageSource>(path, read_image(path, grey));
    cv::VideoCapture video(path.string());
    if (video.isOpened()) return std::make_unique<VideoSource>(std::move(video), grey);
    // Perhaps an image with an unusual name.
    cv::Mat m = cv::imread(path.string(), grey ? cv::IMREAD_GRAYSCALE : cv::IMREAD_COLOR);
    if (!m.empty()) return std::make_unique<ImageSource>(path, m);
    throw std::runtime_error(path.string() + ": neither an image nor a video that can be read");
}

}  // namespace chromatag
