#include "cli/common.hpp"

#include <iostream>

namespace chromatag::cli {

void error(const std::string& program, const std::string& message) {
    std::cerr << program << ": error: " << message << "\n";
}

void warning(const std::string& program, const std::string& message) {
    std::cerr << program << ": warning: " << message << "\n";
}

}  // namespace chromatag::cli
