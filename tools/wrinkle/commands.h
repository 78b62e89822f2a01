// The wrinkle CLI is one binary with subcommands; each lives in its own file and registers itself
// here. A command's run() returns the process exit code (cli/front_end.h).
#pragma once

#include <functional>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "cli/front_end.h"  // exit codes (0 success, 1 failure, 2 bad input), fail(), warn()

namespace wrinkle::cli {

struct Command {
  CLI::App* app = nullptr;  // the subcommand, owned by the parent app
  std::function<int()> run;
};

Command addRenderCommand(CLI::App& app);
Command addTangentsCommand(CLI::App& app);
Command addBakeCommand(CLI::App& app);
Command addBenchCommand(CLI::App& app);
Command addInfoCommand(CLI::App& app);
Command addGoldenCommand(CLI::App& app);

}  // namespace wrinkle::cli
