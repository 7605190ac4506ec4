#include "detect/regions.hpp"

#include <algorithm>
#include <cstdint>
#include <vector>

#include <opencv2/core/hal/intrin.hpp>
#include <opencv2/imgproc.hpp>

namespace chromatag::detect {
namespace {

constexpr int kTile = 4;    // libapriltag's threshold tile, in decimated pixels
constexpr int kMargin = 2;  // tiles around each region: their neighbourhoods then match the whole frame's

// Folds one row into running column minima and maxima.
void column_span(const std::uint8_t* row, std::uint8_t* lo, std::uint8_t* hi, int n) {
    int x = 0;
#if CV_SIMD
    for (; x + cv::v_uint8::nlanes <= n; x += cv::v_uint8::nlanes) {
        const cv::v_uint8 v = cv::vx_load(row + x);
        cv::v_store(lo + x, cv::v_min(cv::vx_load(lo + x), v));
        cv::v_store(hi + x, cv::v_max(cv::vx_load(hi + x), v));
    }
#endif
    for (; x < n; ++x) lo[x] = std::min(lo[x], row[x]), hi[x] = std::max(hi[x], row[x]);
}

// Unions overlapping rectangles where the union adds little area; merging
// every overlap can chain across a cluttered frame into one rectangle
// covering most of it. Rectangles still overlapping may both hold a tag; the
// detector keeps one of its twin detections.
void merge(std::vector<cv::Rect>& rects) {
    for (bool merged = true; merged;) {
        merged = false;
        for (std::size_t i = 0; i < rects.size() && !merged; ++i)
            for (std::size_t j = i + 1; j < rects.size() && !merged; ++j) {
                const double both = (rects[i] & rects[j]).area();
                if (both == 0) continue;
                const cv::Rect u = rects[i] | rects[j];
                if (u.area() > 1.25 * (rects[i].area() + rects[j].area() - both)) continue;
                rects[i] = u;
                rects.erase(rects.begin() + static_cast<std::ptrdiff_t>(j));
                merged = true;
            }
    }
}

}  // namespace

cv::Mat tile_spans(const cv::Mat& channel, int decimate, int row_step) {
    CV_Assert(channel.type() == CV_8UC1 && decimate >= 1 && row_step >= 1);
    const int d = row_step, tile = kTile * decimate;  // a tile, in frame pixels
    // libapriltag thresholds the decimated image, every decimate-th row and
    // column. Every row_step-th row here, but every column.
    const int tw = (channel.cols + tile - 1) / tile, th = (channel.rows + tile - 1) / tile;
    cv::Mat lo(th, tw, CV_8UC1), hi(th, tw, CV_8UC1);
    std::vector<std::uint8_t> col_lo(static_cast<std::size_t>(channel.cols)), col_hi(col_lo.size());
    for (int ty = 0; ty < th; ++ty) {
        std::fill(col_lo.begin(), col_lo.end(), std::uint8_t{255});
        std::fill(col_hi.begin(), col_hi.end(), std::uint8_t{0});
        for (int y = ty * tile; y < std::min(channel.rows, (ty + 1) * tile); y += d)
            column_span(channel.ptr<std::uint8_t>(y), col_lo.data(), col_hi.data(), channel.cols);
        std::uint8_t* l = lo.ptr<std::uint8_t>(ty);
        std::uint8_t* h = hi.ptr<std::uint8_t>(ty);
        for (int tx = 0; tx < tw; ++tx) {
            const std::ptrdiff_t x0 = tx * tile, x1 = std::min(channel.cols, (tx + 1) * tile);
            l[tx] = *std::min_element(col_lo.begin() + x0, col_lo.begin() + x1);
            h[tx] = *std::max_element(col_hi.begin() + x0, col_hi.begin() + x1);
        }
    }
    // A tile's threshold looks at its 3x3 neighbourhood of tiles.
    const cv::Mat k = cv::getStructuringElement(cv::MORPH_RECT, {3, 3});
    cv::erode(lo, lo, k, {-1, -1}, 1, cv::BORDER_REPLICATE);
    cv::dilate(hi, hi, k, {-1, -1}, 1, cv::BORDER_REPLICATE);
    cv::Mat span;
    cv::subtract(hi, lo, span);
    return span;
}

std::vector<cv::Rect> regions_of(const cv::Mat& searched, cv::Size frame, int decimate, double whole_frame_at) {
    const cv::Rect whole(0, 0, frame.width, frame.height);
    const int tile = kTile * decimate;
    cv::Mat labels, stats, centroids;
    const int n = cv::connectedComponentsWithStats(searched, labels, stats, centroids, 8, CV_32S);
    std::vector<cv::Rect> rects;
    for (int i = 1; i < n; ++i) {
        const cv::Rect t(stats.at<int>(i, cv::CC_STAT_LEFT) - kMargin, stats.at<int>(i, cv::CC_STAT_TOP) - kMargin,
                         stats.at<int>(i, cv::CC_STAT_WIDTH) + 2 * kMargin, stats.at<int>(i, cv::CC_STAT_HEIGHT) + 2 * kMargin);
        rects.push_back(cv::Rect(t.x * tile, t.y * tile, t.width * tile, t.height * tile) & whole);
    }
    merge(rects);
    double area = 0;
    for (const cv::Rect& r : rects) area += r.area();
    if (area >= whole_frame_at * whole.area()) return {whole};
    return rects;
}

std::vector<cv::Rect> search_regions(const cv::Mat& channel, const RegionOptions& options) {
    const cv::Mat known = tile_spans(channel, options.decimate, options.decimate) >= options.min_contrast;
    return regions_of(known, channel.size(), options.decimate, options.whole_frame_at);
}

}  // namespace chromatag::detect
