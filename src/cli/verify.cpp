// chromatag-verify: proof that every tag in generator output files decodes,
// at its size and place, from the files alone, optionally through a
// simulated print and capture.
#include <CLI/CLI.hpp>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <map>
#include <nlohmann/json.hpp>
#include <thread>

#include "chromatag/io.hpp"
#include "chromatag/tool_support.hpp"
#include "chromatag/simulate.hpp"
#include "chromatag/verify.hpp"
#include "chromatag/version.hpp"
#include "cli/common.hpp"
#include "common/text.hpp"

using namespace chromatag;

namespace {

const char* kProgram = "chromatag-verify";

// Once a signal has come, report nothing more: the guard ends the program.
void stop_if_interrupted(const CancelGuard& guard) {
    while (guard.signal_number()) std::this_thread::sleep_for(std::chrono::milliseconds(100));
}
constexpr int kFailed = 1;  // a tag failed a check (cli::kInput: an input could not be read)

void print_file(const FileResult& r) {
    if (!r.readable()) {
        std::printf("UNREADABLE  %s\n            %s\n", r.path.c_str(), r.read_error.c_str());
        return;
    }
    std::size_t good = 0;
    double worst_centre = 0, worst_size = 0;
    for (const TagResult& t : r.tags) {
        good += t.ok();
        if (t.found) worst_centre = std::max(worst_centre, t.centre_error_mm), worst_size = std::max(worst_size, std::abs(t.size_error_mm));
    }
    std::printf("%-10s  %s (%s): %zu/%zu tags pass, worst centre error %.3f mm, worst size error %.3f mm, %.1f s\n",
                r.ok() ? "PASS" : "FAIL", r.path.c_str(), to_string(r.kind), good, r.tags.size(), worst_centre, worst_size,
                r.seconds);
    std::size_t shown = 0;
    for (const std::string& p : r.problems)
        if (shown++ < 20) std::printf("            %s\n", p.c_str());
    for (const TagResult& t : r.tags)
        for (const std::string& p : t.problems)
            if (shown++ < 20) std::printf("            %s\n", p.c_str());
    if (shown > 20) std::printf("            ... %zu more problems (see --json)\n", shown - 20);
    // Simulation: how many tags each capture kept decodable.
    std::map<std::string, std::pair<int, int>> sims;
    std::vector<std::string> order;
    for (const TagResult& t : r.tags)
        for (const SimulationResult& s : t.simulations) {
            const std::string key = s.preset + " / " + s.capture;
            if (!sims.count(key)) order.push_back(key);
            auto& [ok, all] = sims[key];
            ok += s.decoded, ++all;
        }
    for (const std::string& k : order) std::printf("            simulated %-50s %d/%d decoded\n", k.c_str(), sims[k].first, sims[k].second);
}

void print_set(const std::filesystem::path& path, const SetResult& s, bool files_ok) {
    std::printf("%-10s  %s (set %s): %zu page%s, %zu tags, in %s%s\n", s.ok() && files_ok ? "SET PASS" : "SET FAIL", path.c_str(),
                s.id.c_str(), s.pages, s.pages == 1 ? "" : "s", s.tags, text::joined(s.formats, ", ").c_str(),
                s.ok() ? (files_ok ? ", every page there once" : ", every page there once, but a file failed") : "");
    for (std::size_t i = 0; i < s.problems.size(); ++i)
        if (i < 20) std::printf("            %s\n", s.problems[i].c_str());
    if (s.problems.size() > 20) std::printf("            ... %zu more problems (see --json)\n", s.problems.size() - 20);
}

void print_board(const BoardResult& b) {
    if (!b.readable()) {
        std::printf("UNREADABLE  %s\n            %s\n", b.path.c_str(), b.read_error.c_str());
        return;
    }
    std::vector<std::string> names;
    for (const auto& f : b.files) names.push_back(f.filename().string());
    std::printf("%-10s  %s (board description): %zu tags%s%s, worst corner %.3f mm from the file's\n",
                b.ok() ? "BOARD PASS" : "BOARD FAIL", b.path.c_str(), b.tags, names.empty() ? "" : " match ",
                text::joined(names, ", ").c_str(), b.worst_corner_error_mm);
    for (std::size_t i = 0; i < b.problems.size() && i < 20; ++i) std::printf("            %s\n", b.problems[i].c_str());
    if (b.problems.size() > 20) std::printf("            ... %zu more problems (see --json)\n", b.problems.size() - 20);
}

// What the command line asks for.
struct Request {
    std::string set;  // the run's manifest
    std::vector<std::string> files;
    std::vector<std::string> boards;  // board descriptions: --board, and those among the files
    std::string simulate;  // preset names, comma separated
    VerifyOptions options;
    bool json = false, list_presets = false;
};

void describe(CLI::App& app) {
    app.footer("Examples:\n"
               "  chromatag-verify chromatag-out/sheet.pdf chromatag-out/sheet.svg chromatag-out/sheet.png\n"
               "  chromatag-verify --simulate default --json out/*.pdf > report.json\n"
               "  chromatag-verify --annotate checked/ --dpi 200 sheet.pdf\n"
               "  chromatag-gen --ids all --out out --manifest run.json && chromatag-verify --set run.json out/*\n"
               "  chromatag-gen --board 4x6 && chromatag-verify chromatag-out/board.*   the board and its description\n"
               "\nChecks: every tag found exactly once with its id pair (b* turned from a*), nothing else,\n"
               "no misread cell, edge within 0.1 mm (or a pixel) of its size, centre within 0.2 mm of its\n"
               "place, every cell the colour its code gives it, each tag's colours within the tolerance\n"
               "of the manifest's palette, every page the size its manifest says, the embedded profile\n"
               "the manifest's. With --set: every page of the run in every format it wrote, once.\n"
               "With a board description: the board files' grid, tags and every corner (within the centre\n"
               "tolerance) as it says.\n"
               "Exit codes: 0 every check holds; 1 a tag failed a check; 2 bad usage;\n"
               "3 an input could not be read (a file: the others are still verified and reported;\n"
               "or an unknown preset or a DPI out of range); 4 an annotated page could not be written.");
}

void add_options(CLI::App& app, Request& r) {
    VerifyOptions& o = r.options;
    app.add_option("files", r.files, "PDF, SVG and PNG files written by chromatag-gen");
    app.add_option("--board", r.boards,
                   "A board description (chromatag-gen --board writes NAME.json and NAME.yml): fail unless the board "
                   "files among the inputs match it; descriptions given as files are checked alike")
        ->allow_extra_args(false)
        ->multi_option_policy(CLI::MultiOptionPolicy::TakeAll);  // one value each time: the files stay positional
    app.add_option("--set", r.set, "The run's manifest (chromatag-gen --manifest): fail unless the files are the whole run, each page once");
    app.add_option("--dpi", o.dpi, "Resolution to render at (" + check_dpi_range() + ")")->capture_default_str();
    app.add_option("--simulate", r.simulate, "Simulation presets, comma separated (see --presets)")
        ->check(CLI::Validator([](std::string& s) { return s.empty() ? std::string("no preset named (see --presets)") : std::string(); },
                               "PRESETS"));
    app.add_flag("--presets", r.list_presets, "List the simulation presets and exit");
    app.add_option("--seed", o.seed, "Seed of every random draw in the simulation (0 or more)")
        ->check(CLI::Validator([](std::string& s) { return s.find('-') == std::string::npos ? std::string() : std::string("a seed is 0 or more"); },
                               "SEED"))
        ->capture_default_str();
    app.add_option("--annotate", o.annotate, "Write each rendered page with its detections drawn into this folder")
        ->check(cli::non_empty_path());
    app.add_option("--max-hamming", o.max_hamming, "Bits a file may need corrected")->check(CLI::Range(0, 3))->capture_default_str();
    app.add_option("--threads", o.threads, "Threads (0: one a core)")->check(CLI::Range(0, 64))->capture_default_str();
    app.add_flag("--json", r.json, "JSON report on stdout");
    app.set_version_flag("--version", std::string(kProgram) + " " + kVersion);
}

void print_presets() {
    for (const SimPreset& p : simulation_presets()) {
        std::printf("%-12s %s\n", p.name.c_str(), p.description.c_str());
        for (const Capture& c : p.captures) std::printf("             - %s\n", c.name.c_str());
    }
}

// One value, split here: a list option would swallow the file names.
std::vector<std::string> split_commas(const std::string& text) {
    std::vector<std::string> parts;
    for (std::size_t start = 0; !text.empty() && start <= text.size();) {
        const std::size_t comma = std::min(text.find(',', start), text.size());
        parts.push_back(text.substr(start, comma - start));
        start = comma + 1;
    }
    return parts;
}

// Fills in the presets; -1 to go on, else the code to exit with.
int check_request(Request& r) {
    // Board descriptions among the files are checked against the others, not opened as outputs.
    std::vector<std::string> outputs;
    for (const std::string& f : r.files) (is_board_description(f) ? r.boards : outputs).push_back(f);
    r.files = outputs;
    if (r.files.empty() && !r.boards.empty()) {
        cli::error(kProgram, "no board file to check " + r.boards.front() + " against (give the PDF, SVG or PNG files of its board)");
        return cli::kUsage;
    }
    if (r.files.empty()) {
        cli::error(kProgram, "no file to verify (give PDF, SVG or PNG files written by chromatag-gen)");
        return cli::kUsage;
    }
    const std::vector<std::string> simulate = split_commas(r.simulate);
    // An input the run cannot use, like a file it cannot read: the
    // documented "could not be read" code, so a CI step treats both alike.
    try {
        for (const std::string& p : simulate) simulation_preset(p);
    } catch (const std::invalid_argument& e) {
        cli::error(kProgram, std::string("--simulate: ") + e.what());
        return cli::kInput;
    }
    r.options.simulate = simulate;
    if (!check_dpi_in_range(r.options.dpi)) {
        cli::error(kProgram, "--dpi " + std::to_string(r.options.dpi) + " out of range (" + check_dpi_range() + ")");
        return cli::kInput;
    }
    return -1;
}

// Verifies the files and reports each as it is done, in the order given.
int run(const Request& r) {
    const CancelGuard guard(CancelGuard::Policy::end_now);
    const std::vector<std::filesystem::path> paths(r.files.begin(), r.files.end());
    const auto report = [&](std::size_t i, const FileResult& result) {
        stop_if_interrupted(guard);
        if (!r.json && isatty(STDERR_FILENO) && paths.size() > 1)
            std::fprintf(stderr, "[%zu/%zu] %s\033[K\r", i + 1, paths.size(), paths[i].c_str());
        if (!r.json) print_file(result);
        if (!result.readable()) cli::error(kProgram, result.read_error);
    };
    Manifest run;
    if (!r.set.empty()) {
        try {
            run = read_run_manifest(r.set);
        } catch (const ReadError& e) {
            const bool not_a_run = e.reason() == ReadError::Reason::not_a_run;
            cli::error(kProgram, std::string("--set: ") + e.what() + (not_a_run ? " (chromatag-gen --manifest writes a run's)" : ""));
            return cli::kInput;
        }
    }
    std::vector<FileResult> results;
    try {
        results = verify_files(paths, r.options, report);
    } catch (const OutputError& e) {
        // The run could not write what it was asked to: no verdict on the tags.
        stop_if_interrupted(guard);
        cli::error(kProgram, std::string("--annotate: ") + e.what());
        return cli::kOutput;
    }
    stop_if_interrupted(guard);
    bool unreadable = false, failed = false;
    nlohmann::ordered_json files = nlohmann::ordered_json::array();
    for (const FileResult& result : results) {
        unreadable |= !result.readable();
        failed |= result.readable() && !result.ok();
        if (r.json) files.push_back(nlohmann::ordered_json::parse(to_json(result)));
    }
    nlohmann::ordered_json json = files;
    nlohmann::ordered_json boards = nlohmann::ordered_json::array();
    for (const std::string& path : r.boards) {
        const BoardResult b = check_board_description(path, results, r.options.centre_tolerance_mm);
        if (!b.readable()) cli::error(kProgram, b.read_error);
        unreadable |= !b.readable();
        failed |= b.readable() && !b.ok();
        if (r.json) boards.push_back(nlohmann::ordered_json::parse(to_json(b)));
        else print_board(b);
    }
    if (r.json && !r.boards.empty()) json = {{"boards", boards}, {"files", files}};
    if (!r.set.empty()) {
        const SetResult set = check_set(run, results);
        failed |= !set.ok();
        if (r.json) {
            json = {{"set", nlohmann::ordered_json::parse(to_json(set, r.set))}, {"files", files}};
            if (!r.boards.empty()) json["boards"] = boards;
        }
        else print_set(r.set, set, !unreadable && !failed);
    }
    if (r.json) std::cout << cli::json_text(json) << "\n";
    return unreadable ? cli::kInput : failed ? kFailed : cli::kOk;
}

}  // namespace

int main(int argc, char** argv) {
    CLI::App app{"Verify chromatag-gen output files: render each as a viewer or print RIP would, detect,\n"
                 "and check every tag against the manifest the file carries.",
                 kProgram};
    Request request;
    describe(app);
    add_options(app, request);
    if (const int code = cli::parse(app, argc, argv, kProgram); code >= 0) return code;
    if (request.list_presets) {
        print_presets();
        return cli::kOk;
    }
    if (const int code = check_request(request); code >= 0) return code;
    return cli::guarded(kProgram, [&] { return run(request); });
}
