#pragma once
// Reading a PDF back with qpdf: pages, colour operators, output intent, info.
#define POINTERHOLDER_TRANSITION 4
#include <qpdf/Buffer.hh>
#include <qpdf/BufferInputSource.hh>
#include <qpdf/QPDF.hh>
#include <qpdf/QPDFObjectHandle.hh>
#include <qpdf/QPDFPageDocumentHelper.hh>
#include <qpdf/QPDFPageObjectHelper.hh>

#include <algorithm>
#include <cstdint>
#include <memory>
#include <map>
#include <string>
#include <vector>

struct PdfContents {
    std::size_t pages = 0;
    // Operator ("k", "rg", "g", ...) -> the operand lists it was used with.
    std::map<std::string, std::vector<std::vector<double>>> colour_ops;
    std::vector<std::string> text_ops;  // operators that show text
    bool warnings = false;
};

class ColourOps : public QPDFObjectHandle::ParserCallbacks {
public:
    explicit ColourOps(PdfContents& out) : out_(out) {}
    void handleObject(QPDFObjectHandle obj, size_t, size_t) override {
        if (obj.isOperator()) {
            const std::string op = obj.getOperatorValue();
            if (op == "k" || op == "K" || op == "rg" || op == "RG" || op == "g" || op == "G" || op == "sc" || op == "scn" || op == "cs")
                out_.colour_ops[op].push_back(operands_);
            if (op == "Tj" || op == "TJ") out_.text_ops.push_back(op);
            operands_.clear();
        } else if (obj.isNumber()) {
            operands_.push_back(obj.getNumericValue());
        } else {
            operands_.clear();
        }
    }
    void handleEOF() override {}

private:
    PdfContents& out_;
    std::vector<double> operands_;
};

inline PdfContents read_pdf(QPDF& pdf, const std::vector<std::uint8_t>& bytes) {
    pdf.setSuppressWarnings(true);
    // qpdf reads lazily: it must own its copy of the bytes (the caller's
    // vector is often a temporary).
    auto* copy = new Buffer(bytes.size());
    std::copy(bytes.begin(), bytes.end(), copy->getBuffer());
    pdf.processInputSource(std::make_shared<BufferInputSource>("test.pdf", copy, true));
    PdfContents c;
    ColourOps ops(c);
    for (QPDFPageObjectHelper& page : QPDFPageDocumentHelper(pdf).getAllPages()) {
        ++c.pages;
        page.parseContents(&ops);
        page.forEachFormXObject(true, [&](QPDFObjectHandle& x, QPDFObjectHandle&, std::string const&) {
            QPDFPageObjectHelper(x).parseContents(&ops);
        });
    }
    c.warnings = pdf.anyWarnings();
    return c;
}
