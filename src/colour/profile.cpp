// Device profiles: Little CMS's sRGB, the presets in profiles/ and ICC
// files, each validated as it is loaded; their serialised bytes and MD5.
#include <lcms2.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <nlohmann/json.hpp>
#include <stdexcept>

#include "chromatag/colour.hpp"
#include "io/data_dir.hpp"
#include "colour/lcms.hpp"
#include "colour/profile_data.hpp"
#include "common/text.hpp"
#include "io/handles.hpp"

namespace chromatag {
namespace {

using colour::double_format;
using colour::own_profile;

namespace fs = std::filesystem;

constexpr const char* kBuiltinSrgb = "builtin:srgb";

// A Little CMS context whose errors are collected here instead of going to
// whatever handler the process has: validation reports them in its message.
class QuietContext {
public:
    QuietContext() : ctx_(cmsCreateContext(nullptr, this)) {
        if (!ctx_) throw std::runtime_error("Little CMS could not create a context");
        cmsSetLogErrorHandlerTHR(ctx_, &QuietContext::collect);
    }
    ~QuietContext() { cmsDeleteContext(ctx_); }
    QuietContext(const QuietContext&) = delete;
    QuietContext& operator=(const QuietContext&) = delete;

    cmsContext get() const { return ctx_; }
    // What Little CMS said since the last call, as " (Little CMS: ...)".
    std::string take() {
        std::string said = messages_.empty() ? std::string() : " (Little CMS: " + messages_ + ")";
        messages_.clear();
        return said;
    }

private:
    static void collect(cmsContext ctx, cmsUInt32Number, const char* text) {
        auto* self = static_cast<QuietContext*>(cmsGetContextUserData(ctx));
        if (!self || !text) return;
        if (!self->messages_.empty()) self->messages_ += "; ";
        self->messages_ += text;
    }
    cmsContext ctx_;
    std::string messages_;
};

// ICC text may end in NULs as well as spaces.
std::string trim(const std::string& s) { return std::string(text::trim(s, std::string_view(" \t\n\r\f\v\0", 7))); }

void append_utf8(std::string& out, char32_t c) {
    if (c < 0x80) {
        out += static_cast<char>(c);
    } else if (c < 0x800) {
        out += static_cast<char>(0xc0 | (c >> 6));
        out += static_cast<char>(0x80 | (c & 0x3f));
    } else if (c < 0x10000) {
        out += static_cast<char>(0xe0 | (c >> 12));
        out += static_cast<char>(0x80 | ((c >> 6) & 0x3f));
        out += static_cast<char>(0x80 | (c & 0x3f));
    } else if (c < 0x110000) {
        out += static_cast<char>(0xf0 | (c >> 18));
        out += static_cast<char>(0x80 | ((c >> 12) & 0x3f));
        out += static_cast<char>(0x80 | ((c >> 6) & 0x3f));
        out += static_cast<char>(0x80 | (c & 0x3f));
    }
}

// The profile's description tag as UTF-8, trimmed; empty if it has none.
std::string description_tag(cmsHPROFILE h) {
    const cmsUInt32Number n = cmsGetProfileInfo(h, cmsInfoDescription, "en", "US", nullptr, 0);
    if (n == 0) return {};
    std::vector<wchar_t> wide(n / sizeof(wchar_t) + 1, L'\0');
    cmsGetProfileInfo(h, cmsInfoDescription, "en", "US", wide.data(), static_cast<cmsUInt32Number>(wide.size() * sizeof(wchar_t)));
    std::string out;
    for (wchar_t c : wide) {
        if (c == L'\0') break;
        append_utf8(out, static_cast<char32_t>(c));
    }
    return trim(out);
}

// A four-character ICC signature as text ("Lab", "GRAY"), trailing blanks dropped.
std::string signature_text(cmsUInt32Number sig) {
    std::string s;
    for (int shift = 24; shift >= 0; shift -= 8) {
        const auto c = static_cast<unsigned char>((sig >> shift) & 0xff);
        s += std::isprint(c) ? static_cast<char>(c) : '?';
    }
    return trim(s);
}

// Signatures are taken as plain numbers: a file may hold any four bytes,
// and a C++ enum of Little CMS's signatures cannot hold every value.
std::string class_problem(cmsUInt32Number cls) {
    const std::string need = "; an output or display profile is needed";
    switch (cls) {
    case cmsSigInputClass: return "is an input (scanner/camera) profile" + need;
    case cmsSigLinkClass: return "is a device link profile" + need;
    case cmsSigAbstractClass: return "is an abstract profile" + need;
    case cmsSigColorSpaceClass: return "is a colour space conversion profile" + need;
    case cmsSigNamedColorClass: return "is a named colour profile" + need;
    default: return "has unknown device class '" + signature_text(cls) + "'" + need;
    }
}

bool ends_with_icc_extension(std::string_view s) {
    if (s.size() < 4) return false;
    const std::string ext = text::lower(s.substr(s.size() - 4));
    return ext == ".icc" || ext == ".icm";
}

std::uint32_t be32(const std::vector<std::uint8_t>& b, std::size_t at) {
    return (std::uint32_t{b[at]} << 24) | (std::uint32_t{b[at + 1]} << 16) | (std::uint32_t{b[at + 2]} << 8) |
           std::uint32_t{b[at + 3]};
}

// What a validated ICC file gives a Profile.
struct CheckedFile {
    std::shared_ptr<const std::vector<std::uint8_t>> bytes;
    std::shared_ptr<void> handle;  // in Little CMS's default context
    DeviceSpace space;
    std::string description;
};

// An ICC file's bytes, whole and with a well-formed header; `what` starts
// every error message and `missing_hint` is added when the file does not
// exist.
std::shared_ptr<std::vector<std::uint8_t>> read_icc_bytes(const std::string& path, const std::string& what,
                                                          const std::string& missing_hint) {
    const auto fail = [&](const std::string& problem) { throw ProfileError(what + ": " + problem); };
    std::error_code ec;
    const fs::file_status st = fs::status(path, ec);
    if (!fs::exists(st)) {
        if (ec && ec != std::errc::no_such_file_or_directory && ec != std::errc::not_a_directory)
            fail("cannot be read (" + ec.message() + ")");
        fail("no such file" + missing_hint);
    }
    if (fs::is_directory(st)) fail("is a directory, not an ICC file");
    if (!fs::is_regular_file(st)) fail("is not a regular file");
    // Read whole: a printer's profile with its tables takes a few MB.
    constexpr std::uintmax_t kMaxIccBytes = 64u << 20;
    if (const std::uintmax_t size = fs::file_size(path, ec); !ec && size > kMaxIccBytes)
        fail(std::to_string(size) + " bytes, too large for an ICC profile (at most 64 MB)");
    std::ifstream in(path, std::ios::binary);
    if (!in) fail(std::string("cannot be read (") + std::strerror(errno) + ")");
    auto bytes = std::make_shared<std::vector<std::uint8_t>>(std::istreambuf_iterator<char>(in),
                                                             std::istreambuf_iterator<char>());
    if (in.bad()) fail("cannot be read (I/O error)");

    // The header: 128 bytes, its size first and 'acsp' at byte 36.
    if (bytes->size() < 128 || std::memcmp(bytes->data() + 36, "acsp", 4) != 0) fail("not an ICC profile");
    const std::uint32_t declared = be32(*bytes, 0);
    if (declared > bytes->size())
        fail("truncated ICC profile (its header declares " + std::to_string(declared) + " bytes, the file has " +
             std::to_string(bytes->size()) + ")");
    if (declared < bytes->size())
        fail("corrupt ICC profile (its header declares " + std::to_string(declared) + " bytes, the file has " +
             std::to_string(bytes->size()) + ")");
    return bytes;
}

// Reads and validates an ICC file: an output or display profile of an RGB,
// CMYK or grey device that Little CMS can transform both ways.
CheckedFile check_icc_file(const std::string& path, const std::string& what, const std::string& missing_hint) {
    const auto fail = [&](const std::string& problem) { throw ProfileError(what + ": " + problem); };
    auto bytes = read_icc_bytes(path, what, missing_hint);
    QuietContext quiet;
    io::LcmsProfile p(cmsOpenProfileFromMemTHR(quiet.get(), bytes->data(), static_cast<cmsUInt32Number>(bytes->size())));
    if (!p) fail("corrupt ICC profile, Little CMS cannot open it" + quiet.take());
    auto* h = static_cast<cmsHPROFILE>(p.get());

    const auto cls = static_cast<cmsUInt32Number>(cmsGetDeviceClass(h));
    if (cls != cmsSigOutputClass && cls != cmsSigDisplayClass) fail(class_problem(cls));
    DeviceSpace space{};
    switch (const auto cs = static_cast<cmsUInt32Number>(cmsGetColorSpace(h))) {
    case cmsSigRgbData: space = DeviceSpace::rgb; break;
    case cmsSigCmykData: space = DeviceSpace::cmyk; break;
    case cmsSigGrayData: space = DeviceSpace::grey; break;
    default: fail("colour space " + signature_text(cs) + " is not RGB, CMYK or grey");
    }

    // Both directions the toolkit uses, relative colorimetric: sRGB design
    // colours onto the device, and device colours back to the camera.
    io::LcmsProfile srgb(cmsCreate_sRGBProfileTHR(quiet.get()));
    if (!srgb) throw std::runtime_error("Little CMS could not create an sRGB profile");
    quiet.take();
    io::LcmsTransform to_device(cmsCreateTransformTHR(quiet.get(), srgb.get(), TYPE_RGB_DBL, h, double_format(space),
                                                      INTENT_RELATIVE_COLORIMETRIC, cmsFLAGS_NOCACHE));
    if (!to_device)
        fail("cannot be the output of a relative colorimetric transform from sRGB (tables or tags missing or damaged)" +
             quiet.take());
    io::LcmsTransform from_device(cmsCreateTransformTHR(quiet.get(), h, double_format(space), srgb.get(), TYPE_RGB_DBL,
                                                        INTENT_RELATIVE_COLORIMETRIC, cmsFLAGS_NOCACHE));
    if (!from_device)
        fail("cannot be the input of a relative colorimetric transform to sRGB (tables or tags missing or damaged)" +
             quiet.take());

    CheckedFile out;
    out.description = description_tag(h);
    out.space = space;
    out.handle = own_profile(cmsOpenProfileFromMem(bytes->data(), static_cast<cmsUInt32Number>(bytes->size())));
    out.bytes = std::move(bytes);
    return out;
}

fs::path presets_dir() { return data_dir("profiles").dir; }

std::string joined(const std::vector<std::string>& names) {
    std::string s;
    for (const auto& n : names) s += (s.empty() ? "" : ", ") + n;
    return s;
}

// Little CMS's built-in sRGB as the bytes icc() gives.
void fix_creation_date(std::vector<std::uint8_t>& bytes) {
    if (bytes.size() < 36) return;
    // Little CMS stamps profiles it creates with the current time (header
    // bytes 24-35); a fixed date keeps output files byte-identical.
    static constexpr std::uint8_t kDate[12] = {0x07, 0xd0, 0, 1, 0, 1, 0, 0, 0, 0, 0, 0};  // 2000-01-01
    std::copy(std::begin(kDate), std::end(kDate), bytes.begin() + 24);
}

}  // namespace

Profile Profile::srgb() {
    Profile p("srgb", DeviceSpace::rgb, own_profile(cmsCreate_sRGBProfile()));
    p.built_in_ = true;
    p.source_ = kBuiltinSrgb;
    p.description_ = description_tag(ProfileData::lcms(p));
    return p;
}

std::vector<std::string> Profile::presets() {
    std::vector<std::string> names;
    std::error_code ec;
    for (fs::directory_iterator it(presets_dir(), ec), end; !ec && it != end; it.increment(ec))
        if (it->path().extension() == ".json" && it->is_regular_file(ec)) names.push_back(it->path().stem().string());
    std::sort(names.begin(), names.end());
    return names;
}

Profile Profile::load(std::string_view name_or_path) {
    const std::string arg(name_or_path);
    if (arg.empty()) throw ProfileError("empty profile name: give a preset name or an ICC file path");

    if (arg.find('/') != std::string::npos || ends_with_icc_extension(arg)) {
        CheckedFile f = check_icc_file(arg, arg, "");
        Profile p(arg, f.space, std::move(f.handle));
        p.description_ = std::move(f.description);
        p.source_ = arg;
        p.file_bytes_ = std::move(f.bytes);
        return p;
    }

    const DataDir found = data_dir("profiles");
    const fs::path& dir = found.dir;
    const fs::path file = dir / (arg + ".json");
    std::error_code ec;
    if (!fs::is_regular_file(file, ec)) {
        const std::vector<std::string> names = presets();
        throw ProfileError("unknown profile preset '" + arg + "'; " +
                           (names.empty() ? "no presets found in " + dir.string()
                                          : "available: " + joined(names) + " (in " + dir.string() + ")") +
                           "; or give the path of an ICC file (" + describe_search(found) + ")");
    }
    const std::string what = "preset '" + arg + "' (" + file.string() + ")";
    nlohmann::json j;
    {
        std::ifstream in(file);
        if (!in) throw ProfileError(what + ": cannot be read (" + std::strerror(errno) + ")");
        try {
            j = nlohmann::json::parse(in);
        } catch (const nlohmann::json::exception& e) {
            throw ProfileError(what + ": not valid JSON (" + e.what() + ")");
        }
    }
    if (!j.is_object() || !j.contains("icc") || !j["icc"].is_string())
        throw ProfileError(what + ": needs an \"icc\" string (an ICC file path or \"" + kBuiltinSrgb + "\")");
    for (const char* key : {"description", "package"})
        if (j.contains(key) && !j[key].is_string())
            throw ProfileError(what + ": \"" + key + "\" must be a string");
    const std::string icc = j["icc"].get<std::string>();
    const std::string description = j.value("description", std::string());
    const std::string package = j.value("package", std::string());

    if (icc.rfind("builtin:", 0) == 0) {
        if (icc != kBuiltinSrgb)
            throw ProfileError(what + ": unknown built-in profile '" + icc + "' (only " + kBuiltinSrgb + ")");
        Profile p = srgb();
        p.name_ = arg;
        if (!description.empty()) p.description_ = description;
        return p;
    }

    fs::path icc_path(icc);
    if (icc_path.is_relative()) icc_path = dir / icc_path;
    const std::string hint = package.empty() ? "" : " (Debian package " + package + " provides it)";
    CheckedFile f = check_icc_file(icc_path.string(), "preset '" + arg + "' (" + icc_path.string() + ")", hint);
    Profile p(arg, f.space, std::move(f.handle));
    p.description_ = description.empty() ? std::move(f.description) : description;
    p.source_ = icc_path.string();
    p.file_bytes_ = std::move(f.bytes);
    return p;
}

int Profile::channels() const {
    switch (space_) {
    case DeviceSpace::rgb: return 3;
    case DeviceSpace::cmyk: return 4;
    case DeviceSpace::grey: return 1;
    }
    return 3;
}

std::vector<std::uint8_t> Profile::icc() const {
    if (file_bytes_) return *file_bytes_;
    cmsUInt32Number size = 0;
    auto* h = static_cast<cmsHPROFILE>(handle_.get());
    if (!cmsSaveProfileToMem(h, nullptr, &size)) throw std::runtime_error("cannot serialise profile " + name_);
    std::vector<std::uint8_t> bytes(size);
    if (!cmsSaveProfileToMem(h, bytes.data(), &size)) throw std::runtime_error("cannot serialise profile " + name_);
    bytes.resize(size);
    if (built_in_) fix_creation_date(bytes);
    return bytes;
}

std::string Profile::md5() const {
    // Over icc() (so a built-in profile's ID does not depend on the clock).
    return icc_md5(icc());
}

std::string icc_md5(std::span<const std::uint8_t> bytes) {
    // Opened afresh so the result does not depend on what was read before.
    QuietContext quiet;
    io::LcmsProfile p(cmsOpenProfileFromMemTHR(quiet.get(), bytes.data(), static_cast<cmsUInt32Number>(bytes.size())));
    if (!p || !cmsMD5computeID(static_cast<cmsHPROFILE>(p.get())))
        throw std::runtime_error("cannot compute the MD5 of an ICC profile" + quiet.take());
    cmsUInt8Number id[16];
    cmsGetHeaderProfileID(static_cast<cmsHPROFILE>(p.get()), id);
    static constexpr char kHex[] = "0123456789abcdef";
    std::string hex;
    for (cmsUInt8Number byte : id) {
        hex += kHex[byte >> 4];
        hex += kHex[byte & 0xf];
    }
    return hex;
}

}  // namespace chromatag
