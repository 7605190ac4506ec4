// Generate sheets, write the PNG files, read them back, detect, and check
// against the manifest each file carries.
#include <gtest/gtest.h>

#include <opencv2/imgcodecs.hpp>

#include "chromatag/render.hpp"
#include "chromatag/verify.hpp"
#include "colour/surface.hpp"
#include "temp_dir.hpp"
#include "verify/png_manifest.hpp"

using namespace chromatag;

namespace {

const Palette& palette() {
    static const Palette p = choose_palette(Profile::srgb(), 256);
    return p;
}

Sheet sheet_of(const char* family, const char* ids, double size_mm) {
    const ChromaFamily& f = ChromaFamily::get(family);
    SheetOptions o;
    o.tag_size_mm = size_mm;
    return layout_sheet(f, parse_tag_specs(ids, f), palette(), o);
}

// Every PNG page of the sheet, from the files alone.
CheckResult round_trip(const Sheet& sheet, double dpi = 150) {
    TempDir dir;
    OutputOptions o;
    o.dir = dir.path();
    o.formats = {Format::png};
    o.dpi = dpi;
    CheckResult all{true, {}};
    for (const auto& path : write_sheet(sheet, o)) {
        const verify::PageManifest m = verify::read_png_manifest(path);
        Detector det(ChromaFamily::get(m.family));
        const cv::Mat img = cv::imread(path.string(), cv::IMREAD_COLOR);
        EXPECT_FALSE(img.empty());
        const CheckResult r = check_detections(m.tags, det.detect(img));
        for (const auto& p : r.problems) all.problems.push_back(path.filename().string() + ": " + p);
        all.ok = all.ok && r.ok;
    }
    return all;
}

std::string joined(const CheckResult& r) {
    std::string s;
    for (const auto& p : r.problems) s += p + "\n";
    return s;
}

}  // namespace

TEST(RoundTrip, SameCodeSheet) {
    const CheckResult r = round_trip(sheet_of("tag36h11", "12,40", 30));
    EXPECT_TRUE(r.ok) << joined(r);
}

TEST(RoundTrip, PairedCodesAndRanges) {
    const CheckResult r = round_trip(sheet_of("tag36h11", "5:9,100:3,0:586,586:0,200-215", 20));
    EXPECT_TRUE(r.ok) << joined(r);
}

TEST(RoundTrip, WholeSmallFamilyOnSeveralPages) {
    const Sheet s = sheet_of("tag16h5", "all", 30);
    EXPECT_GT(s.pages.size(), 1u);
    const CheckResult r = round_trip(s);
    EXPECT_TRUE(r.ok) << joined(r);
}

TEST(RoundTrip, ReversedBorderFamily) {
    const CheckResult r = round_trip(sheet_of("tagStandard41h12", "0:2114,17,1000:3", 25));
    EXPECT_TRUE(r.ok) << joined(r);
}

TEST(RoundTrip, OneFlippedCellFails) {
    for (std::uint8_t bit : {kBitA, kBitB}) {
        Sheet s = sheet_of("tag36h11", "12,40", 30);
        s.pages[0].tags[1].cells.at(3, 4) ^= bit;  // a data cell
        const CheckResult r = round_trip(s);
        EXPECT_FALSE(r.ok) << "flipped bit " << int(bit) << " passed";
    }
}

TEST(RoundTrip, ManyFlippedCellsFail) {
    Sheet s = sheet_of("tag36h11", "12,40", 30);
    for (int x = 2; x <= 7; ++x) s.pages[0].tags[0].cells.at(x, 2) ^= kBitA | kBitB;
    EXPECT_FALSE(round_trip(s).ok);
}

TEST(RoundTrip, SwappedIdsFail) {
    Sheet s = sheet_of("tag36h11", "12:40", 30);
    s.pages[0].tags[0].spec = {40, 12};  // manifest says 40:12, cells carry 12:40
    const CheckResult r = round_trip(s);
    EXPECT_FALSE(r.ok);
    EXPECT_NE(joined(r).find("unexpected tag 12:40"), std::string::npos) << joined(r);
}

TEST(RoundTrip, MissingTagFails) {
    // Tag 12 printed as it is; where the manifest states 41, a blank square.
    Sheet claims = sheet_of("tag36h11", "12,41", 30);
    PlacedTag& blank = claims.pages[0].tags.back();
    blank.cells.cells.assign(blank.cells.cells.size(), kBitA | kBitB);
    const CheckResult r = round_trip(claims);
    EXPECT_FALSE(r.ok);
    EXPECT_NE(joined(r).find("tag 41 expected 1x, found 0x"), std::string::npos) << joined(r);
}

TEST(Check, CountsDuplicatesAndStrangers) {
    Detection d;
    d.a = {12, 0, 100};
    d.b = CodeRead{12, 0, 80};
    EXPECT_TRUE(check_detections({{12, 12}}, {d}).ok);
    EXPECT_FALSE(check_detections({{12, 12}}, {d, d}).ok);       // found twice
    EXPECT_FALSE(check_detections({{12, 12}, {12, 12}}, {d}).ok);  // printed twice, found once
    EXPECT_FALSE(check_detections({}, {d}).ok);
    d.b->hamming = 1;
    EXPECT_FALSE(check_detections({{12, 12}}, {d}).ok);
    EXPECT_TRUE(check_detections({{12, 12}}, {d}, 1).ok);
}
