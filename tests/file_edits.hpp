#pragma once
// Sheets, files written from them, and files edited as a third party
// might edit them: what the verifier's tests feed it.
#ifndef POINTERHOLDER_TRANSITION
#define POINTERHOLDER_TRANSITION 4
#endif
#include <png.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <functional>
#include <map>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <qpdf/QPDF.hh>
#include <qpdf/QPDFWriter.hh>

#include "chromatag/manifest.hpp"
#include "chromatag/render.hpp"
#include "chromatag/verify.hpp"
#include "temp_dir.hpp"

namespace chromatag::test {

inline const Palette& palette(const char* profile = "srgb") {
    static std::map<std::string, Palette> cache;
    auto it = cache.find(profile);
    if (it == cache.end()) it = cache.emplace(profile, choose_palette(Profile::load(profile))).first;
    return it->second;
}

inline Sheet sheet_of(const char* ids, const char* profile = "srgb") {
    const ChromaFamily& f = ChromaFamily::get("tag36h11");
    return layout_sheet(f, parse_tag_specs(ids, f, Copies::allow), palette(profile), {});  // a mutation may print a copy
}

inline void save(const std::filesystem::path& p, const std::vector<std::uint8_t>& b) {
    std::ofstream(p, std::ios::binary).write(reinterpret_cast<const char*>(b.data()), static_cast<std::streamsize>(b.size()));
}
inline void save(const std::filesystem::path& p, const std::string& s) { std::ofstream(p, std::ios::binary) << s; }
inline std::string load(const std::filesystem::path& p) {
    std::ifstream in(p, std::ios::binary);
    return {std::istreambuf_iterator<char>(in), {}};
}

// An RGB PNG of `bgr` carrying `manifest` and `icc`: a file as a third
// party might rewrite one. With `alpha` (8-bit, one channel) it is RGBA.
inline void write_png(const std::filesystem::path& path, const cv::Mat& bgr, const std::string& manifest,
                      const std::vector<std::uint8_t>& icc, double dpi = 150, const cv::Mat& alpha = cv::Mat()) {
    std::FILE* f = std::fopen(path.c_str(), "wb");
    png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, nullptr, nullptr, nullptr);
    png_infop info = png_create_info_struct(png);
    png_init_io(png, f);
    png_set_IHDR(png, info, static_cast<png_uint_32>(bgr.cols), static_cast<png_uint_32>(bgr.rows), 8,
                 alpha.empty() ? PNG_COLOR_TYPE_RGB : PNG_COLOR_TYPE_RGB_ALPHA, PNG_INTERLACE_NONE, PNG_COMPRESSION_TYPE_DEFAULT,
                 PNG_FILTER_TYPE_DEFAULT);
    png_set_iCCP(png, info, "icc", PNG_COMPRESSION_TYPE_BASE, icc.data(), static_cast<png_uint_32>(icc.size()));
    const auto ppm = static_cast<png_uint_32>(std::lround(dpi / 0.0254));
    png_set_pHYs(png, info, ppm, ppm, PNG_RESOLUTION_METER);
    png_text text{};
    text.compression = PNG_ITXT_COMPRESSION_zTXt;
    text.key = const_cast<char*>(kManifestKey);
    std::string m = manifest;
    text.text = m.data();
    text.itxt_length = m.size();
    png_set_text(png, info, &text, 1);
    png_set_compression_level(png, 1);
    png_write_info(png, info);
    cv::Mat rows;
    cv::cvtColor(bgr, rows, cv::COLOR_BGR2RGB);
    if (!alpha.empty()) {
        std::vector<cv::Mat> planes;
        cv::split(rows, planes);
        planes.push_back(alpha);
        cv::merge(planes, rows);
    }
    for (int y = 0; y < rows.rows; ++y) png_write_row(png, rows.ptr(y));
    png_write_end(png, info);
    png_destroy_write_struct(&png, &info);
    std::fclose(f);
}

// The same SVG with another manifest in its metadata.
inline std::string with_manifest(const std::string& svg, const std::string& manifest) {
    const std::string open = std::string("<metadata id=\"") + kManifestKey + "\">";
    const auto a = svg.find(open) + open.size(), b = svg.find("</metadata>");
    std::string escaped;
    for (char c : manifest) escaped += c == '&' ? "&amp;" : c == '<' ? "&lt;" : c == '>' ? "&gt;" : std::string(1, c);
    return svg.substr(0, a) + escaped + svg.substr(b);
}

// A PDF edited with qpdf: `edit` gets the document, the result is written back.
inline void edit_pdf(const std::filesystem::path& path, const std::function<void(QPDF&)>& edit) {
    QPDF pdf;
    pdf.processFile(path.c_str());
    edit(pdf);
    const auto tmp = path.string() + ".new";
    QPDFWriter w(pdf, tmp.c_str());
    w.write();
    std::filesystem::rename(tmp, path);
}

inline VerifyOptions options() {
    VerifyOptions o;
    o.dpi = 150;
    return o;
}

inline std::string problems(const FileResult& r) {
    std::string s = r.read_error + "\n";
    for (const auto& p : r.problems) s += p + "\n";
    for (const auto& t : r.tags)
        for (const auto& p : t.problems) s += p + "\n";
    return s;
}

// Files of each kind for `sheet`; returns their paths.
inline std::vector<std::filesystem::path> write_all(const Sheet& sheet, const TempDir& dir, const std::string& name) {
    OutputOptions o;
    o.dir = dir.path();
    o.basename = name;
    o.dpi = 300;
    o.force = true;
    return write_sheet(sheet, o);
}

}  // namespace chromatag::test
