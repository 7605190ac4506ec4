#pragma once
// What the command-line programs share: exit codes and error reporting.
#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include <string>

namespace chromatag::cli {

// Documented in docs/cli.md.
enum Exit : int {
    kOk = 0,
    kUsage = 2,       // bad option or argument
    kInput = 3,       // an input could not be read
    kOutput = 4,      // an output could not be written
    kInternal = 70,
};

// A path option's check: an empty path is refused (it would name no file,
// and what was asked for would silently not be written).
CLI::Validator non_empty_path();

// Parses the command line. Every number is taken as decimal text only. Returns -1 to go on, else the code to exit with
// (help and version printed: 0; a bad command line reported: kUsage).
int parse(CLI::App& app, int argc, char** argv, const std::string& program);

// "chromatag-gen: error: <message>" on stderr.
void error(const std::string& program, const std::string& message);
void warning(const std::string& program, const std::string& message);

// Runs a program's body; an exception nothing else caught is reported as
// an internal error (kInternal), never a crash.
template <typename Body>
int guarded(const std::string& program, Body&& body) {
    try {
        return body();
    } catch (const std::exception& e) {
        error(program, std::string("internal error: ") + e.what());
    } catch (...) {
        error(program, "internal error");
    }
    return kInternal;
}

// A --json report as text. Strings that are not UTF-8 (a file name, or a
// message quoting a broken file) have their bad bytes replaced by U+FFFD
// rather than ending the program.
std::string json_text(const nlohmann::ordered_json& report);

}  // namespace chromatag::cli
