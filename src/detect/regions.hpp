#pragma once
// Where in a frame libapriltag need look at all. Its threshold leaves out
// every tile whose neighbourhood spans fewer than min_white_black_diff
// levels, and no quad can form there; on the chroma channel that is most of
// a natural scene. The same test, run first, gives the few rectangles that
// hold everything the whole-frame search would find.
#include <vector>

#include <opencv2/core.hpp>

namespace chromatag::detect {

struct RegionOptions {
    int min_contrast = 5;        // libapriltag's qtp.min_white_black_diff
    int decimate = 2;            // libapriltag's quad_decimate (whole numbers only)
    double whole_frame_at = 0.5;  // search the whole frame once the rectangles cover this share of it
};

// Rectangles of `channel`, aligned to libapriltag's threshold tiles so that
// it thresholds them as it would the whole frame, or the whole frame as one;
// none when no tile has the contrast. Two may overlap, and then both may
// hold the same tag.
std::vector<cv::Rect> search_regions(const cv::Mat& channel, const RegionOptions& options);

// `region` grown on every side by `share` of its larger side, in whole
// threshold tiles (so that libapriltag still thresholds it as it would the
// whole frame), within `frame`.
cv::Rect grown_region(const cv::Rect& region, const cv::Rect& frame, int decimate, double share);

// Its two steps. The span of levels in each threshold tile's 3x3
// neighbourhood of tiles (one pixel a tile), from every `row_step`-th row
// and every column: with row_step = decimate, a span at least libapriltag's,
// so the regions hold all it would search; coarser, a faster estimate that
// only the channel's rows at that step need hold:
cv::Mat tile_spans(const cv::Mat& channel, int decimate, int row_step);
// and rectangles around the connected groups of tiles set in `searched`
// (one pixel a tile), in pixels of a frame of `frame`'s size.
std::vector<cv::Rect> regions_of(const cv::Mat& searched, cv::Size frame, int decimate, double whole_frame_at);

}  // namespace chromatag::detect
