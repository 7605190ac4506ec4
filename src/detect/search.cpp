#include "detect/search.hpp"

#include <algorithm>
#include <cmath>

#include <opencv2/core/utility.hpp>
#include <opencv2/imgproc.hpp>

#include "detect/regions.hpp"

namespace chromatag::detect {

Engine::Engine(const std::vector<const Family*>& fs, const DetectorOptions& o, int threads) : td(apriltag_detector_create()) {
    for (const Family* f : fs) {
        families.push_back(FamilyData::instance(*f));
        apriltag_detector_add_family_bits(td, families.back().get(), o.max_hamming);
    }
    td->nthreads = threads;
    td->quad_decimate = o.quad_decimate;
    td->quad_sigma = o.quad_sigma;
    td->refine_edges = o.refine_edges;
    td->decode_sharpening = o.decode_sharpening;
    if (o.min_white_black_diff) td->qtp.min_white_black_diff = *o.min_white_black_diff;
    else if (o.mode == TagMode::chroma) td->qtp.min_white_black_diff = kChromaMinWhiteBlackDiff;
}

Engine::~Engine() { apriltag_detector_destroy(td); }

Engines make_engines(const std::vector<const Family*>& families, const DetectorOptions& options) {
    Engines engines;
    engines.push_back(std::make_unique<Engine>(families, options, options.threads));
    if (options.search_regions && options.threads > 1)
        for (int i = 0; i < options.threads; ++i) engines.push_back(std::make_unique<Engine>(families, options, 1));
    return engines;
}

Found::~Found() {
    for (zarray_t* z : lists) apriltag_detections_destroy(z);
}

cv::Matx33d homography(const apriltag_detection_t* det) {
    cv::Matx33d H;
    for (int r = 0; r < 3; ++r)
        for (int c = 0; c < 3; ++c) H(r, c) = MATD_EL(det->H, r, c);
    return H;
}

namespace {

// Channel noise (levels, channel_noise) from which a region's decimated
// pixels are block means rather than single pixels. The 8-bit encode, JPEG
// and blur leave at most about 1 level (the estimate moves in steps of
// 1.05); sensor noise of 0.01-0.04 of full scale gives 2-7 on the opponent
// channel. Averaging a clean region only blurs it: blurred and tilted tags
// are lost that way (docs/method.md).
constexpr double kMinAveragedNoise = 2;

// Moves a detection made in a region whose corner is `at` into the frame.
void shift(apriltag_detection_t* det, cv::Point at) {
    for (auto& p : det->p) p[0] += at.x, p[1] += at.y;
    det->c[0] += at.x, det->c[1] += at.y;
    for (int c = 0; c < 3; ++c) {
        MATD_EL(det->H, 0, c) += at.x * MATD_EL(det->H, 2, c);
        MATD_EL(det->H, 1, c) += at.y * MATD_EL(det->H, 2, c);
    }
}

// Scales a detection made on an image `k` times the frame's size back to it
// (pixel i spanning [i, i+1) in both).
void scale_down(apriltag_detection_t* det, double k) {
    for (auto& p : det->p) p[0] /= k, p[1] /= k;
    det->c[0] /= k, det->c[1] /= k;
    for (int c = 0; c < 3; ++c) MATD_EL(det->H, 0, c) /= k, MATD_EL(det->H, 1, c) /= k;
}

// What one region's search gave.
struct RegionResult {
    zarray_t* list = nullptr;
    bool undecoded = false;  // quads formed, none decoded
    bool averaged = false;   // handed over on block means
};

// libapriltag on one region, a view into the channel (or the region scaled
// `upsample` times, bilinear), its results moved back into frame
// coordinates. (`channel` by value: a header, whose pixels libapriltag
// reads through a non-const pointer.) With `average` (whole-number
// decimation of 2 or more), a region whose noise reaches kMinAveragedNoise
// is handed to libapriltag with each pixel its decimation keeps made the
// tent mean round it (average_decimated).
RegionResult search_one(apriltag_detector_t* td, cv::Mat channel, const cv::Rect& r, int upsample, int average) {
    cv::Mat view = channel(r);
    if (upsample > 1) cv::resize(channel(r), view, {}, upsample, upsample, cv::INTER_LINEAR);
    RegionResult out;
    // On every fourth row the decimation keeps: still a thousand differences
    // or more in a tag's region, for a quarter of the time every row took.
    out.averaged = average > 1 && channel_noise(view, 4 * average) >= kMinAveragedNoise;
    if (out.averaged) {
        if (upsample == 1) view = view.clone();  // the frame's channel stays as it is, for the refit
        average_decimated(view, average);
    }
    image_u8_t im{view.cols, view.rows, static_cast<std::int32_t>(view.step[0]), view.data};
    out.list = apriltag_detector_detect(td, &im);
    out.undecoded = td->nquads > 0 && zarray_size(out.list) == 0;
    for (int i = 0; i < zarray_size(out.list); ++i) {
        apriltag_detection_t* det = nullptr;
        zarray_get(out.list, i, &det);
        if (upsample > 1) scale_down(det, upsample);
        shift(det, r.tl());  // by nothing for the whole frame
    }
    return out;
}

void add(Found& found, const cv::Rect& r, const RegionResult& result) {
    found.lists.push_back(result.list);
    if (result.undecoded) found.undecoded.push_back(r);
    found.averaged += result.averaged;
}

// The same tag seen from two overlapping regions.
bool has_twin(const Found& found, const apriltag_detection_t* det) {
    return std::any_of(found.all.begin(), found.all.end(), [&](const apriltag_detection_t* o) {
        return o->id == det->id && std::hypot(o->c[0] - det->c[0], o->c[1] - det->c[1]) < 1.0;
    });
}

// libapriltag's decimation set to 1 for the object's life.
struct Undecimated {
    const Engines& engines;
    const float decimate;
    explicit Undecimated(const Engines& e) : engines(e), decimate(e[0]->td->quad_decimate) {
        for (const auto& engine : engines) engine->td->quad_decimate = 1;
    }
    ~Undecimated() {
        for (const auto& engine : engines) engine->td->quad_decimate = decimate;
    }
    Undecimated(const Undecimated&) = delete;
    Undecimated& operator=(const Undecimated&) = delete;
};

}  // namespace

// Every region, the whole frame on the first engine; regions shared out
// among the others, largest first to the least loaded, and searched side by
// side.
Found search(const Engines& engines, const cv::Mat& channel, std::vector<cv::Rect> regions, const SearchSettings& settings) {
    std::optional<Undecimated> undecimated;
    if (settings.full_resolution) undecimated.emplace(engines);
    const int average = settings.full_resolution ? 0 : settings.average;
    const cv::Rect whole(0, 0, channel.cols, channel.rows);
    std::erase_if(regions, [](const cv::Rect& r) { return r.width < kMinFrame || r.height < kMinFrame; });
    Found found;
    found.regions = static_cast<int>(regions.size());
    for (const cv::Rect& r : regions) found.searched += static_cast<double>(r.area()) / whole.area();
    const bool side_by_side = engines.size() > 1 && !(regions.size() == 1 && regions[0] == whole);
    if (!side_by_side) {
        for (const cv::Rect& r : regions) add(found, r, search_one(engines[0]->td, channel, r, settings.upsample, average));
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
        std::vector<std::vector<RegionResult>> results(n);
        cv::parallel_for_(cv::Range(0, static_cast<int>(n)), [&](const cv::Range& range) {
            for (int k = range.start; k < range.end; ++k) {
                const std::size_t e = static_cast<std::size_t>(k);
                for (const cv::Rect& r : share[e])
                    results[e].push_back(search_one(engines[e + 1]->td, channel, r, settings.upsample, average));
            }
        }, static_cast<double>(n));
        // Engine by engine, as the shares were handed out.
        for (std::size_t e = 0; e < n; ++e)
            for (std::size_t i = 0; i < share[e].size(); ++i) add(found, share[e][i], results[e][i]);
    }
    for (zarray_t* z : found.lists)
        for (int i = 0; i < zarray_size(z); ++i) {
            apriltag_detection_t* det = nullptr;
            zarray_get(z, i, &det);
            if (!has_twin(found, det)) found.all.push_back(det);
        }
    return found;
}

}  // namespace chromatag::detect
