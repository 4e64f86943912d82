#pragma once
// The one way `rgbdmon run --board` and `rgbdmon console --board` find the board file:
// a value with a '/' or ending in ".conf" is the file itself; a NAME is
// board/<NAME>/board.conf looked up in the working directory (a checkout), beside the binary
// (<checkout>/build/bin/../../board, an installed <prefix>/bin/../share/rgbdmon/board) and in
// /usr/share/rgbdmon/board, first match; not found anywhere = ./board/<NAME>/board.conf (so
// the error names that path).
#include <filesystem>
#include <string>

namespace firmware::commands {

inline constexpr const char* kBoardOptionHelp =
    "board NAME (board/<NAME>/board.conf in ./board, beside the binary or /usr/share/rgbdmon/board) or board FILE";

std::filesystem::path find_board_file(const std::string& board);

}  // namespace firmware::commands
