#pragma once
// Checking what was found against what a file says it carries.
#include <filesystem>
#include <string>
#include <vector>

#include "chromatag/detect.hpp"
#include "chromatag/tag.hpp"

namespace chromatag {

// What one page of an output file says it carries (its manifest).
struct PageManifest {
    std::string family;
    double tag_size_mm = 0;
    std::vector<TagSpec> tags;
};

// Reads the manifest a PNG written by render_png carries. Throws
// std::runtime_error naming the file when it has none or it is unreadable.
PageManifest read_png_manifest(const std::filesystem::path& png);

struct CheckResult {
    bool ok = false;
    std::vector<std::string> problems;  // one line each, empty when ok
};

// Every expected tag found exactly once with its id pair (b* 180 degrees
// from a*, which the detector enforces), nothing else found, and no cell
// misread: a file straight from the generator decodes with hamming
// distance at most `max_hamming` (0 by default) on both channels.
CheckResult check_detections(const std::vector<TagSpec>& expected, const std::vector<Detection>& found,
                             int max_hamming = 0);

}  // namespace chromatag
