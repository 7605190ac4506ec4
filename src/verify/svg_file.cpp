// SVG files rendered by librsvg onto a Cairo image surface.
#include <librsvg/rsvg.h>

#include <opencv2/imgproc.hpp>

#include "chromatag/units.hpp"
#include "io/handles.hpp"
#include "verify/files.hpp"
#include "verify/readers.hpp"

namespace chromatag {
namespace {

class SvgFile : public verify::Reader {
public:
    SvgFile(const std::filesystem::path& path, double dpi) : Reader(path, FileKind::svg, dpi) {
        svg_ = verify::read_all(path);
        manifest_ = verify::single_page_manifest(verify::svg_manifest(svg_, path), path, "SVG");
        // Before any parser sees it: a DOCTYPE's entities expand as the XML
        // is read (a kilobyte can stand for gigabytes).
        if (svg_.find("<!DOCTYPE") != std::string::npos || svg_.find("<!ENTITY") != std::string::npos)
            throw ReadError(path.string() + ": refused: markup the generator never writes (<!DOCTYPE): a DOCTYPE, whose entities "
                                            "the XML parser would expand");
        dpi_ = verify::cell_dpi(manifest_, dpi, path);
        io::GlibError error;
        const io::SvgDocument handle(
            rsvg_handle_new_from_data(reinterpret_cast<const guint8*>(svg_.data()), svg_.size(), error.out()));
        if (!handle) throw ReadError(path.string() + ": not a readable SVG (" + error.message() + ")");
        verify::check_svg_markup(svg_, path);  // well-formed XML, but only what the generator writes
        gboolean has_w = false, has_h = false, has_box = false;
        RsvgLength w{}, h{};
        RsvgRectangle box{};
        rsvg_handle_get_intrinsic_dimensions(handle.get(), &has_w, &w, &has_h, &h, &has_box, &box);
        if (has_w && has_h) declared_ = {{to_mm(w), to_mm(h)}};
        const cv::Size size = verify::render_pixels(verify::own_size_mm(*this, 0), dpi_, path, 0);
        const io::CairoSurface surface(cairo_image_surface_create(CAIRO_FORMAT_RGB24, size.width, size.height));
        io::CairoContext cr(cairo_create(surface.get()));
        cairo_set_source_rgb(cr.get(), 1, 1, 1);
        cairo_paint(cr.get());
        const RsvgRectangle viewport{0, 0, static_cast<double>(size.width), static_cast<double>(size.height)};
        const bool ok = rsvg_handle_render_document(handle.get(), cr.get(), &viewport, error.out());
        cr.reset();
        if (!ok) throw ReadError(path.string() + ": librsvg cannot render it (" + error.message() + ")");
        cairo_surface_flush(surface.get());
        cv::Mat bgra(size.height, size.width, CV_8UC4, cairo_image_surface_get_data(surface.get()),
                     static_cast<std::size_t>(cairo_image_surface_get_stride(surface.get())));
        cv::cvtColor(bgra, image_, cv::COLOR_BGRA2BGR);
    }
    cv::Mat page(std::size_t) const override { return image_; }

private:
    // An SVG length in millimetres (px at CSS's 96 a inch).
    static double to_mm(const RsvgLength& l) {
        switch (l.unit) {
        case RSVG_UNIT_MM: return l.length;
        case RSVG_UNIT_CM: return l.length * 10;
        case RSVG_UNIT_IN: return l.length * kMmPerInch;
        case RSVG_UNIT_PT: return l.length / kPtPerMm;
        case RSVG_UNIT_PC: return l.length * 12 / kPtPerMm;
        case RSVG_UNIT_PX: return l.length * kMmPerInch / 96;
        default: return 0;  // relative units: no size of its own
        }
    }
    std::string svg_;
    cv::Mat image_;
};

}  // namespace

std::unique_ptr<OutputFile> verify::open_svg(const std::filesystem::path& path, double dpi) {
    return std::make_unique<SvgFile>(path, dpi);
}

}  // namespace chromatag
