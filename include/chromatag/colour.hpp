#pragma once
// Colour: device values, the profile that gives them meaning, and the Lab a
// white-balanced sRGB camera (and so the detector) sees.
#include <cstdint>
#include <memory>
#include <span>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "chromatag/export.hpp"

namespace chromatag {

// CIELab relative to D65: what OpenCV's BGR2Lab computes from an sRGB frame.
struct Lab {
    double L = 0, a = 0, b = 0;
};

enum class DeviceSpace { rgb, cmyk, grey };

// A profile that cannot be used: missing, unreadable, not ICC, corrupt, or
// not an RGB/CMYK/grey output or display profile. The message starts with
// the file or preset and says which.
class CHROMATAG_EXPORT ProfileError : public std::invalid_argument {
public:
    using std::invalid_argument::invalid_argument;
};

// An ICC profile of an output or display device (wraps a Little CMS profile).
class CHROMATAG_EXPORT Profile {
public:
    // Little CMS's built-in sRGB.
    static Profile srgb();
    // A file if the argument contains '/' or ends in .icc/.icm (any case),
    // else a preset NAME.json in $CHROMATAG_PROFILES (default: the
    // project's profiles/ folder). Throws ProfileError.
    static Profile load(std::string_view name_or_path);
    // The names of the presets in the presets folder, sorted.
    static std::vector<std::string> presets();

    // The preset name, the path as given, or "srgb" for srgb().
    const std::string& name() const { return name_; }
    DeviceSpace space() const { return space_; }
    int channels() const;
    // The preset's description, else the profile's own description tag.
    std::string description() const { return description_; }
    // The ICC file's path, or "builtin:srgb".
    std::string source() const { return source_; }
    // Hex MD5 profile ID, as Little CMS's cmsMD5computeID computes it over icc().
    std::string md5() const;
    // The serialised profile: a file's bytes exactly as read, or a built-in
    // profile serialised with a fixed creation date.
    std::vector<std::uint8_t> icc() const;

private:
    friend struct ProfileData;  // the Little CMS profile, for colour code (src/colour/profile_data.hpp)
    Profile(std::string name, DeviceSpace space, std::shared_ptr<void> handle)
        : name_(std::move(name)), space_(space), handle_(std::move(handle)) {}
    std::string name_;
    DeviceSpace space_;
    std::shared_ptr<void> handle_;
    bool built_in_ = false;  // made by Little CMS, not read from a file
    std::string description_;
    std::string source_;
    std::shared_ptr<const std::vector<std::uint8_t>> file_bytes_;  // set for files
};

// Little CMS's MD5 profile ID of serialised ICC bytes (what Profile::md5()
// gives for the same profile). Throws std::runtime_error if they are not ICC.
CHROMATAG_EXPORT std::string icc_md5(std::span<const std::uint8_t> bytes);

// Device values (0..1 a channel, profile.channels() each) to the Lab an sRGB
// camera records: device -> sRGB (relative colorimetric, clipped to what the
// camera can represent) -> XYZ -> Lab(D65). CMYK values are ink amounts
// (0 = paper), grey and RGB values 0 = black.
class CHROMATAG_EXPORT CameraView {
public:
    explicit CameraView(const Profile& device);
    // Lab(D65) the camera sees for each colour (device values, channels() each).
    std::vector<Lab> lab(std::span<const double> device_values) const;
    // lab() of a single colour.
    Lab lab_of(std::span<const double> one_colour) const;
    // sRGB the camera records for these device values, 0..1 a channel.
    std::vector<double> srgb(std::span<const double> device_values) const;
    // Lab(D65) of the device colours themselves (relative colorimetric, D50
    // PCS adapted to D65 as lab() does) without the camera's sRGB clipping:
    // the distance to lab() is how far the clipping moves a colour.
    std::vector<Lab> device_lab(std::span<const double> device_values) const;

private:
    std::vector<double> scaled(std::span<const double> device_values) const;
    int channels_;
    std::shared_ptr<void> to_srgb_;   // device -> sRGB
    std::shared_ptr<void> to_xyz_;    // sRGB -> XYZ (D50 PCS)
    std::shared_ptr<void> device_to_xyz_;  // device -> XYZ (D50 PCS)
};

}  // namespace chromatag
