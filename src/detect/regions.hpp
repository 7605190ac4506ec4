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

// The channel's noise, in levels: a robust estimate of its standard
// deviation from the median absolute difference of horizontally adjacent
// pixels (1.4826 / sqrt(2) times it), on every `row_step`-th row. Edges are
// a minority of the differences even in a tag's region, so the median
// reads the flat areas: 0 on clean, blurred or compressed captures, several
// levels where the sensor's noise shows.
double channel_noise(const cv::Mat& channel, int row_step);

// libapriltag's decimation by `step` keeps pixel (step i, step j) and drops
// the rest. Each kept pixel of `image` becomes a weighted mean of the pixels
// around it (in place): the tent of half-width `step`, centred on it (1 2 1
// each way for step 2, 0.375 of the noise), the low-pass a decimation
// wants, so the quad search sees the neighbourhood's level rather than one
// noisy pixel of it. The other pixels, which libapriltag's decoder and
// edge refinement also read, are left as they are.
void average_decimated(cv::Mat& image, int step);

}  // namespace chromatag::detect
