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

// A page of `mm` at `dpi`, in whole pixels; throws ReadError naming the
// file and page when that is no size or more than kMaxCheckPixels.
cv::Size render_pixels(cv::Size2d mm, double dpi, const std::filesystem::path& path, std::size_t page);
// The page's own size when the file declares one, else the manifest's.
cv::Size2d own_size_mm(const OutputFile& file, std::size_t page);
// `dpi`, or the finer resolution at which the manifest's smallest cell
// spans kMinCellPixels (at most kMaxCheckDpi): what PDF and SVG pages are
// rendered at. Throws ReadError for a family the toolkit does not have.
double cell_dpi(const Manifest& m, double dpi, const std::filesystem::path& path);
// The manifest of a PNG or SVG file, which holds one page; `kind` names
// the format in the error.
Manifest single_page_manifest(const std::string& json, const std::filesystem::path& path, const char* kind);

}  // namespace chromatag::verify
