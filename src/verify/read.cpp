// Reading what an output file says it carries.
#include <png.h>

#include <cstdio>
#include <cstring>
#include <fstream>
#include <sstream>

#include "chromatag/manifest.hpp"
#include "chromatag/verify.hpp"
#include "verify/files.hpp"

namespace chromatag {

const char* to_string(FileKind kind) {
    switch (kind) {
    case FileKind::pdf: return "pdf";
    case FileKind::svg: return "svg";
    case FileKind::png: return "png";
    }
    return "?";
}

namespace verify {

// libpng reports errors by longjmp, so nothing with a destructor lives here.
static bool read_png_text(std::FILE* file, const char* key, char** text, std::size_t* length) {
    png_structp png = png_create_read_struct(PNG_LIBPNG_VER_STRING, nullptr, verify::quiet_png_error, verify::quiet_png_warning);
    if (!png) return false;
    png_infop info = png_create_info_struct(png);
    if (!info || setjmp(png_jmpbuf(png))) {
        png_destroy_read_struct(&png, &info, nullptr);
        return false;
    }
    png_init_io(png, file);
    png_read_info(png, info);
    png_textp chunks = nullptr;
    int n = 0;
    png_get_text(png, info, &chunks, &n);
    *text = nullptr;
    for (int i = 0; i < n; ++i)
        if (std::strcmp(chunks[i].key, key) == 0) {
            const std::size_t len = chunks[i].itxt_length ? chunks[i].itxt_length : chunks[i].text_length;
            *text = static_cast<char*>(std::malloc(len + 1));
            std::memcpy(*text, chunks[i].text, len);
            (*text)[len] = 0;
            *length = len;
        }
    png_destroy_read_struct(&png, &info, nullptr);
    return true;
}

std::string png_manifest(const std::filesystem::path& path) {
    std::FILE* f = std::fopen(path.c_str(), "rb");
    if (!f) throw ReadError(path.string() + ": cannot open: " + std::strerror(errno));
    unsigned char sig[8] = {};
    const bool is_png = std::fread(sig, 1, 8, f) == 8 && png_sig_cmp(sig, 0, 8) == 0;
    std::rewind(f);
    char* text = nullptr;
    std::size_t length = 0;
    const bool read = is_png && read_png_text(f, kManifestKey, &text, &length);
    std::fclose(f);
    if (!is_png) throw ReadError(path.string() + ": not a PNG file");
    if (!read) throw ReadError(path.string() + ": corrupt PNG header");
    if (!text) throw ReadError(path.string() + ": no ChromaTag manifest (not written by chromatag-gen?)");
    std::string json(text, length);
    std::free(text);
    return json;
}

const std::string& srgb_md5() {
    static const std::string md5 = Profile::srgb().md5();
    return md5;
}

std::string svg_manifest(const std::string& svg, const std::filesystem::path& path) {
    static const std::string open = std::string("<metadata id=\"") + kManifestKey + "\">";
    const std::size_t start = svg.find(open);
    const std::size_t end = start == std::string::npos ? start : svg.find("</metadata>", start);
    if (end == std::string::npos) throw ReadError(path.string() + ": no ChromaTag manifest (not written by chromatag-gen?)");
    std::string json;
    for (std::size_t i = start + open.size(); i < end; ++i) {
        if (svg[i] != '&') {
            json += svg[i];
            continue;
        }
        for (const auto& [entity, c] : {std::pair{"&amp;", '&'}, {"&lt;", '<'}, {"&gt;", '>'}, {"&quot;", '"'}, {"&apos;", '\''}})
            if (svg.compare(i, std::strlen(entity), entity) == 0) {
                json += c;
                i += std::strlen(entity) - 1;
                break;
            }
    }
    return json;
}

std::string read_all(const std::filesystem::path& path) {
    std::ifstream in(path, std::ios::binary);
    if (!in) throw ReadError(path.string() + ": cannot open: " + std::strerror(errno));
    std::ostringstream s;
    s << in.rdbuf();
    return s.str();
}

}  // namespace verify

PageManifest read_png_manifest(const std::filesystem::path& path) {
    const Manifest m = parse_manifest(verify::png_manifest(path), path.string());
    PageManifest p{m.family, m.tag_size_mm, {}};
    for (const auto& page : m.pages)
        for (const ManifestTag& t : page) p.tags.push_back(t.spec);
    return p;
}

}  // namespace chromatag
