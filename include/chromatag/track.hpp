#pragma once
// Detection in a sequence (a video, a folder of frames): the tags found in
// one frame seed the next. Each is first confirmed where its motion takes
// it (its corners refitted, its codes read again: no search); one that is
// not is searched for round there. The whole frame is still searched on a
// schedule, so a tag that comes into view (or one lost beyond its window)
// is found within a bounded number of frames; and at once when a quarter
// of the tags are lost together (a cut, a jump, a folder of separate
// views).
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "chromatag/detect.hpp"
#include "chromatag/export.hpp"

namespace chromatag {

struct TrackOptions {
    // The whole frame is searched at least every this many frames: a tag
    // that comes into view while others are tracked is found at most
    // whole_every - 1 frames late. 1: every frame whole (no tracking).
    int whole_every = 8;
    // Around a tag not confirmed, the search reaches this share of its edge
    // beyond its last quad, moved on by its last motion.
    double margin = 0.5;
};

// Throws std::invalid_argument naming the field: whole_every 1..1000,
// margin 0.1..10.
CHROMATAG_EXPORT void check_track_options(const TrackOptions& options);

// How a frame was searched: whole, or its tags confirmed (and searched for
// round them).
enum class Searched { whole, tracked };

// "whole", "tracked".
CHROMATAG_EXPORT const char* to_string(Searched searched);

class CHROMATAG_EXPORT Tracker {
public:
    // The detector is borrowed: it must outlive the tracker.
    explicit Tracker(Detector& detector, TrackOptions options = {});

    // The next frame of the sequence, as Detector::detect; `searched` says
    // how. `stats` are the search's (none on a frame whose tags were all
    // confirmed).
    std::vector<Detection> detect(const cv::Mat& frame, DetectStats* stats = nullptr, Searched* searched = nullptr);

    // Forget the sequence: the next frame is searched whole.
    void reset();

    // Where the next frame would be searched if no tag were confirmed (frame pixels).
    std::vector<cv::Rect> windows() const;

    const TrackOptions& options() const { return options_; }

private:
    struct Track {
        Detection last;
        cv::Point2d motion;  // its centre's move over the last frame
    };
    Detector& detector_;
    TrackOptions options_;
    std::vector<Track> tracks_;
    cv::Size size_;
    int since_whole_ = 0;  // frames since the last whole search
};

}  // namespace chromatag
