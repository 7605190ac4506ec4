#pragma once
// Writers: thin backends over one sheet model, as Cairo's surfaces are over
// one drawing API. Each returns the file's bytes; placing them on disk is
// write_sheet's job (atomically, all or nothing).
#include <cstdint>
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "chromatag/sheet.hpp"

namespace chromatag {

enum class Format { pdf, svg, png };

// What a file carries about itself, as JSON: family, each tag's ids, place
// and size on its page, palette, profile and tool version. `page` < 0 means
// every page (the PDF); otherwise that page alone.
std::string manifest_json(const Sheet& sheet, int page = -1);

std::vector<std::uint8_t> render_pdf(const Sheet& sheet);
std::vector<std::uint8_t> render_svg(const Sheet& sheet, std::size_t page);

struct PngReport {
    double worst_size_change = 0;  // relative change of a tag's size from snapping cells to pixels
};
// Cells snapped to whole device pixels at `dpi`; records pHYs, iCCP, manifest.
std::vector<std::uint8_t> render_png(const Sheet& sheet, std::size_t page, double dpi, PngReport* report = nullptr);

struct OutputOptions {
    std::filesystem::path dir = "chromatag-out";
    std::string basename = "sheet";
    std::vector<Format> formats = {Format::pdf, Format::svg, Format::png};
    double dpi = 600;
    bool force = false;  // replace existing files
};

// Renders every requested format and commits them together: either all files
// appear, or none does and no existing file is touched. Multi-page sheets get
// one PDF and one SVG/PNG per page (basename-pN). Returns the paths written.
struct WriteHooks {
    std::function<void(const std::string&)> warn;                          // e.g. snapping changed a size
    std::function<void(std::size_t done, std::size_t total, const std::filesystem::path&)> progress;
};
std::vector<std::filesystem::path> write_sheet(const Sheet& sheet, const OutputOptions& options,
                                               const WriteHooks& hooks = {});

}  // namespace chromatag
