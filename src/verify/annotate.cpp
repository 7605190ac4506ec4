// Pictures of checked pages: what the detector found, and where the tags
// that failed should be.
#include <cmath>
#include <cstdint>
#include <vector>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "chromatag/io.hpp"
#include "chromatag/tool_support.hpp"
#include "verify/page_check.hpp"

namespace chromatag::verify {
namespace {

// The file's whole path as one name, so a/sheet.pdf and b/sheet.pdf do not
// write over each other's pictures.
std::string annotation_name(const std::filesystem::path& path) {
    std::string name = std::filesystem::absolute(path).lexically_normal().relative_path().string();
    for (char& c : name)
        if (c == '/' || c == '\\' || c == ' ') c = '_';
    return name;
}

void draw_detections(cv::Mat& img, const std::vector<Detection>& found) {
    for (const Detection& d : found) {
        std::vector<cv::Point> quad;
        for (const auto& c : d.corners) quad.emplace_back(static_cast<int>(std::lround(c.x)), static_cast<int>(std::lround(c.y)));
        cv::polylines(img, quad, true, cv::Scalar(0, 160, 0), 2, cv::LINE_AA);
        cv::circle(img, quad[0], 4, cv::Scalar(255, 0, 0), -1, cv::LINE_AA);  // libapriltag's first corner
        const std::string label = std::to_string(d.a.id) + ":" + (d.b ? std::to_string(d.b->id) : "-");
        cv::putText(img, label, cv::Point(static_cast<int>(d.centre.x) - 20, static_cast<int>(d.centre.y)),
                    cv::FONT_HERSHEY_SIMPLEX, 0.6, cv::Scalar(0, 0, 0), 3, cv::LINE_AA);
        cv::putText(img, label, cv::Point(static_cast<int>(d.centre.x) - 20, static_cast<int>(d.centre.y)),
                    cv::FONT_HERSHEY_SIMPLEX, 0.6, cv::Scalar(255, 255, 255), 1, cv::LINE_AA);
    }
}

// A red square where each failed tag should be, with its first problem.
void draw_failures(cv::Mat& img, const std::vector<TagResult>& tags, double ppm) {
    for (const TagResult& t : tags) {
        if (t.ok()) continue;
        const double half = t.expected.size_mm * ppm / 2;
        const cv::Point c(static_cast<int>(t.expected.centre_x_mm * ppm), static_cast<int>(t.expected.centre_y_mm * ppm));
        cv::rectangle(img, c - cv::Point(static_cast<int>(half), static_cast<int>(half)),
                      c + cv::Point(static_cast<int>(half), static_cast<int>(half)), cv::Scalar(0, 0, 255), 3);
        cv::putText(img, t.problems.front().substr(0, 40), c + cv::Point(static_cast<int>(-half), static_cast<int>(half + 18)),
                    cv::FONT_HERSHEY_SIMPLEX, 0.45, cv::Scalar(0, 0, 255), 1, cv::LINE_AA);
    }
}

}  // namespace

void annotate_page(const cv::Mat& page, std::size_t index, const std::vector<Detection>& found, double ppm,
                   const std::filesystem::path& file, const std::filesystem::path& folder, PageOutcome& outcome) {
    const auto picture = folder / (annotation_name(file) + "-p" + std::to_string(index + 1) + ".png");
    cv::Mat img = page.clone();
    draw_detections(img, found);
    draw_failures(img, outcome.tags, ppm);
    std::vector<std::uint8_t> png;
    try {
        if (!cv::imencode(".png", img, png)) png.clear();
    } catch (const cv::Exception& e) {
        throw OutputError("cannot write the annotated page " + picture.string() + ": " + e.what());
    }
    if (png.empty()) throw OutputError("cannot write the annotated page " + picture.string() + ": not encoded");
    // Whole or not at all, and a picture of an earlier run replaced: the
    // folder is this option's own.
    ensure_directory(folder);
    AtomicFileSet files(/*force=*/true);
    files.add(picture, png);
    files.commit();
}

}  // namespace chromatag::verify
