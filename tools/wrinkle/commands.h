// The wrinkle CLI is one binary with subcommands; each lives in its own file and registers itself
// here. A command's run() returns the process exit code: 0 success, 1 failure, 2 bad input.
#pragma once

#include <functional>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

namespace wrinkle::cli {

constexpr int kExitOk = 0;
constexpr int kExitFailure = 1;
constexpr int kExitBadInput = 2;

struct Command {
  CLI::App* app = nullptr;  // the subcommand, owned by the parent app
  std::function<int()> run;
};

/// Prints "wrinkle: error: <message>" on stderr and returns `code`.
int fail(const std::string& message, int code = kExitBadInput);

Command addRenderCommand(CLI::App& app);
Command addTangentsCommand(CLI::App& app);
Command addBakeCommand(CLI::App& app);
Command addBenchCommand(CLI::App& app);

}  // namespace wrinkle::cli
