#include "cli/common.hpp"

#include <iostream>
#include <regex>

namespace chromatag::cli {
namespace {

// CLI11 reads numbers as C's strtoll and strtold do: 0x258 as 600, 010 as
// 8, 0b11 as 3. Those forms are refused; what is no number at all CLI11
// reports itself.
CLI::Validator decimal(bool whole) {
    static const std::regex kWhole("[+-]?0([xXbB].*|[0-9]+)"), kReal("[+-]?0[xXbB].*");
    const std::regex& not_decimal = whole ? kWhole : kReal;
    return CLI::Validator(
        [&not_decimal](std::string& s) { return std::regex_match(s, not_decimal) ? "'" + s + "' is not a decimal number" : std::string(); },
        "");
}

}  // namespace

CLI::Validator non_empty_path() {
    return CLI::Validator([](std::string& s) { return s.empty() ? std::string("an empty path names no file") : std::string(); }, "");
}

int parse(CLI::App& app, int argc, char** argv, const std::string& program) {
    for (CLI::Option* option : app.get_options()) {
        const std::string type = option->get_type_name();
        if (type.rfind("INT", 0) == 0 || type.rfind("UINT", 0) == 0) option->check(decimal(true));
        else if (type.rfind("FLOAT", 0) == 0) option->check(decimal(false));
    }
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
