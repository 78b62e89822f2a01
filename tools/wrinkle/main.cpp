// wrinkle: the command-line front end. Each subcommand lives in its own file (commands.h); this
// file parses, dispatches, and turns exceptions into a message and an exit code.
#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <exception>
#include <optional>
#include <string>
#include <vector>

#include "cli/command_line.h"
#include "commands.h"
#include "core/temporaries.h"
#include "gpu/context.h"

namespace wrinkle::cli {

namespace {

// The first argument that is not an option names the command. CLI11 says only "A subcommand is
// required" for an unknown one: say it is unknown, and which command is nearest.
std::optional<std::string> unknownCommand(const std::string& word,
                                          const std::vector<Command>& commands) {
  std::string names, nearest;
  std::size_t best = SIZE_MAX;
  for (const Command& c : commands) {
    if (c.app->get_name() == word) return std::nullopt;
    names += (names.empty() ? "" : ", ") + c.app->get_name();
    const std::size_t d = editDistance(word, c.app->get_name());
    if (d < best) best = d, nearest = c.app->get_name();
  }
  std::string message = "unknown command '" + word + "'";
  if (best <= 2) message += "; did you mean '" + nearest + "'?";
  return message + " (commands: " + names + ")";
}

}  // namespace

}  // namespace wrinkle::cli

int main(int argc, char** argv) {
  using namespace wrinkle;
  using namespace wrinkle::cli;
  CLI::App app{"wrinkle: bump mapping and normal mapping on Vulkan, measured.\n"
               "Renders offscreen (lavapipe by default) and writes images."};
  app.require_subcommand(0, 1);  // none with --list-devices
  bool listDevices = false;
  app.add_flag("--list-devices", listDevices, "List the Vulkan devices and exit");
  std::vector<Command> commands = {addRenderCommand(app), addTangentsCommand(app),
                                   addBakeCommand(app), addBenchCommand(app), addInfoCommand(app),
                                   addGoldenCommand(app)};

  setHelpPointer("wrinkle --help");
  if (argc > 1 && argv[1][0] != '-')
    if (auto unknown = unknownCommand(argv[1], commands)) return fail(*unknown);
  if (std::optional<int> code = parseCommandLine(app, argc, argv)) return *code;
  if (!listDevices && app.get_subcommands().empty()) {
    std::string names;
    for (const Command& c : commands) names += (names.empty() ? "" : ", ") + c.app->get_name();
    return fail("give a command: " + names);
  }
  try {
    if (listDevices) {
      auto devices = Context::listDevices();
      if (!devices) return fail(devices.error().message, kExitFailure);
      for (const auto& d : *devices)
        std::printf("%u: %s (%s)\n", d.index, d.name.c_str(), deviceTypeName(d.type));
      return kExitOk;
    }
    // SIGINT and SIGTERM remove the temporaries being written; bench and golden defer instead.
    installInterruptHandler();
    for (const Command& c : commands)
      if (c.app->parsed()) return exitCodeAfterGpuWork(c.run());
  } catch (const std::exception& e) {
    return exitCodeAfterGpuWork(fail(std::string("internal error: ") + e.what(), kExitFailure));
  }
  return kExitOk;
}
