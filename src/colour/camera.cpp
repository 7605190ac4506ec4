#include <lcms2.h>

#include <algorithm>
#include <iterator>
#include <stdexcept>

#include "chromatag/colour.hpp"

namespace chromatag {
namespace {

std::shared_ptr<void> own_profile(cmsHPROFILE p) {
    if (!p) throw std::runtime_error("Little CMS could not create a profile");
    return {p, [](void* h) { cmsCloseProfile(static_cast<cmsHPROFILE>(h)); }};
}

std::shared_ptr<void> own_transform(cmsHTRANSFORM t) {
    if (!t) throw std::runtime_error("Little CMS could not create a colour transform");
    return {t, [](void* h) { cmsDeleteTransform(static_cast<cmsHTRANSFORM>(h)); }};
}

cmsUInt32Number double_format(DeviceSpace space) {
    switch (space) {
    case DeviceSpace::rgb: return TYPE_RGB_DBL;
    case DeviceSpace::cmyk: return TYPE_CMYK_DBL;
    case DeviceSpace::grey: return TYPE_GRAY_DBL;
    }
    return TYPE_RGB_DBL;
}

}  // namespace

Profile Profile::srgb() {
    Profile p("srgb", DeviceSpace::rgb, own_profile(cmsCreate_sRGBProfile()));
    p.built_in_ = true;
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
    cmsUInt32Number size = 0;
    auto* h = static_cast<cmsHPROFILE>(handle_.get());
    if (!cmsSaveProfileToMem(h, nullptr, &size)) throw std::runtime_error("cannot serialise profile " + name_);
    std::vector<std::uint8_t> bytes(size);
    if (!cmsSaveProfileToMem(h, bytes.data(), &size)) throw std::runtime_error("cannot serialise profile " + name_);
    bytes.resize(size);
    if (built_in_ && bytes.size() >= 36) {
        // Little CMS stamps profiles it creates with the current time (header
        // bytes 24-35); a fixed date keeps output files byte-identical.
        static constexpr std::uint8_t kDate[12] = {0x07, 0xd0, 0, 1, 0, 1, 0, 0, 0, 0, 0, 0};  // 2000-01-01
        std::copy(std::begin(kDate), std::end(kDate), bytes.begin() + 24);
    }
    return bytes;
}

CameraView::CameraView(const Profile& device) : channels_(device.channels()) {
    auto srgb = own_profile(cmsCreate_sRGBProfile());
    auto xyz = own_profile(cmsCreateXYZProfile());
    // CMYK sources are scaled 0..100 in Little CMS's double format.
    to_srgb_ = own_transform(cmsCreateTransform(static_cast<cmsHPROFILE>(device.handle()),
                                                double_format(device.space()),
                                                static_cast<cmsHPROFILE>(srgb.get()), TYPE_RGB_DBL,
                                                INTENT_RELATIVE_COLORIMETRIC, cmsFLAGS_NOCACHE));
    to_xyz_ = own_transform(cmsCreateTransform(static_cast<cmsHPROFILE>(srgb.get()), TYPE_RGB_DBL,
                                               static_cast<cmsHPROFILE>(xyz.get()), TYPE_XYZ_DBL,
                                               INTENT_RELATIVE_COLORIMETRIC, cmsFLAGS_NOCACHE));
}

std::vector<double> CameraView::srgb(std::span<const double> device_values) const {
    const std::size_t n = device_values.size() / static_cast<std::size_t>(channels_);
    std::vector<double> in(device_values.begin(), device_values.end());
    if (channels_ == 4)
        for (double& v : in) v *= 100.0;
    std::vector<double> rgb(n * 3);
    cmsDoTransform(static_cast<cmsHTRANSFORM>(to_srgb_.get()), in.data(), rgb.data(),
                   static_cast<cmsUInt32Number>(n));
    for (double& v : rgb) v = std::clamp(v, 0.0, 1.0);  // the camera clips
    return rgb;
}

std::vector<Lab> CameraView::lab(std::span<const double> device_values) const {
    const std::vector<double> rgb = srgb(device_values);
    const std::size_t n = rgb.size() / 3;
    std::vector<cmsCIEXYZ> xyz(n);
    cmsDoTransform(static_cast<cmsHTRANSFORM>(to_xyz_.get()), rgb.data(), xyz.data(),
                   static_cast<cmsUInt32Number>(n));
    // Undo the profile's adaptation to D50 so white is D65, as the camera's
    // white balance and OpenCV's Lab both assume.
    cmsCIEXYZ d65;
    const cmsCIExyY d65_xyY{0.3127, 0.3290, 1.0};
    cmsxyY2XYZ(&d65, &d65_xyY);
    std::vector<Lab> out(n);
    for (std::size_t i = 0; i < n; ++i) {
        cmsCIEXYZ adapted;
        cmsAdaptToIlluminant(&adapted, cmsD50_XYZ(), &d65, &xyz[i]);
        cmsCIELab lab;
        cmsXYZ2Lab(&d65, &lab, &adapted);
        out[i] = {lab.L, lab.a, lab.b};
    }
    return out;
}

Lab CameraView::lab_of(std::span<const double> one_colour) const { return lab(one_colour).front(); }

}  // namespace chromatag
