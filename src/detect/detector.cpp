#include "chromatag/detect.hpp"

#include <apriltag/apriltag.h>
#include <apriltag/apriltag_pose.h>

#include <algorithm>
#include <array>
#include <cstdlib>
#include <cmath>
#include <stdexcept>
#include <tuple>
#include <utility>

#include <opencv2/core/utility.hpp>
#include <opencv2/imgproc.hpp>

#include "detect/channels.hpp"
#include "detect/decode.hpp"
#include "detect/refine.hpp"
#include "detect/regions.hpp"
#include "tags/family_data.hpp"

namespace chromatag {

namespace detect {

// One libapriltag detector and the family copy it decodes with (each needs
// its own: see FamilyData::instance).
struct Engine {
    FamilyData::Instance family;
    apriltag_detector_t* td = nullptr;
    Engine(const Family& f, const DetectorOptions& o, int threads) : family(FamilyData::instance(f)), td(apriltag_detector_create()) {
        apriltag_detector_add_family_bits(td, family.get(), o.max_hamming);
        td->nthreads = threads;
        td->quad_decimate = o.quad_decimate;
        td->quad_sigma = o.quad_sigma;
        td->refine_edges = o.refine_edges;
        td->decode_sharpening = o.decode_sharpening;
        if (o.min_white_black_diff) td->qtp.min_white_black_diff = *o.min_white_black_diff;
        else if (o.mode == DetectMode::chroma) td->qtp.min_white_black_diff = kChromaMinWhiteBlackDiff;
    }
    Engine(const Engine&) = delete;
    Engine& operator=(const Engine&) = delete;
    ~Engine() { apriltag_detector_destroy(td); }  // before the family it points into
};

}  // namespace detect

// The first engine searches a whole frame on all the threads; with more
// than one thread, regions are searched side by side, one engine and one
// thread each (libapriltag's own threads cost more than they save on a
// small region: measured, docs/benchmarks.md).
struct Detector::Impl {
    std::vector<std::unique_ptr<detect::Engine>> engines;
    // Code B's search (search_code_b), when code B's family is not code A's.
    std::vector<std::unique_ptr<detect::Engine>> b_engines;
};

namespace {
// What a pose accepts: a camera's focal length and principal point in
// pixels, and a tag's size.
constexpr double kMinFocalPx = 1, kMaxCameraPx = 1e6;
constexpr double kMinTagSizeM = 1e-4, kMaxTagSizeM = 100;
}  // namespace

Detector::Detector(const ChromaFamily& family, DetectorOptions options)
    : family_(family), options_(options), impl_(std::make_unique<Impl>()) {
    if (options_.threads < 1) throw std::invalid_argument("detector threads must be at least 1");
    if (options_.max_hamming < 0 || options_.max_hamming > 3)
        throw std::invalid_argument("max hamming must be 0..3 (libapriltag corrects at most 3 bits)");
    if (options_.min_white_black_diff && (*options_.min_white_black_diff < 0 || *options_.min_white_black_diff > 255))
        throw std::invalid_argument("min white-black difference must be 0..255 levels");
    if (options_.region_min_diff && (*options_.region_min_diff < 0 || *options_.region_min_diff > 255))
        throw std::invalid_argument("region contrast floor must be 0..255 levels");
    if (options_.upsample != 1 && options_.upsample != 2) throw std::invalid_argument("upsample must be 1 or 2");
    // NaN passes a range test written as two comparisons that fail: these
    // are written to pass only a number in range.
    if (!(options_.quad_decimate >= 1 && options_.quad_decimate <= 8))
        throw std::invalid_argument("quad decimation must be a number from 1 to 8");
    if (!(options_.quad_sigma >= 0 && options_.quad_sigma <= 10))
        throw std::invalid_argument("quad blur sigma must be a number from 0 to 10");
    if (!(options_.decode_sharpening >= 0 && options_.decode_sharpening <= 10))
        throw std::invalid_argument("decode sharpening must be a number from 0 to 10");
    if (options_.camera) {
        // Bounds, not only signs: libapriltag's pose code asserts (and
        // aborts) on infinite or extreme values, and a finite 1e300 is no
        // camera either.
        const CameraIntrinsics& k = *options_.camera;
        const auto in = [](double v, double lo, double hi) { return v >= lo && v <= hi; };  // false for NaN
        if (!in(k.fx, kMinFocalPx, kMaxCameraPx) || !in(k.fy, kMinFocalPx, kMaxCameraPx))
            throw std::invalid_argument("camera focal lengths fx and fy must be " + std::to_string(static_cast<int>(kMinFocalPx)) +
                                        " to " + std::to_string(static_cast<int>(kMaxCameraPx)) + " pixels");
        if (!(k.cx > 0 && k.cx <= kMaxCameraPx) || !(k.cy > 0 && k.cy <= kMaxCameraPx))
            throw std::invalid_argument("camera principal point cx and cy must be positive and at most " +
                                        std::to_string(static_cast<int>(kMaxCameraPx)) + " pixels");
        if (!in(options_.tag_size_m, kMinTagSizeM, kMaxTagSizeM))
            throw std::invalid_argument("a pose needs the tag size, 0.1 mm to 100 m");
    }
    const auto engines_for = [&](const Family& f, std::vector<std::unique_ptr<detect::Engine>>& engines) {
        engines.push_back(std::make_unique<detect::Engine>(f, options_, options_.threads));
        if (options_.search_regions && options_.threads > 1)
            for (int i = 0; i < options_.threads; ++i) engines.push_back(std::make_unique<detect::Engine>(f, options_, 1));
    };
    engines_for(family.a(), impl_->engines);
    if (options_.mode == DetectMode::chroma && options_.search_code_b && &family.b() != &family.a())
        engines_for(family.b(), impl_->b_engines);
}

Detector::~Detector() = default;

namespace {

constexpr int kMinFrame = 16;  // pixels a side; libapriltag crashes on frames of a few
// b* levels (Lab units) by which a tag reported on code A alone must show
// its quiet zone above its border: a ChromaTag's rings, not a pattern of
// the scene that happens to decode on the a* channel.
constexpr double kMinRingContrast = 4;
// Channel noise (levels, channel_noise) from which a region's decimated
// pixels are block means rather than single pixels. The 8-bit encode, JPEG
// and blur leave at most about 1 level (the estimate moves in steps of
// 1.05); sensor noise of 0.01-0.04 of full scale gives 2-7 on the opponent
// channel. Averaging a clean region only blurs it: blurred and tilted tags
// are lost that way (docs/method.md).
constexpr double kMinAveragedNoise = 2;
// The largest undecoded region searched again without decimation, in
// decimated pixels a side: 128 px at quad_decimate 2 holds a tag of 40 px
// turned 45 degrees with its ring and a tile round it, and tags of 40 px
// and more decode decimated (docs/benchmarks.md, the JPEG sweep).
constexpr int kMaxUndecimatedSide = 64;
// The narrowest region code B's search looks at, in decimated pixels a
// side: five threshold tiles. The region test adds a tile each side of what
// has contrast, so a narrower one holds at most three tiles of tag and
// ring: a tag under 20 px at quad_decimate 2, under 1.25 decimated pixels a
// cell, which no decimated search finds. Most of a scene's small regions
// are narrower.
constexpr int kMinCodeBSide = 20;

// libapriltag allocates each matrix in one block (a flexible array), and
// does not export matd_destroy.
void free_matrix(matd_t* m) { std::free(m); }

Pose pose_of(apriltag_detection_t* det, const CameraIntrinsics& k, double size_m) {
    apriltag_detection_info_t info{det, size_m, k.fx, k.fy, k.cx, k.cy};
    apriltag_pose_t pose{};
    Pose out;
    out.error = estimate_tag_pose(&info, &pose);
    for (int r = 0; r < 3; ++r) {
        for (int c = 0; c < 3; ++c) out.R(r, c) = MATD_EL(pose.R, r, c);
        out.t[r] = MATD_EL(pose.t, r, 0);
    }
    free_matrix(pose.R);
    free_matrix(pose.t);
    return out;
}

cv::Matx33d homography(const apriltag_detection_t* det) {
    cv::Matx33d H;
    for (int r = 0; r < 3; ++r)
        for (int c = 0; c < 3; ++c) H(r, c) = MATD_EL(det->H, r, c);
    return H;
}

// The tag's corners in libapriltag's tag coordinates, in its order.
constexpr double kTagCorners[4][2] = {{-1, 1}, {1, 1}, {1, -1}, {-1, -1}};

// Moves a detection, ours and libapriltag's (whose pose reads it), onto the
// homography H and the corners it puts at kTagCorners.
void place(apriltag_detection_t* det, const cv::Matx33d& H, const std::array<cv::Point2d, 4>& corners, Detection& d) {
    for (int k = 0; k < 4; ++k) {
        d.corners[static_cast<std::size_t>(k)] = corners[static_cast<std::size_t>(k)];
        det->p[k][0] = corners[static_cast<std::size_t>(k)].x;
        det->p[k][1] = corners[static_cast<std::size_t>(k)].y;
    }
    for (int r = 0; r < 3; ++r)
        for (int c = 0; c < 3; ++c) MATD_EL(det->H, r, c) = H(r, c) / H(2, 2);
    d.centre = detect::project(H, 0, 0);
    det->c[0] = d.centre.x, det->c[1] = d.centre.y;
}

// Moves the detection onto the refitted corners and the homography between.
void refine(apriltag_detection_t* det, const cv::Mat& channel, Detection& d) {
    const int cells = det->family->width_at_border;
    const auto corners = detect::refine_corners(channel, homography(det), cells);
    if (!corners) return;
    cv::Point2f tag[4], img[4];
    for (int k = 0; k < 4; ++k) {
        tag[k] = cv::Point2f(static_cast<float>(kTagCorners[k][0]), static_cast<float>(kTagCorners[k][1]));
        img[k] = cv::Point2f(static_cast<float>((*corners)[static_cast<std::size_t>(k)].x),
                             static_cast<float>((*corners)[static_cast<std::size_t>(k)].y));
    }
    place(det, cv::Matx33d(cv::getPerspectiveTransform(tag, img, cv::DECOMP_SVD)), *corners, d);
}

// Moves a detection made in a region whose corner is `at` into the frame.
void shift(apriltag_detection_t* det, cv::Point at) {
    for (auto& p : det->p) p[0] += at.x, p[1] += at.y;
    det->c[0] += at.x, det->c[1] += at.y;
    for (int c = 0; c < 3; ++c) {
        MATD_EL(det->H, 0, c) += at.x * MATD_EL(det->H, 2, c);
        MATD_EL(det->H, 1, c) += at.y * MATD_EL(det->H, 2, c);
    }
}

// libapriltag's result lists, freed with the detector's frame.
struct Found {
    std::vector<zarray_t*> lists;
    std::vector<apriltag_detection_t*> all;
    // The regions where libapriltag formed quads and decoded none of them.
    std::vector<cv::Rect> undecoded;
    // The same tag seen from two overlapping regions.
    bool has_twin(const apriltag_detection_t* det) const {
        return std::any_of(all.begin(), all.end(), [&](const apriltag_detection_t* o) {
            return o->id == det->id && std::hypot(o->c[0] - det->c[0], o->c[1] - det->c[1]) < 1.0;
        });
    }
    Found() = default;
    Found(Found&&) noexcept = default;  // a moved-from vector is empty: the lists are freed once
    Found(const Found&) = delete;
    Found& operator=(const Found&) = delete;
    ~Found() {
        for (zarray_t* z : lists) apriltag_detections_destroy(z);
    }
};

// Scales a detection made on an image `k` times the frame's size back to it
// (pixel i spanning [i, i+1) in both).
void scale_down(apriltag_detection_t* det, double k) {
    for (auto& p : det->p) p[0] /= k, p[1] /= k;
    det->c[0] /= k, det->c[1] /= k;
    for (int c = 0; c < 3; ++c) MATD_EL(det->H, 0, c) /= k, MATD_EL(det->H, 1, c) /= k;
}

// libapriltag on one region, a view into the channel (or the region scaled
// `upsample` times, bilinear), its results moved back into frame
// coordinates. (`channel` by value: a header, whose pixels libapriltag
// reads through a non-const pointer.)
// `undecoded` is set when libapriltag formed quads there but decoded none.
// With `average` (whole-number decimation of 2 or more), a
// region whose noise reaches kMinAveragedNoise is handed to libapriltag
// with each pixel its decimation keeps made the tent mean round it
// (average_decimated); `averaged` says whether it was.
zarray_t* search_one(apriltag_detector_t* td, cv::Mat channel, const cv::Rect& r, int upsample, int average, bool& undecoded,
                     bool& averaged) {
    cv::Mat view = channel(r);
    if (upsample > 1) cv::resize(channel(r), view, {}, upsample, upsample, cv::INTER_LINEAR);
    // On every fourth row the decimation keeps: still a thousand differences
    // or more in a tag's region, for a quarter of the time every row took.
    averaged = average > 1 && detect::channel_noise(view, 4 * average) >= kMinAveragedNoise;
    if (averaged) {
        if (upsample == 1) view = view.clone();  // the frame's channel stays as it is, for the refit
        detect::average_decimated(view, average);
    }
    image_u8_t im{view.cols, view.rows, static_cast<std::int32_t>(view.step[0]), view.data};
    zarray_t* z = apriltag_detector_detect(td, &im);
    undecoded = td->nquads > 0 && zarray_size(z) == 0;
    for (int i = 0; i < zarray_size(z); ++i) {
        apriltag_detection_t* det = nullptr;
        zarray_get(z, i, &det);
        if (upsample > 1) scale_down(det, upsample);
        shift(det, r.tl());  // by nothing for the whole frame
    }
    return z;
}

// Every region, the whole frame on the first engine; regions shared out
// among the others, largest first to the least loaded, and searched side by
// side.
Found search(const std::vector<std::unique_ptr<detect::Engine>>& engines, const cv::Mat& channel, std::vector<cv::Rect> regions,
             int upsample, int average, DetectStats& stats) {
    const cv::Rect whole(0, 0, channel.cols, channel.rows);
    std::erase_if(regions, [](const cv::Rect& r) { return r.width < kMinFrame || r.height < kMinFrame; });
    for (const cv::Rect& r : regions) stats.searched += static_cast<double>(r.area()) / whole.area();
    Found found;
    const bool side_by_side = engines.size() > 1 && !(regions.size() == 1 && regions[0] == whole);
    if (!side_by_side) {
        for (const cv::Rect& r : regions) {
            bool undecoded = false, averaged = false;
            found.lists.push_back(search_one(engines[0]->td, channel, r, upsample, average, undecoded, averaged));
            if (undecoded) found.undecoded.push_back(r);
            stats.averaged += averaged;
        }
    } else {
        const std::size_t n = std::min(engines.size() - 1, regions.size());
        std::sort(regions.begin(), regions.end(), [](const cv::Rect& a, const cv::Rect& b) { return a.area() > b.area(); });
        std::vector<std::vector<cv::Rect>> share(n);
        std::vector<double> load(n, 0);
        for (const cv::Rect& r : regions) {
            const std::size_t k = static_cast<std::size_t>(std::min_element(load.begin(), load.end()) - load.begin());
            share[k].push_back(r);
            load[k] += r.area();
        }
        std::vector<std::vector<zarray_t*>> lists(n);
        std::vector<std::vector<cv::Rect>> undecoded(n);
        std::vector<int> averaged(n, 0);
        cv::parallel_for_(cv::Range(0, static_cast<int>(n)), [&](const cv::Range& range) {
            for (int k = range.start; k < range.end; ++k)
                for (const cv::Rect& r : share[static_cast<std::size_t>(k)]) {
                    const std::size_t e = static_cast<std::size_t>(k);
                    bool u = false, av = false;
                    lists[e].push_back(search_one(engines[e + 1]->td, channel, r, upsample, average, u, av));
                    if (u) undecoded[e].push_back(r);
                    averaged[e] += av;
                }
        }, static_cast<double>(n));
        for (const auto& l : lists) found.lists.insert(found.lists.end(), l.begin(), l.end());
        for (const auto& u : undecoded) found.undecoded.insert(found.undecoded.end(), u.begin(), u.end());
        for (int a : averaged) stats.averaged += a;
    }
    for (zarray_t* z : found.lists)
        for (int i = 0; i < zarray_size(z); ++i) {
            apriltag_detection_t* det = nullptr;
            zarray_get(z, i, &det);
            if (!found.has_twin(det)) found.all.push_back(det);
        }
    return found;
}

// search() with libapriltag's decimation off, the engines as they were after.
Found search_undecimated(const std::vector<std::unique_ptr<detect::Engine>>& engines, const cv::Mat& channel,
                         const std::vector<cv::Rect>& regions, int upsample, DetectStats& stats) {
    struct Restore {
        const std::vector<std::unique_ptr<detect::Engine>>& engines;
        const float decimate = engines[0]->td->quad_decimate;
        ~Restore() {
            for (const auto& e : engines) e->td->quad_decimate = decimate;
        }
    } restore{engines};
    for (const auto& e : engines) e->td->quad_decimate = 1;
    return search(engines, channel, regions, upsample, 0, stats);
}

// Chroma mode's channel and the regions to search. The region test reads
// every other row libapriltag's decimation at `step` keeps (a tag has
// contrast throughout); the channel is then computed in full only inside
// the regions. `step` 0: the whole frame, no test.
cv::Mat chroma_channel(const cv::Mat& bgr, detect::ChannelRow row, int step, int min_diff, int threads, std::vector<cv::Rect>& regions) {
    const cv::Rect whole(0, 0, bgr.cols, bgr.rows);
    regions = {whole};
    cv::Mat channel;
    const int row_step = 2 * step;  // the rows the region test computes
    if (step > 0) {
        channel = cv::Mat(bgr.size(), CV_8UC1, cv::Scalar(128));  // neutral where it is not computed
        for (int y = 0; y < bgr.rows; y += row_step) row(bgr.ptr<std::uint8_t>(y), channel.ptr<std::uint8_t>(y), bgr.cols);
        regions = detect::regions_of(detect::tile_spans(channel, step, row_step) >= min_diff, bgr.size(), step, 0.5);
    }
    if (regions.size() == 1 && regions[0] == whole) return detect::whole_channel(bgr, row, threads);
    for (const cv::Rect& r : regions) detect::fill_channel(bgr, r, row, channel, row_step);
    return channel;
}

// What one of libapriltag's detections becomes: a Detection, or nothing
// (counted in `stats`). In chroma mode (`b_star` given) code B is read,
// its turn checked, and the corners refitted on `channel`.
std::optional<Detection> accept(apriltag_detection_t* det, const ChromaFamily& family, const DetectorOptions& o,
                                const detect::PixelChannel* b_star, const cv::Mat& channel, DetectStats& stats) {
    ++stats.quads_a;
    Detection d;
    d.family = family.name();
    d.a = {det->id, det->hamming, det->decision_margin};
    for (int k = 0; k < 4; ++k) d.corners[static_cast<std::size_t>(k)] = {det->p[k][0], det->p[k][1]};
    d.centre = {det->c[0], det->c[1]};
    if (b_star) {
        // Code A as decoded, in H's frame: its cells split b*'s threshold in two.
        const CellGrid a_cells = family.a().render(static_cast<std::uint32_t>(det->id));
        double b_contrast = 0;
        const std::optional<detect::ChannelDecode> b = detect::decode_channel(
            family.b(), *b_star, homography(det), o.max_hamming, family.b_quarter_turns(), &a_cells, &b_contrast);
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
        if (o.refine_corners) refine(det, channel, d);
    }
    if (o.camera) d.pose = pose_of(det, *o.camera, o.tag_size_m);
    return d;
}

// Code B's search (search_code_b): libapriltag's detection of code B
// becomes a Detection once code A is read inside it, within each group of
// cells code B's bit makes, on `green` (the inverted green), turned from
// code B as the family says. The detection is moved onto code A's frame
// (corners in libapriltag's order for code A), refitted on `channel`.
std::optional<Detection> accept_code_b(apriltag_detection_t* det, const ChromaFamily& family, const DetectorOptions& o,
                                       const detect::PixelChannel& green, const cv::Mat& channel, DetectStats& stats) {
    const int turns = (4 - family.b_quarter_turns()) % 4;  // code A as code B's frame sees it
    const CellGrid b_cells = family.b().render(static_cast<std::uint32_t>(det->id));
    const cv::Matx33d Hb = homography(det);
    const std::optional<detect::ChannelDecode> a = detect::decode_channel(family.a(), green, Hb, o.max_hamming, turns, &b_cells);
    if (!a || a->rotation != turns) return std::nullopt;
    // Code A's cell p lies where code B's frame has p turned `rotation` times.
    const int w = family.total_width();
    const cv::Point cells[4] = {{0, 0}, {w - 1, 0}, {w - 1, w - 1}, {0, w - 1}};
    cv::Point2f from[4], to[4];
    for (int k = 0; k < 4; ++k) {
        const auto [tx, ty] = turn_cell(cells[k].x, cells[k].y, w, a->rotation);
        const cv::Point2d f = detect::cell_centre(family.a(), cells[k].x, cells[k].y), t = detect::cell_centre(family.a(), tx, ty);
        from[k] = cv::Point2f(static_cast<float>(f.x), static_cast<float>(f.y));
        to[k] = cv::Point2f(static_cast<float>(t.x), static_cast<float>(t.y));
    }
    const cv::Matx33d Ha = Hb * cv::Matx33d(cv::getPerspectiveTransform(from, to));
    Detection d;
    d.family = family.name();
    d.a = a->read;
    d.b = CodeRead{det->id, det->hamming, det->decision_margin};
    det->id = a->read.id;
    det->hamming = a->read.hamming;
    det->decision_margin = static_cast<float>(a->read.margin);
    std::array<cv::Point2d, 4> corners;
    for (int k = 0; k < 4; ++k) corners[static_cast<std::size_t>(k)] = detect::project(Ha, kTagCorners[k][0], kTagCorners[k][1]);
    place(det, Ha, corners, d);
    if (o.refine_corners) refine(det, channel, d);
    if (o.camera) d.pose = pose_of(det, *o.camera, o.tag_size_m);
    ++stats.found_by_code_b;
    return d;
}

}  // namespace

std::vector<Detection> Detector::detect(const cv::Mat& frame, DetectStats* stats) {
    if (frame.empty()) throw std::invalid_argument("empty frame");
    if (frame.depth() != CV_8U) throw std::invalid_argument("frame must be 8 bits a channel");
    cv::Mat bgr = frame;
    if (frame.channels() == 4) cv::cvtColor(frame, bgr, cv::COLOR_BGRA2BGR);
    const bool chroma = options_.mode == DetectMode::chroma;
    if (chroma && bgr.channels() != 3) throw std::invalid_argument("ChromaTag detection needs a colour frame");
    // No tag fits in a frame of a few pixels (and libapriltag crashes on one).
    if (frame.cols < kMinFrame || frame.rows < kMinFrame) {
        if (stats) *stats = {};
        return {};
    }

    const int min_diff = options_.region_min_diff.value_or(impl_->engines[0]->td->qtp.min_white_black_diff);
    const bool regions_on = options_.search_regions && options_.quad_decimate == std::floor(options_.quad_decimate);
    const int step = static_cast<int>(options_.quad_decimate);
    const cv::Rect whole(0, 0, bgr.cols, bgr.rows);
    std::vector<cv::Rect> regions{whole};
    cv::Mat channel;
    if (!chroma) {
        channel = detect::grey(bgr);
        if (!channel.isContinuous()) channel = channel.clone();
        if (regions_on) regions = detect::search_regions(channel, {min_diff, step});
    } else {
        const detect::ChannelRow row = options_.channel == ChromaChannel::lab_a ? detect::a_row_fn() : detect::opponent_row_fn();
        channel = chroma_channel(bgr, row, regions_on ? step : 0, min_diff, options_.threads, regions);
    }
    DetectStats local;
    // Both modes: a noisy grey region gains from the means as the channel does.
    const bool whole_step = options_.quad_decimate == std::floor(options_.quad_decimate);
    const int average = options_.average_noisy && whole_step && step > 1 ? step : 0;
    // Each pass's detections, and the channel that found them (the corner
    // refit reads it); `read_b`: chroma mode, code B to be read.
    struct Pass {
        const cv::Mat* channel;
        Found found;
        bool read_b;
    };
    std::vector<Pass> passes;
    passes.push_back({&channel, search(impl_->engines, channel, regions, options_.upsample, average, local), chroma});
    const std::vector<cv::Rect> undecoded = passes[0].found.undecoded;
    DetectStats ignored;  // regions searched again count once in the stats
    // The lightness channel: every region for opponent_and_lightness; with
    // retry_undecoded only those where quads formed and none decoded, so
    // that it costs time where a tag was missed.
    const bool lightness = chroma && options_.channel == ChromaChannel::opponent_and_lightness;
    const std::vector<cv::Rect> again = lightness                               ? regions
                                        : chroma && options_.retry_undecoded ? undecoded
                                                                              : std::vector<cv::Rect>{};
    cv::Mat second;
    if (!again.empty()) {
        second = cv::Mat(bgr.size(), CV_8UC1, cv::Scalar(128));
        for (const cv::Rect& r : again) detect::fill_channel(bgr, r, detect::lightness_row_fn(), second);
        passes.push_back({&second, search(impl_->engines, second, again, options_.upsample, average, ignored), true});
    }
    // Both modes: the small undecoded regions once more without decimation,
    // on each channel searched: a quad that formed and did not decode may be
    // a tag too small or blurred for the decimated image (and under JPEG's
    // 4:2:0 a chroma channel has half the frame's resolution to begin with).
    // Such a tag lies in a small region; a large one is left out, as a full
    // resolution search costs step squared times the decimated one.
    std::vector<cv::Rect> small;
    for (const cv::Rect& r : undecoded)
        if (std::max(r.width, r.height) <= kMaxUndecimatedSide * step) small.push_back(r);
    if (options_.retry_undecoded && step > 1 && !small.empty()) {
        passes.push_back({&channel, search_undecimated(impl_->engines, channel, small, options_.upsample, ignored), chroma});
        if (!second.empty())
            passes.push_back({&second, search_undecimated(impl_->engines, second, small, options_.upsample, ignored), true});
    }
    local.retried = static_cast<int>(options_.retry_undecoded ? undecoded.size() : 0);
    // April mode: a region holds the black border's edges and a tile
    // around them, but libapriltag's decoder also samples the white ring half
    // a cell outside the border; where cells are larger than about two
    // tiles that lies outside the region, and the quad fails to decode. Such
    // a region is searched once more, grown by a quarter of its size.
    std::vector<cv::Rect> grown;
    if (!chroma)
        for (const cv::Rect& r : undecoded)
            if (const cv::Rect g = detect::grown_region(r, whole, step, 0.25); g != r) grown.push_back(g);
    if (!grown.empty()) passes.push_back({&channel, search(impl_->engines, channel, grown, options_.upsample, average, ignored), false});

    const detect::PixelChannel b_star{bgr.size(), [&](int x, int y) { return detect::b_at(bgr, x, y); }};
    std::vector<Detection> out;
    // A later pass finds most of the earlier ones' tags again: only the others.
    const auto seen = [&](const apriltag_detection_t* det) {
        return std::any_of(out.begin(), out.end(), [&](const Detection& o) {
            const double edge = cv::norm(o.corners[0] - o.corners[1]);
            return std::hypot(o.centre.x - det->c[0], o.centre.y - det->c[1]) < std::max(2.0, 0.25 * edge);
        });
    };
    for (const Pass& p : passes)
        for (apriltag_detection_t* det : p.found.all)
            if (&p == &passes.front() || !seen(det))
                if (auto d = accept(det, family_, options_, p.read_b ? &b_star : nullptr, *p.channel, local)) out.push_back(std::move(*d));
    // Chroma mode: code B's search in the small regions where no tag was
    // found (search_code_b), at the same decimation, then, where its quads
    // formed and none decoded, without (retry_undecoded).
    if (chroma && options_.search_code_b) {
        std::vector<cv::Rect> bare;
        for (const cv::Rect& r : regions)
            if (std::max(r.width, r.height) <= kMaxUndecimatedSide * step && std::min(r.width, r.height) >= kMinCodeBSide * step &&
                std::none_of(out.begin(), out.end(), [&](const Detection& d) { return r.contains(cv::Point(d.centre)); }))
                bare.push_back(r);
        if (!bare.empty()) {
            const auto& engines = impl_->b_engines.empty() ? impl_->engines : impl_->b_engines;
            // Into the opponent channel's own buffer: every detection that
            // read it has been accepted, and a frame-sized new one costs more
            // than the search of a few small regions.
            for (const cv::Rect& r : bare) detect::fill_channel(bgr, r, detect::code_b_row_fn(), channel);
            std::vector<Found> found;
            found.push_back(search(engines, channel, bare, options_.upsample, average, ignored));
            if (options_.retry_undecoded && step > 1 && !found[0].undecoded.empty())
                found.push_back(search_undecimated(engines, channel, found[0].undecoded, options_.upsample, ignored));
            const detect::PixelChannel green{bgr.size(), [&](int x, int y) { return 255 - bgr.ptr<std::uint8_t>(y)[3 * x + 1]; }};
            for (const Found& f : found)
                for (apriltag_detection_t* det : f.all)
                    if (!seen(det))
                        if (auto d = accept_code_b(det, family_, options_, green, channel, local)) out.push_back(std::move(*d));
            local.code_b_regions = static_cast<int>(bare.size());
        }
    }
    // A stable, readable order: by ids, then position.
    const auto key = [](const Detection& d) {
        return std::make_tuple(d.a.id, d.b ? d.b->id : -1, d.centre.y, d.centre.x);
    };
    std::sort(out.begin(), out.end(), [&](const Detection& x, const Detection& y) { return key(x) < key(y); });
    if (stats) *stats = local;
    return out;
}

}  // namespace chromatag
