#pragma once
// The manifest: what a generator output file says it carries (family, mode,
// each tag's ids, place and size on its page, palette, profile, tool), and
// its JSON. Every writer embeds the manifest of its pages; the verifier
// reads it back and checks the file against it, never against the
// generator's memory. Part of the layout stage: a manifest describes a laid
// out sheet, and the sheet's mode is declared here.
#include <array>
#include <cstddef>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "chromatag/colour.hpp"
#include "chromatag/io.hpp"
#include "chromatag/tag.hpp"
#include "chromatag/export.hpp"

namespace chromatag {

struct Sheet;

// Where a file keeps its manifest: the key of the PNG text chunk and the id
// of the SVG <metadata> element; and the key in a PDF's document information.
inline constexpr const char* kManifestKey = "chromatag-manifest";
inline constexpr const char* kPdfManifestKey = "/ChromaTagManifest";


// The run a file belongs to. Every file of one chromatag-gen run carries
// the same set, so a verifier can tell a missing page or tag from one that
// was never meant to be printed.
struct ManifestSet {
    std::string id;         // 16 hex digits from the run's content: equal runs, equal ids
    std::size_t pages = 0;  // pages of the run: the PDF's pages, one SVG and one PNG each
    std::string tags;       // every tag of the run in order, as an id list (tag.hpp), copies repeated
};

struct ManifestTag {
    TagSpec spec;
    double centre_x_mm = 0, centre_y_mm = 0, size_mm = 0;
};

// A board's geometry on its page (board.hpp has the board itself): the
// grid, the paper between size squares as a fraction of the tag size, and
// the top-left corner of the top-left tag's size square, the board frame's
// origin, in page millimetres.
struct BoardGeometry {
    int cols = 0, rows = 0;
    double spacing = 0;
    double origin_x_mm = 0, origin_y_mm = 0;
};

struct Manifest {
    std::string tool;  // "chromatag " and its version
    std::string family;
    TagMode mode = TagMode::chroma;
    double tag_size_mm = 0;
    std::string paper_name;
    double paper_width_mm = 0, paper_height_mm = 0;
    bool per_tag = false;
    std::string profile_name, profile_source, profile_md5;
    std::string profile_space;                    // "rgb", "cmyk" or "grey"
    std::array<Lab, 4> palette{};                 // Lab targets, by cell bits
    std::array<std::vector<double>, 4> device{};  // the device values printed for them
    double contrast_a = 0, contrast_b = 0;
    std::vector<std::vector<ManifestTag>> pages;  // in file order
    std::vector<std::size_t> page_numbers;        // each page's number in the set, from 1
    ManifestSet set;                              // no id: a version 1 manifest, from before sets
    std::vector<std::string> formats;             // the run's own manifest (--manifest): what it wrote
    double png_dpi = 0;                           // and the resolution of its PNGs, if it wrote any
    std::optional<BoardGeometry> board;           // a board's page: its tags are the board's, row by row
};


// The manifest of `count` pages of `sheet` from `first`, and of every page.
CHROMATAG_EXPORT Manifest manifest_of(const Sheet& sheet, std::size_t first, std::size_t count);
CHROMATAG_EXPORT Manifest manifest_of(const Sheet& sheet);

// As the writers embed it: one line of UTF-8 JSON, keys in a fixed order.
CHROMATAG_EXPORT std::string to_json(const Manifest& manifest);
// to_json(manifest_of(...)): what a file of those pages carries.
CHROMATAG_EXPORT std::string manifest_json(const Sheet& sheet, std::size_t first, std::size_t count);
CHROMATAG_EXPORT std::string manifest_json(const Sheet& sheet);

// The newest layout of the JSON this release writes and reads.
inline constexpr int kManifestVersion = 2;
// The largest paper or tag a manifest may state, in mm: what a length on
// the command line may be (units.hpp).
inline constexpr double kMaxManifestMm = 100000;

// Parses a manifest and checks every field before anything uses it: its
// type, its range, and that the fields agree (each swatch's device values
// fit the profile's space, each tag lies on its page, the pages are the
// set's). Throws ReadError prefixed `where` and naming the field. Fields
// no check relies on are taken when present and of their type.
CHROMATAG_EXPORT Manifest parse_manifest(const std::string& json, const std::string& where);

// What only the family can tell: every tag's codes exist in it, and the
// set's id list parses in it; returns that list. Throws ReadError.
CHROMATAG_EXPORT std::vector<TagSpec> check_manifest_family(const Manifest& manifest, const ChromaFamily& family, const std::string& where);

}  // namespace chromatag
