// Output-device profiles: presets and ICC files, what is refused and why,
// identity (description, source, MD5, faithful bytes), and the camera's view
// of CMYK and grey devices.
#include <gtest/gtest.h>
#include <lcms2.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <optional>
#include <string>
#include <vector>

#include "chromatag/colour.hpp"
#include "colour/profile_data.hpp"
#include "throws.hpp"

namespace fs = std::filesystem;
using namespace chromatag;

namespace {

const std::string kIccDir = "/usr/share/color/icc/";
const std::string kSwopFile = kIccDir + "ghostscript/default_cmyk.icc";
const std::string kGrayFile = kIccDir + "ghostscript/default_gray.icc";
const std::string kAdobeFile = kIccDir + "compatibleWithAdobeRGB1998.icc";
const std::string kLabIdentityFile = kIccDir + "LCMSLABI.ICM";
const std::string kItuLabFile = kIccDir + "ITULab.icc";

std::vector<std::uint8_t> read_bytes(const fs::path& p) {
    std::ifstream in(p, std::ios::binary);
    return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

void write_bytes(const fs::path& p, const std::vector<std::uint8_t>& bytes) {
    std::ofstream out(p, std::ios::binary);
    out.write(reinterpret_cast<const char*>(bytes.data()), static_cast<std::streamsize>(bytes.size()));
}

void write_text(const fs::path& p, const std::string& text) { std::ofstream(p) << text; }

// The message of the ProfileError `load` throws, or a failure if it throws none.
std::string load_error(const std::string& arg) {
    try {
        Profile::load(arg);
    } catch (const ProfileError& e) {
        return e.what();
    }
    ADD_FAILURE() << "Profile::load(\"" << arg << "\") was accepted";
    return {};
}

bool starts_with(const std::string& s, const std::string& prefix) { return s.rfind(prefix, 0) == 0; }
bool has(const std::string& s, const std::string& part) { return s.find(part) != std::string::npos; }

double delta_e(const Lab& x, const Lab& y) { return std::hypot(x.L - y.L, x.a - y.a, x.b - y.b); }

// Unsets CHROMATAG_PROFILES for the test (so presets come from the project's
// folder) and restores it after; gives each test its own temporary folder.
class ProfileTest : public ::testing::Test {
protected:
    void SetUp() override {
        cwd_ = fs::current_path();
        if (const char* v = std::getenv("CHROMATAG_PROFILES")) saved_env_ = v;
        unsetenv("CHROMATAG_PROFILES");
        const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
        tmp_ = fs::temp_directory_path() /
               ("chromatag-profile-" + std::to_string(getpid()) + "-" + info->name());
        fs::remove_all(tmp_);
        fs::create_directories(tmp_);
    }
    void TearDown() override {
        fs::current_path(cwd_);
        if (saved_env_) setenv("CHROMATAG_PROFILES", saved_env_->c_str(), 1);
        else unsetenv("CHROMATAG_PROFILES");
        std::error_code ec;
        fs::remove_all(tmp_, ec);
    }
    // Saves a Little CMS profile (and closes it) as `name` in the temp folder.
    std::string save(cmsHPROFILE h, const std::string& name) {
        const std::string path = (tmp_ / name).string();
        EXPECT_TRUE(cmsSaveProfileToFile(h, path.c_str()));
        cmsCloseProfile(h);
        return path;
    }
    fs::path tmp_, cwd_;
    std::optional<std::string> saved_env_;
};

// ---- presets and files -------------------------------------------------

TEST_F(ProfileTest, PresetsLoadWithTheirSpaceChannelsAndSource) {
    struct Expect {
        const char* name;
        DeviceSpace space;
        int channels;
        std::string source;
        const char* in_description;
    };
    const Expect expected[] = {
        {"srgb", DeviceSpace::rgb, 3, "builtin:srgb", "sRGB"},
        {"swop", DeviceSpace::cmyk, 4, kSwopFile, "SWOP"},
        {"adobergb", DeviceSpace::rgb, 3, kAdobeFile, "Adobe RGB"},
        {"gray", DeviceSpace::grey, 1, kGrayFile, "sGray"},
    };
    for (const Expect& e : expected) {
        SCOPED_TRACE(e.name);
        const Profile p = Profile::load(e.name);
        EXPECT_EQ(p.name(), e.name);
        EXPECT_EQ(p.space(), e.space);
        EXPECT_EQ(p.channels(), e.channels);
        EXPECT_EQ(p.source(), e.source);
        EXPECT_TRUE(has(p.description(), e.in_description)) << p.description();
        EXPECT_NE(ProfileData::lcms(p), nullptr);
    }
    // The preset's own description wins over the profile's tag.
    EXPECT_EQ(Profile::load("swop").description(),
              "Artifex CMYK SWOP (coated press), shipped by Debian's libgs-common");
}

TEST_F(ProfileTest, PresetListIsSortedAndHasTheShippedOnes) {
    const std::vector<std::string> names = Profile::presets();
    EXPECT_TRUE(std::is_sorted(names.begin(), names.end()));
    for (const char* n : {"adobergb", "gray", "srgb", "swop"})
        EXPECT_NE(std::find(names.begin(), names.end(), n), names.end()) << n;
}

TEST_F(ProfileTest, PathLoadsTheFileWithItsOwnDescriptionAndExactBytes) {
    const Profile p = Profile::load(kSwopFile);
    EXPECT_EQ(p.name(), kSwopFile);
    EXPECT_EQ(p.source(), kSwopFile);
    EXPECT_EQ(p.space(), DeviceSpace::cmyk);
    EXPECT_EQ(p.channels(), 4);
    EXPECT_EQ(p.description(), "Artifex CMYK SWOP Profile");
    const std::vector<std::uint8_t> file = read_bytes(kSwopFile);
    ASSERT_EQ(file.size(), 187484u);
    EXPECT_EQ(p.icc(), file);                       // embedded as read, not re-serialised
    EXPECT_EQ(Profile::load("swop").icc(), file);  // the preset is the same file

    const Profile g = Profile::load(kGrayFile);
    EXPECT_EQ(g.space(), DeviceSpace::grey);
    EXPECT_EQ(g.channels(), 1);
    EXPECT_EQ(g.icc(), read_bytes(kGrayFile));
}

TEST_F(ProfileTest, IccOrIcmEndingInAnyCaseIsAPathNotAPreset) {
    // No '/', but the ending makes it a file: "no such file", not "unknown preset".
    for (const std::string arg : {"swop.ICC", "swop.icm", "Swop.Icm"}) {
        const std::string msg = load_error(arg);
        EXPECT_TRUE(starts_with(msg, arg + ": no such file")) << msg;
    }
    // And a relative path with a slash is read relative to the working folder.
    fs::copy_file(kGrayFile, tmp_ / "grey.ICM");
    fs::current_path(tmp_);  // TearDown goes back
    const Profile p = Profile::load("grey.ICM");
    const Profile q = Profile::load("./grey.ICM");
    EXPECT_EQ(p.space(), DeviceSpace::grey);
    EXPECT_EQ(q.source(), "./grey.ICM");
}

TEST_F(ProfileTest, BuiltInSrgbKeepsItsSerialisation) {
    const Profile a = Profile::srgb();
    EXPECT_EQ(a.name(), "srgb");
    EXPECT_EQ(a.source(), "builtin:srgb");
    EXPECT_FALSE(a.description().empty());
    const std::vector<std::uint8_t> bytes = a.icc();
    ASSERT_GE(bytes.size(), 128u);
    const std::vector<std::uint8_t> date(bytes.begin() + 24, bytes.begin() + 36);
    EXPECT_EQ(date, (std::vector<std::uint8_t>{0x07, 0xd0, 0, 1, 0, 1, 0, 0, 0, 0, 0, 0}));
    EXPECT_EQ(Profile::load("srgb").icc(), bytes);
}

// ---- identity ----------------------------------------------------------

TEST_F(ProfileTest, Md5IsStableForTheSameFileAndDiffersBetweenProfiles) {
    const std::string swop = Profile::load("swop").md5();
    EXPECT_EQ(swop.size(), 32u);
    EXPECT_EQ(swop.find_first_not_of("0123456789abcdef"), std::string::npos) << swop;
    EXPECT_EQ(Profile::load(kSwopFile).md5(), swop);
    // A copy elsewhere is the same profile; using the profile does not change it.
    fs::copy_file(kSwopFile, tmp_ / "copy.icc");
    const Profile copy = Profile::load((tmp_ / "copy.icc").string());
    const CameraView used(copy);
    (void)used.lab_of(std::array{0.5, 0.5, 0.5, 0.5});
    EXPECT_EQ(copy.md5(), swop);

    const std::string srgb = Profile::srgb().md5();
    EXPECT_EQ(Profile::srgb().md5(), srgb);  // no clock in it
    EXPECT_EQ(Profile::load("srgb").md5(), srgb);
    EXPECT_NE(srgb, swop);
    EXPECT_NE(Profile::load("gray").md5(), swop);
    EXPECT_NE(Profile::load("adobergb").md5(), srgb);
}

// ---- what is refused ---------------------------------------------------

TEST_F(ProfileTest, MissingFileIsRefusedByName) {
    const std::string path = (tmp_ / "nowhere" / "printer.icc").string();
    EXPECT_EQ(load_error(path), path + ": no such file");
    const std::string dir = tmp_.string() + "/";
    EXPECT_EQ(load_error(dir), dir + ": is a directory, not an ICC file");
    EXPECT_EQ(load_error("/dev/null"), "/dev/null: is not a regular file");
    const std::string under_file = kGrayFile + "/x.icc";  // a file where a folder should be
    EXPECT_EQ(load_error(under_file), under_file + ": no such file");
}

TEST_F(ProfileTest, TextFileRenamedIccIsNotAnIccProfile) {
    const std::string path = (tmp_ / "notes.icc").string();
    write_text(path, "This is not a colour profile, just some text that is long enough to fill a header. "
                     "More text, more text, more text, more text, more text, more text.\n");
    EXPECT_EQ(load_error(path), path + ": not an ICC profile");
    const std::string empty = (tmp_ / "empty.icm").string();
    write_text(empty, "");
    EXPECT_EQ(load_error(empty), empty + ": not an ICC profile");
}

TEST_F(ProfileTest, TruncatedCopyIsRefused) {
    std::vector<std::uint8_t> bytes = read_bytes(kSwopFile);
    ASSERT_EQ(bytes.size(), 187484u);
    bytes.resize(100000);
    const std::string path = (tmp_ / "truncated_cmyk.icc").string();
    write_bytes(path, bytes);
    EXPECT_EQ(load_error(path),
              path + ": truncated ICC profile (its header declares 187484 bytes, the file has 100000)");
}

TEST_F(ProfileTest, CorruptTagTableIsRefusedWithLittleCmsReasonAndNothingGoesToItsGlobalHandler) {
    std::vector<std::uint8_t> bytes = read_bytes(kGrayFile);
    ASSERT_GE(bytes.size(), 132u);
    bytes[128] = bytes[129] = bytes[130] = bytes[131] = 0xff;  // tag count 4294967295
    const std::string path = (tmp_ / "corrupt.icc").string();
    write_bytes(path, bytes);

    static int global_messages;
    global_messages = 0;
    cmsSetLogErrorHandler([](cmsContext, cmsUInt32Number, const char*) { ++global_messages; });
    const std::string msg = load_error(path);
    cmsSetLogErrorHandler(nullptr);
    EXPECT_TRUE(starts_with(msg, path + ": corrupt ICC profile, Little CMS cannot open it (Little CMS: ")) << msg;
    EXPECT_EQ(global_messages, 0) << "Little CMS reported through the process-wide handler";
}

TEST_F(ProfileTest, ProfileMissingTheTagsATransformNeedsIsRefused) {
    cmsHPROFILE h = cmsCreate_sRGBProfile();
    ASSERT_TRUE(cmsWriteTag(h, cmsSigRedColorantTag, nullptr));  // delete rXYZ
    const std::string path = save(h, "no_red.icc");
    const std::string msg = load_error(path);
    EXPECT_TRUE(starts_with(msg, path + ": cannot be the output of a relative colorimetric transform from sRGB"))
        << msg;
}

TEST_F(ProfileTest, InputClassProfileIsRefused) {
    cmsHPROFILE h = cmsCreate_sRGBProfile();
    cmsSetDeviceClass(h, cmsSigInputClass);
    const std::string path = save(h, "camera.icc");
    EXPECT_EQ(load_error(path),
              path + ": is an input (scanner/camera) profile; an output or display profile is needed");
}

TEST_F(ProfileTest, DeviceLinkIsRefused) {
    const std::string path = save(cmsCreateInkLimitingDeviceLink(cmsSigCmykData, 300), "inklimit.icc");
    EXPECT_EQ(load_error(path), path + ": is a device link profile; an output or display profile is needed");
}

TEST_F(ProfileTest, LabSpaceProfilesAreRefused) {
    // A display-class profile in Lab: refused for its colour space.
    EXPECT_EQ(load_error(kLabIdentityFile), kLabIdentityFile + ": colour space Lab is not RGB, CMYK or grey");
    // A colour-space-class Lab profile: refused for its class first.
    EXPECT_EQ(load_error(kItuLabFile),
              kItuLabFile + ": is a colour space conversion profile; an output or display profile is needed");
}

TEST_F(ProfileTest, UnknownPresetListsTheAvailableOnes) {
    const std::string msg = load_error("nosuchpreset");
    EXPECT_TRUE(starts_with(msg, "unknown profile preset 'nosuchpreset'; available: ")) << msg;
    EXPECT_TRUE(has(msg, "adobergb, gray, srgb, swop")) << msg;
    EXPECT_TRUE(has(load_error(""), "empty profile name"));
}

TEST_F(ProfileTest, PresetsFolderFromTheEnvironment) {
    write_text(tmp_ / "house.json", R"({"description": "our press", "icc": "house.icc", "package": "house-icc"})");
    write_text(tmp_ / "screen.json", R"({"icc": "builtin:srgb"})");
    write_text(tmp_ / "ghost.json", R"({"icc": "/nonexistent/ghost.icc", "package": "ghost-profiles"})");
    write_text(tmp_ / "broken.json", R"({"icc": )");
    write_text(tmp_ / "noicc.json", R"({"description": "x"})");
    write_text(tmp_ / "magic.json", R"({"icc": "builtin:adobergb"})");
    fs::copy_file(kGrayFile, tmp_ / "house.icc");
    setenv("CHROMATAG_PROFILES", tmp_.c_str(), 1);

    const Profile house = Profile::load("house");  // relative to the presets folder
    EXPECT_EQ(house.space(), DeviceSpace::grey);
    EXPECT_EQ(house.description(), "our press");
    EXPECT_EQ(house.source(), (tmp_ / "house.icc").string());
    const Profile screen = Profile::load("screen");
    EXPECT_EQ(screen.source(), "builtin:srgb");
    EXPECT_EQ(screen.name(), "screen");
    EXPECT_FALSE(screen.description().empty());  // the profile's own

    const std::string label = "preset 'ghost' (/nonexistent/ghost.icc)";
    EXPECT_EQ(load_error("ghost"), label + ": no such file (Debian package ghost-profiles provides it)");
    EXPECT_TRUE(starts_with(load_error("broken"), "preset 'broken' (" + (tmp_ / "broken.json").string() +
                                                      "): not valid JSON"));
    EXPECT_TRUE(has(load_error("noicc"), "): needs an \"icc\" string"));
    EXPECT_TRUE(has(load_error("magic"), "unknown built-in profile 'builtin:adobergb'"));
    // The listing is of this folder now.
    EXPECT_TRUE(has(load_error("swop"), "available: broken, ghost, house, magic, noicc, screen (in "))
        << load_error("swop");
}

// ---- the camera's view of other devices --------------------------------

TEST_F(ProfileTest, SwopPaperIsWhiteAndFullBlackIsDark) {
    const CameraView camera(Profile::load("swop"));
    const Lab paper = camera.lab_of(std::array{0.0, 0.0, 0.0, 0.0});
    EXPECT_NEAR(paper.L, 100.0, 1.0);
    EXPECT_NEAR(paper.a, 0.0, 1.0);
    EXPECT_NEAR(paper.b, 0.0, 1.0);
    const Lab black = camera.lab_of(std::array{0.0, 0.0, 0.0, 1.0});
    EXPECT_LT(black.L, 35.0);
    const Lab rich = camera.lab_of(std::array{1.0, 1.0, 1.0, 1.0});
    EXPECT_LT(rich.L, black.L);
    // Inks are 0..1 here (scaled to Little CMS's 0..100): full cyan is a
    // strong blue-green, not a faint tint of paper.
    // (measured: L 67.5, a -15.1, b -42.1 after the camera's clipping).
    const Lab cyan = camera.lab_of(std::array{1.0, 0.0, 0.0, 0.0});
    EXPECT_LT(cyan.L, 75.0);
    EXPECT_LT(cyan.a, -10.0);
    EXPECT_LT(cyan.b, -35.0);
}

TEST_F(ProfileTest, SeedPaletteThroughSwopKeepsItsContrast) {
    // bits 00, 10 (a), 01 (b), 11: kBitA = 1, kBitB = 2 order.
    const std::array<std::array<std::uint8_t, 3>, 4> seed = {{
        {25, 255, 255},   // 00
        {200, 114, 239},  // a-bit: 10
        {82, 255, 0},     // b-bit: 01
        {255, 125, 42},   // 11
    }};
    const Profile swop = Profile::load("swop");
    cmsHPROFILE srgb = cmsCreate_sRGBProfile();
    cmsHTRANSFORM to_swop = cmsCreateTransform(srgb, TYPE_RGB_8, ProfileData::lcms(swop),
                                               TYPE_CMYK_DBL, INTENT_RELATIVE_COLORIMETRIC, cmsFLAGS_NOCACHE);
    ASSERT_NE(to_swop, nullptr);
    std::vector<double> cmyk(16);
    cmsDoTransform(to_swop, seed.data(), cmyk.data(), 4);
    cmsDeleteTransform(to_swop);
    cmsCloseProfile(srgb);
    for (double& v : cmyk) v /= 100.0;  // Little CMS's percentages to 0..1

    const std::vector<Lab> lab = CameraView(swop).lab(cmyk);
    ASSERT_EQ(lab.size(), 4u);
    const Lab &c00 = lab[0], &c10 = lab[1], &c01 = lab[2], &c11 = lab[3];
    const double a_contrast = std::min(c11.a, c10.a) - std::max(c01.a, c00.a);
    const double b_contrast = std::min(c11.b, c01.b) - std::max(c10.b, c00.b);
    EXPECT_NEAR(a_contrast, 52.1, 1.0);
    EXPECT_NEAR(b_contrast, 66.5, 1.0);
}

TEST_F(ProfileTest, GreyDeviceRunsFromBlackToWhiteWithoutColour) {
    const CameraView camera(Profile::load("gray"));
    const std::vector<double> steps = {0.0, 0.25, 0.5, 0.75, 1.0};
    const std::vector<Lab> lab = camera.lab(steps);
    ASSERT_EQ(lab.size(), steps.size());
    EXPECT_LT(lab.front().L, 2.0);
    EXPECT_NEAR(lab.back().L, 100.0, 1.0);
    for (std::size_t i = 0; i < lab.size(); ++i) {
        EXPECT_NEAR(lab[i].a, 0.0, 0.5) << i;
        EXPECT_NEAR(lab[i].b, 0.0, 0.5) << i;
        if (i > 0) {
            EXPECT_GT(lab[i].L, lab[i - 1].L + 10.0) << i;
        }
    }
    EXPECT_EQ(camera.srgb(steps).size(), 3 * steps.size());
}

TEST_F(ProfileTest, DeviceLabSkipsTheCameraClipping) {
    // sRGB device: the camera clips nothing, so both views agree.
    const CameraView srgb_camera(Profile::srgb());
    const std::vector<double> rgb = {1, 0, 0, 0, 1, 0, 0.2, 0.4, 0.9, 1, 1, 1};
    const std::vector<Lab> seen = srgb_camera.lab(rgb), own = srgb_camera.device_lab(rgb);
    ASSERT_EQ(own.size(), 4u);
    for (std::size_t i = 0; i < own.size(); ++i) EXPECT_LT(delta_e(seen[i], own[i]), 0.05) << i;

    // Adobe RGB's full green lies outside sRGB: the clipping moves it; mid grey stays.
    const CameraView adobe(Profile::load("adobergb"));
    const std::vector<double> green_grey = {0, 1, 0, 0.5, 0.5, 0.5};
    const std::vector<Lab> a_seen = adobe.lab(green_grey), a_own = adobe.device_lab(green_grey);
    EXPECT_GT(delta_e(a_seen[0], a_own[0]), 10.0);
    EXPECT_LT(a_own[0].a, a_seen[0].a);  // the device's green is greener than the camera can record
    EXPECT_LT(delta_e(a_seen[1], a_own[1]), 0.05);

    // SWOP: paper is in the camera's gamut, full cyan is not.
    const CameraView swop(Profile::load("swop"));
    const std::vector<double> paper_cyan = {0, 0, 0, 0, 1, 0, 0, 0};
    const std::vector<Lab> s_seen = swop.lab(paper_cyan), s_own = swop.device_lab(paper_cyan);
    EXPECT_NEAR(s_own[0].L, 100.0, 1.0);
    EXPECT_LT(delta_e(s_seen[0], s_own[0]), 0.05);
    EXPECT_GT(delta_e(s_seen[1], s_own[1]), 10.0);  // measured: 18.7
    EXPECT_LT(s_own[1].a, s_seen[1].a);
}

TEST_F(ProfileTest, DeviceValuesMustComeInWholeColours) {
    const CameraView swop(Profile::load("swop"));
    const std::vector<double> five = {0, 0, 0, 0, 0};
    EXPECT_TRUE(throws<std::invalid_argument>([&] { swop.lab(five); }, "device values come 4 a colour, got 5"));
    EXPECT_TRUE(throws<std::invalid_argument>([&] { swop.device_lab(five); }, "device values come 4 a colour, got 5"));
}

}  // namespace
