#pragma once
// Verification: a generator output file rendered as a viewer or print RIP
// would, and checks of the tags found in it against the manifest it
// carries (manifest.hpp).
#include <array>
#include <filesystem>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "chromatag/colour.hpp"
#include "chromatag/detect.hpp"
#include "chromatag/manifest.hpp"
#include "chromatag/tag.hpp"
#include "chromatag/export.hpp"

namespace chromatag {

enum class FileKind { pdf, svg, png };
CHROMATAG_EXPORT const char* to_string(FileKind kind);

// The resolutions files are rendered at for checking: below, a cell is too
// few pixels to measure; above, a page's raster outgrows memory.
inline constexpr double kMinCheckDpi = 36, kMaxCheckDpi = 1200;
inline bool check_dpi_in_range(double dpi) { return dpi >= kMinCheckDpi && dpi <= kMaxCheckDpi; }
// "36-1200", for messages.
inline std::string check_dpi_range() {
    return std::to_string(static_cast<int>(kMinCheckDpi)) + "-" + std::to_string(static_cast<int>(kMaxCheckDpi));
}
// A cell's span when its colour is checked, in pixels; and the largest page
// rendered (600 MB as 8-bit BGR; a side at most what a Cairo image surface
// can be), whatever a file states.
inline constexpr double kMinCellPixels = 6, kMaxCheckPixels = 2e8, kMaxCheckSide = 32767;

// A generator output opened for checking: its manifest, and its pages
// rendered to 8-bit BGR sRGB at `dpi` — PDF by Ghostscript with DeviceCMYK
// read through the file's OutputIntent profile (relative colorimetric, as
// the palette was predicted), SVG by librsvg, PNG through its embedded
// profile and resampled to `dpi`. PDF and SVG pages are rendered finer when
// `dpi` would give a cell fewer than kMinCellPixels (so every cell can be
// told apart), and no page larger than kMaxCheckPixels is rendered.
class CHROMATAG_EXPORT OutputFile {
public:
    // Throws ReadError naming the file and the problem.
    static std::unique_ptr<OutputFile> open(const std::filesystem::path& path, double dpi);
    virtual ~OutputFile() = default;

    const std::filesystem::path& path() const { return path_; }
    FileKind kind() const { return kind_; }
    const Manifest& manifest() const { return manifest_; }
    double dpi() const { return dpi_; }
    std::size_t pages() const { return manifest_.pages.size(); }
    // MD5 of the profile the file embeds (PDF OutputIntent, PNG iCCP); empty for SVG.
    const std::string& embedded_profile_md5() const { return embedded_md5_; }
    // The size the file itself declares for page i (PDF MediaBox, SVG width
    // and height, PNG pixels over its pHYs resolution), in mm; 0 x 0 if it
    // declares none.
    cv::Size2d declared_size_mm(std::size_t i) const { return i < declared_.size() ? declared_[i] : cv::Size2d(); }
    // Page i rendered at dpi() at its own size (the declared one, else the
    // manifest's), as a viewer would show it; throws ReadError.
    virtual cv::Mat page(std::size_t i) const = 0;
    // Pixels a millimetre of the file's own pixels, for a file that has them
    // (PNG), else 0: cells are then checked on the rendered page.
    virtual double native_ppm() const { return 0; }
    // The sRGB colour (BGR) of the file's own pixel (x, y) on page i, when
    // native_ppm() > 0; false outside the page.
    virtual bool native_pixel(std::size_t, int, int, cv::Vec3b&) const { return false; }

protected:
    std::filesystem::path path_;
    FileKind kind_ = FileKind::png;
    Manifest manifest_;
    double dpi_ = 0;
    std::string embedded_md5_;
    std::vector<cv::Size2d> declared_;  // by page
};

struct CheckResult {
    bool ok = false;
    std::vector<std::string> problems;  // one line each, empty when ok
};

// Ids only: every expected tag found as many times as it is listed, with its id pair (b* as
// the family turns it, which the detector enforces), nothing else found,
// and no cell misread (hamming at most `max_hamming` on both channels).
CHROMATAG_EXPORT CheckResult check_detections(const std::vector<TagSpec>& expected, const std::vector<Detection>& found,
                             int max_hamming = 0);

struct VerifyOptions {
    double dpi = 150;
    int max_hamming = 0;               // a file straight from the generator has no misread cell
    double centre_tolerance_mm = 0.2;
    double size_tolerance_mm = 0.1;    // or one pixel, whichever is larger
    double palette_tolerance = 8;      // Lab units between a tag's cells and the manifest's targets
    std::vector<std::string> simulate;  // preset names (simulate.hpp)
    std::uint64_t seed = 1;
    int threads = 0;                   // 0: one a core
    std::filesystem::path annotate;    // write each page with its detections drawn here
};

struct SimulationResult {
    std::string preset, capture;
    bool decoded = false;
};

struct TagResult {
    std::size_t page = 0;
    ManifestTag expected;
    int found = 0;                       // 1 when a detection with these ids was matched to it (the nearest unused one), else 0
    double centre_error_mm = -1;         // -1: not found
    double size_error_mm = -1;
    int hamming_a = -1, hamming_b = -1;
    double margin_a = 0, margin_b = 0;
    int wrong_cells = -1;                // cells not the colour their code gives them; -1: not looked at (not found)
    std::array<double, 4> palette_delta_e{-1, -1, -1, -1};  // the tag's cells of each bits value against the palette; -1: none
    std::vector<SimulationResult> simulations;
    std::vector<std::string> problems;
    bool ok() const { return problems.empty(); }
};

struct CHROMATAG_EXPORT FileResult {
    std::filesystem::path path;
    FileKind kind = FileKind::png;
    std::string read_error;              // set when the file could not be read
    std::vector<std::string> problems;   // file-level: profile, palette, page size, strangers
    std::vector<TagResult> tags;
    std::array<double, 4> palette_delta_e{-1, -1, -1, -1};  // the worst tag's, by bits value
    Manifest manifest;                   // what the file says it carries, when readable
    double dpi = 0;                      // what its pages were rendered at
    double native_ppm = 0;               // its own pixels a millimetre (PNG), else 0
    double seconds = 0;
    bool readable() const { return read_error.empty(); }
    bool ok() const;
};

// Opens, renders, detects and checks one file. Never throws for a bad file:
// a read failure is reported in the result. An annotated page that cannot
// be written is an error of the run: OutputError (io.hpp) naming it.
CHROMATAG_EXPORT FileResult verify_file(const std::filesystem::path& path, const VerifyOptions& options);

// Told of each file's result in the order the files were given, as soon as
// it and those before it are done; calls never overlap, and come from
// whichever thread finished the file that let them.
using FileReport = std::function<void(std::size_t index, const FileResult& result)>;

// verify_file for every file on options.threads: several files side by
// side, one a thread, or a lone file's pages on them all. The results come
// in the order the files were given. The annotation folder, if asked for,
// is made (or refused with OutputError) before any file is opened.
CHROMATAG_EXPORT std::vector<FileResult> verify_files(const std::vector<std::filesystem::path>& paths, const VerifyOptions& options,
                                     const FileReport& report = {});

// A whole run checked: its files against the manifest chromatag-gen
// --manifest wrote for it.
struct SetResult {
    std::string id;
    std::size_t pages = 0, tags = 0;   // in the run, each format
    std::vector<std::string> formats;  // that it wrote
    std::vector<std::string> problems; // missing, doubled or foreign pages; empty when every page is there once
    bool ok() const { return problems.empty(); }
};

// The manifest of a run (OutputOptions::manifest), checked as parse_manifest
// checks a file's, and that it is a run's: it names its formats, holds every
// page of its set, and its pages hold the set's tags. Throws ReadError;
// its reason is not_a_run for the manifest of one file.
CHROMATAG_EXPORT Manifest read_run_manifest(const std::filesystem::path& path);

// Whether `files` are the whole run: every page of the run in every format
// it wrote, each exactly once, with the run's tags at the run's places and
// sizes, on the run's paper, in its palette and profile, PNGs at its
// resolution; no file of another run or of a format it did not write. A
// file's own checks (its pixels against its own manifest) are in its result.
CHROMATAG_EXPORT SetResult check_set(const Manifest& run, const std::vector<FileResult>& files);

// A board description (board.hpp) checked against the board files it
// describes: among the files, those whose manifest is a board's with the
// description's family and tags. Each must have its grid, tag size and
// spacing, every tag at the description's place in the grid, and every
// corner within `tolerance_mm` of where the file's manifest puts it
// (centre and size on the page, less the board's origin).
struct BoardResult {
    std::filesystem::path path;               // the description
    std::string read_error;                   // set when it could not be read
    std::vector<std::filesystem::path> files; // the board files it was checked against
    std::size_t tags = 0;
    double worst_corner_error_mm = 0;
    std::vector<std::string> problems;        // empty when it matches every file, and there is one
    bool readable() const { return read_error.empty(); }
    bool ok() const { return readable() && problems.empty() && !files.empty(); }
};

// Whether `path` names a board description: a .json, .yml or .yaml file
// whose text says it is one (a manifest or any other JSON is not).
CHROMATAG_EXPORT bool is_board_description(const std::filesystem::path& path);

CHROMATAG_EXPORT BoardResult check_board_description(const std::filesystem::path& description, const std::vector<FileResult>& files,
                                    double tolerance_mm);

// The reports as JSON text, in the fields chromatag-verify --json prints
// (docs/verify.md); text that is not UTF-8 is replaced, not refused.
CHROMATAG_EXPORT std::string to_json(const FileResult& result);
CHROMATAG_EXPORT std::string to_json(const SetResult& result, const std::filesystem::path& manifest);
CHROMATAG_EXPORT std::string to_json(const BoardResult& result);

}  // namespace chromatag
