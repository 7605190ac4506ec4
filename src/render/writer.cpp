#include <algorithm>
#include <cmath>
#include <cstdio>
#include <mutex>

#include "chromatag/io.hpp"
#include "chromatag/tool_support.hpp"
#include "chromatag/render.hpp"
#include "chromatag/units.hpp"
#include "io/workers.hpp"

namespace chromatag {
namespace {

void check_request(const Sheet& sheet, const OutputOptions& options) {
    if (sheet.pages.empty()) throw OutputError("nothing to write: the sheet has no tags");
    check_output_name(options.basename);
    check_output_folder(options.dir);
    if (options.formats.empty()) throw std::invalid_argument("no output format chosen");
    // Cells under two device dots print as mush, whichever the format.
    for (const Page& page : sheet.pages)
        for (const PlacedTag& t : page.tags)
            if (t.cell_mm * options.dpi / kMmPerInch < 2) {
                char msg[200];
                std::snprintf(msg, sizeof msg,
                              "a %.4g mm tag has cells of %.3g mm, under two dots at %g dpi", t.size_mm,
                              t.cell_mm, options.dpi);
                throw LayoutError(msg, LayoutError::Reason::cells_too_small);
            }
}

struct Job {
    std::filesystem::path path;
    std::function<std::vector<std::uint8_t>(double* snap)> render;
};

std::vector<Job> plan(const Sheet& sheet, const OutputOptions& o, double& board_dpi) {
    std::vector<Job> jobs;
    const auto has = [&](Format f) { return std::find(o.formats.begin(), o.formats.end(), f) != o.formats.end(); };
    const auto png = [&sheet, dpi = o.dpi, &board_dpi](std::size_t p) {
        return [&sheet, dpi, p, &board_dpi](double* snap) {
            PngReport r;
            auto bytes = render_png(sheet, p, dpi, &r);
            *snap = r.worst_size_change;
            if (sheet.board) board_dpi = r.dpi;
            return bytes;
        };
    };
    const auto svg = [&sheet](std::size_t p) { return [&sheet, p](double*) { return render_svg(sheet, p); }; };
    if (sheet.per_tag) {
        for (std::size_t p = 0; p < sheet.pages.size(); ++p) {
            const std::string stem = tag_file_stem(sheet.family, sheet.pages[p].tags.front().spec);
            if (has(Format::pdf)) jobs.push_back({o.dir / (stem + ".pdf"), [&sheet, p](double*) { return render_pdf(sheet, p, 1); }});
            if (has(Format::svg)) jobs.push_back({o.dir / (stem + ".svg"), svg(p)});
            if (has(Format::png)) jobs.push_back({o.dir / (stem + ".png"), png(p)});
        }
        return jobs;
    }
    const bool many = sheet.pages.size() > 1;
    const auto page_path = [&](std::size_t p, const char* ext) {
        return o.dir / (o.basename + (many ? "-p" + std::to_string(p + 1) : "") + ext);
    };
    if (has(Format::pdf)) jobs.push_back({o.dir / (o.basename + ".pdf"), [&sheet](double*) { return render_pdf(sheet); }});
    if (has(Format::svg))
        for (std::size_t p = 0; p < sheet.pages.size(); ++p) jobs.push_back({page_path(p, ".svg"), svg(p)});
    if (has(Format::png))
        for (std::size_t p = 0; p < sheet.pages.size(); ++p) jobs.push_back({page_path(p, ".png"), png(p)});
    if (sheet.board) {
        // The board's description beside its files, whichever formats: what detection and calibration read.
        const auto bytes = [](std::string text) { return std::vector<std::uint8_t>(text.begin(), text.end()); };
        jobs.push_back({o.dir / (o.basename + ".json"), [&sheet, bytes](double*) { return bytes(board_json(board_of(sheet))); }});
        jobs.push_back({o.dir / (o.basename + ".yml"), [&sheet, bytes](double*) { return bytes(board_yaml(board_of(sheet))); }});
    }
    return jobs;
}

std::vector<std::filesystem::path> write_files(const Sheet& sheet, const OutputOptions& options,
                                               const WriteHooks& hooks) {
    AtomicFileSet files(options.force);
    for (const std::filesystem::path& input : options.inputs) files.protect(input);
    double board_dpi = 0;  // a board's PNG: the resolution its cells are whole pixels at (render_png)
    const std::vector<Job> jobs = plan(sheet, options, board_dpi);
    // Every path claimed before anything is rendered: a clash or an existing
    // file is refused at once.
    for (const Job& j : jobs) files.reserve(j.path);
    if (!options.manifest.empty()) files.reserve(options.manifest);
    const std::size_t total = jobs.size() + (options.manifest.empty() ? 0 : 1);

    // Workers take jobs in turn; each holds one rendered file at a time.
    std::mutex mutex;
    std::size_t done = 0;
    double worst_snap = 0;
    const auto stage = [&](const std::filesystem::path& path, const std::vector<std::uint8_t>& bytes) {
        std::lock_guard lock(mutex);
        files.add(path, bytes);
        if (hooks.progress) hooks.progress(++done, total, path);
    };
    io::on_workers(jobs.size(), options.threads, [&] {
        return [&](std::size_t i) {
            double snap = 0;
            const std::vector<std::uint8_t> bytes = jobs[i].render(&snap);
            stage(jobs[i].path, bytes);
            std::lock_guard lock(mutex);
            worst_snap = std::max(worst_snap, snap);
        };
    });

    if (!options.manifest.empty()) stage(options.manifest, [&] {
        // The run's manifest also names the formats it wrote: what a check of the set expects.
        Manifest run = manifest_of(sheet);
        for (const Format f : {Format::pdf, Format::svg, Format::png})
            if (std::find(options.formats.begin(), options.formats.end(), f) != options.formats.end())
                run.formats.push_back(to_string(f));
        if (std::find(options.formats.begin(), options.formats.end(), Format::png) != options.formats.end())
            run.png_dpi = board_dpi > 0 ? board_dpi : options.dpi;
        const std::string m = to_json(run);
        return std::vector<std::uint8_t>(m.begin(), m.end());
    }());
    if (board_dpi > 0 && std::abs(board_dpi - options.dpi) > 0.005 && hooks.warn) {
        char msg[200];
        std::snprintf(msg, sizeof msg,
                      "the board's PNG is at %.2f dpi, not %g, so that its cells are whole pixels: print it at its "
                      "own resolution (or print the PDF)",
                      board_dpi, options.dpi);
        hooks.warn(msg);
    }
    if (worst_snap > 0.005 && hooks.warn) {
        char msg[160];
        std::snprintf(msg, sizeof msg,
                      "snapping cells to whole pixels at %g dpi changes the tag size in the PNG by %.2f%%",
                      options.dpi, worst_snap * 100);
        hooks.warn(msg);
    }
    std::vector<std::filesystem::path> written = files.commit();
    std::sort(written.begin(), written.end());
    return written;
}

}  // namespace

const char* to_string(Format format) {
    static constexpr const char* kNames[] = {"pdf", "svg", "png"};  // Format's order
    return kNames[static_cast<int>(format)];
}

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
