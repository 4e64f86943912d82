#include "firmware/commands/board_path.hpp"

namespace firmware::commands {

namespace fs = std::filesystem;

fs::path find_board_file(const std::string& board) {
  if (board.find('/') != std::string::npos || board.ends_with(".conf")) return board;
  std::error_code ec;
  const fs::path exe_dir = fs::read_symlink("/proc/self/exe", ec).parent_path();
  for (const fs::path& base : {fs::path("board"), exe_dir / "../../board", exe_dir / "../share/rgbdmon/board",
                               fs::path("/usr/share/rgbdmon/board")})
    if (fs::exists(base / board / "board.conf", ec)) return (base / board / "board.conf").lexically_normal();
  return fs::path("board") / board / "board.conf";
}

}  // namespace firmware::commands
