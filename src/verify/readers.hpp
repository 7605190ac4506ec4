#pragma once
// The readers OutputFile::open chooses between, one a format, and what
// they share.
#include <filesystem>
#include <memory>
#include <string>

#include <opencv2/core.hpp>

#include "chromatag/verify.hpp"

namespace chromatag::verify {

// What every reader fills in alike.
class Reader : public OutputFile {
protected:
    Reader(const std::filesystem::path& path, FileKind kind, double dpi) {
        path_ = path;
        kind_ = kind;
        dpi_ = dpi;
    }
};

// Each throws ReadError naming the file and the problem.
std::unique_ptr<OutputFile> open_png(const std::filesystem::path& path, double dpi);
std::unique_ptr<OutputFile> open_svg(const std::filesystem::path& path, double dpi);
std::unique_ptr<OutputFile> open_pdf(const std::filesystem::path& path, double dpi);

// The manifest's page at `dpi`, in whole pixels.
cv::Size page_pixels(const Manifest& m, double dpi);
// The manifest of a PNG or SVG file, which holds one page; `kind` names
// the format in the error.
Manifest single_page_manifest(const std::string& json, const std::filesystem::path& path, const char* kind);

}  // namespace chromatag::verify
