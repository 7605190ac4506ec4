#include <map>

#include "chromatag/verify.hpp"

namespace chromatag {

CheckResult check_detections(const std::vector<TagSpec>& expected, const std::vector<Detection>& found,
                             int max_hamming) {
    CheckResult result;
    std::map<TagSpec, int> want, seen;
    for (const TagSpec& s : expected) ++want[s];
    for (const Detection& d : found) {
        if (d.a.id < 0 || !d.b) {
            result.problems.push_back("a detection without a b* code at (" + std::to_string(d.centre.x) + ", " +
                                      std::to_string(d.centre.y) + ")");
            continue;
        }
        const TagSpec s{static_cast<std::uint32_t>(d.a.id), static_cast<std::uint32_t>(d.b->id)};
        ++seen[s];
        if (d.a.hamming > max_hamming || d.b->hamming > max_hamming)
            result.problems.push_back("tag " + to_string(s) + " decoded with " + std::to_string(d.a.hamming) + "+" +
                                      std::to_string(d.b->hamming) + " bits corrected (a*+b*); allowed " +
                                      std::to_string(max_hamming));
    }
    for (const auto& [spec, n] : want) {
        const int got = seen.count(spec) ? seen[spec] : 0;
        if (got != n)
            result.problems.push_back("tag " + to_string(spec) + " expected " + std::to_string(n) + "x, found " +
                                      std::to_string(got) + "x");
    }
    for (const auto& [spec, n] : seen)
        if (!want.count(spec)) result.problems.push_back("unexpected tag " + to_string(spec) + " found " + std::to_string(n) + "x");
    result.ok = result.problems.empty();
    return result;
}

}  // namespace chromatag
