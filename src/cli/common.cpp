#include "cli/common.hpp"

#include <iostream>

namespace chromatag::cli {

int parse(CLI::App& app, int argc, char** argv, const std::string& program) {
    try {
        app.parse(argc, argv);
        return -1;
    } catch (const CLI::CallForHelp& e) {
        return app.exit(e);
    } catch (const CLI::CallForVersion& e) {
        return app.exit(e);
    } catch (const CLI::ParseError& e) {
        error(program, e.what());
        std::cerr << "Run with --help for usage.\n";
        return kUsage;
    }
}

void error(const std::string& program, const std::string& message) {
    std::cerr << program << ": error: " << message << "\n";
}

void warning(const std::string& program, const std::string& message) {
    std::cerr << program << ": warning: " << message << "\n";
}

std::string json_text(const nlohmann::ordered_json& report) {
    return report.dump(2, ' ', false, nlohmann::ordered_json::error_handler_t::replace);
}

}  // namespace chromatag::cli
