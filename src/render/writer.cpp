#include <algorithm>
#include <cstdio>

#include "chromatag/io.hpp"
#include "chromatag/render.hpp"
#include "chromatag/units.hpp"

namespace chromatag {
namespace {

void check_request(const Sheet& sheet, const OutputOptions& options) {
    if (sheet.pages.empty()) throw OutputError("nothing to write: the sheet has no tags");
    const std::string& name = options.basename;
    if (name.empty() || name.find('/') != std::string::npos || name[0] == '.')
        throw std::invalid_argument("bad output name '" + name + "' (a plain file name, without folders)");
    const bool png = std::find(options.formats.begin(), options.formats.end(), Format::png) != options.formats.end();
    for (const Page& page : sheet.pages)
        for (const PlacedTag& t : page.tags)
            if (png && t.cell_mm * options.dpi / kMmPerInch < 2) {
                char msg[200];
                std::snprintf(msg, sizeof msg,
                              "a %.4g mm tag has cells of %.3g mm, under two pixels at %g dpi (raise --dpi or --size)",
                              t.size_mm, t.cell_mm, options.dpi);
                throw LayoutError(msg);
            }
}

std::vector<std::filesystem::path> write_files(const Sheet& sheet, const OutputOptions& options,
                                               const WriteHooks& hooks) {
    AtomicFileSet files(options.force);
    const bool many = sheet.pages.size() > 1;
    const auto page_path = [&](std::size_t page, const char* ext) {
        const std::string suffix = many ? "-p" + std::to_string(page + 1) : "";
        return options.dir / (options.basename + suffix + ext);
    };
    std::size_t total = 0, done = 0;
    for (Format f : options.formats) total += f == Format::pdf ? 1 : sheet.pages.size();
    const auto stage = [&](const std::filesystem::path& path, const std::vector<std::uint8_t>& bytes) {
        files.add(path, bytes);
        if (hooks.progress) hooks.progress(++done, total, path);
    };
    double worst_snap = 0;
    for (Format f : options.formats) {
        switch (f) {
        case Format::pdf: stage(options.dir / (options.basename + ".pdf"), render_pdf(sheet)); break;
        case Format::svg:
            for (std::size_t p = 0; p < sheet.pages.size(); ++p) stage(page_path(p, ".svg"), render_svg(sheet, p));
            break;
        case Format::png:
            for (std::size_t p = 0; p < sheet.pages.size(); ++p) {
                PngReport report;
                stage(page_path(p, ".png"), render_png(sheet, p, options.dpi, &report));
                worst_snap = std::max(worst_snap, report.worst_size_change);
            }
            break;
        }
    }
    if (worst_snap > 0.005 && hooks.warn) {
        char msg[160];
        std::snprintf(msg, sizeof msg,
                      "snapping cells to whole pixels at %g dpi changes the tag size in the PNG by %.2f%%",
                      options.dpi, worst_snap * 100);
        hooks.warn(msg);
    }
    return files.commit();
}

}  // namespace

std::vector<std::filesystem::path> write_sheet(const Sheet& sheet, const OutputOptions& options,
                                               const WriteHooks& hooks) {
    check_request(sheet, options);
    // Folders this call creates go again if nothing could be written.
    const std::filesystem::path dir = std::filesystem::absolute(options.dir);
    std::filesystem::path first_created;
    for (auto p = dir; !std::filesystem::exists(p) && p != p.parent_path(); p = p.parent_path()) first_created = p;
    ensure_directory(options.dir);
    try {
        return write_files(sheet, options, hooks);
    } catch (...) {
        std::error_code ec;
        if (!first_created.empty())
            for (auto p = dir; std::filesystem::remove(p, ec) && p != first_created; p = p.parent_path()) {
            }
        throw;
    }
}

}  // namespace chromatag
