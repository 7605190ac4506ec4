#include <png.h>

#include <cstdio>
#include <cstring>
#include <stdexcept>

#include <nlohmann/json.hpp>

#include "chromatag/verify.hpp"

namespace chromatag {
namespace {

// libpng reports errors by longjmp, so nothing with a destructor lives here.
bool read_text_chunk(std::FILE* file, const char* key, char** text, std::size_t* length) {
    png_structp png = png_create_read_struct(PNG_LIBPNG_VER_STRING, nullptr, nullptr, nullptr);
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

}  // namespace

PageManifest read_png_manifest(const std::filesystem::path& path) {
    std::FILE* f = std::fopen(path.c_str(), "rb");
    if (!f) throw std::runtime_error(path.string() + ": cannot open: " + std::strerror(errno));
    unsigned char sig[8] = {};
    const bool is_png = std::fread(sig, 1, 8, f) == 8 && png_sig_cmp(sig, 0, 8) == 0;
    std::rewind(f);
    char* text = nullptr;
    std::size_t length = 0;
    const bool read = is_png && read_text_chunk(f, "chromatag-manifest", &text, &length);
    std::fclose(f);
    if (!is_png) throw std::runtime_error(path.string() + ": not a PNG file");
    if (!read) throw std::runtime_error(path.string() + ": corrupt PNG header");
    if (!text) throw std::runtime_error(path.string() + ": no ChromaTag manifest (not written by chromatag-gen?)");
    const std::string json(text, length);
    std::free(text);

    PageManifest m;
    try {
        const auto j = nlohmann::json::parse(json);
        m.family = j.at("family").get<std::string>();
        m.tag_size_mm = j.at("tag_size_mm").get<double>();
        for (const auto& page : j.at("pages"))
            for (const auto& t : page.at("tags")) m.tags.push_back({t.at("a").get<std::uint32_t>(), t.at("b").get<std::uint32_t>()});
    } catch (const nlohmann::json::exception& e) {
        throw std::runtime_error(path.string() + ": malformed ChromaTag manifest: " + e.what());
    }
    return m;
}

}  // namespace chromatag
