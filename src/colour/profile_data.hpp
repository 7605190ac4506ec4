#pragma once
// The Little CMS profile behind a Profile, for the code that builds
// transforms from it. Not part of the public API: a user holds profiles and
// asks for colours, never for Little CMS's handles.
#include <lcms2.h>

#include "chromatag/colour.hpp"

namespace chromatag {

struct ProfileData {
    static cmsHPROFILE lcms(const Profile& p) { return static_cast<cmsHPROFILE>(p.handle_.get()); }
};

}  // namespace chromatag
