#include <cairo-svg.h>

#include <map>
#include <regex>
#include <stdexcept>
#include <string>

#include "chromatag/manifest.hpp"
#include "chromatag/render.hpp"
#include "io/handles.hpp"
#include "render/cairo_scene.hpp"

namespace chromatag {
namespace {

std::string xml_escape(const std::string& s) {
    std::string out;
    for (char c : s) {
        switch (c) {
        case '&': out += "&amp;"; break;
        case '<': out += "&lt;"; break;
        case '>': out += "&gt;"; break;
        default: out += c;
        }
    }
    return out;
}

// Cairo numbers SVG surfaces with a process-wide counter; number them from
// 1 in each file so the same sheet always gives the same bytes.
std::string renumber_surfaces(const std::string& svg) {
    static const std::regex surface_id("surface([0-9]+)");
    std::map<std::string, int> number;
    std::string out;
    auto last = svg.cbegin();
    for (std::sregex_iterator it(svg.begin(), svg.end(), surface_id), end; it != end; ++it) {
        const auto& m = *it;
        out.append(last, m[0].first);
        auto [pos, fresh] = number.emplace(m[1].str(), static_cast<int>(number.size()) + 1);
        out += "surface" + std::to_string(pos->second);
        last = m[0].second;
    }
    out.append(last, svg.cend());
    return out;
}

}  // namespace

std::vector<std::uint8_t> render_svg(const Sheet& sheet, std::size_t page) {
    std::vector<std::uint8_t> out;
    // With the document unit set to mm, Cairo takes the surface size and the
    // user unit as millimetres: width="210mm", viewBox in mm.
    const io::CairoSurface surface(
        cairo_svg_surface_create_for_stream(render::append_to_vector, &out, sheet.paper.width_mm, sheet.paper.height_mm));
    cairo_svg_surface_restrict_to_version(surface.get(), CAIRO_SVG_VERSION_1_2);
    cairo_svg_surface_set_document_unit(surface.get(), CAIRO_SVG_UNIT_MM);
    io::CairoContext cr(cairo_create(surface.get()));
    // SVG is for screens: white paper, the sRGB proof of the colours.
    cairo_set_source_rgb(cr.get(), 1, 1, 1);
    cairo_paint(cr.get());
    render::draw_scene(cr.get(), render::page_scene(sheet, page), render::rgb_inks(sheet.palette, false));
    cr.reset();
    cairo_surface_finish(surface.get());
    const cairo_status_t status = cairo_surface_status(surface.get());
    if (status != CAIRO_STATUS_SUCCESS)
        throw std::runtime_error(std::string("SVG rendering failed: ") + cairo_status_to_string(status));

    // Cairo has no metadata call: put the manifest right inside <svg>.
    std::string svg = renumber_surfaces(std::string(out.begin(), out.end()));
    const std::size_t root = svg.find("<svg");
    const std::size_t open_end = root == std::string::npos ? root : svg.find('>', root);
    if (open_end == std::string::npos) throw std::runtime_error("SVG rendering produced no <svg> element");
    const std::string meta = std::string("\n<metadata id=\"") + kManifestKey + "\">" +
                             xml_escape(manifest_json(sheet, page, 1)) + "</metadata>";
    svg.insert(open_end + 1, meta);
    return {svg.begin(), svg.end()};
}

}  // namespace chromatag
