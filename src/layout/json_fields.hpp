#pragma once
// Reading a JSON document a field at a time, every field checked for its
// type and range before anything uses it; an error names the file and the
// field by its path ("pages[2].tags[0].a"). Manifests and board
// descriptions are read with it.
#include <cmath>
#include <cstdint>
#include <string>

#include <nlohmann/json.hpp>

#include "chromatag/io.hpp"
#include "common/text.hpp"

namespace chromatag::layout {

using nlohmann::json;
using text::format;

inline std::string item(const std::string& path, std::size_t i) { return path + "[" + std::to_string(i) + "]"; }

// The fields of one manifest, each read with its checks.
class JsonFields {
public:
    // `where` (the file) and `noun` (e.g. "manifest field") start every message.
    JsonFields(const std::string& where, const char* noun) : where_(where), noun_(noun) {}

    [[noreturn]] void fail(const std::string& field, const std::string& why) const {
        throw ReadError(where_ + ": " + noun_ + " " + field + " " + why);
    }

    const json& at(const json& j, const std::string& field) const {
        const std::string key = field.substr(field.rfind('.') + 1);
        if (!j.is_object()) fail(field.substr(0, field.rfind('.')), "is not an object");
        const auto it = j.find(key);
        if (it == j.end()) fail(field, "is missing");
        return *it;
    }
    const json& object(const json& j, const std::string& field) const {
        const json& v = at(j, field);
        if (!v.is_object()) fail(field, "is not an object");
        return v;
    }
    const json& array(const json& j, const std::string& field, std::size_t min, std::size_t max) const {
        const json& v = at(j, field);
        if (!v.is_array()) fail(field, "is not an array");
        if (v.size() < min || v.size() > max)
            fail(field, min == max ? "must have " + std::to_string(min) + " items, not " + std::to_string(v.size())
                                   : "has " + std::to_string(v.size()) + " items (" + std::to_string(min) + "-" +
                                         std::to_string(max) + " allowed)");
        return v;
    }
    std::string text(const json& j, const std::string& field) const {
        const json& v = at(j, field);
        if (!v.is_string()) fail(field, "is not a string");
        return v.get<std::string>();
    }
    // A number in [lo, hi], or in (0, hi] when `positive`.
    double number_of(const json& v, const std::string& field, double lo, double hi, bool positive = false) const {
        if (!v.is_number()) fail(field, "is not a number");
        const double x = v.get<double>();
        if (!std::isfinite(x) || (positive ? !(x > 0) : x < lo) || x > hi)
            fail(field, format("is %g, out of range ", x) + (positive ? format("(0, %g]", hi) : format("[%g, %g]", lo, hi)));
        return x;
    }
    double number(const json& j, const std::string& field, double lo, double hi, bool positive = false) const {
        return number_of(at(j, field), field, lo, hi, positive);
    }
    // A whole number in [lo, hi]: 0.9 is not an id, nor is 2^32.
    std::uint64_t whole_of(const json& v, const std::string& field, std::uint64_t lo, std::uint64_t hi) const {
        const std::string range = std::to_string(lo) + "-" + std::to_string(hi);
        if (!v.is_number()) fail(field, "is not a number");
        if (!v.is_number_integer() || (!v.is_number_unsigned() && v.get<std::int64_t>() < 0))
            fail(field, "is " + v.dump() + ", not a whole number in " + range);
        const std::uint64_t x = v.get<std::uint64_t>();
        if (x < lo || x > hi) fail(field, "is " + std::to_string(x) + ", out of range " + range);
        return x;
    }
    std::uint64_t whole(const json& j, const std::string& field, std::uint64_t lo, std::uint64_t hi) const {
        return whole_of(at(j, field), field, lo, hi);
    }
    // An optional field: absent leaves `out` as it was; present, it must be of its type.
    template <class T>
    void optional(const json& j, const std::string& field, T& out) const {
        const std::string key = field.substr(field.rfind('.') + 1);
        const auto it = j.find(key);
        if (it == j.end()) return;
        try {
            out = it->get<T>();
        } catch (const json::exception&) {
            fail(field, "is not of its type");
        }
    }

private:
    const std::string& where_;
    const char* noun_;
};

}  // namespace chromatag::layout
