// chromatag-gen: ChromaTag sheets as PDF, SVG and PNG.
#include <CLI/CLI.hpp>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <iostream>
#include <nlohmann/json.hpp>

#include "chromatag/board.hpp"
#include "chromatag/io.hpp"
#include "chromatag/tool_support.hpp"
#include "chromatag/manifest.hpp"
#include "chromatag/palette.hpp"
#include "chromatag/render.hpp"
#include "chromatag/sheet.hpp"
#include "chromatag/tag.hpp"
#include "chromatag/units.hpp"
#include "chromatag/version.hpp"
#include "cli/common.hpp"

using namespace chromatag;

namespace {

const char* kProgram = "chromatag-gen";

// How far the camera's clipping to sRGB moves each printed colour (Lab
// units): 0 when the camera records the print as it is.
double gamut_distance(const Palette& p, const Swatch& s) {
    const Lab printed = CameraView(p.profile).device_lab(s.device).front();
    return std::hypot(printed.L - s.lab.L, printed.a - s.lab.a, printed.b - s.lab.b);
}

nlohmann::ordered_json palette_json(const Palette& p) {
    nlohmann::ordered_json out;
    out["profile"] = {{"name", p.profile.name()}, {"source", p.profile.source()}, {"md5", p.profile.md5()}};
    for (int bits = 0; bits < 4; ++bits) {
        const Swatch& s = p.swatches[static_cast<std::size_t>(bits)];
        out["swatches"].push_back({{"a_bit", bits & 1}, {"b_bit", bits >> 1},
                                   {"lab", {s.lab.L, s.lab.a, s.lab.b}}, {"device", s.device},
                                   {"srgb", s.srgb}, {"gamut_distance", gamut_distance(p, s)}});
    }
    out["contrast_a"] = p.contrast().a;
    out["contrast_b"] = p.contrast().b;
    return out;
}

void print_palette(const Palette& p) {
    std::printf("palette for %s (%s)\n", p.profile.name().c_str(), p.profile.description().c_str());
    std::printf("Lab targets as a white-balanced sRGB camera sees the print (D65)\n");
    std::printf("  a b      L*      a*      b*   gamut  device values (0-1)\n");
    for (int bits = 0; bits < 4; ++bits) {
        const Swatch& s = p.swatches[static_cast<std::size_t>(bits)];
        std::printf("  %d %d  %6.1f  %6.1f  %6.1f  %5.1f  ", bits & 1, bits >> 1, s.lab.L, s.lab.a, s.lab.b,
                    gamut_distance(p, s));
        for (double v : s.device) std::printf(" %.4f", v);
        std::printf("\n");
    }
    const Contrast c = p.contrast();
    std::printf("predicted contrast: a* %.1f, b* %.1f (the smaller, %.1f, is what the palette maximises)\n", c.a, c.b,
                c.min());
    std::printf("gamut: how far the camera's sRGB clipping moves the printed colour, in Lab units\n");
}

// What the command line asks for.
struct Args {
    std::string ids = "12,40", family_name = "tag36h11", size_text = "3cm", paper_name = "A4", margin_text = "10mm";
    std::string out_dir = "chromatag-out", basename = "sheet", profile_name = "srgb", ink_text = "300%";
    std::string orientation = "portrait", manifest_path, mode_text = to_string(TagMode::chroma);
    std::string board;  // "4x6"
    double spacing = 0.3;
    long long first_id = 0;
    bool use_first_id = false;  // a board's tags from first_id on (no --ids given)
    std::vector<std::string> formats = {"pdf", "svg", "png"};
    double dpi = 600;
    int threads = 0;
    bool per_tag = false, force = false, json = false, palette_only = false, quiet = false, allow_copies = false;
};

void add_options(CLI::App& app, Args& a) {
    app.footer("Examples:\n"
               "  chromatag-gen                                  IDs 12 and 40, 3 cm, A4, into chromatag-out/\n"
               "  chromatag-gen --ids 12,40 --size 3cm           the same, said out loud\n"
               "  chromatag-gen --ids 5:9,100-120 --size 1in     code 5 on a*, 9 on b*; then 100..120\n"
               "  chromatag-gen --ids all --family tag16h5 --out family16h5 --format pdf\n"
               "  chromatag-gen --profile swop --ink-limit 280%   colours a SWOP press can print, CMYK PDF\n"
               "  chromatag-gen --ids all --per-tag --format png  one PNG per tag of tag36h11\n"
               "  chromatag-gen --palette --profile swop         the four colours, their contrasts and a chart\n"
               "  chromatag-gen --mode april --ids 12,40         the same as black-and-white AprilTags, to compare\n"
               "  chromatag-gen --board 4x6 --size 3cm --spacing 0.3 --first-id 0\n"
               "                                                 a calibration board, ids 0-23, with board.json and\n"
               "                                                 board.yml (its corners in metres) beside it\n"
               "\nThe size is the edge where the black and white borders meet (the size pose\n"
               "estimation wants); the quiet zone is drawn outside it.");
    app.add_option("--ids", a.ids, "Tags: N (code N on both axes), A:B, N-M, all; comma separated")
        ->capture_default_str();
    app.add_flag("--allow-copies", a.allow_copies, "Print a tag listed more than once (12,12; all,all) as often as listed");
    app.add_option("--family", a.family_name, "AprilTag family (libapriltag's names)")->capture_default_str();
    app.add_option("--size", a.size_text, "Tag size with unit: mm, cm, in, pt")->capture_default_str();
    app.add_option("--paper", a.paper_name, "A3, A4, A5, Letter, Legal or WxH (e.g. 100x150mm)")->capture_default_str();
    app.add_option("--margin", a.margin_text, "Page margin with unit")->capture_default_str();
    app.add_option("--orientation", a.orientation, "portrait or landscape")
        ->check(CLI::IsMember({"portrait", "landscape"}))
        ->capture_default_str();
    app.add_option("--profile", a.profile_name, "Output device: a preset in profiles/ (srgb, swop, ...) or an ICC file")
        ->capture_default_str();
    app.add_option("--ink-limit", a.ink_text, "CMYK: largest total ink coverage, e.g. 300%")->capture_default_str();
    app.add_option("--mode", a.mode_text, "chroma: ChromaTags; april: black-and-white AprilTags of the same ids and size")
        ->check(CLI::IsMember(tag_mode_names()))
        ->capture_default_str();
    app.add_option("--board", a.board,
                   "A board instead of a sheet: COLSxROWS tags (e.g. 4x6) on one page, with its description "
                   "(NAME.json, NAME.yml: every tag's ids and corners in metres); NAME defaults to board");
    app.add_option("--spacing", a.spacing, "Board: paper between neighbouring tags, as a fraction of the tag size")
        ->capture_default_str();
    app.add_option("--first-id", a.first_id, "Board: the first tag's code (on both axes); the others follow, row by row")
        ->capture_default_str();
    app.add_flag("--per-tag", a.per_tag, "One file per tag, named by family and ids, instead of sheets");
    app.add_option("--manifest", a.manifest_path, "Also write the manifest (what the files carry) to this JSON file")
        ->check(cli::non_empty_path());
    app.add_option("--threads", a.threads, "Rendering threads (0: one a core)")->check(CLI::Range(0, 64))->capture_default_str();
    app.add_option("-o,--out", a.out_dir, "Output folder (created if missing)")->capture_default_str();
    app.add_option("--name", a.basename, "Base name of the output files")->capture_default_str();
    app.add_option("--format", a.formats, "Formats to write")
        ->delimiter(',')
        ->check(CLI::IsMember({"pdf", "svg", "png"}))
        ->capture_default_str();
    app.add_option("--dpi", a.dpi, "PNG resolution")->check(CLI::Range(36.0, 2400.0))->capture_default_str();
    app.add_flag("-f,--force", a.force, "Replace existing output files");
    app.add_flag("--palette", a.palette_only,
                 "Report the palette (Lab targets, device values, contrasts, gamut distance) and write its chart, "
                 "NAME-palette.png, instead of sheets");
    app.add_flag("--json", a.json, "Machine-readable report on stdout");
    app.add_flag("-q,--quiet", a.quiet, "No progress on stderr");
    app.set_version_flag("--version", std::string(kProgram) + " " + kVersion);
}

// The sheet the arguments describe, in the library's terms.
SheetRequest request_of(const Args& a) {
    SheetRequest r;
    r.ids = a.ids;
    r.family = a.family_name;
    r.size = a.size_text;
    r.paper = a.paper_name;
    r.margin = a.margin_text;
    r.profile = a.profile_name;
    r.gamut.ink_limit = parse_ink_limit(a.ink_text);
    r.mode = *parse_tag_mode(a.mode_text);  // --mode admits only the modes' words
    r.landscape = a.orientation == "landscape";
    r.per_tag = a.per_tag;
    r.copies = a.allow_copies ? Copies::allow : Copies::refuse;
    r.board = a.board;
    r.spacing = a.spacing;
    if (a.use_first_id) r.first_id = a.first_id;
    return r;
}

// --palette: the chart written, the palette reported.
void report_palette(const Args& a, const SheetRequest& r) {
    const SheetColours c = request_colours(r);
    check_output_name(a.basename);
    check_output_folder(a.out_dir);
    ensure_directory(a.out_dir);
    AtomicFileSet files(a.force);
    files.protect(a.profile_name);
    files.add(std::filesystem::path(a.out_dir) / (a.basename + "-palette.png"),
              render_palette_chart(c.palette, sample_gamut(c.profile, r.gamut)));
    const auto written = files.commit();
    if (a.json) {
        auto j = palette_json(c.palette);
        j["chart"] = written.front().string();
        std::cout << cli::json_text(j) << "\n";
    } else {
        print_palette(c.palette);
        if (!a.quiet) std::printf("chart: %s\n", written.front().c_str());
    }
}

OutputOptions output_options(const Args& a) {
    OutputOptions oo;
    oo.dir = a.out_dir;
    oo.basename = a.basename;
    if (!std::isfinite(a.dpi)) throw std::invalid_argument("--dpi must be a number from 36 to 2400");
    oo.dpi = a.dpi;
    oo.force = a.force;
    oo.manifest = a.manifest_path;
    oo.threads = a.threads;
    oo.inputs = {a.profile_name};  // the ICC file, when --profile names one
    oo.formats.clear();
    for (const std::string& f : a.formats)
        oo.formats.push_back(f == "pdf" ? Format::pdf : f == "svg" ? Format::svg : Format::png);
    return oo;
}

// Warnings always; a progress line only on a terminal.
WriteHooks write_hooks(bool quiet) {
    WriteHooks hooks;
    hooks.warn = [](const std::string& m) { cli::warning(kProgram, m); };
    if (!quiet && isatty(STDERR_FILENO))
        hooks.progress = [](std::size_t done, std::size_t total, const std::filesystem::path& p) {
            std::fprintf(stderr, "\r[%zu/%zu] %s\033[K", done, total, p.filename().c_str());
            if (done == total) std::fputc('\n', stderr);
        };
    return hooks;
}

void report_sheet(const Args& a, const Sheet& sheet, std::size_t tags,
                  const std::vector<std::filesystem::path>& written) {
    if (a.json) {
        nlohmann::ordered_json r;
        r["family"] = sheet.family;
        r["tags"] = tags;
        r["pages"] = sheet.pages.size();
        r["tag_size_mm"] = sheet.tag_size_mm;
        r["palette"] = palette_json(sheet.palette);
        if (sheet.board)
            r["board"] = {{"cols", sheet.board->cols}, {"rows", sheet.board->rows}, {"spacing", sheet.board->spacing},
                          {"size_m", {board_of(sheet).size_m().width, board_of(sheet).size_m().height}}};
        for (const auto& p : written) r["files"].push_back(p.string());
        std::cout << cli::json_text(r) << "\n";
    } else if (!a.quiet && sheet.board) {
        const cv::Size2d size = board_of(sheet).size_m();
        std::printf("a %dx%d board of %zu %s tags, %.4g mm, spacing %g (%.4g x %.4g mm corner to corner):\n",
                    sheet.board->cols, sheet.board->rows, tags, sheet.family.c_str(), sheet.tag_size_mm,
                    sheet.board->spacing, size.width * 1000, size.height * 1000);
        for (const auto& p : written) std::printf("  %s\n", p.c_str());
    } else if (!a.quiet) {
        std::printf("%zu %s tag%s on %zu page%s, %.4g mm:\n", tags, sheet.family.c_str(), tags == 1 ? "" : "s",
                    sheet.pages.size(), sheet.pages.size() == 1 ? "" : "s", sheet.tag_size_mm);
        for (const auto& p : written) std::printf("  %s\n", p.c_str());
    }
}

// A board's options checked against each other, and its ids: --ids as
// given, else --first-id and the codes after it, row by row.
void resolve_board(const CLI::App& app, Args& a) {
    const bool board = !a.board.empty();
    for (const char* option : {"--spacing", "--first-id"})
        if (!board && app.count(option)) throw std::invalid_argument(std::string(option) + " is for boards: add --board COLSxROWS");
    if (!board) return;
    if (a.palette_only) throw std::invalid_argument("--palette reports colours, not a board: leave out --board");
    if (!app.count("--name")) a.basename = "board";
    if (app.count("--ids")) {
        if (app.count("--first-id")) throw std::invalid_argument("give a board's tags by --ids or by --first-id, not both");
        return;
    }
    parse_board_grid(a.board);  // a bad grid is named before the colours are chosen
    a.use_first_id = true;
}

void run(const Args& a) {
    ChromaFamily::get(a.family_name);  // an unknown family is the first error named, --palette too
    const SheetRequest request = request_of(a);
    if (a.palette_only) {
        report_palette(a, request);
        return;
    }
    const Sheet sheet = make_sheet(request);
    const std::vector<std::filesystem::path> written = write_sheet(sheet, output_options(a), write_hooks(a.quiet));
    std::size_t tags = 0;
    for (const Page& p : sheet.pages) tags += p.tags.size();
    report_sheet(a, sheet, tags, written);
}

// The flag that would fix what the library reports, where one would.
std::string hint(const LayoutError& e, const Args& a) {
    switch (e.reason()) {
    case LayoutError::Reason::does_not_fit:
        return a.board.empty() ? " (try a larger paper, a smaller tag or --per-tag)"
                               : " (try a larger --paper, a smaller --size or --spacing, or fewer tags)";
    case LayoutError::Reason::cells_too_small: return " (raise --size or --dpi)";
    case LayoutError::Reason::page_too_large: return ": lower --dpi";
    case LayoutError::Reason::two_codes_in_april: return " (use --mode chroma)";
    case LayoutError::Reason::other: break;
    }
    return "";
}

std::string hint(const SpecError& e) {
    return e.reason() == SpecError::Reason::duplicate ? "; pass --allow-copies to print it more than once" : "";
}

std::string hint(const OutputError& e) {
    return e.reason() == OutputError::Reason::exists ? " (use --force to replace it)" : "";
}

}  // namespace

int main(int argc, char** argv) {
    CLI::App app{"Generate printable ChromaTag sheets: two AprilTag codes per tag, code A on the\n"
                 "CIELab a* axis and code B, turned 180 degrees, on b*. Writes PDF, SVG and PNG.",
                 kProgram};
    Args args;
    add_options(app, args);
    if (const int code = cli::parse(app, argc, argv, kProgram); code >= 0) return code;

    // A signal stops the writing at its next file; a second ends the run at once.
    const CancelGuard guard(CancelGuard::Policy::unwind);
    try {
        ChromaFamily::get(args.family_name);  // an unknown family is the first error named
        resolve_board(app, args);
        run(args);
        return cli::kOk;
    } catch (const OutputError& e) {
        cli::error(kProgram, e.what() + hint(e));
        return guard.signal_number() ? guard.exit_status() : cli::kOutput;
    } catch (const std::filesystem::filesystem_error& e) {
        cli::error(kProgram, e.what());
        return cli::kOutput;
    } catch (const LayoutError& e) {
        cli::error(kProgram, e.what() + hint(e, args));
        return cli::kUsage;
    } catch (const SpecError& e) {
        cli::error(kProgram, e.what() + hint(e));
        return cli::kUsage;
    } catch (const std::invalid_argument& e) {
        cli::error(kProgram, e.what());
        return cli::kUsage;
    } catch (const std::exception& e) {
        cli::error(kProgram, e.what());
        return cli::kInternal;
    }
}
