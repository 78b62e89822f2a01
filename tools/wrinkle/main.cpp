// wrinkle: the command-line front end. Each subcommand lives in its own file (commands.h); this
// file parses, dispatches, and turns exceptions into a message and an exit code.
#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <exception>
#include <optional>
#include <string>
#include <vector>

#include "commands.h"
#include "gpu/context.h"

namespace wrinkle::cli {

namespace {

// Levenshtein distance, for suggesting the command a typo meant.
std::size_t editDistance(const std::string& a, const std::string& b) {
  std::vector<std::size_t> row(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diagonal = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t up = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diagonal + (a[i - 1] == b[j - 1] ? 0 : 1)});
      diagonal = up;
    }
  }
  return row[b.size()];
}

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
  app.require_subcommand(1);
  bool listDevices = false;
  app.add_flag("--list-devices", listDevices, "List the Vulkan devices and exit");
  std::vector<Command> commands = {addRenderCommand(app), addTangentsCommand(app),
                                   addBakeCommand(app), addBenchCommand(app), addInfoCommand(app),
                                   addGoldenCommand(app)};

  if (argc > 1 && argv[1][0] != '-')
    if (auto unknown = unknownCommand(argv[1], commands)) return fail(*unknown);
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    if (!(listDevices && e.get_name() == "RequiredError")) {  // --list-devices needs no subcommand
      std::fprintf(stderr, "wrinkle: error: %s\nRun 'wrinkle --help' or 'wrinkle <command> --help'.\n",
                   e.what());
      return kExitBadInput;
    }
  }
  try {
    if (listDevices) {
      auto devices = Context::listDevices();
      if (!devices) return fail(devices.error().message, kExitFailure);
      for (const auto& d : *devices)
        std::printf("%u: %s (%s)\n", d.index, d.name.c_str(), deviceTypeName(d.type));
      return kExitOk;
    }
    for (const Command& c : commands)
      if (c.app->parsed()) return exitCodeAfterGpuWork(c.run());
  } catch (const std::exception& e) {
    return exitCodeAfterGpuWork(fail(std::string("internal error: ") + e.what(), kExitFailure));
  }
  return kExitOk;
}
