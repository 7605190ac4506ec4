// A run's files against the run's own manifest: every page there, once,
// in every format, so a deleted or doubled file cannot pass unnoticed.
#include <algorithm>
#include <map>

#include "chromatag/verify.hpp"
#include "io/input_file.hpp"
#include "verify/files.hpp"

namespace chromatag {
namespace {

// 587 tags take 60 KB; a run's manifest is never near this.
constexpr std::uintmax_t kMaxManifestBytes = 256u << 20;

std::vector<TagSpec> specs_of(const std::vector<ManifestTag>& page) {
    std::vector<TagSpec> specs;
    for (const ManifestTag& t : page) specs.push_back(t.spec);
    return specs;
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
        for (std::size_t i = 0; i < m.pages.size(); ++i) {
            const std::size_t number = m.page_numbers[i];
            if (number > run.pages.size()) {
                r.problems.push_back(f.path.string() + ": page " + std::to_string(number) + " is beyond the run's " + std::to_string(run.pages.size()));
                continue;
            }
            ++seen[{format, number}];
            if (specs_of(m.pages[i]) != specs_of(run.pages[number - 1]))
                r.problems.push_back(f.path.string() + ": page " + std::to_string(number) + " does not carry the run's tags of that page");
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
