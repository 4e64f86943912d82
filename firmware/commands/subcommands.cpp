#include "firmware/commands/subcommands.hpp"

#include <cstdio>
#include <cstring>

#include "firmware/commands/commands.hpp"
#include "firmware/console/version_text.hpp"
#include "firmware/version.hpp"

namespace firmware::commands {

namespace {

void print_help(FILE* f, const char* program, const char* title, const std::vector<Subcommand>& table) {
  std::fprintf(f,
               "%s %s - %s\n\n"
               "usage: %s <command> [options]   (%s <command> --help for details)\n\n"
               "commands:\n",
               program, firmware::kVersion, title, program, program);
  for (const auto& c : table) std::fprintf(f, "  %-10s %s\n", c.name, c.summary);
  std::fprintf(f, "\nData formats: the epoch bundle contract rgbd-epoch/1 (docs/contract.md).\n");
}

}  // namespace

const std::vector<Subcommand>& product_subcommands() {
  static const std::vector<Subcommand> table = {
      {"process", process_main, "measure 3D displacements between a reference and a current epoch bundle"},
      {"fuse", fuse_main, "fuse an epoch's scan into its image: D channel (depth.tiff), ROI and preview"},
      {"match", match_main, "match two plain images with sub-pixel refinement (checks the matcher alone)"},
      {"run", run_main, "the appliance: the epoch cycle on its schedule (board/rpi4, board/bbb)"},
      {"console", console_main, "the technicians' console on a serial line, or --attach to the running appliance"},
      {"import", import_main, "instrument exports (E57 with images, Trimble JobXML jobs, a folder) -> epoch bundles"},
      {"info", info_main, "what files hold (point clouds, E57, JobXML, epoch bundles), as one JSON object per file"},
  };
  return table;
}

int dispatch(const char* program, const char* title, const std::vector<Subcommand>& table, int argc, char** argv) {
  if (argc < 2) {
    print_help(stderr, program, title, table);
    return 2;
  }
  if (!std::strcmp(argv[1], "--help") || !std::strcmp(argv[1], "-h") || !std::strcmp(argv[1], "help")) {
    print_help(stdout, program, title, table);
    return 0;
  }
  if (!std::strcmp(argv[1], "--version")) {
    std::printf("%s %s\n", program, console::version_text().c_str());
    return 0;
  }
  for (const auto& c : table)
    if (!std::strcmp(argv[1], c.name)) return c.main(argc, argv);
  std::fprintf(stderr, "%s: unknown command '%s' (see %s --help)\n", program, argv[1], program);
  return 2;
}

}  // namespace firmware::commands
