// One file: open, render, detect, check against its manifest; and a list of
// files on the worker pool.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <tuple>
#include <utility>

#include "chromatag/io.hpp"
#include "chromatag/tool_support.hpp"
#include "chromatag/manifest.hpp"
#include "chromatag/simulate.hpp"
#include "chromatag/verify.hpp"
#include "io/workers.hpp"
#include "common/text.hpp"
#include "verify/files.hpp"
#include "verify/page_check.hpp"

namespace chromatag {

bool FileResult::ok() const {
    if (!readable() || !problems.empty()) return false;
    for (const TagResult& t : tags)
        if (!t.ok()) return false;
    return true;
}

namespace {

using text::format;

// This thread's detector for a family and mode, built once for the run, not
// once a file: building one builds libapriltag's decode table, too slow to
// repeat for every file (docs/benchmarks.md).
Detector& thread_detector(const ChromaFamily& family, const DetectorOptions& options) {
    // Families live as long as the program (ChromaFamily::get), so their
    // addresses are keys.
    thread_local std::map<std::tuple<const ChromaFamily*, TagMode, int>, std::unique_ptr<Detector>> detectors;
    auto& d = detectors[{&family, options.mode, options.max_hamming}];
    if (!d) d = std::make_unique<Detector>(family, options);
    return *d;
}

// The profile a manifest names must be the one it describes: a preset is
// loaded and compared (an SVG embeds no profile, so this is its only
// check). A profile file is named by a path that may mean another file
// here, so it is not.
void check_named_profile(const Manifest& m, const std::filesystem::path& path) {
    static std::mutex mutex;
    static std::map<std::string, std::optional<Profile>> known;  // by name, loaded once a run
    std::optional<Profile> profile;
    {
        std::lock_guard lock(mutex);
        auto it = known.find(m.profile_name);
        if (it == known.end()) {
            std::optional<Profile> loaded;
            const std::vector<std::string> presets = Profile::presets();
            try {
                if (m.profile_name == "srgb") loaded = Profile::srgb();
                else if (std::find(presets.begin(), presets.end(), m.profile_name) != presets.end()) loaded = Profile::load(m.profile_name);
            } catch (const ProfileError&) {
            }
            it = known.emplace(m.profile_name, std::move(loaded)).first;
        }
        profile = it->second;
    }
    if (!profile) return;
    const std::string where = path.string() + ": manifest field profile.";
    if (profile->md5() != m.profile_md5)
        throw ReadError(where + "md5 is " + m.profile_md5 + " but profile " + m.profile_name + " is " + profile->md5());
    const char* space = profile->space() == DeviceSpace::cmyk ? "cmyk" : profile->space() == DeviceSpace::grey ? "grey" : "rgb";
    if (m.profile_space != space)
        throw ReadError(where + "space is " + m.profile_space + " but profile " + m.profile_name + " is " + space);
}

// The file opened and its family and presets looked up; null, with the
// reason in result.read_error, if any of them cannot be.
std::unique_ptr<OutputFile> open_file(const std::filesystem::path& path, const VerifyOptions& o, FileResult& result,
                                      const ChromaFamily** family) {
    std::unique_ptr<OutputFile> file;
    try {
        file = OutputFile::open(path, o.dpi);
        result.kind = file->kind();
    } catch (const ReadError& e) {
        result.read_error = e.what();
        return nullptr;
    } catch (const std::exception& e) {
        result.read_error = path.string() + ": " + e.what();
        return nullptr;
    }
    try {
        *family = &ChromaFamily::get(file->manifest().family);
        for (const std::string& p : o.simulate) simulation_preset(p);
        check_manifest_family(file->manifest(), **family, path.string());
        check_named_profile(file->manifest(), path);
    } catch (const ReadError& e) {
        result.read_error = e.what();
        return nullptr;
    } catch (const std::invalid_argument& e) {
        result.read_error = path.string() + ": " + e.what();
        return nullptr;
    }
    result.manifest = file->manifest();
    result.dpi = file->dpi();
    result.native_ppm = file->native_ppm();
    return file;
}

// Every page must be the size its manifest states: a file scaled for
// printing ("fit to page"), or one page of it, is not the sheet it says it is.
void check_page_size(const OutputFile& file, std::vector<std::string>& problems) {
    const Manifest& m = file.manifest();
    for (std::size_t i = 0; i < file.pages(); ++i) {
        const cv::Size2d own = file.declared_size_mm(i);
        const std::string page = file.pages() > 1 ? "page " + std::to_string(i + 1) + " " : "page ";
        if (own.width <= 0)
            problems.push_back(page + "declares no size of its own (PNG without pHYs, SVG without width and height)");
        else if (std::abs(own.width - m.paper_width_mm) > 0.1 || std::abs(own.height - m.paper_height_mm) > 0.1)
            problems.push_back(page + format("is %.2f x %.2f mm", own.width, own.height) +
                               format(" but its manifest says %.2f x %.2f mm", m.paper_width_mm, m.paper_height_mm));
    }
}

// The profile the file embeds must be the one its manifest names (PNG
// and SVG of a non-RGB device carry the sRGB proof).
void check_profile(const OutputFile& file, std::vector<std::string>& problems) {
    const Manifest& m = file.manifest();
    const std::string& want = file.kind() == FileKind::pdf || m.profile_space == "rgb" ? m.profile_md5 : verify::srgb_md5();
    if (file.kind() != FileKind::svg && file.embedded_profile_md5() != want)
        problems.push_back("embeds profile " + (file.embedded_profile_md5().empty() ? "none" : file.embedded_profile_md5()) +
                           " but its manifest calls for " + want + " (" + m.profile_name + ")");
}

// Pages on the threads the file has, one detector each. Throws ReadError
// if a page cannot be rendered.
std::vector<verify::PageOutcome> check_pages(const OutputFile& file, const ChromaFamily& family, const VerifyOptions& o) {
    std::vector<verify::PageOutcome> pages(file.pages());
    DetectorOptions dopt;
    dopt.mode = file.manifest().mode;
    // A file should need no bit corrected: one bit more than allowed is
    // enough to say how many it needed. A simulated capture may need two.
    // libapriltag's table grows with the bits corrected: for tagCircle49h12
    // one bit takes about 0.2 GB, two would take about 4.
    dopt.max_hamming = o.simulate.empty() ? std::min(o.max_hamming + 1, 3) : std::max(o.max_hamming, 2);
    io::on_workers(pages.size(), o.threads, [&] {
        return [&, detector = &thread_detector(family, dopt)](std::size_t i) {
            pages[i] = verify::check_page(file, i, family, *detector, o);
        };
    });
    return pages;
}

// The worst tag's distance to the palette, by bits value: the file's summary.
void summarise_palette(FileResult& result) {
    for (const TagResult& t : result.tags)
        for (std::size_t bits = 0; bits < 4; ++bits)
            result.palette_delta_e[bits] = std::max(result.palette_delta_e[bits], t.palette_delta_e[bits]);
}

// Delivers results in the order of their files as they come in.
class InOrder {
public:
    InOrder(std::vector<FileResult>& results, const FileReport& report)
        : results_(results), report_(report), done_(results.size(), false) {}

    void done(std::size_t i, FileResult result) {
        std::lock_guard lock(mutex_);
        results_[i] = std::move(result);
        done_[i] = true;
        for (; next_ < done_.size() && done_[next_]; ++next_)
            if (report_) report_(next_, results_[next_]);
    }

private:
    std::vector<FileResult>& results_;
    const FileReport& report_;
    std::vector<bool> done_;
    std::size_t next_ = 0;  // the first file not yet reported
    std::mutex mutex_;
};

}  // namespace

FileResult verify_file(const std::filesystem::path& path, const VerifyOptions& o) {
    const auto t0 = std::chrono::steady_clock::now();
    FileResult result;
    result.path = path;
    const ChromaFamily* family = nullptr;
    const std::unique_ptr<OutputFile> file = open_file(path, o, result, &family);
    if (!file) return result;
    check_page_size(*file, result.problems);
    check_profile(*file, result.problems);
    std::vector<verify::PageOutcome> pages;
    try {
        pages = check_pages(*file, *family, o);
    } catch (const OutputError&) {
        throw;  // an annotated page not written: the run's error, not the file's
    } catch (const std::exception& e) {
        result.read_error = e.what();
        return result;
    }
    for (verify::PageOutcome& p : pages) {
        result.tags.insert(result.tags.end(), p.tags.begin(), p.tags.end());
        result.problems.insert(result.problems.end(), p.problems.begin(), p.problems.end());
    }
    summarise_palette(result);
    result.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    return result;
}

std::vector<FileResult> verify_files(const std::vector<std::filesystem::path>& paths, const VerifyOptions& options,
                                     const FileReport& report) {
    if (!options.annotate.empty()) ensure_directory(options.annotate);  // before any work
    VerifyOptions each = options;
    each.threads = io::threads_each(options.threads, paths.size());
    std::vector<FileResult> results(paths.size());
    InOrder in_order(results, report);
    io::on_workers(paths.size(), options.threads, [&] {
        return [&](std::size_t i) { in_order.done(i, verify_file(paths[i], each)); };
    });
    return results;
}

}  // namespace chromatag
