#pragma once
// One page of an output file checked against its manifest: what
// verify_file gathers from each page, and the helpers its checks share.
#include <array>
#include <cstddef>
#include <cstdio>
#include <filesystem>
#include <string>
#include <unordered_map>
#include <vector>

#include <opencv2/core.hpp>

#include "chromatag/detect.hpp"
#include "chromatag/verify.hpp"
#include "common/text.hpp"

namespace chromatag::verify {

using text::format;

struct PageOutcome {
    std::vector<TagResult> tags;
    std::vector<std::string> problems;  // the page's own: strangers, a page with no tags
};

// A page's pixels as its cells are checked: the file's own pixels where it
// has them (PNG, at its own resolution), else the page as rendered. Lab as
// the camera sees sRGB, as the palette's targets were computed.
class PagePixels {
public:
    PagePixels(const OutputFile& file, std::size_t index, const cv::Mat& rendered, double rendered_ppm);
    double ppm() const { return ppm_; }
    // How far inside a cell's edge, in pixels, a pixel must lie to be pure:
    // the file's own pixels are the cells' (cells are whole pixels), a
    // rendered page blends a pixel across an edge and may sit up to half a
    // pixel off the nominal grid.
    double inset() const { return native_ ? 0 : 1; }
    // False off the page.
    bool pixel(int x, int y, cv::Vec3b& bgr) const;
    const Lab& lab(const cv::Vec3b& bgr);

private:
    const OutputFile& file_;
    std::size_t index_;
    const cv::Mat& rendered_;
    bool native_ = false;
    double ppm_ = 0;
    CameraView camera_;
    std::unordered_map<std::uint32_t, Lab> labs_;  // a page has few colours
};

// A tag's cells as the page shows them.
struct CellCheck {
    int wrong = 0;                           // cells with a pixel not the colour the code gives them
    std::vector<std::string> wrong_cells;    // the first few, described
    std::array<Lab, 4> measured{};           // mean colour of the cells of each bits value
    std::array<double, 4> delta_e{-1, -1, -1, -1};  // its distance to the palette's target; -1: none measured
    // Of the pixels showing the right colour, by cell bits: the farthest
    // from its target, where it is and what it measures (-1: none).
    std::array<double, 4> worst_delta_e{-1, -1, -1, -1};
    std::array<cv::Point, 4> worst_at{};
    std::array<Lab, 4> worst_lab{};
};
CellCheck check_cells(PagePixels& pixels, const ChromaFamily& family, const Manifest& m, const ManifestTag& t);

// Page `index` rendered, its tags detected and each checked against the
// manifest: found once at its place and size, no cell misread, every cell
// the colour its code gives it, the tag's colours the palette's, and still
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
