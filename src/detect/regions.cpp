#include "detect/regions.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <vector>

#include <opencv2/core/hal/intrin.hpp>
#include <opencv2/imgproc.hpp>

namespace chromatag::detect {
namespace {

constexpr int kTile = 4;    // libapriltag's threshold tile, in decimated pixels
// Tiles around each group: a tile's threshold reads its 3x3 neighbourhood
// of tiles, so one ring gives every tile of the group the threshold the
// whole frame would (a ring tile's own, from fewer neighbours, can only
// span less and be left out, as it would be there).
constexpr int kMargin = 1;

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

// Makes each byte the minimum (in `lo`) and maximum (in `hi`) of the
// `width` bytes from it (a power of two; fewer at the row's end), by
// doubling: a tile's span is then two reads, not a scan of its columns.
// Each pass reads ahead of where it writes, so it can run in place.
void fold_windows(std::uint8_t* lo, std::uint8_t* hi, int n, int width) {
    for (int w = 1; w < width; w *= 2) {
        int x = 0;
#if CV_SIMD
        for (; x + w + cv::v_uint8::nlanes <= n; x += cv::v_uint8::nlanes) {
            const cv::v_uint8 l = cv::v_min(cv::vx_load(lo + x), cv::vx_load(lo + x + w));
            const cv::v_uint8 h = cv::v_max(cv::vx_load(hi + x), cv::vx_load(hi + x + w));
            cv::v_store(lo + x, l);
            cv::v_store(hi + x, h);
        }
#endif
        for (; x + w < n; ++x) lo[x] = std::min(lo[x], lo[x + w]), hi[x] = std::max(hi[x], hi[x + w]);
    }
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
    int window = 1;  // the largest power of two in a tile
    while (2 * window <= tile) window *= 2;
    for (int ty = 0; ty < th; ++ty) {
        std::fill(col_lo.begin(), col_lo.end(), std::uint8_t{255});
        std::fill(col_hi.begin(), col_hi.end(), std::uint8_t{0});
        for (int y = ty * tile; y < std::min(channel.rows, (ty + 1) * tile); y += d)
            column_span(channel.ptr<std::uint8_t>(y), col_lo.data(), col_hi.data(), channel.cols);
        fold_windows(col_lo.data(), col_hi.data(), channel.cols, window);
        std::uint8_t* l = lo.ptr<std::uint8_t>(ty);
        std::uint8_t* h = hi.ptr<std::uint8_t>(ty);
        for (int tx = 0; tx < tw; ++tx) {
            // Two windows from the tile's ends cover it (the last tile may be short).
            const std::size_t x0 = static_cast<std::size_t>(tx * tile);
            const std::size_t x1 = static_cast<std::size_t>(std::max(tx * tile, std::min(channel.cols, (tx + 1) * tile) - window));
            l[tx] = std::min(col_lo[x0], col_lo[x1]);
            h[tx] = std::max(col_hi[x0], col_hi[x1]);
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
    // The outer contours' boxes are the 8-connected groups' boxes (a group
    // in another's hole lies inside the other's box), and cost less than
    // labelling every tile with statistics (docs/benchmarks.md).
    std::vector<std::vector<cv::Point>> contours;
    cv::findContours(searched, contours, cv::RETR_EXTERNAL, cv::CHAIN_APPROX_SIMPLE);
    std::vector<cv::Rect> rects;
    for (const auto& c : contours) {
        const cv::Rect b = cv::boundingRect(c);
        const cv::Rect t(b.x - kMargin, b.y - kMargin, b.width + 2 * kMargin, b.height + 2 * kMargin);
        rects.push_back(cv::Rect(t.x * tile, t.y * tile, t.width * tile, t.height * tile) & whole);
    }
    merge(rects);
    double area = 0;
    for (const cv::Rect& r : rects) area += r.area();
    if (area >= whole_frame_at * whole.area()) return {whole};
    return rects;
}

cv::Rect grown_region(const cv::Rect& region, const cv::Rect& frame, int decimate, double share) {
    const int tile = kTile * decimate;
    const int by = static_cast<int>(std::ceil(share * std::max(region.width, region.height) / tile)) * tile;
    return cv::Rect(region.x - by, region.y - by, region.width + 2 * by, region.height + 2 * by) & frame;
}

std::vector<cv::Rect> search_regions(const cv::Mat& channel, const RegionOptions& options) {
    const cv::Mat known = tile_spans(channel, options.decimate, options.decimate) >= options.min_contrast;
    return regions_of(known, channel.size(), options.decimate, options.whole_frame_at);
}

double channel_noise(const cv::Mat& channel, int row_step) {
    CV_Assert(channel.type() == CV_8UC1 && row_step >= 1);
    int hist[256] = {};
    long n = 0;
    for (int y = 0; y < channel.rows; y += row_step) {
        const std::uint8_t* p = channel.ptr<std::uint8_t>(y);
        for (int x = 0; x + 1 < channel.cols; ++x) ++hist[std::abs(p[x + 1] - p[x])];
        n += std::max(0, channel.cols - 1);
    }
    if (n == 0) return 0;
    long below = 0;
    int median = 0;
    while (median < 255 && 2 * (below + hist[median]) < n) below += hist[median++];
    return 1.4826 / std::sqrt(2.0) * median;
}

void average_decimated(cv::Mat& image, int step) {
    CV_Assert(image.type() == CV_8UC1 && step >= 1);
    if (step == 1) return;
    // The tent of half-width `step` (weights step - |d|; 1 2 1 for step 2),
    // centred on the kept pixel, each way. Its window reaches no other kept
    // pixel, so each is read before it is written, and in place will do.
    const int r = step - 1, norm = step * step * step * step;
    for (int y = 0; y < image.rows; y += step)
        for (int x = 0; x < image.cols; x += step) {
            int sum = 0;
            for (int dy = -r; dy <= r; ++dy) {
                const std::uint8_t* p = image.ptr<std::uint8_t>(std::clamp(y + dy, 0, image.rows - 1));
                int row = 0;
                for (int dx = -r; dx <= r; ++dx) row += (step - std::abs(dx)) * p[std::clamp(x + dx, 0, image.cols - 1)];
                sum += (step - std::abs(dy)) * row;
            }
            image.at<std::uint8_t>(y, x) = static_cast<std::uint8_t>((sum + norm / 2) / norm);
        }
}

}  // namespace chromatag::detect
