#include "chromatag/frames.hpp"
#include "common/text.hpp"
#include "detect/image_size.hpp"
#include "io/input_file.hpp"

#include <algorithm>
#include <fstream>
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

// Refused by its header before it is decoded: a few MB of PNG may hold
// billions of pixels.
void check_image_size(const std::filesystem::path& p) {
    const auto size = detect::header_image_size(p);
    if (size && static_cast<double>(size->width) * static_cast<double>(size->height) > kMaxFramePixels)
        throw std::runtime_error(p.string() + ": an image of " + std::to_string(size->width) + "x" + std::to_string(size->height) +
                                 " pixels, more than the " + text::format("%g", kMaxFramePixels / 1e6) +
                                 " million a frame may have");
}

cv::Mat imread_checked(const std::filesystem::path& p, bool grey) {
    check_image_size(p);
    try {
        return cv::imread(p.string(), grey ? cv::IMREAD_GRAYSCALE : cv::IMREAD_COLOR);
    } catch (const cv::Exception& e) {  // its own size limit, for a format whose header is not read above
        throw std::runtime_error(p.string() + ": not a readable image (" + e.err + ")");
    }
}

cv::Mat read_image(const std::filesystem::path& p, bool grey) {
    if (const std::string kind = io::special_file(p); !kind.empty())
        throw std::runtime_error(p.string() + ": is " + kind + ", not a regular file");
    cv::Mat m = imread_checked(p, grey);
    if (m.empty()) throw std::runtime_error(p.string() + ": not a readable image");
    return m;
}

// An HLS playlist (or ffmpeg's concat list) names the files the video is
// read from: each must be a regular file here, since a FIFO among them
// blocks the reader for ever. Lists within lists are followed a few deep.
void check_playlist(const std::filesystem::path& path, int depth = 0) {
    std::ifstream in(path, std::ios::binary);
    std::string line(8, '\0');
    in.read(line.data(), 8);
    const bool hls = line.rfind("#EXTM3U", 0) == 0, concat = line.rfind("ffconcat", 0) == 0;
    if (!hls && !concat) return;
    std::error_code ec;
    if (depth > 3 || std::filesystem::file_size(path, ec) > (1u << 20))
        throw std::runtime_error(path.string() + ": a playlist too large or nested too deep to be checked");
    in.seekg(0);
    while (std::getline(in, line)) {
        std::string_view entry = text::trim(line);
        if (concat) {
            if (entry.rfind("file ", 0) != 0) continue;
            entry = text::trim(entry.substr(5), " \t'\"");
        } else if (const std::size_t uri = entry.find("URI=\""); !entry.empty() && entry[0] == '#') {
            if (uri == std::string_view::npos) continue;
            entry = entry.substr(uri + 5);  // a tag's file (EXT-X-MAP, EXT-X-MEDIA)
            entry = entry.substr(0, entry.find('"'));
        }
        if (entry.empty()) continue;
        const std::filesystem::path file = path.parent_path() / std::string(entry);
        if (entry.find("://") != std::string_view::npos)
            throw std::runtime_error(path.string() + ": a playlist naming " + std::string(entry) + ", not a local file");
        if (const std::string kind = io::special_file(file); !kind.empty())
            throw std::runtime_error(path.string() + ": a playlist naming " + file.string() + ", which is " + kind +
                                     ", not a regular file");
        check_playlist(file, depth + 1);
    }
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

std::vector<std::filesystem::path> FrameSource::folder_images(const std::filesystem::path& dir) {
    std::error_code ec;
    std::vector<std::filesystem::path> files;
    for (const auto& e : std::filesystem::directory_iterator(dir, ec))
        if (e.is_regular_file() && image_extension(e.path())) files.push_back(e.path());
    std::sort(files.begin(), files.end());
    return files;
}

std::unique_ptr<FrameSource> FrameSource::open(const std::filesystem::path& path, bool grey) {
    std::error_code ec;
    if (std::filesystem::is_directory(path, ec)) {
        std::vector<std::filesystem::path> files = folder_images(path);
        if (files.empty()) throw std::runtime_error(path.string() + ": a folder with no images");
        return std::make_unique<FolderSource>(std::move(files), grey);
    }
    if (const std::string kind = io::special_file(path); !kind.empty())
        throw std::runtime_error(path.string() + ": is " + kind + ", not a regular file");
    if (!std::filesystem::is_regular_file(path, ec)) throw std::runtime_error(path.string() + ": no such file");
    if (std::filesystem::file_size(path, ec) == 0) throw std::runtime_error(path.string() + ": empty file");
    if (image_extension(path)) return std::make_unique<ImageSource>(path, read_image(path, grey));
    check_playlist(path);
    cv::VideoCapture video(path.string());
    if (video.isOpened()) return std::make_unique<VideoSource>(std::move(video), grey);
    // Perhaps an image with an unusual name.
    cv::Mat m = imread_checked(path, grey);
    if (!m.empty()) return std::make_unique<ImageSource>(path, m);
    throw std::runtime_error(path.string() + ": neither an image nor a video that can be read");
}

}  // namespace chromatag
