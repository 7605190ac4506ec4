#include <cairo-pdf.h>

#include <stdexcept>
#include <string>

#include "chromatag/render.hpp"
#include "chromatag/units.hpp"
#include "chromatag/version.hpp"
#include "render/draw.hpp"

namespace chromatag {

std::vector<std::uint8_t> render_pdf(const Sheet& sheet) {
    std::vector<std::uint8_t> out;
    cairo_surface_t* surface = cairo_pdf_surface_create_for_stream(
        render::append_to_vector, &out, sheet.paper.width_mm * kPtPerMm, sheet.paper.height_mm * kPtPerMm);
    const std::string title = "ChromaTag sheet, " + sheet.family;
    const std::string creator = std::string("chromatag-gen ") + kVersion;
    cairo_pdf_surface_set_metadata(surface, CAIRO_PDF_METADATA_TITLE, title.c_str());
    cairo_pdf_surface_set_metadata(surface, CAIRO_PDF_METADATA_CREATOR, creator.c_str());
    // Same input, same bytes: no wall-clock date in the file.
    cairo_pdf_surface_set_metadata(surface, CAIRO_PDF_METADATA_CREATE_DATE, "2000-01-01T00:00:00Z");
    cairo_pdf_surface_set_metadata(surface, CAIRO_PDF_METADATA_SUBJECT, manifest_json(sheet).c_str());
    cairo_t* cr = cairo_create(surface);
    cairo_scale(cr, kPtPerMm, kPtPerMm);
    for (std::size_t page = 0; page < sheet.pages.size(); ++page) {
        render::draw_page(cr, sheet, page, {});
        cairo_show_page(cr);
    }
    cairo_destroy(cr);
    cairo_surface_finish(surface);
    const cairo_status_t status = cairo_surface_status(surface);
    cairo_surface_destroy(surface);
    if (status != CAIRO_STATUS_SUCCESS)
        throw std::runtime_error(std::string("PDF rendering failed: ") + cairo_status_to_string(status));
    return out;
}

}  // namespace chromatag
