// Output files rendered as a viewer or a print RIP would render them: the
// reader by the file's extension.
#include <cmath>

#include "chromatag/units.hpp"
#include "common/text.hpp"
#include "verify/readers.hpp"

namespace chromatag {
namespace verify {

cv::Size page_pixels(const Manifest& m, double dpi) {
    const double ppm = dpi / kMmPerInch;
    return {static_cast<int>(std::lround(m.paper_width_mm * ppm)), static_cast<int>(std::lround(m.paper_height_mm * ppm))};
}

Manifest single_page_manifest(const std::string& json, const std::filesystem::path& path, const char* kind) {
    Manifest m = parse_manifest(json, path.string());
    if (m.pages.size() != 1) throw ReadError(path.string() + ": a " + kind + " manifest must describe one page");
    return m;
}

}  // namespace verify

std::unique_ptr<OutputFile> OutputFile::open(const std::filesystem::path& path, double dpi) {
    if (!check_dpi_in_range(dpi)) throw ReadError(path.string() + ": DPI " + std::to_string(dpi) + " out of range (" + check_dpi_range() + ")");
    std::error_code ec;
    if (!std::filesystem::is_regular_file(path, ec)) throw ReadError(path.string() + ": no such file");
    const std::string ext = text::lower_extension(path);
    if (ext == ".png") return verify::open_png(path, dpi);
    if (ext == ".svg") return verify::open_svg(path, dpi);
    if (ext == ".pdf") return verify::open_pdf(path, dpi);
    throw ReadError(path.string() + ": not a PDF, SVG or PNG file (by its name)");
}

}  // namespace chromatag
