#pragma once
// libapriltag on a channel's regions: its detector structs (engines), one
// region's search, and many regions shared out among the engines.
#include <memory>
#include <vector>

#include <apriltag/apriltag.h>
#include <opencv2/core.hpp>

#include "chromatag/detect.hpp"
#include "tags/family_data.hpp"

namespace chromatag::detect {

// No tag fits in a frame of a few pixels, and libapriltag crashes on one:
// frames and regions narrower than this are not searched (pixels a side).
inline constexpr int kMinFrame = 16;

// One libapriltag detector and the family copies it decodes with (each
// needs its own: see FamilyData::instance), one a family as
// apriltag_detector_add_family takes them: one quad search, every family
// decoded in each quad.
struct Engine {
    std::vector<FamilyData::Instance> families;
    apriltag_detector_t* td = nullptr;
    Engine(const std::vector<const Family*>& fs, const DetectorOptions& o, int threads);
    Engine(const Engine&) = delete;
    Engine& operator=(const Engine&) = delete;
    ~Engine();  // the detector before the family it points into
};

// The first engine searches a whole frame on all the threads; with more
// than one thread, regions are searched side by side, one engine and one
// thread each (libapriltag's own threads cost more than they save on a
// small region: measured, docs/benchmarks.md).
using Engines = std::vector<std::unique_ptr<Engine>>;
Engines make_engines(const std::vector<const Family*>& families, const DetectorOptions& options);

// libapriltag's result lists, freed with the object.
struct Found {
    std::vector<zarray_t*> lists;
    std::vector<apriltag_detection_t*> all;  // in frame coordinates, one of each tag
    std::vector<cv::Rect> undecoded;         // regions where quads formed and none decoded
    int regions = 0;                         // regions searched (kMinFrame a side or more)
    double searched = 0;                     // their share of the frame
    int averaged = 0;                        // of them, searched on block means
    Found() = default;
    Found(Found&&) noexcept = default;  // a moved-from vector is empty: the lists are freed once
    Found(const Found&) = delete;
    Found& operator=(const Found&) = delete;
    ~Found();
};

// How a channel's regions are searched.
struct SearchSettings {
    int upsample = 1;              // each region at this many times its size, bilinear
    int average = 0;               // whole decimation >= 2: noisy regions on block means (average_decimated)
    bool full_resolution = false;  // libapriltag's decimation off, the engines as they were after
};

// Every region of `channel` (its frame's size) on the engines, detections
// moved back into frame coordinates; a tag two overlapping regions both
// hold is kept once.
Found search(const Engines& engines, const cv::Mat& channel, std::vector<cv::Rect> regions, const SearchSettings& settings);

// libapriltag's homography of a detection.
cv::Matx33d homography(const apriltag_detection_t* det);

}  // namespace chromatag::detect
