// The manifest read back: what the writers emit round-trips, and every
// field a file could lie in is refused with its name.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "chromatag/manifest.hpp"
#include "chromatag/sheet.hpp"
#include "file_edits.hpp"

using namespace chromatag;
using namespace chromatag::test;
using nlohmann::json;

namespace {

json good() { return json::parse(manifest_json(sheet_of("12,40,5:9"))); }

// The error parse_manifest gives for `j`, empty if it reads.
std::string error_of(const json& j) {
    try {
        parse_manifest(j.dump(), "m.json");
    } catch (const ReadError& e) {
        return e.what();
    }
    return "";
}

}  // namespace

TEST(Manifest, RoundTripsWithItsSet) {
    const Sheet s = sheet_of("12,40,5:9,100-120");
    const Manifest m = manifest_of(s);
    const Manifest back = parse_manifest(to_json(m), "m");
    EXPECT_EQ(back.set.id, m.set.id);
    EXPECT_EQ(back.set.tags, "12,40,5:9,100-120");
    EXPECT_EQ(back.set.pages, s.pages.size());
    EXPECT_EQ(back.page_numbers, m.page_numbers);
    EXPECT_EQ(to_json(back), to_json(m));
    EXPECT_EQ(parse_tag_specs(back.set.tags, ChromaFamily::get("tag36h11")).size(), 24u);
}

// What places a tag is the set's identity: margins, and so every place, as
// much as the ids, the size and the paper.
TEST(Manifest, SetIdsCoverWhatPlacesATag) {
    const ChromaFamily& f = ChromaFamily::get("tag36h11");
    const auto id = [&](const std::function<void(SheetOptions&)>& change) {
        SheetOptions o;
        change(o);
        return manifest_of(layout_sheet(f, parse_tag_specs("0-9", f), palette(), o)).set.id;
    };
    const std::string base = id([](SheetOptions&) {});
    EXPECT_EQ(id([](SheetOptions&) {}), base);
    EXPECT_NE(id([](SheetOptions& o) { o.margin_mm = 5; }), base);
    EXPECT_NE(id([](SheetOptions& o) { o.tag_size_mm = 29; }), base);
    EXPECT_NE(id([](SheetOptions& o) { o.paper = paper_by_name("Letter"); }), base);
}

TEST(Manifest, IdListsAreCompactedAndParseBack) {
    const ChromaFamily& f = ChromaFamily::get("tag36h11");
    for (const char* ids : {"0-586", "12,40", "5:9,100-120,3", "7,8,10,11,11", "1:1,2:3,4-5"}) {
        const std::vector<TagSpec> specs = parse_tag_specs(ids, f, Copies::allow);
        EXPECT_EQ(parse_tag_specs(compact_id_list(specs), f, Copies::allow), specs) << ids;
    }
    EXPECT_EQ(compact_id_list(parse_tag_specs("all", f)), "0-586");
    EXPECT_EQ(compact_id_list(parse_tag_specs("7,8,10,11,11", f, Copies::allow)), "7-8,10-11,11");
}

TEST(Manifest, EveryLyingFieldIsNamed) {
    ASSERT_EQ(error_of(good()), "");
    struct Case {
        const char* field;
        std::function<void(json&)> lie;
    };
    const std::vector<Case> cases = {
        {"manifest field version is 99, out of range 1-2", [](json& j) { j["version"] = 99; }},
        {"manifest field mode 'bogus' is not one of chroma, april", [](json& j) { j["mode"] = "bogus"; }},
        {"manifest field pages[0].tags[0].a is 0.9, not a whole number", [](json& j) { j["pages"][0]["tags"][0]["a"] = 0.9; }},
        {"manifest field pages[0].tags[0].b is 4294967296, out of range", [](json& j) { j["pages"][0]["tags"][0]["b"] = 4294967296ull; }},
        {"manifest field pages[0].tags[1].a is -1, not a whole number", [](json& j) { j["pages"][0]["tags"][1]["a"] = -1; }},
        {"manifest field tag_size_mm is -30, out of range (0, 100000]", [](json& j) { j["tag_size_mm"] = -30; }},
        {"manifest field paper.height_mm is 1e+06, out of range", [](json& j) { j["paper"]["height_mm"] = 1e6; }},
        {"manifest field pages[0].tags[0].size_mm is 0", [](json& j) { j["pages"][0]["tags"][0]["size_mm"] = 0; }},
        {"manifest field pages[0].tags[0].centre_mm[0] is 500, out of range [0, 210]", [](json& j) { j["pages"][0]["tags"][0]["centre_mm"][0] = 500; }},
        {"manifest field palette.swatches[0].device has 3 values, but profile.space cmyk has 4 channels",
         [](json& j) { j["profile"]["space"] = "cmyk"; }},
        {"manifest field profile.space 'lab' is not rgb, cmyk or grey", [](json& j) { j["profile"]["space"] = "lab"; }},
        {"manifest field profile.md5 'xyz' is not 32 lowercase hex digits", [](json& j) { j["profile"]["md5"] = "xyz"; }},
        {"manifest field palette.swatches must have 4 items, not 3", [](json& j) { j["palette"]["swatches"].erase(0); }},
        {"manifest field palette.swatches[1] repeats the bits", [](json& j) { j["palette"]["swatches"][1]["a_bit"] = 0; }},
        {"manifest field palette.swatches[2].lab[0] is 150", [](json& j) { j["palette"]["swatches"][2]["lab"][0] = 150; }},
        {"manifest field set.id 'run' is not 16 lowercase hex digits", [](json& j) { j["set"]["id"] = "run"; }},
        {"manifest field set is missing", [](json& j) { j.erase("set"); }},
        {"manifest field pages[0].page is 2, out of range 1-1", [](json& j) { j["pages"][0]["page"] = 2; }},
        {"manifest field family is not a string", [](json& j) { j["family"] = 36; }},
        {"manifest field paper is missing", [](json& j) { j.erase("paper"); }},
        {"manifest field formats[0] is not pdf, svg or png", [](json& j) { j["formats"] = {"tiff"}; }},
        {"manifest field png_dpi is given, though the run wrote no PNG", [](json& j) { j["formats"] = {"pdf"}, j["png_dpi"] = 300; }},
        {"manifest field png_dpi is 0, out of range (0, 100000]", [](json& j) { j["formats"] = {"png"}, j["png_dpi"] = 0; }},
        {"manifest field png_dpi is not a number", [](json& j) { j["formats"] = {"png"}, j["png_dpi"] = "300"; }},
        {"not a ChromaTag manifest", [](json& j) { j["format"] = "other"; }},
        {"not a ChromaTag manifest", [](json& j) { j["format"] = 66665; }},  // found by the manifest fuzz target
        {"not a ChromaTag manifest", [](json& j) { j.erase("format"); }},
    };
    for (const Case& c : cases) {
        json j = good();
        c.lie(j);
        const std::string e = error_of(j);
        EXPECT_EQ(e.rfind("m.json: ", 0), 0u) << e;
        EXPECT_NE(e.find(c.field), std::string::npos) << "want: " << c.field << "\n got: " << e;
    }
    EXPECT_NE(error_of(json::parse("[1, 2]")).find("not a ChromaTag manifest"), std::string::npos);
    try {
        parse_manifest("{\"format\": ", "m.json");
        ADD_FAILURE() << "truncated JSON read";
    } catch (const ReadError& e) {
        EXPECT_NE(std::string(e.what()).find("m.json: malformed ChromaTag manifest"), std::string::npos) << e.what();
    }
}

// A version 1 manifest, from before sets, still reads (without a set).
TEST(Manifest, VersionOneReads) {
    json j = good();
    j["version"] = 1;
    j.erase("set");
    const Manifest m = parse_manifest(j.dump(), "v1");
    EXPECT_TRUE(m.set.id.empty());
    EXPECT_EQ(m.pages.size(), 1u);
}

TEST(Manifest, CodesOutsideTheFamilyAreNamed) {
    const ChromaFamily& f = ChromaFamily::get("tag36h11");
    json j = good();
    j["pages"][0]["tags"][2]["b"] = 587;
    try {
        check_manifest_family(parse_manifest(j.dump(), "m.json"), f, "m.json");
        ADD_FAILURE() << "code 587 of tag36h11 accepted";
    } catch (const ReadError& e) {
        EXPECT_NE(std::string(e.what()).find("manifest field pages[0].tags[2].b is 587, not a code of tag36h11 (0-586)"),
                  std::string::npos)
            << e.what();
    }
    j = good();
    j["set"]["tags"] = "12,x";
    try {
        check_manifest_family(parse_manifest(j.dump(), "m.json"), f, "m.json");
        ADD_FAILURE() << "a bad set id list accepted";
    } catch (const ReadError& e) {
        EXPECT_NE(std::string(e.what()).find("manifest field set.tags is not an id list of tag36h11"), std::string::npos) << e.what();
    }
}

// Text nested far deeper than a manifest is refused as it is read, not
// parsed into gigabytes first.
TEST(Manifest, DeepNestingIsRefusedAsItIsRead) {
    const std::string deep(100000, '[');
    try {
        parse_manifest(deep, "m.json");
        ADD_FAILURE() << "100000 brackets read";
    } catch (const ReadError& e) {
        EXPECT_EQ(std::string(e.what()), "m.json: not a ChromaTag manifest (nested more than 16 deep)");
    }
    EXPECT_EQ(error_of(good()), "") << "the good manifest nests less";
}

// check_set is public: a run's manifest a caller built itself, of a family
// the library does not know, is a problem of the set, not an exception.
TEST(Manifest, ASetOfAnUnknownFamilyIsAProblem) {
    Manifest run = parse_manifest(good().dump(), "m.json");
    run.family = "tag99h99";
    const SetResult r = check_set(run, {});
    ASSERT_EQ(r.problems.size(), 1u);
    EXPECT_EQ(r.problems[0].rfind("the run's manifest: unknown family 'tag99h99' (known: ", 0), 0u) << r.problems[0];
}
