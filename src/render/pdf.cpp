// PDF: Cairo draws the vector page with placeholder colours; qpdf then puts
// the device's exact values in their place (DeviceCMYK for a press) and adds
// an OutputIntent carrying the profile, as PDF/X does, so a RIP reproduces
// the values without guessing.
#define POINTERHOLDER_TRANSITION 4  // qpdf 11: std::shared_ptr only
#include <cairo-pdf.h>
#include <qpdf/Buffer.hh>
#include <qpdf/QPDF.hh>
#include <qpdf/QPDFObjectHandle.hh>
#include <qpdf/QPDFPageDocumentHelper.hh>
#include <qpdf/QPDFPageObjectHelper.hh>
#include <qpdf/QPDFWriter.hh>

#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <string>

#include "chromatag/manifest.hpp"
#include "chromatag/render.hpp"
#include "chromatag/units.hpp"
#include "chromatag/version.hpp"
#include "io/handles.hpp"
#include "render/cairo_scene.hpp"

namespace chromatag {
namespace {

// Distinct, exactly printable stand-ins, one per ink.
render::Rgb placeholder(int ink) { return {(ink + 1) / 16.0, 0.5, 0.25}; }

std::string number(double v) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.6g", std::abs(v) < 5e-7 ? 0.0 : v);
    return buf;
}

// The fill and stroke operators of each ink, in the device's own values.
struct InkOperators {
    std::string fill[render::kInks], stroke[render::kInks];
};

InkOperators device_operators(const Palette& palette) {
    const DeviceSpace space = palette.profile.space();
    const auto ops = [&](const std::vector<double>& v) {
        std::string s;
        for (double x : v) s += number(x) + " ";
        switch (space) {
        case DeviceSpace::cmyk: return std::make_pair(s + "k", s + "K");
        case DeviceSpace::rgb: return std::make_pair(s + "rg", s + "RG");
        case DeviceSpace::grey: return std::make_pair(s + "g", s + "G");
        }
        return std::make_pair(s + "rg", s + "RG");
    };
    const int n = palette.profile.channels();
    // Marks and text: black alone (K only on a press, for crisp edges).
    std::vector<double> black(static_cast<std::size_t>(n), 0.0), paper(static_cast<std::size_t>(n), space == DeviceSpace::cmyk ? 0.0 : 1.0);
    if (space == DeviceSpace::cmyk) black[3] = 1;
    InkOperators out;
    const auto set = [&](render::Ink ink, const std::vector<double>& v) {
        auto [f, s] = ops(v);
        out.fill[static_cast<int>(ink)] = f;
        out.stroke[static_cast<int>(ink)] = s;
    };
    set(render::Ink::paper, paper);
    set(render::Ink::black, black);
    for (int bits = 0; bits < 4; ++bits) set(render::cell_ink(bits), palette.swatches[static_cast<std::size_t>(bits)].device);
    return out;
}

// Rewrites "r g b rg" / "RG" whose values are a placeholder into the ink's
// device operator. Any other colour in the page is a bug: refuse to write it.
class InkFilter : public QPDFObjectHandle::TokenFilter {
public:
    explicit InkFilter(InkOperators ops) : ops_(std::move(ops)) {}

    void handleToken(QPDFTokenizer::Token const& token) override {
        const auto type = token.getType();
        if (type == QPDFTokenizer::tt_integer || type == QPDFTokenizer::tt_real || type == QPDFTokenizer::tt_space) {
            pending_.push_back(token);
            return;
        }
        if (type == QPDFTokenizer::tt_word && (token.getValue() == "rg" || token.getValue() == "RG")) {
            std::vector<double> v;
            for (const auto& t : pending_)
                if (t.getType() != QPDFTokenizer::tt_space) v.push_back(std::stod(t.getValue()));
            if (v.size() < 3) throw std::runtime_error("PDF colour operator without three operands");
            const int ink = match(v[v.size() - 3], v[v.size() - 2], v[v.size() - 1]);
            if (ink < 0) throw std::runtime_error("PDF page has a colour that is not a palette ink");
            // Keep what came before the three operands, then the device values.
            std::size_t numbers = 0, cut = pending_.size();
            while (cut > 0 && numbers < 3)
                if (pending_[--cut].getType() != QPDFTokenizer::tt_space) ++numbers;
            for (std::size_t i = 0; i < cut; ++i) writeToken(pending_[i]);
            pending_.clear();
            write(token.getValue() == "rg" ? ops_.fill[ink] : ops_.stroke[ink]);
            return;
        }
        flush();
        writeToken(token);
    }
    void handleEOF() override { flush(); }

private:
    static int match(double r, double g, double b) {
        for (int ink = 0; ink < render::kInks; ++ink) {
            const render::Rgb p = placeholder(ink);
            if (std::abs(p[0] - r) < 1e-4 && std::abs(p[1] - g) < 1e-4 && std::abs(p[2] - b) < 1e-4) return ink;
        }
        return -1;
    }
    void flush() {
        for (const auto& t : pending_) writeToken(t);
        pending_.clear();
    }
    InkOperators ops_;
    std::vector<QPDFTokenizer::Token> pending_;
};

std::vector<std::uint8_t> cairo_pdf(const Sheet& sheet, std::size_t first, std::size_t count) {
    std::vector<std::uint8_t> out;
    const io::CairoSurface surface(cairo_pdf_surface_create_for_stream(
        render::append_to_vector, &out, sheet.paper.width_mm * kPtPerMm, sheet.paper.height_mm * kPtPerMm));
    io::CairoContext cr(cairo_create(surface.get()));
    cairo_scale(cr.get(), kPtPerMm, kPtPerMm);
    render::InkTable inks;
    for (int ink = 0; ink < render::kInks; ++ink) inks[static_cast<std::size_t>(ink)] = placeholder(ink);
    for (std::size_t page = first; page < first + count; ++page) {
        render::draw_scene(cr.get(), render::page_scene(sheet, page), inks);
        cairo_show_page(cr.get());
    }
    cr.reset();
    cairo_surface_finish(surface.get());
    const cairo_status_t status = cairo_surface_status(surface.get());
    if (status != CAIRO_STATUS_SUCCESS)
        throw std::runtime_error(std::string("PDF rendering failed: ") + cairo_status_to_string(status));
    return out;
}

}  // namespace

std::vector<std::uint8_t> render_pdf(const Sheet& sheet, std::size_t first, std::size_t count) {
    if (count == 0 || first + count > sheet.pages.size()) throw std::out_of_range("PDF page range outside the sheet");
    const std::vector<std::uint8_t> drawn = cairo_pdf(sheet, first, count);

    QPDF pdf;
    pdf.setSuppressWarnings(true);
    pdf.processMemoryFile("sheet.pdf", reinterpret_cast<const char*>(drawn.data()), drawn.size());
    const auto filter = std::make_shared<InkFilter>(device_operators(sheet.palette));
    for (QPDFPageObjectHelper& page : QPDFPageDocumentHelper(pdf).getAllPages()) {
        page.addContentTokenFilter(filter);
        page.forEachFormXObject(true, [&](QPDFObjectHandle& xobj, QPDFObjectHandle&, std::string const&) {
            xobj.addTokenFilter(filter);
        });
    }

    // The output intent: the device profile, embedded.
    const Profile& profile = sheet.palette.profile;
    const std::vector<std::uint8_t> icc = profile.icc();
    QPDFObjectHandle icc_stream = pdf.newStream(std::string(icc.begin(), icc.end()));
    icc_stream.getDict().replaceKey("/N", QPDFObjectHandle::newInteger(profile.channels()));
    QPDFObjectHandle intent = QPDFObjectHandle::newDictionary();
    intent.replaceKey("/Type", QPDFObjectHandle::newName("/OutputIntent"));
    intent.replaceKey("/S", QPDFObjectHandle::newName("/GTS_PDFX"));
    intent.replaceKey("/OutputConditionIdentifier", QPDFObjectHandle::newUnicodeString(profile.name()));
    intent.replaceKey("/Info", QPDFObjectHandle::newUnicodeString(profile.name()));
    intent.replaceKey("/DestOutputProfile", icc_stream);
    pdf.getRoot().replaceKey("/OutputIntents", QPDFObjectHandle::newArray({pdf.makeIndirectObject(intent)}));

    // Document information, manifest included; a fixed date for equal bytes.
    QPDFObjectHandle info = QPDFObjectHandle::newDictionary();
    info.replaceKey("/Title", QPDFObjectHandle::newUnicodeString("ChromaTag sheet, " + sheet.family));
    info.replaceKey("/Creator", QPDFObjectHandle::newUnicodeString(std::string("chromatag-gen ") + kVersion));
    info.replaceKey("/Producer", QPDFObjectHandle::newUnicodeString("cairo and qpdf"));
    info.replaceKey("/CreationDate", QPDFObjectHandle::newString("D:20000101000000Z"));
    info.replaceKey(kPdfManifestKey, QPDFObjectHandle::newUnicodeString(manifest_json(sheet, first, count)));
    pdf.getTrailer().replaceKey("/Info", pdf.makeIndirectObject(info));

    QPDFWriter writer(pdf);
    writer.setOutputMemory();
    writer.setDeterministicID(true);
    writer.setCompressStreams(true);
    writer.setObjectStreamMode(qpdf_o_generate);
    writer.write();
    const auto buffer = writer.getBufferSharedPointer();
    return {buffer->getBuffer(), buffer->getBuffer() + buffer->getSize()};
}

std::vector<std::uint8_t> render_pdf(const Sheet& sheet) { return render_pdf(sheet, 0, sheet.pages.size()); }

}  // namespace chromatag
