// The Lab an sRGB camera records of device colours: Little CMS transforms
// from a Profile to sRGB, XYZ and Lab(D65).
#include <lcms2.h>

#include <algorithm>
#include <memory>
#include <span>
#include <stdexcept>
#include <string>
#include <vector>

#include "chromatag/colour.hpp"
#include "colour/lcms.hpp"
#include "colour/profile_data.hpp"
#include "io/handles.hpp"

namespace chromatag {
namespace {

using colour::double_format;
using colour::own_profile;

std::shared_ptr<void> own_transform(cmsHTRANSFORM t) {
    io::LcmsTransform owned(t);
    if (!owned) throw std::runtime_error("Little CMS could not create a colour transform");
    return owned;
}

// XYZ relative to the D50 PCS to Lab relative to D65: undo the profile's
// adaptation to D50 so white is D65, as the camera's white balance and
// OpenCV's Lab both assume.
std::vector<Lab> pcs_xyz_to_lab_d65(const std::vector<cmsCIEXYZ>& xyz) {
    cmsCIEXYZ d65;
    const cmsCIExyY d65_xyY{0.3127, 0.3290, 1.0};
    cmsxyY2XYZ(&d65, &d65_xyY);
    std::vector<Lab> out(xyz.size());
    for (std::size_t i = 0; i < xyz.size(); ++i) {
        cmsCIEXYZ adapted;
        cmsAdaptToIlluminant(&adapted, cmsD50_XYZ(), &d65, &xyz[i]);
        cmsCIELab lab;
        cmsXYZ2Lab(&d65, &lab, &adapted);
        out[i] = {lab.L, lab.a, lab.b};
    }
    return out;
}

}  // namespace

CameraView::CameraView(const Profile& device) : channels_(device.channels()) {
    auto srgb = own_profile(cmsCreate_sRGBProfile());
    auto xyz = own_profile(cmsCreateXYZProfile());
    auto* dev = ProfileData::lcms(device);
    to_srgb_ = own_transform(cmsCreateTransform(dev, double_format(device.space()), static_cast<cmsHPROFILE>(srgb.get()),
                                                TYPE_RGB_DBL, INTENT_RELATIVE_COLORIMETRIC, cmsFLAGS_NOCACHE));
    to_xyz_ = own_transform(cmsCreateTransform(static_cast<cmsHPROFILE>(srgb.get()), TYPE_RGB_DBL,
                                               static_cast<cmsHPROFILE>(xyz.get()), TYPE_XYZ_DBL,
                                               INTENT_RELATIVE_COLORIMETRIC, cmsFLAGS_NOCACHE));
    device_to_xyz_ = own_transform(cmsCreateTransform(dev, double_format(device.space()),
                                                      static_cast<cmsHPROFILE>(xyz.get()), TYPE_XYZ_DBL,
                                                      INTENT_RELATIVE_COLORIMETRIC, cmsFLAGS_NOCACHE));
}

std::vector<double> CameraView::scaled(std::span<const double> device_values) const {
    if (device_values.size() % static_cast<std::size_t>(channels_) != 0)
        throw std::invalid_argument("device values come " + std::to_string(channels_) + " a colour, got " +
                                    std::to_string(device_values.size()));
    std::vector<double> in(device_values.begin(), device_values.end());
    // Little CMS's double formats take ink spaces (CMYK) as 0..100 per
    // cent, RGB and grey as 0..1.
    if (channels_ == 4)
        for (double& v : in) v *= 100.0;
    return in;
}

std::vector<double> CameraView::srgb(std::span<const double> device_values) const {
    const std::vector<double> in = scaled(device_values);
    const std::size_t n = in.size() / static_cast<std::size_t>(channels_);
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
    return pcs_xyz_to_lab_d65(xyz);
}

std::vector<Lab> CameraView::device_lab(std::span<const double> device_values) const {
    const std::vector<double> in = scaled(device_values);
    const std::size_t n = in.size() / static_cast<std::size_t>(channels_);
    std::vector<cmsCIEXYZ> xyz(n);
    cmsDoTransform(static_cast<cmsHTRANSFORM>(device_to_xyz_.get()), in.data(), xyz.data(),
                   static_cast<cmsUInt32Number>(n));
    return pcs_xyz_to_lab_d65(xyz);
}

Lab CameraView::lab_of(std::span<const double> one_colour) const { return lab(one_colour).front(); }

}  // namespace chromatag
