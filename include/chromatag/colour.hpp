#pragma once
// Colour: device values, the profile that gives them meaning, and the Lab a
// white-balanced sRGB camera (and so the detector) sees.
#include <cstdint>
#include <memory>
#include <span>
#include <string>
#include <vector>

namespace chromatag {

// CIELab relative to D65: what OpenCV's BGR2Lab computes from an sRGB frame.
struct Lab {
    double L = 0, a = 0, b = 0;
};

enum class DeviceSpace { rgb, cmyk, grey };

// An ICC profile of an output or display device (wraps a Little CMS profile).
class Profile {
public:
    static Profile srgb();

    const std::string& name() const { return name_; }
    DeviceSpace space() const { return space_; }
    int channels() const;
    std::vector<std::uint8_t> icc() const;  // the serialised profile
    void* handle() const { return handle_.get(); }

private:
    Profile(std::string name, DeviceSpace space, std::shared_ptr<void> handle)
        : name_(std::move(name)), space_(space), handle_(std::move(handle)) {}
    std::string name_;
    DeviceSpace space_;
    std::shared_ptr<void> handle_;
    bool built_in_ = false;  // made by Little CMS, not read from a file
};

// Device values (0..1 a channel, profile.channels() each) to the Lab an sRGB
// camera records: device -> sRGB (relative colorimetric, clipped to what the
// camera can represent) -> XYZ -> Lab(D65).
class CameraView {
public:
    explicit CameraView(const Profile& device);
    std::vector<Lab> lab(std::span<const double> device_values) const;
    Lab lab_of(std::span<const double> one_colour) const;
    // sRGB the camera records for these device values, 0..1 a channel.
    std::vector<double> srgb(std::span<const double> device_values) const;

private:
    int channels_;
    std::shared_ptr<void> to_srgb_;   // device -> sRGB
    std::shared_ptr<void> to_xyz_;    // sRGB -> XYZ (D50 PCS)
};

}  // namespace chromatag
