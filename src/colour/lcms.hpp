#pragma once
// What the colour stage's files (profile.cpp, camera_view.cpp) share of
// Little CMS: a profile handle held by shared owner, and the double format
// a device's values come in.
#include <lcms2.h>

#include <memory>
#include <stdexcept>

#include "chromatag/colour.hpp"
#include "io/handles.hpp"

namespace chromatag::colour {

// Shared: a Profile's copies and a CameraView keep the same handles.
inline std::shared_ptr<void> own_profile(cmsHPROFILE p) {
    io::LcmsProfile owned(p);
    if (!owned) throw std::runtime_error("Little CMS could not create a profile");
    return owned;
}

inline cmsUInt32Number double_format(DeviceSpace space) {
    switch (space) {
    case DeviceSpace::rgb: return TYPE_RGB_DBL;
    case DeviceSpace::cmyk: return TYPE_CMYK_DBL;
    case DeviceSpace::grey: return TYPE_GRAY_DBL;
    }
    return TYPE_RGB_DBL;
}

}  // namespace chromatag::colour
