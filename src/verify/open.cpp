// Output files rendered as a viewer or a print RIP would render them: the
// reader by the file's extension.
#include <algorithm>
#include <cmath>

#include "chromatag/units.hpp"
#include "common/text.hpp"
#include "io/input_file.hpp"
#include "verify/readers.hpp"

namespace chromatag {
namespace verify {

cv::Size render_pixels(cv::Size2d mm, double dpi, const std::filesystem::path& path, std::size_t page) {
    const double ppm = dpi / kMmPerInch, w = std::round(mm.width * ppm), h = std::round(mm.height * ppm);
    const std::string at = path.string() + ": page " + std::to_string(page + 1);
    if (!(w >= 1 && h >= 1)) throw ReadError(at + text::format(" is %g x %g mm, too small to render", mm.width, mm.height));
    if (w * h > kMaxCheckPixels || w > kMaxCheckSide || h > kMaxCheckSide)
        throw ReadError(at + text::format(" is %g x %g mm", mm.width, mm.height) +
                        text::format(": %g pixels at %g dpi, more than the verifier renders", w * h, dpi) +
                        text::format(" (%g, %g a side); try a lower resolution (dpi)", kMaxCheckPixels, kMaxCheckSide));
    return {static_cast<int>(w), static_cast<int>(h)};
}

cv::Size2d own_size_mm(const OutputFile& file, std::size_t page) {
    const cv::Size2d declared = file.declared_size_mm(page);
    if (declared.width > 0 && declared.height > 0) return declared;
    return {file.manifest().paper_width_mm, file.manifest().paper_height_mm};
}

double cell_dpi(const Manifest& m, double dpi, const std::filesystem::path& path) {
    double cell_mm = 1e300;
    try {
        const double cells = ChromaFamily::get(m.family).width_at_border();
        for (const auto& page : m.pages)
            for (const ManifestTag& t : page) cell_mm = std::min(cell_mm, t.size_mm / cells);
    } catch (const std::invalid_argument& e) {
        throw ReadError(path.string() + ": " + e.what());
    }
    return std::clamp(kMinCellPixels * kMmPerInch / cell_mm, dpi, std::max(dpi, kMaxCheckDpi));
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
    if (const std::string kind = io::special_file(path); !kind.empty()) throw ReadError(path.string() + ": is " + kind + ", not a regular file");
    if (!std::filesystem::is_regular_file(path, ec)) throw ReadError(path.string() + ": no such file");
    const std::string ext = text::lower_extension(path);
    if (ext == ".png") return verify::open_png(path, dpi);
    if (ext == ".svg") return verify::open_svg(path, dpi);
    if (ext == ".pdf") return verify::open_pdf(path, dpi);
    throw ReadError(path.string() + ": not a PDF, SVG or PNG file (by its name)");
}

}  // namespace chromatag
