// Tag sizes by id, in apriltag_ros's config/tags.yaml layout.
#include <cmath>
#include <string>

#include <opencv2/core.hpp>

#include "chromatag/calibrate.hpp"
#include "chromatag/io.hpp"
#include "io/filestorage_text.hpp"

namespace chromatag {
namespace {

constexpr double kMinSizeM = 1e-4, kMaxSizeM = 100;  // the Detector's range

// One entry, {id: N, size: S[, name: ...]}, into `sizes`.
void add_entry(const cv::FileNode& e, const std::string& where, const std::string& list, int index, std::map<int, double>& sizes) {
    const std::string at = where + ": " + list + " entry " + std::to_string(index + 1);
    if (!e.isMap()) throw ReadError(at + " is not {id: N, size: S}");
    const cv::FileNode id = e["id"], size = e["size"];
    if (!id.isInt()) throw ReadError(at + ": id must be a whole number");
    const int tag = static_cast<int>(id);
    if (tag < 0) throw ReadError(at + ": id " + std::to_string(tag) + " is negative");
    if (!size.isReal() && !size.isInt()) throw ReadError(at + " (id " + std::to_string(tag) + "): size must be a number, in metres");
    const double s = static_cast<double>(size);
    if (!(s >= kMinSizeM && s <= kMaxSizeM))
        throw ReadError(at + " (id " + std::to_string(tag) + "): size " + cv::format("%g", s) + " m is not 0.1 mm to 100 m");
    if (!sizes.emplace(tag, s).second) throw ReadError(at + ": id " + std::to_string(tag) + " is given twice");
}

}  // namespace

std::map<int, double> parse_tag_sizes(const std::string& text, const std::string& where) {
    // apriltag_ros's files are plain YAML; OpenCV's reader wants its header.
    const std::string yaml = text.rfind("%YAML", 0) == 0 ? text : "%YAML:1.0\n" + text;
    cv::FileStorage fs;
    io::open_filestorage_yaml(fs, yaml, where, "tag size file", "YAML as apriltag_ros's tags.yaml");
    std::map<int, double> sizes;
    const cv::FileNode standalone = fs["standalone_tags"], bundles = fs["tag_bundles"];
    if (standalone.empty() && bundles.empty())
        throw ReadError(where + ": no standalone_tags (a list of {id: N, size: S}, as apriltag_ros's tags.yaml)");
    if (!standalone.empty() && !standalone.isSeq()) throw ReadError(where + ": standalone_tags must be a list of {id: N, size: S}");
    for (int i = 0; i < static_cast<int>(standalone.size()); ++i) add_entry(standalone[i], where, "standalone_tags", i, sizes);
    // A bundle's layout names its tags' sizes too; their places are not read.
    if (!bundles.empty() && !bundles.isSeq()) throw ReadError(where + ": tag_bundles must be a list");
    for (int b = 0; b < static_cast<int>(bundles.size()); ++b) {
        const cv::FileNode layout = bundles[b]["layout"];
        if (!layout.isSeq()) throw ReadError(where + ": tag_bundles entry " + std::to_string(b + 1) + " has no layout list");
        for (int i = 0; i < static_cast<int>(layout.size()); ++i)
            add_entry(layout[i], where, "tag_bundles " + std::to_string(b + 1) + " layout", i, sizes);
    }
    return sizes;
}

std::map<int, double> read_tag_sizes(const std::filesystem::path& path) {
    return parse_tag_sizes(read_input_text(path, "tag size file"), path.string());
}

}  // namespace chromatag
