#pragma once
// What the fuzz targets of the verifier's readers check of any file: the
// reader throws ReadError, or every page comes at its own size (the one
// the file declares, else the manifest's) at the file's resolution, in
// 8-bit BGR, within a pixel; and then the whole verification, which never
// throws.
#include <cstddef>
#include <cstdlib>
#include <filesystem>
#include <memory>

#include "chromatag/verify.hpp"
#include "verify/readers.hpp"

namespace fuzz {

// Small rasters, yet the seeds' pixels as written (make_corpus.sh): at
// 72 dpi, at two and three times that to scale down by whole factors.
inline constexpr double kDpi = 72;

inline void open_and_verify(const std::filesystem::path& path) {
    using namespace chromatag;
    std::unique_ptr<OutputFile> file;
    try {
        file = OutputFile::open(path, kDpi);
        if (file->dpi() < kDpi) __builtin_trap();
        for (std::size_t i = 0; i < file->pages(); ++i) {
            const cv::Size want = verify::render_pixels(verify::own_size_mm(*file, i), file->dpi(), path, i);
            const cv::Mat page = file->page(i);
            if (std::abs(page.cols - want.width) > 1 || std::abs(page.rows - want.height) > 1 || page.type() != CV_8UC3)
                __builtin_trap();
        }
    } catch (const ReadError&) {
        return;
    }
    VerifyOptions options;
    options.dpi = kDpi;
    options.threads = 1;
    const FileResult result = verify_file(path, options);
    if (result.path != path) __builtin_trap();
}

}  // namespace fuzz
