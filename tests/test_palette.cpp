// The palette reaches the corners of the a*b* region an sRGB display shows.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

#include <lcms2.h>
#include <opencv2/imgproc.hpp>

#include "chromatag/palette.hpp"
#include "chromatag/tag.hpp"
#include "colour/surface.hpp"
#include "throws.hpp"

using namespace chromatag;

namespace {

// An independent exhaustive search: every colour of the RGB cube at
// `levels` a channel, every pair of integer a* thresholds, and for each the
// widest b* gap the colours on either side allow. Returns the best
// min(a*, b*) contrast (a lower bound of the optimum, within 2 units).
double exhaustive_best(const std::vector<Lab>& labs) {
    constexpr int kLo = -160, kHi = 160, kN = kHi - kLo + 1;
    const double inf = std::numeric_limits<double>::infinity();
    // Per integer t: extremes of b* over colours with a* >= t (hi) and a* <= t (lo).
    std::vector<double> hi_max(kN + 1, -inf), hi_min(kN + 1, inf), lo_max(kN, -inf), lo_min(kN, inf);
    for (const Lab& c : labs) {
        const int f = std::clamp(static_cast<int>(std::floor(c.a)), kLo, kHi) - kLo;
        const int e = std::clamp(static_cast<int>(std::ceil(c.a)), kLo, kHi) - kLo;
        hi_max[f] = std::max(hi_max[f], c.b), hi_min[f] = std::min(hi_min[f], c.b);
        lo_max[e] = std::max(lo_max[e], c.b), lo_min[e] = std::min(lo_min[e], c.b);
    }
    for (int t = kN - 1; t-- > 0;) hi_max[t] = std::max(hi_max[t], hi_max[t + 1]), hi_min[t] = std::min(hi_min[t], hi_min[t + 1]);
    for (int t = 1; t < kN; ++t) lo_max[t] = std::max(lo_max[t], lo_max[t - 1]), lo_min[t] = std::min(lo_min[t], lo_min[t - 1]);
    double best = 0;
    for (int lo = 0; lo < kN; ++lo)
        for (int hi = lo + 1; hi < kN; ++hi) {
            const double b_gap = std::min(hi_max[hi], lo_max[lo]) - std::max(hi_min[hi], lo_min[lo]);
            best = std::max(best, std::min(static_cast<double>(hi - lo), b_gap));
        }
    return best;
}

// Lab(D65) an sRGB camera records for device values, by another route than
// CameraView's: Little CMS from the profile's own ICC bytes to sRGB
// (relative colorimetric), clipped, then OpenCV's sRGB to Lab.
std::vector<Lab> camera_lab(const Profile& device, const std::vector<double>& values) {
    const std::vector<std::uint8_t> icc = device.icc();
    cmsHPROFILE in = cmsOpenProfileFromMem(icc.data(), static_cast<cmsUInt32Number>(icc.size()));
    cmsHPROFILE srgb = cmsCreate_sRGBProfile();
    const int n = device.channels();
    const cmsUInt32Number format = n == 4 ? TYPE_CMYK_DBL : n == 1 ? TYPE_GRAY_DBL : TYPE_RGB_DBL;
    cmsHTRANSFORM t = cmsCreateTransform(in, format, srgb, TYPE_RGB_DBL, INTENT_RELATIVE_COLORIMETRIC, cmsFLAGS_NOCACHE);
    std::vector<double> scaled = values;
    if (n == 4)
        for (double& v : scaled) v *= 100;  // Little CMS's ink amounts are per cent
    const std::size_t count = values.size() / static_cast<std::size_t>(n);
    cv::Mat rgb(1, static_cast<int>(count), CV_64FC3);
    cmsDoTransform(t, scaled.data(), rgb.ptr<double>(), static_cast<cmsUInt32Number>(count));
    cmsDeleteTransform(t);
    cmsCloseProfile(srgb);
    cmsCloseProfile(in);
    cv::Mat rgb32, lab;
    cv::min(cv::max(rgb, 0.0), 1.0, rgb);  // the camera clips
    rgb.convertTo(rgb32, CV_32FC3);
    cv::cvtColor(rgb32, lab, cv::COLOR_RGB2Lab);
    std::vector<Lab> out(count);
    for (std::size_t i = 0; i < count; ++i) {
        const cv::Vec3f v = lab.at<cv::Vec3f>(0, static_cast<int>(i));
        out[i] = {v[0], v[1], v[2]};
    }
    return out;
}

double exhaustive_best(int levels) {
    std::vector<double> device;
    for (int r = 0; r < levels; ++r)
        for (int g = 0; g < levels; ++g)
            for (int b = 0; b < levels; ++b)
                for (int c : {r, g, b}) device.push_back(static_cast<double>(c) / (levels - 1));
    return exhaustive_best(camera_lab(Profile::srgb(), device));
}

// Every CMYK colour of a grid (26 levels of C, M and Y, 6 of K) within the
// ink limit, as planning measured it.
double exhaustive_best_cmyk(const Profile& press, double ink_limit) {
    std::vector<double> device;
    for (int k = 0; k < 6; ++k)
        for (int c = 0; c < 26; ++c)
            for (int m = 0; m < 26; ++m)
                for (int y = 0; y < 26; ++y) {
                    const double v[4] = {c / 25.0, m / 25.0, y / 25.0, k / 5.0};
                    if (v[0] + v[1] + v[2] + v[3] <= ink_limit + 1e-9) device.insert(device.end(), v, v + 4);
                }
    return exhaustive_best(camera_lab(press, device));
}

Contrast opencv_contrast(const Palette& p) {
    // What the detector's colour conversion makes of the 8-bit colours.
    cv::Mat bgr(1, 4, CV_8UC3);
    for (int i = 0; i < 4; ++i) {
        const auto& d = p.swatches[static_cast<std::size_t>(i)].device;
        bgr.at<cv::Vec3b>(0, i) = cv::Vec3b(cv::saturate_cast<uchar>(d[2] * 255), cv::saturate_cast<uchar>(d[1] * 255),
                                            cv::saturate_cast<uchar>(d[0] * 255));
    }
    cv::Mat f, lab;
    bgr.convertTo(f, CV_32F, 1.0 / 255);
    cv::cvtColor(f, lab, cv::COLOR_BGR2Lab);
    std::array<Lab, 4> labs;
    for (int i = 0; i < 4; ++i) {
        const cv::Vec3f v = lab.at<cv::Vec3f>(0, i);
        labs[static_cast<std::size_t>(i)] = {v[0], v[1], v[2]};
    }
    return contrast_of(labs);
}

}  // namespace

// The palette's Lab targets are what the camera records, by the other
// route too: each swatch's device values, through Little CMS and OpenCV.
TEST(Palette, TargetsAreWhatAnSrgbCameraRecords) {
    for (const char* name : {"srgb", "swop", "adobergb"}) {
        const Profile profile = Profile::load(name);
        const Palette p = choose_palette(profile);
        for (const Swatch& w : p.swatches) {
            const Lab want = camera_lab(profile, w.device).front();
            EXPECT_NEAR(w.lab.L, want.L, 0.5) << name;
            EXPECT_NEAR(w.lab.a, want.a, 0.5) << name;
            EXPECT_NEAR(w.lab.b, want.b, 0.5) << name;
        }
    }
}

TEST(Palette, SeedPaletteMatchesTheMeasuredFigures) {
    // ../shared notes: a* 92.6, b* 77.8 on an sRGB screen (OpenCV's Lab).
    const Contrast ours = seed_palette().contrast();
    const Contrast cv = opencv_contrast(seed_palette());
    EXPECT_NEAR(cv.a, 92.6, 0.15);
    EXPECT_NEAR(cv.b, 77.8, 0.15);
    EXPECT_NEAR(ours.a, cv.a, 0.5);
    EXPECT_NEAR(ours.b, cv.b, 0.5);
}

TEST(Palette, ChosenPaletteNearTheExhaustiveBest) {
    const double best = exhaustive_best(52);
    const Palette p = choose_palette(Profile::srgb(), 256);
    const Contrast c = p.contrast();
    std::printf("exhaustive best (52 levels, integer thresholds): %.1f; chosen: a* %.1f, b* %.1f\n", best, c.a, c.b);
    EXPECT_GT(best, 100);  // the search itself works (planning measured 103.6)
    EXPECT_GE(c.min(), 0.97 * best);
    EXPECT_GT(c.min(), seed_palette().contrast().b);
    EXPECT_GT(c.min(), 77.8);
}

TEST(Palette, DetectorSeesThePredictedContrast) {
    const Palette p = choose_palette(Profile::srgb(), 256);
    const Contrast predicted = p.contrast(), seen = opencv_contrast(p);
    EXPECT_NEAR(seen.a, predicted.a, 1.0);
    EXPECT_NEAR(seen.b, predicted.b, 1.0);
}

TEST(Palette, SwatchesSitInTheirQuadrants) {
    const Palette p = choose_palette(Profile::srgb(), 64);
    for (int bits = 0; bits < 4; ++bits) {
        const Lab& lab = p.swatches[static_cast<std::size_t>(bits)].lab;
        EXPECT_EQ(lab.a > 0, (bits & kBitA) != 0) << bits;
        EXPECT_EQ(lab.b > 0, (bits & kBitB) != 0) << bits;
        EXPECT_EQ(p.swatches[static_cast<std::size_t>(bits)].device.size(), 3u);
    }
}

TEST(Palette, ExactSweepBeatsEveryRandomQuadruple) {
    // On a small sample set the sweep's answer is at least as good as any
    // four samples drawn at random, one per quadrant role.
    const Profile srgb = Profile::srgb();
    const std::vector<GamutSample> samples = sample_gamut_surface(srgb, 9);
    const double chosen = choose_palette(srgb, samples).contrast().min();
    cv::RNG rng(7);
    for (int trial = 0; trial < 20000; ++trial) {
        std::array<Lab, 4> labs;
        for (auto& l : labs) l = samples[static_cast<std::size_t>(rng.uniform(0, static_cast<int>(samples.size())))].lab;
        EXPECT_LE(contrast_of(labs).min(), chosen + 1e-9);
    }
}

TEST(Palette, SwopPaletteNearItsExhaustiveBestAndWellAboveTheSeed) {
    const Profile swop = Profile::load("swop");
    const double best = exhaustive_best_cmyk(swop, 3.0);
    const Palette p = choose_palette(swop);
    const Contrast c = p.contrast();
    std::printf("swop: exhaustive best %.1f; chosen a* %.1f, b* %.1f\n", best, c.a, c.b);
    EXPECT_GT(best, 75);  // planning measured about 79
    EXPECT_GE(c.min(), 0.97 * best);
    EXPECT_GE(c.min(), 1.4 * 52.1);  // the seed palette printed through SWOP
    for (const Swatch& s : p.swatches) {
        ASSERT_EQ(s.device.size(), 4u);
        EXPECT_LE(s.device[0] + s.device[1] + s.device[2] + s.device[3], 3.0 + 1e-9);
    }
}

TEST(Palette, InkLimitIsRespected) {
    const Profile swop = Profile::load("swop");
    GamutOptions tight;
    tight.ink_limit = 1.6;
    const Palette p = choose_palette(swop, tight);
    for (const Swatch& s : p.swatches) EXPECT_LE(s.device[0] + s.device[1] + s.device[2] + s.device[3], 1.6 + 1e-9);
    EXPECT_LT(p.contrast().min(), choose_palette(swop).contrast().min() + 1e-9);
    tight.ink_limit = 0;
    EXPECT_TRUE(throws<std::invalid_argument>([&] { choose_palette(swop, tight); }, "ink limit must be above 0%"));
}

TEST(Palette, CoarseToFineMatchesTheFullSurfaceSweep) {
    const Profile srgb = Profile::srgb();
    const double full = choose_palette(srgb, 256).contrast().min();  // every 8-bit colour of the surface
    EXPECT_NEAR(choose_palette(srgb).contrast().min(), full, 0.05);
}

namespace {
// Swatches at (+-a/2, +-b/2): contrasts exactly a and b.
Palette palette_with_contrast(double a, double b) {
    Palette p;
    for (int bits = 0; bits < 4; ++bits)
        p.swatches[static_cast<std::size_t>(bits)].lab = {50, (bits & kBitA) ? a / 2 : -a / 2, (bits & kBitB) ? b / 2 : -b / 2};
    return p;
}
}  // namespace

TEST(ContrastFloor, RefusesAPaletteWeakOnEitherAxis) {
    EXPECT_NO_THROW(check_chroma_contrast(palette_with_contrast(kMinChromaContrast, kMinChromaContrast)));
    // Refused for the axis that is weak: the message gives both.
    char weak_a[64], weak_b[64];
    std::snprintf(weak_a, sizeof weak_a, "reaches a* %.1f, b* 80.0", kMinChromaContrast - 0.1);
    std::snprintf(weak_b, sizeof weak_b, "reaches a* 80.0, b* %.1f", kMinChromaContrast - 0.1);
    EXPECT_TRUE(throws<PaletteError>([] { check_chroma_contrast(palette_with_contrast(kMinChromaContrast - 0.1, 80)); }, weak_a));
    EXPECT_TRUE(throws<PaletteError>([] { check_chroma_contrast(palette_with_contrast(80, kMinChromaContrast - 0.1)); }, weak_b));
}

TEST(ContrastFloor, GreyCannotPrintChromaTagsAndTheMessageSaysWhy) {
    EXPECT_NO_THROW(check_chroma_contrast(choose_palette(Profile::srgb(), 64)));
    const Profile grey = Profile::load("gray");
    try {
        check_chroma_contrast(choose_palette(grey));
        FAIL() << "a grey device passed the contrast floor";
    } catch (const PaletteError& e) {
        const std::string m = e.what();
        EXPECT_NE(m.find("profile " + grey.name() + " cannot print ChromaTags"), std::string::npos) << m;
        EXPECT_NE(m.find("at least 10"), std::string::npos) << m;
        EXPECT_EQ(m.find("--"), std::string::npos) << "names a flag: " << m;
    }
}
