// PDF files: qpdf for the manifest and the output intent, Ghostscript to
// render the pages.
#define POINTERHOLDER_TRANSITION 4
#include <qpdf/Buffer.hh>
#include <qpdf/QPDF.hh>
#include <qpdf/QPDFExc.hh>
#include <qpdf/QPDFPageDocumentHelper.hh>
#include <qpdf/QPDFPageObjectHelper.hh>

#include <algorithm>
#include <cmath>
#include <cerrno>
#include <cstring>
#include <fstream>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "chromatag/manifest.hpp"
#include "chromatag/units.hpp"
#include "io/process.hpp"
#include "io/temp_folder.hpp"
#include "io/workers.hpp"
#include "verify/readers.hpp"

namespace chromatag {
namespace {

constexpr std::size_t kMaxGhostscripts = 2;

class PdfFile : public verify::Reader {
public:
    PdfFile(const std::filesystem::path& path, double dpi) : Reader(path, FileKind::pdf, dpi) {
        std::size_t pdf_pages = 0;
        manifest_ = parse_manifest(read_document(&pdf_pages), path.string());
        if (pdf_pages != manifest_.pages.size())
            throw ReadError(path.string() + ": has " + std::to_string(pdf_pages) + " pages, its manifest " +
                            std::to_string(manifest_.pages.size()));
        dpi_ = verify::cell_dpi(manifest_, dpi, path);
        // Every page at its own size, each within what is rendered.
        for (std::size_t i = 0; i < pdf_pages; ++i) sizes_.push_back(verify::render_pixels(verify::own_size_mm(*this, i), dpi_, path, i));
        if (!dir_.create("chromatag-verify")) throw ReadError(path.string() + ": cannot make a temporary folder");
        render();
    }

    cv::Mat page(std::size_t i) const override {
        std::size_t part = first_page_.size() - 1;
        while (first_page_[part] > i) --part;
        const auto file = dir_ / ("part" + std::to_string(part) + "-" + std::to_string(i - first_page_[part] + 1) + ".png");
        cv::Mat img = cv::imread(file.string(), cv::IMREAD_COLOR);
        if (img.empty()) throw ReadError(path_.string() + ": Ghostscript rendered no page " + std::to_string(i + 1));
        // Ghostscript rounds a page to pixels its own way; a pixel more or less is that, not another size.
        const cv::Size want = sizes_.at(i);
        if (std::abs(img.cols - want.width) > 1 || std::abs(img.rows - want.height) > 1)
            throw ReadError(path_.string() + ": Ghostscript rendered page " + std::to_string(i + 1) + " at " +
                            std::to_string(img.cols) + " x " + std::to_string(img.rows) + " pixels, not " +
                            std::to_string(want.width) + " x " + std::to_string(want.height));
        return img;
    }

private:
    // A page's MediaBox in mm, turned as the page says; 0 x 0 if it has none.
    static cv::Size2d page_size_mm(QPDFPageObjectHelper& page) {
        QPDFObjectHandle box = page.getAttribute("/MediaBox", false);
        if (!box.isRectangle()) return {};
        const auto r = box.getArrayAsRectangle();
        const cv::Size2d size(std::abs(r.urx - r.llx) / kPtPerMm, std::abs(r.ury - r.lly) / kPtPerMm);
        QPDFObjectHandle rotate = page.getAttribute("/Rotate", false);
        const bool turned = rotate.isInteger() && std::abs(rotate.getIntValue() / 90) % 2 == 1;
        return turned ? cv::Size2d(size.height, size.width) : size;
    }

    // "/OP" or "/op" if any dictionary of the file sets it true (graphics
    // states, wherever they hang), else empty. Ghostscript renders to RGB
    // without simulating overprint; a printer's RIP applies it.
    static std::string overprint_key(QPDF& pdf) {
        std::vector<QPDFObjectHandle> todo = pdf.getAllObjects();
        std::size_t budget = 10'000'000;  // direct objects visited: a file's own size bounds it, this bounds the time
        while (!todo.empty() && budget-- > 0) {
            QPDFObjectHandle o = todo.back();
            todo.pop_back();
            if (o.isStream()) o = o.getDict();
            if (o.isDictionary()) {
                for (const char* key : {"/OP", "/op"})
                    if (o.hasKey(key) && o.getKey(key).isBool() && o.getKey(key).getBoolValue()) return key;
                for (const std::string& k : o.getKeys())
                    if (QPDFObjectHandle v = o.getKey(k); !v.isIndirect() && (v.isDictionary() || v.isArray())) todo.push_back(v);
            } else if (o.isArray()) {
                for (int i = 0; i < o.getArrayNItems(); ++i)
                    if (QPDFObjectHandle v = o.getArrayItem(i); !v.isIndirect() && (v.isDictionary() || v.isArray())) todo.push_back(v);
            }
        }
        return {};
    }

    // The manifest's text, and what the file itself declares: its number
    // of pages, page size and output intent's profile.
    std::string read_document(std::size_t* pages) {
        const std::filesystem::path& path = path_;
        try {
            QPDF pdf;
            pdf.setSuppressWarnings(true);
            pdf.processFile(path.c_str());
            auto all = QPDFPageDocumentHelper(pdf).getAllPages();
            *pages = all.size();
            for (QPDFPageObjectHelper& page : all) declared_.push_back(page_size_mm(page));
            // A file qpdf had to repair (truncated, damaged xref) is not what was written.
            if (pdf.anyWarnings()) throw ReadError(path.string() + ": damaged or truncated PDF");
            if (const std::string key = overprint_key(pdf); !key.empty())
                throw ReadError(path.string() + ": refused: it turns overprint on (" + key +
                                " true), which the generator never does: a RIP would lay its inks otherwise than this "
                                "check renders them");
            QPDFObjectHandle info = pdf.getTrailer().getKey("/Info");
            if (!info.isDictionary() || !info.getKey(kPdfManifestKey).isString())
                throw ReadError(path.string() + ": no ChromaTag manifest (not written by chromatag-gen?)");
            std::string json = info.getKey(kPdfManifestKey).getUTF8Value();
            QPDFObjectHandle intents = pdf.getRoot().getKey("/OutputIntents");
            if (intents.isArray() && intents.getArrayNItems() > 0) {
                QPDFObjectHandle icc = intents.getArrayItem(0).getKey("/DestOutputProfile");
                if (icc.isStream()) {
                    const auto data = icc.getStreamData();
                    embedded_md5_ = icc_md5({data->getBuffer(), data->getSize()});
                }
            }
            return json;
        } catch (const QPDFExc& e) {
            throw ReadError(path.string() + ": not a readable PDF (" + e.getMessageDetail() + ")");
        } catch (const std::runtime_error& e) {
            if (dynamic_cast<const ReadError*>(&e)) throw;
            throw ReadError(path.string() + ": not a readable PDF (" + e.what() + ")");
        }
    }

    // Every page into the folder. DeviceCMYK through the file's output
    // intent, relative colorimetric without black point compensation: the
    // transform the palette was predicted with. Each page at its own
    // MediaBox, as a viewer shows it. Long files are split between two
    // Ghostscripts, one a core.
    void render() {
        const std::size_t n = manifest_.pages.size();
        const std::size_t parts = io::worker_count(0, std::min<std::size_t>(n, kMaxGhostscripts));
        std::vector<std::unique_ptr<io::ChildProcess>> ghostscripts;
        std::string problem;
        for (std::size_t part = 0; part < parts; ++part) {
            const std::size_t first = part * n / parts, last = (part + 1) * n / parts;  // [first, last)
            first_page_.push_back(first);
            ghostscripts.push_back(std::make_unique<io::ChildProcess>(
                std::vector<std::string>{
                    "gs", "-q", "-dSAFER", "-dBATCH", "-dNOPAUSE", "-sDEVICE=png16m", "-dUsePDFX3Profile",
                    "-dRenderIntent=1", "-dBlackPtComp=0", "-dTextAlphaBits=4", "-dGraphicsAlphaBits=4",
                    "-r" + std::to_string(dpi_),
                    "-dFirstPage=" + std::to_string(first + 1), "-dLastPage=" + std::to_string(last),
                    "-sOutputFile=" + (dir_ / ("part" + std::to_string(part) + "-%d.png")).string(),
                    std::filesystem::absolute(path_).string()},  // never read as a switch
                log(part)));
            if (const int e = ghostscripts.back()->start_error(); e != 0 && problem.empty())
                problem = e == ECANCELED ? "interrupted" : std::string("cannot run Ghostscript (gs): ") + std::strerror(e);
        }
        for (std::size_t part = 0; part < ghostscripts.size(); ++part) {
            io::ChildProcess& gs = *ghostscripts[part];
            if (gs.start_error() == 0 && !gs.succeeded() && problem.empty()) problem = failure(part);
        }
        if (!problem.empty()) throw ReadError(path_.string() + ": " + problem);
    }

    std::filesystem::path log(std::size_t part) const { return dir_ / ("gs" + std::to_string(part) + ".log"); }

    // What a Ghostscript that failed said first.
    std::string failure(std::size_t part) const {
        std::ifstream in(log(part));
        std::string first;
        std::getline(in, first);
        return "Ghostscript failed" + (first.empty() ? std::string() : ": " + first);
    }

    io::TempFolder dir_;
    std::vector<cv::Size> sizes_;          // each page's pixels at dpi_
    std::vector<std::size_t> first_page_;  // first page of each Ghostscript's part
};

}  // namespace

std::unique_ptr<OutputFile> verify::open_pdf(const std::filesystem::path& path, double dpi) {
    return std::make_unique<PdfFile>(path, dpi);
}

}  // namespace chromatag
