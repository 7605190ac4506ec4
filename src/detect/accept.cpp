#include "detect/accept.hpp"

#include <algorithm>
#include <cmath>

#include <opencv2/imgproc.hpp>

#include "common/geometry.hpp"
#include "detect/pose.hpp"
#include "detect/refine.hpp"
#include "detect/search.hpp"

namespace chromatag::detect {
namespace {

// b* levels (Lab units) by which a tag reported on code A alone must show
// its quiet zone above its border: a ChromaTag's rings, not a pattern of
// the scene that happens to decode on the a* channel.
constexpr double kMinRingContrast = 4;

// How far (px) a confirmed tag's refit may move its corners and be kept
// without a second refit.
constexpr double kRefitAgainPx = 1;

// The tag's corners in libapriltag's tag coordinates, in its order.
constexpr double kTagCorners[4][2] = {{-1, 1}, {1, 1}, {1, -1}, {-1, -1}};

// Moves a detection onto the homography H and the corners it puts at kTagCorners.
void place(const cv::Matx33d& H, const std::array<cv::Point2d, 4>& corners, Detection& d) {
    d.corners = corners;
    for (int r = 0; r < 3; ++r)
        for (int c = 0; c < 3; ++c) d.homography(r, c) = H(r, c) / H(2, 2);
    d.centre = project(H, 0, 0);
}

// Moves the detection onto the refitted corners and the homography between.
void refine(const cv::Mat& frame, const DetectorOptions& o, int cells, Detection& d) {
    if (!o.refine_corners) return;
    const auto corners = refine_corners(frame, linear_table(o.tone_curve), d.homography, cells, o.camera ? &*o.camera : nullptr);
    if (!corners) return;
    cv::Point2d tag[4], img[4];
    for (int k = 0; k < 4; ++k) tag[k] = {kTagCorners[k][0], kTagCorners[k][1]}, img[k] = (*corners)[static_cast<std::size_t>(k)];
    place(geometry::homography_of(tag, img), *corners, d);
}

}  // namespace

namespace {

// Steps 2-4 for a quad whose code A is read (`d`: its family, code A,
// corners and homography): code B read and its turn checked in chroma
// mode, the corners refitted (unless they are already).
std::optional<Detection> accept_read(Detection d, const ChromaFamily& family, const DetectorOptions& o, const AcceptChannels& channels,
                                     DetectStats& stats, bool refit = true) {
    ++stats.quads_a;
    if (channels.b_star) {
        // Code A as decoded, in H's frame: its cells split b*'s threshold in two.
        const CellGrid a_cells = family.a().render(static_cast<std::uint32_t>(d.a.id));
        double b_contrast = 0;
        const std::optional<ChannelDecode> b = decode_channel(family.b(), *channels.b_star, d.homography, o.max_hamming,
                                                              family.b_quarter_turns(), &a_cells, &b_contrast);
        if (b && b->rotation != family.b_quarter_turns()) {
            ++stats.rejected_rotation;
            return std::nullopt;
        }
        if (b) {
            d.b = b->read;
        } else if (o.pairs_only || !(b_contrast >= kMinRingContrast)) {
            ++stats.rejected_b;
            return std::nullopt;
        } else {
            ++stats.a_only;
        }
    }
    if (refit) refine(channels.frame, o, family.a().width_at_border(), d);
    return d;
}

}  // namespace

std::optional<Detection> accept_code_a(const apriltag_detection_t* det, const ChromaFamily& family, const DetectorOptions& o,
                                       const AcceptChannels& channels, DetectStats& stats) {
    Detection d;
    d.family = family.name();
    d.a = {det->id, det->hamming, det->decision_margin};
    for (int k = 0; k < 4; ++k) d.corners[static_cast<std::size_t>(k)] = {det->p[k][0], det->p[k][1]};
    d.centre = {det->c[0], det->c[1]};
    d.homography = homography(det);
    return accept_read(std::move(d), family, o, channels, stats);
}

std::optional<Detection> confirm_code_a(const cv::Matx33d& H, int id, const ChromaFamily& family, const DetectorOptions& o,
                                        const PixelChannel& code_a, const AcceptChannels& channels) {
    if (!o.refine_corners) return std::nullopt;  // nothing then places the quad
    Detection d;
    d.family = family.name();
    d.homography = H;
    // The refit places the quad, and the codes are read on it. Its profiles
    // lie across the edges it starts from: from a start more than
    // kRefitAgainPx off, once more from where it ended, as near as a quad
    // libapriltag fitted would start it.
    for (int round = 0; round < 2; ++round) {
        const auto corners = refine_corners(channels.frame, linear_table(o.tone_curve), d.homography, family.a().width_at_border(),
                                            o.camera ? &*o.camera : nullptr);
        if (!corners) return std::nullopt;
        cv::Point2d tag[4], img[4];
        double moved = 0;
        for (int k = 0; k < 4; ++k) {
            tag[k] = {kTagCorners[k][0], kTagCorners[k][1]}, img[k] = (*corners)[static_cast<std::size_t>(k)];
            moved = std::max(moved, cv::norm(img[k] - project(d.homography, tag[k].x, tag[k].y)));
        }
        place(geometry::homography_of(tag, img), *corners, d);
        if (moved <= kRefitAgainPx) break;
    }
    const std::optional<ChannelDecode> a = decode_channel(family.a(), code_a, d.homography, o.max_hamming, 0);
    if (!a || a->rotation != 0 || a->read.id != id) return std::nullopt;
    d.a = a->read;
    DetectStats unused;  // a confirmed tag is no quad of the search
    return accept_read(std::move(d), family, o, channels, unused, false);
}

std::optional<Detection> accept_code_b(const apriltag_detection_t* det, const ChromaFamily& family, const DetectorOptions& o,
                                       const PixelChannel& green, const cv::Mat& frame, DetectStats& stats) {
    const int turns = (4 - family.b_quarter_turns()) % 4;  // code A as code B's frame sees it
    const CellGrid b_cells = family.b().render(static_cast<std::uint32_t>(det->id));
    const cv::Matx33d Hb = homography(det);
    const std::optional<ChannelDecode> a = decode_channel(family.a(), green, Hb, o.max_hamming, turns, &b_cells);
    if (!a || a->rotation != turns) return std::nullopt;
    // Code A's cell p lies where code B's frame has p turned `rotation` times.
    const int w = family.total_width();
    const cv::Point cells[4] = {{0, 0}, {w - 1, 0}, {w - 1, w - 1}, {0, w - 1}};
    cv::Point2f from[4], to[4];
    for (int k = 0; k < 4; ++k) {
        const auto [tx, ty] = turn_cell(cells[k].x, cells[k].y, w, a->rotation);
        const cv::Point2d f = cell_centre(family.a(), cells[k].x, cells[k].y), t = cell_centre(family.a(), tx, ty);
        from[k] = cv::Point2f(static_cast<float>(f.x), static_cast<float>(f.y));
        to[k] = cv::Point2f(static_cast<float>(t.x), static_cast<float>(t.y));
    }
    const cv::Matx33d Ha = Hb * cv::Matx33d(cv::getPerspectiveTransform(from, to));
    Detection d;
    d.family = family.name();
    d.a = a->read;
    d.b = CodeRead{det->id, det->hamming, det->decision_margin};
    std::array<cv::Point2d, 4> corners;
    for (int k = 0; k < 4; ++k) corners[static_cast<std::size_t>(k)] = project(Ha, kTagCorners[k][0], kTagCorners[k][1]);
    place(Ha, corners, d);
    refine(frame, o, det->family->width_at_border, d);
    ++stats.found_by_code_b;
    return d;
}

void report(Detection& d, const DetectorOptions& o) {
    // OpenCV's pixel convention from libapriltag's: half a pixel back.
    const cv::Matx33d back(1, 0, -0.5, 0, 1, -0.5, 0, 0, 1);
    for (cv::Point2d& c : d.corners) c -= cv::Point2d(0.5, 0.5);
    d.centre -= cv::Point2d(0.5, 0.5);
    d.homography = back * d.homography;
    const auto sized = o.tag_sizes_m.find(d.a.id);
    const double size = sized != o.tag_sizes_m.end() ? sized->second : o.tag_size_m;
    if (!o.camera || size <= 0) return;
    PoseResult p = tag_pose(d.corners, *o.camera, size);
    d.pose = std::move(p.pose);
    d.no_pose = std::move(p.why_not);
}

}  // namespace chromatag::detect
