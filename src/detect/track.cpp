#include "chromatag/track.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <tuple>

#include "common/text.hpp"

namespace chromatag {
namespace {

double edge_of(const Detection& d) {
    double e = 0;
    for (int i = 0; i < 4; ++i) e = std::max(e, cv::norm(d.corners[static_cast<std::size_t>(i)] - d.corners[static_cast<std::size_t>((i + 1) % 4)]));
    return e;
}

// Rectangles merged until none overlaps another: libapriltag then sees a
// tag near two of them once, whole.
std::vector<cv::Rect> merged(std::vector<cv::Rect> rects) {
    for (bool again = true; again;) {
        again = false;
        for (std::size_t i = 0; i < rects.size() && !again; ++i)
            for (std::size_t j = i + 1; j < rects.size(); ++j)
                if ((rects[i] & rects[j]).area() > 0) {
                    rects[i] |= rects[j];
                    rects.erase(rects.begin() + static_cast<std::ptrdiff_t>(j));
                    again = true;
                    break;
                }
    }
    std::sort(rects.begin(), rects.end(), [](const cv::Rect& a, const cv::Rect& b) { return std::make_pair(a.y, a.x) < std::make_pair(b.y, b.x); });
    return rects;
}

}  // namespace

void check_track_options(const TrackOptions& o) {
    if (o.whole_every < 1 || o.whole_every > 1000)
        throw std::invalid_argument("track option whole_every must be 1 to 1000 (got " + std::to_string(o.whole_every) + ")");
    if (!(o.margin >= 0.1 && o.margin <= 10))  // false for NaN
        throw std::invalid_argument(text::format("track option margin must be 0.1 to 10 (got %g)", o.margin));
}

const char* to_string(Searched s) {
    switch (s) {
    case Searched::whole: return "whole";
    case Searched::tracked: return "tracked";
    }
    return "?";
}

Tracker::Tracker(Detector& detector, TrackOptions options) : detector_(detector), options_(options) { check_track_options(options_); }

void Tracker::reset() {
    tracks_.clear();
    since_whole_ = 0;
}

std::vector<cv::Rect> Tracker::windows() const {
    // Aligned to libapriltag's threshold tiles, so that it thresholds a
    // window as it would the whole frame.
    const float decimate = detector_.options().quad_decimate;
    const int tile = decimate == std::floor(decimate) ? 4 * static_cast<int>(decimate) : 4;
    const cv::Rect frame(0, 0, size_.width, size_.height);
    std::vector<cv::Rect> out;
    for (const Track& t : tracks_) {
        double x0 = std::numeric_limits<double>::max(), y0 = x0, x1 = -x0, y1 = -x0;
        for (const cv::Point2d& p : t.last.corners) {
            x0 = std::min(x0, p.x + t.motion.x), x1 = std::max(x1, p.x + t.motion.x);
            y0 = std::min(y0, p.y + t.motion.y), y1 = std::max(y1, p.y + t.motion.y);
        }
        const double grow = options_.margin * edge_of(t.last);
        const auto down = [&](double v) { return static_cast<int>(std::floor((v - grow) / tile)) * tile; };
        const auto up = [&](double v) { return static_cast<int>(std::ceil((v + grow + 1) / tile)) * tile; };
        const cv::Rect r = cv::Rect(cv::Point(down(x0), down(y0)), cv::Point(up(x1), up(y1))) & frame;
        if (!r.empty()) out.push_back(r);
    }
    return merged(out);
}

std::vector<Detection> Tracker::detect(const cv::Mat& frame, DetectStats* stats, Searched* searched) {
    const bool whole = tracks_.empty() || frame.size() != size_ || since_whole_ + 1 >= options_.whole_every;
    size_ = frame.size();
    std::vector<Detection> found;
    std::vector<int> track_of;  // each found tag's track, -1 for none
    // Each tag a whole search found, its track: the same family and code A,
    // nearest where it was expected.
    const auto match_whole = [this](const std::vector<Detection>& all, std::vector<int>& of) {
        std::vector<bool> taken(tracks_.size(), false);
        for (const Detection& f : all) {
            int best = -1;
            double nearest = std::numeric_limits<double>::max();
            for (std::size_t k = 0; k < tracks_.size(); ++k) {
                const Detection& last = tracks_[k].last;
                if (taken[k] || last.family != f.family || last.a.id != f.a.id) continue;
                if (const double d = cv::norm(f.centre - (last.centre + tracks_[k].motion)); d < nearest) nearest = d, best = static_cast<int>(k);
            }
            if (best >= 0) taken[static_cast<std::size_t>(best)] = true;
            of.push_back(best);
        }
    };
    bool whole_now = whole;
    if (!whole) {
        ++since_whole_;
        // Each tag where its motion takes it, confirmed there without a search.
        std::vector<Detection> expected;
        for (const Track& t : tracks_) {
            Detection e = t.last;
            e.homography = cv::Matx33d(1, 0, t.motion.x, 0, 1, t.motion.y, 0, 0, 1) * e.homography;
            expected.push_back(std::move(e));
        }
        const std::vector<std::optional<Detection>> confirmed = detector_.confirm(frame, expected);
        std::vector<Track> lost;
        for (std::size_t k = 0; k < confirmed.size(); ++k) {
            if (confirmed[k]) {
                found.push_back(*confirmed[k]);
                track_of.push_back(static_cast<int>(k));
            } else {
                lost.push_back(tracks_[k]);
            }
        }
        // The others searched for round where they were expected.
        if (!lost.empty()) {
            std::swap(lost, tracks_);
            const std::vector<cv::Rect> around = windows();
            std::swap(lost, tracks_);
            for (Detection& d : detector_.detect(frame, around, stats)) {
                const bool twin = std::any_of(found.begin(), found.end(), [&](const Detection& f) {
                    return f.family == d.family && f.a.id == d.a.id && cv::norm(f.centre - d.centre) < 0.25 * edge_of(f);
                });
                if (twin) continue;
                int of = -1;
                for (std::size_t k = 0; k < tracks_.size(); ++k)
                    if (!confirmed[k] && tracks_[k].last.family == d.family && tracks_[k].last.a.id == d.a.id) of = static_cast<int>(k);
                found.push_back(std::move(d));
                track_of.push_back(of);
            }
        } else if (stats) {
            *stats = {};
        }
        // A quarter of the tags gone at once is another scene (a cut, a
        // jump, a folder of separate views): searched whole, now.
        const auto tracked = static_cast<std::size_t>(std::count_if(track_of.begin(), track_of.end(), [](int k) { return k >= 0; }));
        if (4 * (tracks_.size() - tracked) > tracks_.size()) {
            found.clear(), track_of.clear();
            whole_now = true;
        }
    }
    if (whole_now) {
        found = detector_.detect(frame, stats);
        since_whole_ = 0;
        match_whole(found, track_of);
    }
    std::vector<Track> next;
    for (std::size_t i = 0; i < found.size(); ++i) {
        Track t{found[i], {}};
        if (track_of[i] >= 0) t.motion = found[i].centre - tracks_[static_cast<std::size_t>(track_of[i])].last.centre;
        next.push_back(std::move(t));
    }
    tracks_ = std::move(next);
    // A stable order, as Detector::detect's.
    const auto key = [](const Detection& d) { return std::make_tuple(d.a.id, d.b ? d.b->id : -1, d.centre.y, d.centre.x); };
    std::sort(found.begin(), found.end(), [&](const Detection& x, const Detection& y) { return key(x) < key(y); });
    if (searched) *searched = whole_now ? Searched::whole : Searched::tracked;
    return found;
}

}  // namespace chromatag
