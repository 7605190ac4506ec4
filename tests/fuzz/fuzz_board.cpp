// The board description reader on any text, JSON or FileStorage YAML: a
// ReadError, or a board whose description reads back as the same board.
#include <cstddef>
#include <cstdint>
#include <string>

#include "chromatag/board.hpp"
#include "chromatag/manifest.hpp"

using namespace chromatag;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    const std::string text(reinterpret_cast<const char*>(data), size);
    try {
        const Board b = parse_board(text, "input");
        if (b.tags.empty() || b.tags.size() != static_cast<std::size_t>(b.grid.tags())) __builtin_trap();
        const std::string json = board_json(b);
        if (board_json(parse_board(json, "again")) != json) __builtin_trap();
        if (board_json(parse_board(board_yaml(b), "yaml")) != json) __builtin_trap();
    } catch (const ReadError&) {
    }
    return 0;
}
