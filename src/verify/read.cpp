// Reading what an output file says it carries.
#include <cerrno>
#include <cstring>
#include <fstream>
#include <sstream>

#include "chromatag/manifest.hpp"
#include "chromatag/verify.hpp"
#include "verify/files.hpp"
#include "verify/png_manifest.hpp"

namespace chromatag {

const char* to_string(FileKind kind) {
    static constexpr const char* kNames[] = {"pdf", "svg", "png"};  // FileKind's order
    return kNames[static_cast<int>(kind)];
}

namespace verify {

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

PageManifest read_png_manifest(const std::filesystem::path& path) {
    const Manifest m = parse_manifest(png_manifest(path), path.string());
    PageManifest p{m.family, m.tag_size_mm, {}};
    for (const auto& page : m.pages)
        for (const ManifestTag& t : page) p.tags.push_back(t.spec);
    return p;
}

}  // namespace verify
}  // namespace chromatag
