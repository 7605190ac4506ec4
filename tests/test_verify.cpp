// The verifier on good files, and on every kind of broken file: a verifier
// that passes a broken sheet is worse than none.
#include <gtest/gtest.h>

#include <png.h>
#include <zlib.h>

#include <fstream>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "chromatag/manifest.hpp"
#include "chromatag/render.hpp"
#include "chromatag/verify.hpp"
#include "pdf_reader.hpp"
#include "file_edits.hpp"
#include "temp_dir.hpp"
#include "verify/png_manifest.hpp"

#include <qpdf/QPDFWriter.hh>

using namespace chromatag;
using namespace chromatag::test;


TEST(Verify, GoodFilesPassEveryCheck) {
    TempDir dir;
    for (const char* profile : {"srgb", "swop"}) {
        for (const auto& path : write_all(sheet_of("12,40,5:9,100-104", profile), dir, profile)) {
            const FileResult r = verify_file(path, options());
            EXPECT_TRUE(r.ok()) << path << "\n" << problems(r);
            EXPECT_EQ(r.tags.size(), 8u);
            for (const TagResult& t : r.tags) {
                EXPECT_LT(t.centre_error_mm, 0.1) << path;
                EXPECT_LT(std::abs(t.size_error_mm), 0.17) << path;
                EXPECT_EQ(t.hamming_a, 0);
                EXPECT_EQ(t.hamming_b, 0);
            }
            for (double de : r.palette_delta_e) EXPECT_LT(de, 4) << path;
        }
    }
}

// A 300 dpi PNG checked at 250, 120 and 100 dpi: whole factors and not
// (the page is then boxed by the largest whole factor under the scale and
// resized), with the same verdict and places.
TEST(Verify, PngsAtAnyCheckResolution) {
    TempDir dir;
    save(dir / "s.png", render_png(sheet_of("12,40,5:9,100-104"), 0, 300));
    for (const double dpi : {250.0, 120.0, 100.0}) {
        VerifyOptions o = options();
        o.dpi = dpi;
        const FileResult r = verify_file(dir / "s.png", o);
        EXPECT_TRUE(r.ok()) << dpi << "\n" << problems(r);
        EXPECT_EQ(r.dpi, dpi);
        ASSERT_EQ(r.tags.size(), 8u);
        for (const TagResult& t : r.tags) EXPECT_LT(t.centre_error_mm, 0.1) << dpi;
    }
}

TEST(Verify, AprilSheetsToo) {
    TempDir dir;
    const ChromaFamily& f = ChromaFamily::get("tag36h11");
    SheetOptions so;
    so.mode = TagMode::april;
    const Sheet s = layout_sheet(f, parse_tag_specs("12,40", f), black_and_white_palette(Profile::srgb()), so);
    for (const auto& path : write_all(s, dir, "april")) {
        const FileResult r = verify_file(path, options());
        EXPECT_TRUE(r.ok()) << path << "\n" << problems(r);
    }
}

TEST(Mutation, OneFlippedCellFailsInEveryFormat) {
    TempDir dir;
    Sheet s = sheet_of("12,40");
    s.pages[0].tags[1].cells.at(4, 4) ^= kBitB;
    for (const auto& path : write_all(s, dir, "flip")) {
        const FileResult r = verify_file(path, options());
        EXPECT_FALSE(r.ok()) << path;
        // Tag 40 is read, one b* bit corrected, and the cell itself is found.
        EXPECT_NE(problems(r).find("page 1 tag 40: decoded with 0+1 bits corrected"), std::string::npos) << problems(r);
        EXPECT_NE(problems(r).find("page 1 tag 40: 1 cell differs from its code (column 4, row 4 is "), std::string::npos) << problems(r);
    }
}

TEST(Mutation, SwappedTagsFail) {
    TempDir dir;
    Sheet s = sheet_of("12,40");
    std::swap(s.pages[0].tags[0].spec, s.pages[0].tags[1].spec);  // the manifest swaps them, the cells do not
    for (const auto& path : write_all(s, dir, "swap")) {
        const FileResult r = verify_file(path, options());
        EXPECT_FALSE(r.ok()) << path;
        // Each is found, but where the other was stated.
        EXPECT_NE(problems(r).find("tag 12: centre 41."), std::string::npos) << problems(r);
        EXPECT_NE(problems(r).find("tag 40: centre 41."), std::string::npos) << problems(r);
    }
}

TEST(Mutation, MissingAndDuplicatedTagsFail) {
    TempDir dir;
    Sheet missing = sheet_of("12,40");
    for (auto& c : missing.pages[0].tags[1].cells.cells) c = kBitA | kBitB;  // a blank square where 40 is stated
    for (const auto& path : write_all(missing, dir, "missing")) {
        const FileResult r = verify_file(path, options());
        EXPECT_FALSE(r.ok()) << path;
        EXPECT_NE(problems(r).find("tag 40: not found"), std::string::npos) << problems(r);
    }
    // A third tag, a copy of 12, printed where the manifest says nothing is.
    const Sheet stated = sheet_of("12,40");
    Sheet printed = sheet_of("12,40,12");
    const std::string manifest = manifest_json(stated, 0, 1);
    const auto svg = render_svg(printed, 0);
    save(dir / "dup.svg", with_manifest(std::string(svg.begin(), svg.end()), manifest));
    const FileResult r = verify_file(dir / "dup.svg", options());
    EXPECT_FALSE(r.ok());
    EXPECT_NE(problems(r).find("unexpected tag 12:12"), std::string::npos) << problems(r);
}

TEST(Mutation, WrongPaletteFails) {
    TempDir dir;
    // Printed in the paper's seed colours, the manifest stating the chosen palette.
    Sheet printed = sheet_of("12,40");
    printed.palette = seed_palette();
    const std::string manifest = manifest_json(sheet_of("12,40"), 0, 1);
    const auto svg = render_svg(printed, 0);
    save(dir / "p.svg", with_manifest(std::string(svg.begin(), svg.end()), manifest));
    const FileResult r = verify_file(dir / "p.svg", options());
    EXPECT_FALSE(r.ok());
    EXPECT_NE(problems(r).find("manifest's palette"), std::string::npos) << problems(r);
    // And a PDF whose stated palette is another's.
    save(dir / "p.pdf", render_pdf(printed));
    edit_pdf(dir / "p.pdf", [&](QPDF& pdf) {
        pdf.getTrailer().getKey("/Info").replaceKey(kPdfManifestKey,
                                                    QPDFObjectHandle::newUnicodeString(manifest_json(sheet_of("12,40"))));
    });
    const FileResult pdf = verify_file(dir / "p.pdf", options());
    EXPECT_FALSE(pdf.ok());
    EXPECT_NE(problems(pdf).find("manifest's palette"), std::string::npos) << problems(pdf);
}

TEST(Mutation, PageScaledTo97PercentFails) {
    TempDir dir;
    const Sheet s = sheet_of("12,40");
    // PDF: the page content scaled, as a "fit to page" print would be.
    save(dir / "s.pdf", render_pdf(s));
    edit_pdf(dir / "s.pdf", [](QPDF& pdf) {
        for (QPDFPageObjectHelper& page : QPDFPageDocumentHelper(pdf).getAllPages())
            page.addPageContents(pdf.newStream("0.97 0 0 0.97 0 0 cm\n"), true);
    });
    FileResult r = verify_file(dir / "s.pdf", options());
    EXPECT_FALSE(r.ok());
    // Both tags found, and each too small: the failure is their size's.
    const auto both_small = [](const FileResult& f) {
        const std::string p = problems(f);
        return p.find("page 1 tag 12: edge ") != std::string::npos && p.find("page 1 tag 40: edge ") != std::string::npos;
    };
    EXPECT_TRUE(both_small(r)) << problems(r);
    // PNG: the page image scaled and padded back to its size.
    save(dir / "s.png", render_png(s, 0, 150));
    cv::Mat img = cv::imread((dir / "s.png").string(), cv::IMREAD_COLOR), small;
    cv::resize(img, small, {}, 0.97, 0.97, cv::INTER_AREA);
    cv::Mat page(img.size(), img.type(), cv::Scalar(255, 255, 255));
    small.copyTo(page(cv::Rect(0, 0, small.cols, small.rows)));
    const std::string stated = verify::png_manifest(dir / "s.png");  // the snapped geometry it holds
    write_png(dir / "s2.png", page, stated, Profile::srgb().icc());
    r = verify_file(dir / "s2.png", options());
    EXPECT_FALSE(r.ok());
    EXPECT_TRUE(both_small(r)) << problems(r);
    // The same rewrite unscaled passes: the failure is the scaling's.
    write_png(dir / "s3.png", img, stated, Profile::srgb().icc());
    r = verify_file(dir / "s3.png", options());
    EXPECT_TRUE(r.ok()) << problems(r);
    // The same pixels claiming 3% more of them to the inch: printed at 97%.
    write_png(dir / "s4.png", img, stated, Profile::srgb().icc(), 150 / 0.97);
    r = verify_file(dir / "s4.png", options());
    EXPECT_FALSE(r.ok());
    EXPECT_NE(problems(r).find("page is 203.68 x 288.11 mm but its manifest says 210.00 x 297.00 mm"), std::string::npos) << problems(r);
    // SVG: the document declared 97% of its size.
    const auto bytes = render_svg(s, 0);
    std::string svg(bytes.begin(), bytes.end());
    for (const auto& [from, to] : {std::pair<std::string, std::string>{"width=\"210mm\"", "width=\"203.7mm\""},
                                   {"height=\"297mm\"", "height=\"288.09mm\""}}) {
        const auto at = svg.find(from);
        ASSERT_NE(at, std::string::npos) << from;
        svg.replace(at, from.size(), to);
    }
    save(dir / "s.svg", svg);
    r = verify_file(dir / "s.svg", options());
    EXPECT_FALSE(r.ok());
    EXPECT_NE(problems(r).find("page is 203.70 x 288.09 mm but its manifest says 210.00 x 297.00 mm"), std::string::npos) << problems(r);
}

TEST(Mutation, ProfileDifferentFromTheManifestFails) {
    TempDir dir;
    const Sheet s = sheet_of("12,40", "swop");
    save(dir / "s.pdf", render_pdf(s));
    edit_pdf(dir / "s.pdf", [](QPDF& pdf) {
        const auto other = Profile::load("adobergb").icc();
        QPDFObjectHandle intent = pdf.getRoot().getKey("/OutputIntents").getArrayItem(0);
        QPDFObjectHandle icc = pdf.newStream(std::string(other.begin(), other.end()));
        icc.getDict().replaceKey("/N", QPDFObjectHandle::newInteger(3));
        intent.replaceKey("/DestOutputProfile", icc);
    });
    FileResult r = verify_file(dir / "s.pdf", options());
    EXPECT_FALSE(r.ok());
    EXPECT_NE(problems(r).find("embeds profile"), std::string::npos) << problems(r);
    // A PNG of an sRGB sheet that claims to carry Adobe RGB values.
    const Sheet rgb = sheet_of("12,40");
    save(dir / "s.png", render_png(rgb, 0, 150));
    write_png(dir / "s2.png", cv::imread((dir / "s.png").string()), verify::png_manifest(dir / "s.png"),
              Profile::load("adobergb").icc());
    r = verify_file(dir / "s2.png", options());
    EXPECT_FALSE(r.ok());
    EXPECT_NE(problems(r).find("embeds profile"), std::string::npos) << problems(r);
}

TEST(Mutation, TruncatedFilesCannotBeRead) {
    TempDir dir;
    for (const auto& path : write_all(sheet_of("12,40"), dir, "t")) {
        const std::string bytes = load(path);
        save(path, bytes.substr(0, bytes.size() / 2));
        const FileResult r = verify_file(path, options());
        EXPECT_FALSE(r.readable()) << path;
        EXPECT_NE(r.read_error.find(path.string()), std::string::npos) << r.read_error;
        // Unreadable as its format, not refused for something else. qpdf
        // either gives up or repairs it (and a repaired file is refused).
        const std::string at = path.string() + ": ";
        const std::string ext = path.extension().string();
        if (ext == ".pdf") {
            EXPECT_TRUE(r.read_error.rfind(at + "not a readable PDF (", 0) == 0 || r.read_error == at + "damaged or truncated PDF")
                << r.read_error;
        } else {
            EXPECT_EQ(r.read_error.rfind(at + (ext == ".png" ? "truncated or corrupt PNG" : "not a readable SVG ("), 0), 0u) << r.read_error;
        }
    }
}

TEST(Verify, FilesThatAreNotOutputsAreNamed) {
    TempDir dir;
    cv::imwrite((dir / "photo.png").string(), cv::Mat(50, 50, CV_8UC3, cv::Scalar(1, 2, 3)));
    FileResult r = verify_file(dir / "photo.png", options());
    EXPECT_FALSE(r.readable());
    EXPECT_NE(r.read_error.find("no ChromaTag manifest"), std::string::npos) << r.read_error;
    save(dir / "x.svg", std::string("<svg xmlns='http://www.w3.org/2000/svg'/>"));
    r = verify_file(dir / "x.svg", options());
    EXPECT_FALSE(r.readable());
    EXPECT_EQ(r.read_error.rfind((dir / "x.svg").string() + ": no ChromaTag manifest", 0), 0u) << r.read_error;
    r = verify_file(dir / "none.pdf", options());
    EXPECT_FALSE(r.readable());
    EXPECT_EQ(r.read_error, (dir / "none.pdf").string() + ": no such file");
    VerifyOptions bad = options();
    bad.dpi = 5000;
    save(dir / "s.svg", render_svg(sheet_of("12"), 0));
    r = verify_file(dir / "s.svg", bad);
    EXPECT_FALSE(r.readable());
    EXPECT_EQ(r.read_error.rfind((dir / "s.svg").string() + ": DPI 5000", 0), 0u) << r.read_error;
    EXPECT_NE(r.read_error.find(" out of range ("), std::string::npos) << r.read_error;
}

// A tag lost under a simulation asked for fails the file, naming the
// preset and the capture: at 10 px across no detector reads tag36h11.
TEST(Verify, ATagLostUnderSimulationFails) {
    TempDir dir;
    save(dir / "s.png", render_png(sheet_of("12"), 0, 150));
    VerifyOptions o = options();
    o.simulate = {"distance"};
    const FileResult r = verify_file(dir / "s.png", o);
    ASSERT_EQ(r.tags.size(), 1u) << problems(r);
    EXPECT_FALSE(r.ok());
    EXPECT_NE(problems(r).find("page 1 tag 12: lost under simulation distance / 10 px"), std::string::npos) << problems(r);
    int lost = 0;
    for (const SimulationResult& s : r.tags[0].simulations) lost += !s.decoded;
    EXPECT_GE(lost, 1);
    const std::string listed = problems(r);  // the read error's line (empty), then one a problem
    EXPECT_EQ(static_cast<std::ptrdiff_t>(lost), std::count(listed.begin(), listed.end(), '\n') - 1) << listed;
}

// Printed 5:7 where the manifest says 5:9: the same code A, another code
// B. The tag stated is not found, and the one printed is a stranger.
TEST(Verify, ATagWithAnotherCodeBIsNotTheStatedTag) {
    TempDir dir;
    const std::string manifest = manifest_json(sheet_of("5:9,12"), 0, 1);
    const auto svg = render_svg(sheet_of("5:7,12"), 0);
    save(dir / "b.svg", with_manifest(std::string(svg.begin(), svg.end()), manifest));
    const FileResult r = verify_file(dir / "b.svg", options());
    ASSERT_EQ(r.tags.size(), 2u) << problems(r);
    EXPECT_EQ(r.tags[0].found, 0) << problems(r);
    EXPECT_TRUE(r.tags[1].ok()) << problems(r);
    EXPECT_NE(problems(r).find("page 1 tag 5:9: not found"), std::string::npos) << problems(r);
    EXPECT_NE(problems(r).find("page 1: unexpected tag 5:7 at ("), std::string::npos) << problems(r);
}

// A PDF with a page more than its manifest (page 1 doubled) or a page less
// cannot be the file its manifest describes.
TEST(Verify, APdfWithPagesOtherThanItsManifestIsUnreadable) {
    TempDir dir;
    const Sheet s = sheet_of("0-39");
    ASSERT_EQ(s.pages.size(), 2u);
    save(dir / "doubled.pdf", render_pdf(s));
    edit_pdf(dir / "doubled.pdf", [](QPDF& pdf) {
        QPDFPageDocumentHelper pages(pdf);
        pages.addPage(pages.getAllPages().at(0).getObjectHandle().shallowCopy(), false);
    });
    FileResult r = verify_file(dir / "doubled.pdf", options());
    EXPECT_FALSE(r.readable());
    EXPECT_EQ(r.read_error, (dir / "doubled.pdf").string() + ": has 3 pages, its manifest 2");
    save(dir / "short.pdf", render_pdf(s));
    edit_pdf(dir / "short.pdf", [](QPDF& pdf) {
        QPDFPageDocumentHelper pages(pdf);
        pages.removePage(pages.getAllPages().at(1));
    });
    r = verify_file(dir / "short.pdf", options());
    EXPECT_EQ(r.read_error, (dir / "short.pdf").string() + ": has 1 pages, its manifest 2");
}

// A MediaBox need not start at 0 0: the same A4 page moved to start at
// (100, 50) pt, its content moved with it, is the same page.
TEST(Verify, APdfPageIsMeasuredFromItsMediaBoxsOrigin) {
    TempDir dir;
    save(dir / "s.pdf", render_pdf(sheet_of("12,40")));
    edit_pdf(dir / "s.pdf", [](QPDF& pdf) {
        for (QPDFPageObjectHelper& page : QPDFPageDocumentHelper(pdf).getAllPages()) {
            const auto box = page.getAttribute("/MediaBox", false).getArrayAsRectangle();
            page.getObjectHandle().replaceKey("/MediaBox", QPDFObjectHandle::newArray(QPDFObjectHandle::Rectangle(
                                                               box.llx + 100, box.lly + 50, box.urx + 100, box.ury + 50)));
            page.addPageContents(pdf.newStream("1 0 0 1 100 50 cm\n"), true);
        }
    });
    const FileResult r = verify_file(dir / "s.pdf", options());
    EXPECT_TRUE(r.ok()) << problems(r);
    EXPECT_NEAR(r.manifest.paper_width_mm, 210, 1e-9);
}

// A manifest naming a preset profile must give that preset's MD5: an SVG
// embeds no profile, so this is its only profile check.
TEST(Verify, AManifestNamingAPresetWithAnotherMd5IsUnreadable) {
    TempDir dir;
    nlohmann::json j = nlohmann::json::parse(manifest_json(sheet_of("12"), 0, 1));
    const std::string real = j["profile"]["md5"];
    j["profile"]["md5"] = std::string(32, 'a');
    const auto svg = render_svg(sheet_of("12"), 0);
    save(dir / "md5.svg", with_manifest(std::string(svg.begin(), svg.end()), j.dump()));
    const FileResult r = verify_file(dir / "md5.svg", options());
    EXPECT_FALSE(r.readable());
    EXPECT_EQ(r.read_error, (dir / "md5.svg").string() + ": manifest field profile.md5 is " + std::string(32, 'a') +
                                " but profile srgb is " + real);
}
