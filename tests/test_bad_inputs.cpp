// Inputs that once crashed a reader or parser (found by the fuzz targets,
// tests/fuzz/; each is also in its target's corpus as regress-*): each is
// now refused with the reader's own error, naming what is wrong.
#include <gtest/gtest.h>
#include <sys/resource.h>

#include <fstream>
#include <sstream>
#include <string>

#include "chromatag/manifest.hpp"
#include "chromatag/verify.hpp"

using namespace chromatag;

namespace {

std::string read_text(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    std::ostringstream s;
    s << in.rdbuf();
    return s.str();
}

// The manifest of a one-tag sheet as the generator writes it.
std::string good_manifest() { return read_text("tests/fuzz/corpus/manifest/seed-srgb.json"); }

// `json` with the first `from` replaced by `to`.
std::string replaced(std::string json, const std::string& from, const std::string& to) {
    const std::size_t at = json.find(from);
    EXPECT_NE(at, std::string::npos) << from;
    if (at != std::string::npos) json.replace(at, from.size(), to);
    return json;
}

// The ReadError parse_manifest throws, or "" if it accepts the text.
std::string manifest_error(const std::string& json) {
    try {
        parse_manifest(json, "sheet.png");
    } catch (const ReadError& e) {
        return e.what();
    }
    return "";
}

// The most memory this process has held so far, in MB.
long peak_mb() {
    rusage usage{};
    getrusage(RUSAGE_SELF, &usage);
    return usage.ru_maxrss / 1024;
}

}  // namespace

TEST(BadInputs, TheGoodManifestReads) {
    EXPECT_EQ(manifest_error(good_manifest()), "");
}

// A swatch's bits index the palette: a_bit 5 or b_bit 2 went past it
// (std::out_of_range, not a ReadError), a negative b_bit was shifted.
TEST(BadInputs, SwatchBitsOtherThanZeroOrOne) {
    for (const auto& [from, to] : {std::pair{"\"a_bit\":1,\"b_bit\":0", "\"a_bit\":5,\"b_bit\":0"},
                                   {"\"a_bit\":0,\"b_bit\":1", "\"a_bit\":0,\"b_bit\":2"},
                                   {"\"a_bit\":0,\"b_bit\":1", "\"a_bit\":0,\"b_bit\":-1"}}) {
        const std::string error = manifest_error(replaced(good_manifest(), from, to));
        EXPECT_NE(error.find("sheet.png: "), std::string::npos) << to << ": " << error;
        EXPECT_NE(error.find("_bit is "), std::string::npos) << to << ": " << error;
        EXPECT_NE(error.find(" 0-1"), std::string::npos) << to << ": " << error;
    }
    EXPECT_NE(manifest_error(read_text("tests/fuzz/corpus/manifest/regress-swatch-bits.json")), "");
}

TEST(BadInputs, FamilyWholeNumbersOutOfRange) {
    try {
        ChromaFamily::load("tests/fuzz/corpus/family/regress-float-rotation.json");
        ADD_FAILURE() << "loaded";
    } catch (const std::invalid_argument& e) {
        EXPECT_NE(std::string(e.what()).find("regress-float-rotation.json: b_rotation_deg must be a whole number"),
                  std::string::npos)
            << e.what();
    }
}

// An ICC file whose colour space is no signature Little CMS names: held in
// its C++ enum, the value was undefined behaviour (UBSan fails this test
// in the sanitizer build; the message was right either way).
TEST(BadInputs, IccSignatureNoEnumHolds) {
    try {
        Profile::load("tests/fuzz/corpus/icc/regress-colour-space.icc");
        ADD_FAILURE() << "loaded";
    } catch (const ProfileError& e) {
        EXPECT_NE(std::string(e.what()).find("is not RGB, CMYK or grey"), std::string::npos) << e.what();
    }
}

// A 1.4 KB PNG whose text chunk states 1.2 GB: libpng allocated and cleared
// that much before finding the file short. Refused before libpng reads it.
TEST(BadInputs, PngChunkLongerThanTheFile) {
    const long before = peak_mb();
    try {
        OutputFile::open("tests/fuzz/corpus/png/regress-chunk-length.png", 72);
        ADD_FAILURE() << "opened";
    } catch (const ReadError& e) {
        EXPECT_NE(std::string(e.what()).find("regress-chunk-length.png: truncated or corrupt PNG"), std::string::npos)
            << e.what();
    }
    EXPECT_LT(peak_mb() - before, 100) << "MB held at most while reading it";
}

// An iCCP chunk whose profile Little CMS cannot open: icc_md5's
// std::runtime_error escaped OutputFile::open, which throws ReadError only.
TEST(BadInputs, PngProfileThatIsNotIcc) {
    try {
        OutputFile::open("tests/fuzz/corpus/png/regress-icc-not-icc.png", 72);
        ADD_FAILURE() << "opened";
    } catch (const ReadError& e) {
        EXPECT_NE(std::string(e.what()).find("regress-icc-not-icc.png: its embedded ICC profile cannot be used"),
                  std::string::npos)
            << e.what();
    }
}
