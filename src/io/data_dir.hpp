#pragma once
// Where the toolkit finds its data: the family definitions (families/) and
// the profile presets (profiles/).
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

namespace chromatag {

struct DataDir {
    std::filesystem::path dir;                  // the folder used
    std::vector<std::string> searched;          // every place looked at, in order, for messages
};

// `kind` is "families" or "profiles". The first of these that applies:
//   1. $CHROMATAG_FAMILIES or $CHROMATAG_PROFILES, when set, whether or not it exists;
//   2. $CHROMATAG_DATA/<kind>, when set;
//   3. <prefix>/share/chromatag/<kind>, the prefix found from where
//      libchromatag (or a program linking it statically) is installed, so
//      an install can be moved;
//   4. the source tree's folder, for programs run from the build tree.
// When none exists, the last of them, so that a message names it.
DataDir data_dir(std::string_view kind);

// "searched A, B; ...": the places data_dir() looked at, for messages.
std::string describe_search(const DataDir& d);

}  // namespace chromatag
