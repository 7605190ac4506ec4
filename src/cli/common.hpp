#pragma once
// What the command-line programs share: exit codes and error reporting.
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

// "chromatag-gen: error: <message>" on stderr.
void error(const std::string& program, const std::string& message);
void warning(const std::string& program, const std::string& message);

}  // namespace chromatag::cli
