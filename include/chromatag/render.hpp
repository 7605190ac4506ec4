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
#include "chromatag/export.hpp"

namespace chromatag {

enum class Format { pdf, svg, png };
CHROMATAG_EXPORT const char* to_string(Format format);  // "pdf", "svg", "png"

// Vector PDF of `count` pages from `first`, in the device's own values
// (DeviceCMYK for a CMYK profile), with the profile as OutputIntent.
CHROMATAG_EXPORT std::vector<std::uint8_t> render_pdf(const Sheet& sheet, std::size_t first, std::size_t count);
CHROMATAG_EXPORT std::vector<std::uint8_t> render_pdf(const Sheet& sheet);
// Vector SVG in millimetres, sRGB (the on-screen proof of the colours).
CHROMATAG_EXPORT std::vector<std::uint8_t> render_svg(const Sheet& sheet, std::size_t page);

struct PngReport {
    double worst_size_change = 0;  // relative change of a tag's size from snapping cells to pixels
    double dpi = 0;                // the resolution written
};
// Cells snapped to whole device pixels at `dpi`; records pHYs, iCCP, manifest.
// A board's page is written at the resolution nearest `dpi` at which its
// cells are whole pixels instead, so that its tags keep their size.
CHROMATAG_EXPORT std::vector<std::uint8_t> render_png(const Sheet& sheet, std::size_t page, double dpi, PngReport* report = nullptr);

// PNG chart of the a*b* plane: the printable region as the camera sees it,
// the four swatches, the thresholds their contrasts are measured across.
CHROMATAG_EXPORT std::vector<std::uint8_t> render_palette_chart(const Palette& palette, const std::vector<GamutSample>& samples);

struct OutputOptions {
    std::filesystem::path dir = "chromatag-out";
    std::string basename = "sheet";  // per-tag sheets name files by family and ids instead
    std::vector<Format> formats = {Format::pdf, Format::svg, Format::png};
    double dpi = 600;
    bool force = false;                 // replace existing files
    std::filesystem::path manifest;     // also write the whole manifest here, as JSON
    int threads = 0;                    // files rendered side by side; 0: one a core
    std::vector<std::filesystem::path> inputs;  // files the run read (an ICC profile): never written over
};

// What write_sheet tells its caller as it goes: warnings, and progress
// after each staged file.
struct WriteHooks {
    std::function<void(const std::string&)> warn;                          // e.g. snapping changed a size
    std::function<void(std::size_t done, std::size_t total, const std::filesystem::path&)> progress;
};
// Renders every requested format and commits them together: without force,
// either all files appear or none does. Multi-page sheets get one PDF and
// one SVG/PNG per page (basename-pN); per-tag sheets one file of each
// format per tag, named by family and ids. Each worker renders and stages
// one file at a time (options.threads side by side), so memory grows with
// the threads, not the pages. Returns the paths written.
CHROMATAG_EXPORT std::vector<std::filesystem::path> write_sheet(const Sheet& sheet, const OutputOptions& options,
                                               const WriteHooks& hooks = {});

}  // namespace chromatag
