#pragma once
// One page of an output file checked against its manifest: what
// verify_file gathers from each page, and the helpers its checks share.
#include <array>
#include <cstddef>
#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "chromatag/detect.hpp"
#include "chromatag/verify.hpp"
#include "common/text.hpp"

namespace chromatag::verify {

using text::format;

// Sums of the colour of every cell, by its bits, to compare with the palette.
struct CellColours {
    std::array<cv::Vec3d, 4> sum{};
    std::array<long, 4> n{};
    void add(const CellColours& o) {
        for (std::size_t i = 0; i < 4; ++i) sum[i] += o.sum[i], n[i] += o.n[i];
    }
};

struct PageOutcome {
    std::vector<TagResult> tags;
    std::vector<std::string> problems;  // the page's own: strangers
    CellColours colours;
};

// Page `index` rendered, its tags detected and each checked against the
// manifest: found once at its place and size, no cell misread, and still
// decoded through the simulations asked for. Throws ReadError if the page
// cannot be rendered.
PageOutcome check_page(const OutputFile& file, std::size_t index, const ChromaFamily& family, Detector& detector,
                       const VerifyOptions& options);

// The page with its detections, and the tags that failed, drawn into
// `folder`. A picture that cannot be written is an error of the run, not a
// problem of the file: it throws OutputError naming the picture.
void annotate_page(const cv::Mat& page, std::size_t index, const std::vector<Detection>& found, double ppm,
                   const std::filesystem::path& file, const std::filesystem::path& folder, PageOutcome& outcome);

}  // namespace chromatag::verify
