// chromatag-gen: ChromaTag sheets as PDF, SVG and PNG.
#include <CLI/CLI.hpp>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <iostream>
#include <nlohmann/json.hpp>

#include "chromatag/io.hpp"
#include "chromatag/manifest.hpp"
#include "chromatag/palette.hpp"
#include "chromatag/render.hpp"
#include "chromatag/sheet.hpp"
#include "chromatag/units.hpp"
#include "chromatag/version.hpp"
#include "cli/common.hpp"

using namespace chromatag;

namespace {

const char* kProgram = "chromatag-gen";
constexpr double kMinContrast = 10;  // Lab units on each axis

// "300%" or "300" to 300; throws std::invalid_argument naming the text.
double parse_percent(const std::string& text) {
    std::string t = text;
    if (!t.empty() && t.back() == '%') t.pop_back();
    std::size_t used = 0;
    double v = 0;
    try {
        v = std::stod(t, &used);
    } catch (const std::exception&) {
        used = 0;
    }
    if (used == 0 || used != t.size() || !(v > 0) || v > 400)
        throw std::invalid_argument("bad ink limit '" + text + "' (a percentage above 0 and at most 400, e.g. 300%)");
    return v;
}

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

}  // namespace

int main(int argc, char** argv) {
    CLI::App app{"Generate printable ChromaTag sheets: two AprilTag codes per tag, code A on the\n"
                 "CIELab a* axis and code B, turned 180 degrees, on b*. Writes PDF, SVG and PNG.",
                 kProgram};
    app.footer("Examples:\n"
               "  chromatag-gen                                  IDs 12 and 40, 3 cm, A4, into chromatag-out/\n"
               "  chromatag-gen --ids 12,40 --size 3cm           the same, said out loud\n"
               "  chromatag-gen --ids 5:9,100-120 --size 1in     code 5 on a*, 9 on b*; then 100..120\n"
               "  chromatag-gen --ids all --family tag16h5 --out family16h5 --format pdf\n"
               "  chromatag-gen --profile swop --ink-limit 280%   colours a SWOP press can print, CMYK PDF\n"
               "  chromatag-gen --ids all --per-tag --format png  one PNG per tag of tag36h11\n"
               "  chromatag-gen --palette --profile swop         the four colours, their contrasts and a chart\n"
               "  chromatag-gen --mode april --ids 12,40         the same as black-and-white AprilTags, to compare\n"
               "\nThe size is the edge where the black and white borders meet (the size pose\n"
               "estimation wants); the quiet zone is drawn outside it.");
    std::string ids = "12,40", family_name = "tag36h11", size_text = "3cm", paper_name = "A4", margin_text = "10mm";
    std::string out_dir = "chromatag-out", basename = "sheet", profile_name = "srgb", ink_text = "300%";
    std::string orientation = "portrait", manifest_path;
    int threads = 0;
    bool per_tag = false;
    std::string mode_text = to_string(TagMode::chroma);
    std::vector<std::string> formats = {"pdf", "svg", "png"};
    double dpi = 600;
    bool force = false, json = false, palette_only = false, quiet = false;
    app.add_option("--ids", ids, "Tags: N (code N on both axes), A:B, N-M, all; comma separated")
        ->capture_default_str();
    app.add_option("--family", family_name, "AprilTag family (libapriltag's names)")->capture_default_str();
    app.add_option("--size", size_text, "Tag size with unit: mm, cm, in, pt")->capture_default_str();
    app.add_option("--paper", paper_name, "A3, A4, A5, Letter, Legal or WxH (e.g. 100x150mm)")->capture_default_str();
    app.add_option("--margin", margin_text, "Page margin with unit")->capture_default_str();
    app.add_option("--orientation", orientation, "portrait or landscape")
        ->check(CLI::IsMember({"portrait", "landscape"}))
        ->capture_default_str();
    app.add_option("--profile", profile_name, "Output device: a preset in profiles/ (srgb, swop, ...) or an ICC file")
        ->capture_default_str();
    app.add_option("--ink-limit", ink_text, "CMYK: largest total ink coverage, e.g. 300%")->capture_default_str();
    app.add_option("--mode", mode_text, "chroma: ChromaTags; april: black-and-white AprilTags of the same ids and size")
        ->check(CLI::IsMember(tag_mode_names()))
        ->capture_default_str();
    app.add_flag("--per-tag", per_tag, "One file per tag, named by family and ids, instead of sheets");
    app.add_option("--manifest", manifest_path, "Also write the manifest (what the files carry) to this JSON file");
    app.add_option("--threads", threads, "Rendering threads (0: one a core)")->check(CLI::Range(0, 64))->capture_default_str();
    app.add_option("-o,--out", out_dir, "Output folder (created if missing)")->capture_default_str();
    app.add_option("--name", basename, "Base name of the output files")->capture_default_str();
    app.add_option("--format", formats, "Formats to write")
        ->delimiter(',')
        ->check(CLI::IsMember({"pdf", "svg", "png"}))
        ->capture_default_str();
    app.add_option("--dpi", dpi, "PNG resolution")->check(CLI::Range(36.0, 2400.0))->capture_default_str();
    app.add_flag("-f,--force", force, "Replace existing output files");
    app.add_flag("--palette", palette_only,
                 "Report the palette (Lab targets, device values, contrasts, gamut distance) and write its chart, "
                 "NAME-palette.png, instead of sheets");
    app.add_flag("--json", json, "Machine-readable report on stdout");
    app.add_flag("-q,--quiet", quiet, "No progress on stderr");
    app.set_version_flag("--version", std::string(kProgram) + " " + kVersion);

    if (const int code = cli::parse(app, argc, argv, kProgram); code >= 0) return code;

    // A signal stops the writing at its next file; a second ends the run at once.
    const CancelGuard guard(CancelGuard::Policy::unwind);
    try {
        const ChromaFamily& family = ChromaFamily::get(family_name);
        const Profile profile = Profile::load(profile_name);
        GamutOptions gamut;
        gamut.ink_limit = parse_percent(ink_text) / 100;
        const TagMode mode = *parse_tag_mode(mode_text);  // --mode admits only the modes' words
        const Palette palette = mode == TagMode::april ? black_and_white_palette(profile) : choose_palette(profile, gamut);
        if (mode == TagMode::chroma && palette.contrast().min() < kMinContrast) {
            char msg[256];
            std::snprintf(msg, sizeof msg,
                          "profile %s cannot print ChromaTags: its best palette reaches a* %.1f, b* %.1f "
                          "(at least %.0f on both axes is needed)",
                          profile.name().c_str(), palette.contrast().a, palette.contrast().b, kMinContrast);
            throw std::invalid_argument(msg);
        }
        if (palette_only) {
            if (basename.empty() || basename.find('/') != std::string::npos || basename[0] == '.')
                throw std::invalid_argument("bad output name '" + basename + "' (a plain file name, without folders)");
            ensure_directory(out_dir);
            AtomicFileSet files(force);
            files.add(std::filesystem::path(out_dir) / (basename + "-palette.png"), render_palette_chart(palette, sample_gamut(profile, gamut)));
            const auto written = files.commit();
            if (json) {
                auto j = palette_json(palette);
                j["chart"] = written.front().string();
                std::cout << cli::json_text(j) << "\n";
            } else {
                print_palette(palette);
                if (!quiet) std::printf("chart: %s\n", written.front().c_str());
            }
            return cli::kOk;
        }
        const std::vector<TagSpec> specs = parse_tag_specs(ids, family);
        if (mode == TagMode::april)
            for (const TagSpec& s : specs)
                if (s.a != s.b)
                    throw std::invalid_argument("AprilTags carry one code: '" + to_string(s) + "' needs --mode chroma");
        SheetOptions so;
        so.paper = paper_by_name(paper_name);
        so.landscape = orientation == "landscape";
        so.per_tag = per_tag;
        so.mode = mode;
        so.tag_size_mm = parse_length_mm(size_text);
        so.margin_mm = parse_length_mm(margin_text, /*allow_zero=*/true);
        const Sheet sheet = layout_sheet(family, specs, palette, so);

        OutputOptions oo;
        oo.dir = out_dir;
        oo.basename = basename;
        if (!std::isfinite(dpi)) throw std::invalid_argument("--dpi must be a number from 36 to 2400");
        oo.dpi = dpi;
        oo.force = force;
        oo.manifest = manifest_path;
        oo.threads = threads;
        oo.formats.clear();
        for (const std::string& f : formats)
            oo.formats.push_back(f == "pdf" ? Format::pdf : f == "svg" ? Format::svg : Format::png);
        WriteHooks hooks;
        hooks.warn = [](const std::string& m) { cli::warning(kProgram, m); };
        const bool show_progress = !quiet && isatty(STDERR_FILENO);
        if (show_progress)
            hooks.progress = [](std::size_t done, std::size_t total, const std::filesystem::path& p) {
                std::fprintf(stderr, "\r[%zu/%zu] %s\033[K", done, total, p.filename().c_str());
                if (done == total) std::fputc('\n', stderr);
            };
        const std::vector<std::filesystem::path> written = write_sheet(sheet, oo, hooks);

        if (json) {
            nlohmann::ordered_json r;
            r["family"] = family.name();
            r["tags"] = specs.size();
            r["pages"] = sheet.pages.size();
            r["tag_size_mm"] = so.tag_size_mm;
            r["palette"] = palette_json(palette);
            for (const auto& p : written) r["files"].push_back(p.string());
            std::cout << cli::json_text(r) << "\n";
        } else if (!quiet) {
            std::printf("%zu %s tag%s on %zu page%s, %.4g mm:\n", specs.size(), family.name().c_str(),
                        specs.size() == 1 ? "" : "s", sheet.pages.size(), sheet.pages.size() == 1 ? "" : "s",
                        so.tag_size_mm);
            for (const auto& p : written) std::printf("  %s\n", p.c_str());
        }
        return cli::kOk;
    } catch (const OutputError& e) {
        cli::error(kProgram, e.what());
        return guard.signal_number() ? guard.exit_status() : cli::kOutput;
    } catch (const std::filesystem::filesystem_error& e) {
        cli::error(kProgram, e.what());
        return cli::kOutput;
    } catch (const std::invalid_argument& e) {
        cli::error(kProgram, e.what());
        return cli::kUsage;
    } catch (const std::exception& e) {
        cli::error(kProgram, e.what());
        return cli::kInternal;
    }
}
