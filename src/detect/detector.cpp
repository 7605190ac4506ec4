// The detector: its passes planned (passes.cpp), run on libapriltag
// (search.cpp) and their detections accepted (accept.cpp).
#include "chromatag/detect.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <tuple>
#include <utility>

#include <opencv2/imgproc.hpp>

#include "detect/accept.hpp"
#include "detect/channels.hpp"
#include "detect/passes.hpp"
#include "detect/pose.hpp"
#include "detect/regions.hpp"
#include "detect/search.hpp"

namespace chromatag {

struct Detector::Impl {
    detect::Engines engines;
    // Code B's search (passes code_b and code_b_full_resolution), when code B's family is not code A's.
    detect::Engines b_engines;
};

namespace {
// The tag sizes a pose accepts.
constexpr double kMinTagSizeM = 1e-4, kMaxTagSizeM = 100;

void check_options(const DetectorOptions& o) {
    for (const DetectorOption& option : detector_options())
        if (const std::string why = check_option(option, option.get(o)); !why.empty())
            throw std::invalid_argument("detector option " + std::string(option.name) + " " + why + " (got " +
                                        option_text(option.get(o)) + ")");
    if (o.camera) check_camera(*o.camera);
    const auto size_ok = [](double s) { return s >= kMinTagSizeM && s <= kMaxTagSizeM; };  // false for NaN
    if (o.tag_size_m != 0 && !size_ok(o.tag_size_m)) throw std::invalid_argument("a tag size for the pose must be 0.1 mm to 100 m");
    for (const auto& [id, size] : o.tag_sizes_m) {
        if (id < 0) throw std::invalid_argument("a tag size is given for id " + std::to_string(id) + ", which no tag has");
        if (!size_ok(size))
            throw std::invalid_argument("the size of tag " + std::to_string(id) + " must be 0.1 mm to 100 m");
    }
    if ((o.tag_size_m != 0 || !o.tag_sizes_m.empty()) && !o.camera)
        throw std::invalid_argument("a tag size gives a pose only with the camera");
}

}  // namespace

Detector::Detector(const ChromaFamily& family, DetectorOptions options) : Detector(std::vector<const ChromaFamily*>{&family}, options) {}

namespace {
const ChromaFamily& first_of(const std::vector<const ChromaFamily*>& families) {
    if (families.empty() || !families[0]) throw std::invalid_argument("a detector needs a family");
    return *families[0];
}

// The family a libapriltag detection decoded as: by its code A's name, or
// (code_b) its code B's.
const ChromaFamily* family_of(const std::vector<const ChromaFamily*>& families, const apriltag_detection_t* det, bool code_b) {
    for (const ChromaFamily* f : families)
        if ((code_b ? f->b() : f->a()).name() == det->family->name) return f;
    return nullptr;
}
}  // namespace

Detector::Detector(const std::vector<const ChromaFamily*>& families, DetectorOptions options)
    : family_(first_of(families)), families_(families), options_(options), impl_(std::make_unique<Impl>()) {
    check_options(options_);
    std::vector<const Family*> a, b;
    bool b_own = false;  // a family whose code B is of another family than its code A
    for (std::size_t i = 0; i < families.size(); ++i) {
        if (!families[i]) throw std::invalid_argument("a detector needs a family");
        for (std::size_t j = 0; j < i; ++j)
            if (families[j]->name() == families[i]->name()) throw std::invalid_argument("family " + families[i]->name() + " is given twice");
        a.push_back(&families[i]->a());
        b.push_back(&families[i]->b());
        b_own = b_own || &families[i]->b() != &families[i]->a();
    }
    impl_->engines = detect::make_engines(a, options_);
    if (options_.mode == TagMode::chroma && options_.search_code_b && b_own) impl_->b_engines = detect::make_engines(b, options_);
}



Detector::~Detector() = default;

namespace {

// Chroma mode's channel and the primary pass's regions. The region test reads every
// other row libapriltag's decimation at `step` keeps (a tag has contrast
// throughout); the channel is then computed in full only inside the
// regions. `step` 0: the whole frame, no test.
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

// A channel made only inside `regions`, neutral elsewhere.
cv::Mat partial_channel(const cv::Mat& bgr, const std::vector<cv::Rect>& regions, detect::ChannelRow row) {
    cv::Mat out(bgr.size(), CV_8UC1, cv::Scalar(128));
    for (const cv::Rect& r : regions) detect::fill_channel(bgr, r, row, out);
    return out;
}

const char* search_channel_name(const DetectorOptions& o) {
    if (o.mode == TagMode::april) return "grey";
    return o.channel == ChromaChannel::lab_a ? "lab_a" : "opponent";
}

// One pass run: libapriltag's detections, and the channel they were found on.
struct Ran {
    detect::Pass pass;
    const cv::Mat* channel;
    detect::Found found;
    std::size_t stats;  // its PassStats in DetectStats::passes
};

}  // namespace

std::vector<Detection> Detector::detect(const cv::Mat& frame, DetectStats* stats) { return run(frame, nullptr, stats); }

std::vector<Detection> Detector::detect(const cv::Mat& frame, const std::vector<cv::Rect>& within, DetectStats* stats) {
    return run(frame, &within, stats);
}

std::vector<std::optional<Detection>> Detector::confirm(const cv::Mat& frame, const std::vector<Detection>& expected) {
    if (frame.empty()) throw std::invalid_argument("empty frame");
    if (frame.depth() != CV_8U) throw std::invalid_argument("frame must be 8 bits a channel");
    cv::Mat bgr = frame;
    if (frame.channels() == 4) cv::cvtColor(frame, bgr, cv::COLOR_BGRA2BGR);
    const bool chroma = options_.mode == TagMode::chroma;
    if (chroma && bgr.channels() != 3) throw std::invalid_argument("ChromaTag detection needs a colour frame");
    std::vector<std::optional<Detection>> out(expected.size());
    if (expected.empty()) return out;
    // The search channel read only where the decoder looks.
    cv::Mat grey;
    if (!chroma) grey = detect::grey(bgr);
    const detect::ChannelRow row = options_.channel == ChromaChannel::lab_a ? detect::a_row_fn() : detect::opponent_row_fn();
    const detect::PixelChannel code_a{bgr.size(), [&](int x, int y) {
        if (!chroma) return static_cast<int>(grey.ptr<std::uint8_t>(y)[x]);
        std::uint8_t v = 0;
        row(bgr.ptr<std::uint8_t>(y) + 3 * x, &v, 1);
        return static_cast<int>(v);
    }};
    const detect::PixelChannel b_star{bgr.size(), [&](int x, int y) { return detect::b_at(bgr, x, y); }};
    const detect::AcceptChannels channels{bgr, chroma ? &b_star : nullptr};
    // Into libapriltag's convention (pixel i spanning [i, i+1)) and back.
    const cv::Matx33d forth(1, 0, 0.5, 0, 1, 0.5, 0, 0, 1);
    const auto confirm_range = [&](const cv::Range& range) {
        for (int k = range.start; k < range.end; ++k) {
            const std::size_t i = static_cast<std::size_t>(k);
            const ChromaFamily* f = nullptr;
            for (const ChromaFamily* g : families_)
                if (g->name() == expected[i].family) f = g;
            if (!f) continue;
            if (auto d = detect::confirm_code_a(forth * expected[i].homography, expected[i].a.id, *f, options_, code_a, channels)) {
                detect::report(*d, options_);
                out[i] = std::move(*d);
            }
        }
    };
    const cv::Range all(0, static_cast<int>(expected.size()));
    if (options_.threads > 1 && expected.size() > 1) cv::parallel_for_(all, confirm_range, options_.threads);
    else confirm_range(all);
    return out;
}

std::vector<Detection> Detector::run(const cv::Mat& frame, const std::vector<cv::Rect>* within, DetectStats* stats) {
    if (frame.empty()) throw std::invalid_argument("empty frame");
    if (frame.depth() != CV_8U) throw std::invalid_argument("frame must be 8 bits a channel");
    cv::Mat bgr = frame;
    if (frame.channels() == 4) cv::cvtColor(frame, bgr, cv::COLOR_BGRA2BGR);
    const bool chroma = options_.mode == TagMode::chroma;
    if (chroma && bgr.channels() != 3) throw std::invalid_argument("ChromaTag detection needs a colour frame");
    if (frame.cols < detect::kMinFrame || frame.rows < detect::kMinFrame) {
        if (stats) *stats = {};
        return {};
    }

    // The primary pass's channel and regions.
    const bool whole_step = options_.quad_decimate == std::floor(options_.quad_decimate);
    const int step = static_cast<int>(options_.quad_decimate);
    const int min_diff = options_.region_min_diff.value_or(impl_->engines[0]->td->qtp.min_white_black_diff);
    const bool regions_on = options_.search_regions && whole_step;
    const cv::Rect whole(0, 0, bgr.cols, bgr.rows);
    std::vector<cv::Rect> regions{whole};
    cv::Mat search_channel, lightness, code_b;
    if (within) {
        // The caller's regions stand for the region test: only they are searched.
        regions.clear();
        for (const cv::Rect& r : *within)
            if (const cv::Rect c = r & whole; !c.empty()) regions.push_back(c);
        const detect::ChannelRow row = options_.channel == ChromaChannel::lab_a ? detect::a_row_fn() : detect::opponent_row_fn();
        if (!chroma) search_channel = detect::grey(bgr);
        else search_channel = partial_channel(bgr, regions, row);
        if (!search_channel.isContinuous()) search_channel = search_channel.clone();
    } else if (!chroma) {
        search_channel = detect::grey(bgr);
        if (!search_channel.isContinuous()) search_channel = search_channel.clone();
        if (regions_on) regions = detect::search_regions(search_channel, {min_diff, step});
    } else {
        const detect::ChannelRow row = options_.channel == ChromaChannel::lab_a ? detect::a_row_fn() : detect::opponent_row_fn();
        search_channel = chroma_channel(bgr, row, regions_on ? step : 0, min_diff, options_.threads, regions);
    }

    DetectStats local;
    // Both modes: a noisy grey region gains from the means as the channel does.
    const detect::SearchSettings decimated{options_.upsample, options_.average_noisy && whole_step && step > 1 ? step : 0, false};
    const detect::SearchSettings undecimated{options_.upsample, 0, true};
    const auto run = [&](const detect::Pass& pass, const detect::Engines& engines) {
        const cv::Mat* channel = pass.channel == detect::Channel::search      ? &search_channel
                                 : pass.channel == detect::Channel::lightness ? &lightness
                                                                              : &code_b;
        Ran ran{pass, channel, detect::search(engines, *channel, pass.regions, pass.full_resolution ? undecimated : decimated),
                local.passes.size()};
        PassStats s;
        s.pass = detect::to_string(pass.kind);
        s.channel = pass.channel == detect::Channel::search ? search_channel_name(options_)
                    : pass.channel == detect::Channel::lightness ? "lightness"
                                                                 : "code_b";
        s.regions = ran.found.regions;
        s.searched = ran.found.searched;
        s.averaged = ran.found.averaged;
        s.undecoded = static_cast<int>(ran.found.undecoded.size());
        local.passes.push_back(s);
        return ran;
    };

    // Passes primary to grown: code A's quads.
    std::vector<Ran> ran;
    ran.push_back(run({detect::PassKind::primary, detect::Channel::search, regions, false}, impl_->engines));
    local.regions = ran[0].found.regions;
    local.searched = ran[0].found.searched;
    local.averaged = ran[0].found.averaged;
    const std::vector<detect::Pass> retries = detect::plan_retries(options_, regions, ran[0].found.undecoded, whole, step, local.retried);
    for (const detect::Pass& p : retries) {
        if (p.kind == detect::PassKind::lightness) lightness = partial_channel(bgr, p.regions, detect::lightness_row_fn());
        ran.push_back(run(p, impl_->engines));
    }

    std::vector<Detection> out;
    // A later pass finds most of the earlier ones' tags again: only the others.
    const auto seen = [&](const apriltag_detection_t* det) {
        return std::any_of(out.begin(), out.end(), [&](const Detection& o) {
            const double edge = cv::norm(o.corners[0] - o.corners[1]);
            return std::hypot(o.centre.x - det->c[0], o.centre.y - det->c[1]) < std::max(2.0, 0.25 * edge);
        });
    };
    const detect::PixelChannel b_star{bgr.size(), [&](int x, int y) { return detect::b_at(bgr, x, y); }};
    for (const Ran& r : ran) {
        // Code B is read inside every chroma-mode quad (grown is april mode's).
        const detect::AcceptChannels channels{bgr, chroma ? &b_star : nullptr};
        for (const apriltag_detection_t* det : r.found.all)
            if (&r == &ran.front() || !seen(det))
                if (const ChromaFamily* f = family_of(families_, det, false))
                    if (auto d = detect::accept_code_a(det, *f, options_, channels, local)) {
                        out.push_back(std::move(*d));
                        ++local.passes[r.stats].found;
                    }
    }

    // Passes code_b and code_b_full_resolution: code B's quads, on a channel of their own.
    if (chroma && options_.search_code_b) {
        const std::vector<cv::Rect> bare = detect::plan_code_b(regions, out, step);
        local.code_b_regions = static_cast<int>(bare.size());
        if (!bare.empty()) {
            const detect::Engines& engines = impl_->b_engines.empty() ? impl_->engines : impl_->b_engines;
            code_b = partial_channel(bgr, bare, detect::code_b_row_fn());
            const detect::PixelChannel green{bgr.size(), [&](int x, int y) { return 255 - bgr.ptr<std::uint8_t>(y)[3 * x + 1]; }};
            std::vector<Ran> b_ran;
            b_ran.push_back(run({detect::PassKind::code_b, detect::Channel::code_b, bare, false}, engines));
            if (const detect::Pass p = detect::plan_code_b_full_resolution(options_, b_ran[0].found.undecoded, step); !p.regions.empty())
                b_ran.push_back(run(p, engines));
            for (const Ran& r : b_ran)
                for (const apriltag_detection_t* det : r.found.all)
                    if (!seen(det))
                        if (const ChromaFamily* f = family_of(families_, det, true))
                            if (auto d = detect::accept_code_b(det, *f, options_, green, bgr, local)) {
                                out.push_back(std::move(*d));
                                ++local.passes[r.stats].found;
                            }
        }
    }

    for (Detection& d : out) detect::report(d, options_);
    // A stable, readable order: by ids, then position.
    const auto key = [](const Detection& d) { return std::make_tuple(d.a.id, d.b ? d.b->id : -1, d.centre.y, d.centre.x); };
    std::sort(out.begin(), out.end(), [&](const Detection& x, const Detection& y) { return key(x) < key(y); });
    if (stats) *stats = std::move(local);
    return out;
}

}  // namespace chromatag
