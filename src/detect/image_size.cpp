#include "detect/image_size.hpp"

#include <algorithm>
#include <array>
#include <cctype>
#include <cstdint>
#include <fstream>
#include <string>

namespace chromatag::detect {
namespace {

using Size = cv::Size_<long long>;

std::uint32_t be(const unsigned char* p, int n) {
    std::uint32_t v = 0;
    for (int i = 0; i < n; ++i) v = v << 8 | p[i];
    return v;
}
std::uint32_t le(const unsigned char* p, int n) {
    std::uint32_t v = 0;
    for (int i = n - 1; i >= 0; --i) v = v << 8 | p[i];
    return v;
}

// JPEG: the markers up to the first start of frame (SOF0-SOF15 but DHT,
// JPG and DAC), which holds the height and then the width.
std::optional<Size> jpeg_size(std::ifstream& in) {
    in.seekg(2);
    unsigned char m[9];
    while (in.read(reinterpret_cast<char*>(m), 4)) {
        if (m[0] != 0xFF) return std::nullopt;
        if (m[1] == 0xFF) {  // fill bytes
            in.seekg(-3, std::ios::cur);
            continue;
        }
        const std::uint32_t length = be(m + 2, 2);
        const bool sof = m[1] >= 0xC0 && m[1] <= 0xCF && m[1] != 0xC4 && m[1] != 0xC8 && m[1] != 0xCC;
        if (sof) {
            if (!in.read(reinterpret_cast<char*>(m), 5)) return std::nullopt;
            return Size(be(m + 3, 2), be(m + 1, 2));
        }
        if (length < 2) return std::nullopt;
        in.seekg(length - 2, std::ios::cur);
    }
    return std::nullopt;
}

// TIFF: the first image's ImageWidth (256) and ImageLength (257).
std::optional<Size> tiff_size(std::ifstream& in, bool little) {
    const auto num = [&](const unsigned char* p, int n) { return little ? le(p, n) : be(p, n); };
    unsigned char b[12];
    in.seekg(4);
    if (!in.read(reinterpret_cast<char*>(b), 4)) return std::nullopt;
    in.seekg(num(b, 4));
    if (!in.read(reinterpret_cast<char*>(b), 2)) return std::nullopt;
    long long w = -1, h = -1;
    for (std::uint32_t n = num(b, 2), i = 0; i < n && in.read(reinterpret_cast<char*>(b), 12); ++i) {
        const std::uint32_t tag = num(b, 2), type = num(b + 2, 2);
        const std::uint32_t value = type == 3 ? num(b + 8, 2) : num(b + 8, 4);  // SHORT or LONG
        if (tag == 256) w = value;
        if (tag == 257) h = value;
    }
    if (w < 0 || h < 0) return std::nullopt;
    return Size(w, h);
}

// PNM: "P1"-"P6", then width and height as decimal text, comments between.
std::optional<Size> pnm_size(std::ifstream& in) {
    in.seekg(2);
    long long v[2];
    for (long long& n : v) {
        int c = in.get();
        while (c == '#' || std::isspace(c)) {
            if (c == '#')
                while (c != '\n' && c != EOF) c = in.get();
            c = in.get();
        }
        if (!std::isdigit(c)) return std::nullopt;
        for (n = 0; std::isdigit(c) && n < (1LL << 40); c = in.get()) n = n * 10 + (c - '0');
    }
    return Size(v[0], v[1]);
}

}  // namespace

std::optional<Size> header_image_size(const std::filesystem::path& path) {
    std::ifstream in(path, std::ios::binary);
    std::array<unsigned char, 30> h{};
    in.read(reinterpret_cast<char*>(h.data()), h.size());
    const std::streamsize n = in.gcount();
    in.clear();
    const auto starts = [&](const char* magic, std::size_t size, std::size_t at = 0) {
        return static_cast<std::size_t>(n) >= at + size &&
               std::equal(magic, magic + size, h.begin() + static_cast<long>(at),
                          [](char m, unsigned char c) { return static_cast<unsigned char>(m) == c; });
    };
    if (starts("\x89PNG\r\n\x1a\n", 8) && n >= 24) return Size(be(&h[16], 4), be(&h[20], 4));
    if (starts("\xFF\xD8", 2)) return jpeg_size(in);
    if (starts("BM", 2) && n >= 26) {
        const auto height = static_cast<std::int32_t>(le(&h[22], 4));  // negative: rows top down
        return Size(static_cast<std::int32_t>(le(&h[18], 4)), height < 0 ? -static_cast<long long>(height) : height);
    }
    if (starts("RIFF", 4) && starts("WEBP", 4, 8) && n >= 30) {
        if (starts("VP8X", 4, 12)) return Size(le(&h[24], 3) + 1, le(&h[27], 3) + 1);
        if (starts("VP8L", 4, 12)) {
            const std::uint32_t bits = le(&h[21], 4);
            return Size((bits & 0x3FFF) + 1, (bits >> 14 & 0x3FFF) + 1);
        }
        if (starts("VP8 ", 4, 12)) return Size(le(&h[26], 2) & 0x3FFF, le(&h[28], 2) & 0x3FFF);
    }
    if (starts("II*\0", 4) || starts("MM\0*", 4)) return tiff_size(in, h[0] == 'I');
    if (n >= 2 && h[0] == 'P' && h[1] >= '1' && h[1] <= '6') return pnm_size(in);
    return std::nullopt;
}

}  // namespace chromatag::detect
