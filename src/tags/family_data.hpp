#pragma once
// libapriltag's own struct behind a Family, for the code that hands it to
// libapriltag (the detector, and tests that compare with it). Not part of
// the public API: a user names families, never libapriltag's structs.
#include <memory>

#include <apriltag/apriltag.h>

#include "chromatag/family.hpp"

namespace chromatag {

struct FamilyData {
    // The family's shared struct: read it, never hand it to a detector.
    static apriltag_family* raw(const Family& f) { return f.raw_; }

    // A private copy for one detector: libapriltag keeps its decode table
    // inside the struct and frees it when a detector is destroyed, so
    // detectors must not share one.
    using Instance = std::unique_ptr<apriltag_family, void (*)(apriltag_family*)>;
    static Instance instance(const Family& f) { return {f.create_(), f.destroy_}; }
};

}  // namespace chromatag
