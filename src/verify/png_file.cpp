// PNG files decoded with libpng, through their embedded profile to sRGB.
#include <lcms2.h>
#include <png.h>

#include <algorithm>
#include <array>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>

#include <opencv2/imgproc.hpp>

#include "chromatag/manifest.hpp"
#include "io/handles.hpp"
#include "verify/files.hpp"
#include "verify/png_manifest.hpp"
#include "verify/readers.hpp"

namespace chromatag {
namespace {

// libpng prints its errors unless told otherwise; ours report them instead.
[[noreturn]] void quiet_png_error(png_structp png, png_const_charp) { png_longjmp(png, 1); }
void quiet_png_warning(png_structp, png_const_charp) {}

struct DecodedPng {
    int width = 0, height = 0;
    bool indexed = false;             // palette indices, else RGB
    bool nibbles = false;             // indexed, two pixels a byte (what the generator writes)
    bool alpha = false;               // RGB read with its alpha, until composited
    double px_per_mm = 0;             // from pHYs, 0 if absent
    std::vector<unsigned char> data;  // indices or RGB, row-major
    std::vector<cv::Vec3b> palette;   // RGB of each index
    std::vector<unsigned char> icc;
    std::string manifest;             // the manifest text chunk, if any
    std::vector<png_bytep> rows;      // libpng's pointers into data
    bool too_large = false;           // more pixels than are read
};

// The largest PNG read: what the generator can write (a byte an index),
// and for a third party's RGB file the largest page the verifier renders.
constexpr png_uint_32 kMaxPngSide = 200000;
constexpr double kMaxPngIndices = 2e9;

// The chunks libpng has gathered into `info`: after png_read_info those
// before the pixels, after png_read_end those after them too.
void take_chunks(png_structp png, png_infop info, DecodedPng* out) {
    png_textp chunks = nullptr;
    int n_text = 0;
    png_get_text(png, info, &chunks, &n_text);
    for (int i = 0; i < n_text; ++i)
        if (std::strcmp(chunks[i].key, kManifestKey) == 0)
            out->manifest.assign(chunks[i].text, chunks[i].itxt_length ? chunks[i].itxt_length : chunks[i].text_length);
    png_charp name = nullptr;
    int comp = 0;
    png_bytep profile = nullptr;
    png_uint_32 len = 0;
    if (png_get_iCCP(png, info, &name, &comp, &profile, &len)) out->icc.assign(profile, profile + len);
    png_uint_32 rx = 0, ry = 0;
    int unit = 0;
    if (png_get_pHYs(png, info, &rx, &ry, &unit) && unit == PNG_RESOLUTION_METER && rx == ry && rx > 0)
        out->px_per_mm = rx / 1000.0;
}

// Transparency composited over white paper, in the file's own values, as
// a viewer shows it and a printer prints it (it lays no ink there): the
// transparent parts of a tag are not the tag.
void over_white(unsigned char* rgb, unsigned alpha) {
    for (int c = 0; c < 3; ++c) rgb[c] = static_cast<unsigned char>((rgb[c] * alpha + 255 * (255 - alpha) + 127) / 255);
}

// Palette images stay indices (a quarter of the bytes); the rest RGB.
void choose_layout(png_structp png, png_infop info, DecodedPng* out) {
    out->indexed = png_get_color_type(png, info) == PNG_COLOR_TYPE_PALETTE;
    out->nibbles = out->indexed && png_get_bit_depth(png, info) == 4;
    if (out->indexed) {
        if (!out->nibbles) png_set_packing(png);
        png_colorp plte = nullptr;
        int n = 0;
        png_get_PLTE(png, info, &plte, &n);
        out->palette.assign(256, cv::Vec3b(0, 0, 0));
        for (int i = 0; i < n; ++i) out->palette[static_cast<std::size_t>(i)] = {plte[i].red, plte[i].green, plte[i].blue};
        png_bytep trans = nullptr;
        int n_trans = 0;
        if (png_get_tRNS(png, info, &trans, &n_trans, nullptr))
            for (int i = 0; i < std::min(n_trans, n); ++i) over_white(out->palette[static_cast<std::size_t>(i)].val, trans[i]);
    } else {
        png_set_expand(png);  // a tRNS chunk becomes alpha too
        png_set_strip_16(png);
        png_set_gray_to_rgb(png);
        out->alpha = (png_get_color_type(png, info) & PNG_COLOR_MASK_ALPHA) || png_get_valid(png, info, PNG_INFO_tRNS);
    }
    png_read_update_info(png, info);
}

void read_pixels(png_structp png, png_infop info, DecodedPng* out) {
    const png_uint_32 w = png_get_image_width(png, info), h = png_get_image_height(png, info);
    const std::size_t row_bytes = out->nibbles ? (w + 1) / 2 : static_cast<std::size_t>(w) * (out->indexed ? 1 : out->alpha ? 4 : 3);
    if (png_get_rowbytes(png, info) != row_bytes) png_error(png, "unexpected pixel layout");
    out->width = static_cast<int>(w);
    out->height = static_cast<int>(h);
    out->data.resize(row_bytes * h);
    out->rows.resize(h);
    png_set_check_for_invalid_index(png, 0);  // indices are checked against the palette below
    for (png_uint_32 y = 0; y < h; ++y) out->rows[y] = out->data.data() + static_cast<std::size_t>(y) * row_bytes;
    png_read_image(png, out->rows.data());
    if (!out->alpha) return;
    // RGBA to RGB in place, each pixel over white.
    unsigned char* d = out->data.data();
    for (std::size_t i = 0, n = static_cast<std::size_t>(w) * h; i < n; ++i) {
        unsigned char* px = d + 4 * i;
        over_white(px, px[3]);
        std::memmove(d + 3 * i, px, 3);
    }
    out->data.resize(static_cast<std::size_t>(w) * h * 3);
    out->alpha = false;
}

// The one libpng reading path: the header's chunks, and unless
// `header_only` the pixels and the chunks after them. libpng reports
// errors by longjmp, so nothing with a destructor is made here after
// setjmp: the owner of libpng's structs comes before it, and what is
// allocated after lives in `out`, never in a local the jump skips. The
// helpers called after setjmp make nothing with a destructor either.
bool decode_png(std::FILE* file, bool header_only, DecodedPng* out) {
    const io::PngReader reader(quiet_png_error, quiet_png_warning);
    if (!reader || setjmp(png_jmpbuf(reader.png()))) return false;
    png_structp png = reader.png();
    png_infop info = reader.info();
    png_init_io(png, file);
    png_set_user_limits(png, kMaxPngSide, kMaxPngSide);
    png_read_info(png, info);
    // Checked before any pixel is allocated: a header can claim anything.
    const double pixels = static_cast<double>(png_get_image_width(png, info)) * png_get_image_height(png, info);
    out->too_large = pixels > (png_get_color_type(png, info) == PNG_COLOR_TYPE_PALETTE ? kMaxPngIndices : kMaxCheckPixels);
    if (out->too_large) return false;
    if (!header_only) {
        choose_layout(png, info, out);
        read_pixels(png, info, out);
        png_read_end(png, info);  // info gathers text chunks after the pixels too
    }
    take_chunks(png, info, out);
    return true;
}

// Whether every chunk up to IEND fits in the file as its length says:
// libpng allocates (and clears) what a chunk states before reading it, a
// gigabyte for a 1 KB file that says so.
bool chunks_fit(std::FILE* f) {
    if (std::fseek(f, 0, SEEK_END) != 0) return false;
    const long size = std::ftell(f);
    long at = 8;            // after the signature
    unsigned char head[8];  // a chunk's length and type
    while (at + 8 <= size) {
        if (std::fseek(f, at, SEEK_SET) != 0 || std::fread(head, 1, 8, f) != 8) return false;
        const long length = static_cast<long>(png_get_uint_32(head));
        if (length > size - at - 12) return false;  // its data and CRC
        if (std::memcmp(head + 4, "IEND", 4) == 0) break;
        at += 12 + length;
    }
    return true;
}

// A PNG file decoded; throws ReadError, `corrupt` saying what a file
// libpng refuses is.
DecodedPng decode_file(const std::filesystem::path& path, bool header_only, const char* corrupt) {
    std::FILE* f = std::fopen(path.c_str(), "rb");
    if (!f) throw ReadError(path.string() + ": cannot open: " + std::strerror(errno));
    unsigned char sig[8] = {};
    const bool is_png = std::fread(sig, 1, 8, f) == 8 && png_sig_cmp(sig, 0, 8) == 0;
    const bool fits = is_png && chunks_fit(f);
    std::rewind(f);
    DecodedPng png;
    const bool ok = fits && decode_png(f, header_only, &png);
    std::fclose(f);
    if (!is_png) throw ReadError(path.string() + ": not a PNG file");
    if (png.too_large) throw ReadError(path.string() + ": has more pixels than the verifier reads");
    if (!ok) throw ReadError(path.string() + ": " + corrupt);
    if (png.manifest.empty()) throw ReadError(path.string() + ": no ChromaTag manifest (not written by chromatag-gen?)");
    return png;
}

// Palette index of pixel x in a row.
inline int index_at(const DecodedPng& png, const unsigned char* row, int x) {
    return png.nibbles ? (x & 1 ? row[x >> 1] & 0x0f : row[x >> 1] >> 4) : row[x];
}

// An indexed page straight to RGB, box-averaging k x k indices through the
// palette into `out_size`, each box clamped to the image.
cv::Mat box_to_rgb(const DecodedPng& png, int k, cv::Size out_size) {
    const std::size_t row_bytes = png.nibbles ? static_cast<std::size_t>(png.width + 1) / 2 : static_cast<std::size_t>(png.width);
    cv::Mat out(out_size, CV_8UC3);
    const int area = k * k;
    std::vector<cv::Vec3i> acc(static_cast<std::size_t>(out_size.width));
    // Two pixels a byte and an even factor: sum whole bytes at once.
    std::array<cv::Vec3i, 256> pair{};
    for (int byte = 0; byte < 256; ++byte) {
        const cv::Vec3b &hi = png.palette[static_cast<std::size_t>(byte >> 4)], &lo = png.palette[static_cast<std::size_t>(byte & 15)];
        pair[static_cast<std::size_t>(byte)] = cv::Vec3i(hi[0] + lo[0], hi[1] + lo[1], hi[2] + lo[2]);
    }
    const bool by_bytes = png.nibbles && k % 2 == 0 && static_cast<std::size_t>(out_size.width * k / 2) <= row_bytes;
    for (int oy = 0; oy < out_size.height; ++oy) {
        std::fill(acc.begin(), acc.end(), cv::Vec3i(0, 0, 0));
        for (int dy = 0; by_bytes && dy < k; ++dy) {
            const int sy = std::min(oy * k + dy, png.height - 1);
            const unsigned char* row = png.data.data() + static_cast<std::size_t>(sy) * row_bytes;
            for (int ox = 0; ox < out_size.width; ++ox)
                for (int j = 0; j < k / 2; ++j) acc[static_cast<std::size_t>(ox)] += pair[row[ox * k / 2 + j]];
        }
        for (int dy = 0; !by_bytes && dy < k; ++dy) {
            const int sy = std::min(oy * k + dy, png.height - 1);
            const unsigned char* row = png.data.data() + static_cast<std::size_t>(sy) * row_bytes;
            for (int ox = 0; ox < out_size.width; ++ox)
                for (int dx = 0; dx < k; ++dx) {
                    const cv::Vec3b& c = png.palette[static_cast<std::size_t>(index_at(png, row, std::min(ox * k + dx, png.width - 1)))];
                    acc[static_cast<std::size_t>(ox)] += cv::Vec3i(c[0], c[1], c[2]);
                }
        }
        auto* dst = out.ptr<cv::Vec3b>(oy);
        for (int ox = 0; ox < out_size.width; ++ox) {
            const cv::Vec3i& a = acc[static_cast<std::size_t>(ox)];
            dst[ox] = {static_cast<uchar>((a[0] + area / 2) / area), static_cast<uchar>((a[1] + area / 2) / area),
                       static_cast<uchar>((a[2] + area / 2) / area)};
        }
    }
    return out;
}

// An indexed page to RGB at the target size: boxes of k x k indices when
// the scale is a whole factor k (the usual 600 to 150 dpi), else boxes of
// the largest whole factor under it, then an area resize. Never the whole
// image in RGB: that is three bytes a pixel where the indices take one or
// half.
cv::Mat indexed_to_rgb(const DecodedPng& png, cv::Size want) {
    // A whole factor, give or take the rounding of the page to pixels.
    const int k = static_cast<int>(std::lround(static_cast<double>(png.width) / want.width));
    if (k >= 1 && std::abs(png.width - want.width * k) < k && std::abs(png.height - want.height * k) < k) return box_to_rgb(png, k, want);
    const int under = std::max(1, std::min(png.width / want.width, png.height / want.height));
    const cv::Mat reduced = box_to_rgb(png, under, {std::max(1, png.width / under), std::max(1, png.height / under)});
    if (reduced.size() == want) return reduced;
    cv::Mat out;
    cv::resize(reduced, out, want, 0, 0, cv::INTER_AREA);
    return out;
}

class PngFile : public verify::Reader {
public:
    PngFile(const std::filesystem::path& path, double dpi) : Reader(path, FileKind::png, dpi) {
        png_ = decode_file(path, false, "truncated or corrupt PNG");
        manifest_ = verify::single_page_manifest(png_.manifest, path, "PNG");
        if (png_.px_per_mm > 0) declared_ = {{png_.width / png_.px_per_mm, png_.height / png_.px_per_mm}};
        const cv::Size want = verify::render_pixels(verify::own_size_mm(*this, 0), dpi, path, 0);
        to_srgb(path);
        cv::Mat rgb;
        if (png_.indexed) {
            rgb = indexed_to_rgb(png_, want);
        } else {
            const cv::Mat full(png_.height, png_.width, CV_8UC3, png_.data.data());
            if (full.size() == want) rgb = full.clone();
            else cv::resize(full, rgb, want, 0, 0, cv::INTER_AREA);
        }
        cv::cvtColor(rgb, image_, cv::COLOR_RGB2BGR);
    }
    cv::Mat page(std::size_t) const override { return image_; }

    double native_ppm() const override {
        return png_.px_per_mm > 0 ? png_.px_per_mm : png_.width / manifest_.paper_width_mm;
    }
    bool native_pixel(std::size_t, int x, int y, cv::Vec3b& bgr) const override {
        if (x < 0 || y < 0 || x >= png_.width || y >= png_.height) return false;
        if (png_.indexed) {
            const std::size_t row_bytes = png_.nibbles ? static_cast<std::size_t>(png_.width + 1) / 2 : static_cast<std::size_t>(png_.width);
            const cv::Vec3b& rgb = png_.palette[static_cast<std::size_t>(index_at(png_, png_.data.data() + y * row_bytes, x))];
            bgr = {rgb[2], rgb[1], rgb[0]};
        } else {
            const unsigned char* p = png_.data.data() + (static_cast<std::size_t>(y) * png_.width + x) * 3;
            bgr = {p[2], p[1], p[0]};
        }
        return true;
    }

private:
    // The file's colours through its embedded profile to sRGB, unless it is
    // sRGB already: the palette of an indexed image, else every pixel.
    void to_srgb(const std::filesystem::path& path) {
        if (png_.icc.empty()) return;
        try {
            embedded_md5_ = icc_md5(png_.icc);
        } catch (const std::runtime_error& e) {  // not ICC
            throw ReadError(path.string() + ": its embedded ICC profile cannot be used (" + e.what() + ")");
        }
        if (embedded_md5_ == verify::srgb_md5()) return;
        const io::LcmsProfile src(cmsOpenProfileFromMem(png_.icc.data(), static_cast<cmsUInt32Number>(png_.icc.size())));
        const io::LcmsProfile dst(cmsCreate_sRGBProfile());
        const io::LcmsTransform t(src && dst ? cmsCreateTransform(src.get(), TYPE_RGB_8, dst.get(), TYPE_RGB_8,
                                                                  INTENT_RELATIVE_COLORIMETRIC, 0)
                                             : nullptr);
        if (!t) throw ReadError(path.string() + ": its embedded ICC profile cannot be used");
        if (png_.indexed)
            cmsDoTransform(t.get(), png_.palette.data(), png_.palette.data(), static_cast<cmsUInt32Number>(png_.palette.size()));
        else
            cmsDoTransform(t.get(), png_.data.data(), png_.data.data(), static_cast<cmsUInt32Number>(png_.data.size() / 3));
    }
    DecodedPng png_;
    cv::Mat image_;
};

}  // namespace

std::string verify::png_manifest(const std::filesystem::path& path) {
    return decode_file(path, true, "corrupt PNG header").manifest;
}

std::unique_ptr<OutputFile> verify::open_png(const std::filesystem::path& path, double dpi) {
    return std::make_unique<PngFile>(path, dpi);
}

}  // namespace chromatag
