// A run's files against the run's own manifest: every page there, once,
// in every format, so a deleted or doubled file cannot pass unnoticed.
#include <algorithm>
#include <cmath>
#include <map>

#include "chromatag/units.hpp"
#include "chromatag/verify.hpp"
#include "common/text.hpp"
#include "io/input_file.hpp"
#include "verify/files.hpp"

namespace chromatag {
namespace {

// 587 tags take 60 KB, all 65535 of tagCircle49h12 7 MB; a run's manifest is never near this.
constexpr std::uintmax_t kMaxManifestBytes = 64u << 20;

std::vector<TagSpec> specs_of(const std::vector<ManifestTag>& page) {
    std::vector<TagSpec> specs;
    for (const ManifestTag& t : page) specs.push_back(t.spec);
    return specs;
}

// The first field in which a file's manifest says something of the whole
// run other than the run's own: its pixels are checked against what it
// says, so what it says must be the run's. Empty if none.
std::string run_field_differing(const Manifest& f, const Manifest& run) {
    if (f.family != run.family) return "family";
    if (f.mode != run.mode) return "mode";
    if (f.tag_size_mm != run.tag_size_mm) return "tag_size_mm";
    if (f.paper_name != run.paper_name || f.paper_width_mm != run.paper_width_mm || f.paper_height_mm != run.paper_height_mm)
        return "paper";
    if (f.per_tag != run.per_tag) return "per_tag";
    if (f.profile_md5 != run.profile_md5 || f.profile_space != run.profile_space) return "profile";
    for (std::size_t bits = 0; bits < 4; ++bits)
        if (f.palette[bits].L != run.palette[bits].L || f.palette[bits].a != run.palette[bits].a ||
            f.palette[bits].b != run.palette[bits].b || f.device[bits] != run.device[bits])
            return "palette";
    if (f.board.has_value() != run.board.has_value()) return "board";
    if (f.board && (f.board->cols != run.board->cols || f.board->rows != run.board->rows || f.board->spacing != run.board->spacing))
        return "board";
    return {};
}

// Where a file puts a tag against where the run did. PDF and SVG keep the
// run's numbers exactly; a PNG snaps each tag to its pixels: every cell
// round(cell x ppm) pixels, the grid's corner on a pixel, so the centre
// moves by at most half a pixel and nothing else is free.
std::string place_differing(const ManifestTag& f, const ManifestTag& run, double cells, double png_ppm) {
    const double tol = 1e-6;
    if (png_ppm <= 0) {
        if (std::abs(f.centre_x_mm - run.centre_x_mm) > tol || std::abs(f.centre_y_mm - run.centre_y_mm) > tol) return "centre";
        if (std::abs(f.size_mm - run.size_mm) > tol) return "size";
        return {};
    }
    const double want_cell = std::max(1.0, std::round(run.size_mm / cells * png_ppm)), cell = f.size_mm / cells * png_ppm;
    if (std::abs(cell - want_cell) > 1e-4 * want_cell) return "size";
    const double half_px = 0.5 / png_ppm + 1e-4;
    if (std::abs(f.centre_x_mm - run.centre_x_mm) > half_px || std::abs(f.centre_y_mm - run.centre_y_mm) > half_px) return "centre";
    return {};
}

std::string place_text(const ManifestTag& t) {
    return text::format("(%.3f, %.3f) mm", t.centre_x_mm, t.centre_y_mm) + text::format(", %.3f mm", t.size_mm);
}

// A page of a file against the run's: the same tags, in order, each where
// the run put it. Empty if so.
std::string page_differing(const std::vector<ManifestTag>& f, const std::vector<ManifestTag>& run, double cells, double png_ppm) {
    if (specs_of(f) != specs_of(run)) return "does not carry the run's tags of that page";
    for (std::size_t k = 0; k < f.size(); ++k)
        if (const std::string what = place_differing(f[k], run[k], cells, png_ppm); !what.empty())
            return "puts tag " + to_string(f[k].spec) + " at " + place_text(f[k]) + " where the run put it at " + place_text(run[k]) +
                   " (its " + what + " differs)";
    return {};
}

}  // namespace

Manifest read_run_manifest(const std::filesystem::path& path) {
    const std::string where = path.string();
    std::error_code ec;
    if (const std::string kind = io::special_file(path); !kind.empty()) throw ReadError(where + ": is " + kind + ", not a regular file");
    if (!std::filesystem::is_regular_file(path, ec)) throw ReadError(where + ": no such file");
    if (std::filesystem::file_size(path, ec) > kMaxManifestBytes) throw ReadError(where + ": too large for a manifest");
    const Manifest m = parse_manifest(verify::read_all(path), where);
    if (m.set.id.empty() || m.formats.empty())
        throw ReadError(where + ": is the manifest of one file, not of a run", ReadError::Reason::not_a_run);
    if (m.pages.size() != m.set.pages)
        throw ReadError(where + ": holds " + std::to_string(m.pages.size()) + " pages of a set of " + std::to_string(m.set.pages));
    const ChromaFamily* family = nullptr;
    try {
        family = &ChromaFamily::get(m.family);
    } catch (const std::invalid_argument& e) {
        throw ReadError(where + ": " + e.what());
    }
    std::vector<TagSpec> printed;
    for (const auto& page : m.pages)
        for (const ManifestTag& t : page) printed.push_back(t.spec);
    if (check_manifest_family(m, *family, where) != printed)
        throw ReadError(where + ": manifest field set.tags is not the tags of its pages");
    return m;
}

SetResult check_set(const Manifest& run, const std::vector<FileResult>& files) {
    SetResult r;
    r.id = run.set.id;
    r.pages = run.set.pages;
    r.formats = run.formats;
    for (const auto& page : run.pages) r.tags += page.size();
    std::map<std::pair<std::string, std::size_t>, int> seen;  // (format, page) -> files holding it
    double cells = 0;
    try {  // read_run_manifest checks the family; a caller's own manifest may not
        cells = ChromaFamily::get(run.family).width_at_border();
    } catch (const std::invalid_argument& e) {
        r.problems.push_back(std::string("the run's manifest: ") + e.what());
        return r;
    }
    for (const FileResult& f : files) {
        if (!f.readable()) {
            r.problems.push_back(f.path.string() + ": unreadable, so its pages are not counted");
            continue;
        }
        const Manifest& m = f.manifest;
        const std::string format = to_string(f.kind);
        if (m.set.id != run.set.id) {
            r.problems.push_back(f.path.string() + ": belongs to set " + (m.set.id.empty() ? "none (an older file)" : m.set.id) +
                                 ", not this run's " + run.set.id);
            continue;
        }
        if (std::find(run.formats.begin(), run.formats.end(), format) == run.formats.end()) {
            r.problems.push_back(f.path.string() + ": is " + format + ", a format the run did not write");
            continue;
        }
        // A file of this set that states the run otherwise is there, but wrong:
        // its pages count as present, and the difference is its problem.
        std::string wrong;
        if (const std::string field = run_field_differing(m, run); !field.empty()) wrong = ": its manifest's " + field + " is not the run's";
        const bool png = f.kind == FileKind::png;
        // pHYs holds whole pixels a metre: the run's resolution within that rounding.
        if (wrong.empty() && png && run.png_dpi > 0 && std::abs(f.native_ppm * kMmPerInch - run.png_dpi) > 0.0127 + 1e-9)
            wrong = text::format(": is at %.2f dpi, the run wrote its PNGs at %.2f", f.native_ppm * kMmPerInch, run.png_dpi);
        if (!wrong.empty()) r.problems.push_back(f.path.string() + wrong);
        const double png_ppm = !png ? 0 : run.png_dpi > 0 ? run.png_dpi / kMmPerInch : f.native_ppm;
        for (std::size_t i = 0; i < m.pages.size(); ++i) {
            const std::size_t number = m.page_numbers[i];
            if (number > run.pages.size()) {
                r.problems.push_back(f.path.string() + ": page " + std::to_string(number) + " is beyond the run's " + std::to_string(run.pages.size()));
                continue;
            }
            ++seen[{format, number}];
            if (!wrong.empty()) continue;
            if (const std::string what = page_differing(m.pages[i], run.pages[number - 1], cells, png_ppm); !what.empty())
                r.problems.push_back(f.path.string() + ": page " + std::to_string(number) + " " + what);
        }
    }
    for (const std::string& format : run.formats)
        for (std::size_t number = 1; number <= run.set.pages; ++number) {
            const int n = seen[{format, number}];
            const std::string page = "page " + std::to_string(number) + " of " + std::to_string(run.set.pages);
            if (n == 0)
                r.problems.push_back(page + " is missing in " + format + " (tags " + compact_id_list(specs_of(run.pages[number - 1])) + ")");
            else if (n > 1)
                r.problems.push_back(page + " is in " + std::to_string(n) + " " + format + " files");
        }
    return r;
}

}  // namespace chromatag
