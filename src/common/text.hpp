#pragma once
// Small text helpers every stage may use: written once, so that a name is
// compared, trimmed and listed alike in every message.
#include <algorithm>
#include <cctype>
#include <cstdio>
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

namespace chromatag::text {

inline std::string lower(std::string_view s) {
    std::string out(s);
    for (char& c : out) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    return out;
}

// ".PNG" and ".png" alike.
inline std::string lower_extension(const std::filesystem::path& p) { return lower(p.extension().string()); }

// Without the leading and trailing characters in `chars` (white space by default).
inline std::string_view trim(std::string_view s, std::string_view chars = " \t\n\r\f\v") {
    const std::size_t first = s.find_first_not_of(chars);
    if (first == std::string_view::npos) return {};
    return s.substr(first, s.find_last_not_of(chars) - first + 1);
}

// Up to three numbers into a message, printf style (the format's own
// conversions decide how many are used).
inline std::string format(const char* f, double a, double b = 0, double c = 0) {
    char buf[256];
    std::snprintf(buf, sizeof buf, f, a, b, c);
    return buf;
}

// "a, b, c": the names a message lists after "known: ".
inline std::string joined(const std::vector<std::string>& names, std::string_view separator = ", ") {
    std::string out;
    for (const std::string& n : names) {
        if (!out.empty()) out += separator;
        out += n;
    }
    return out;
}

}  // namespace chromatag::text
