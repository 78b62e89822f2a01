// wrinkle: the command-line front end. Each subcommand lives in its own file (commands.h); this
// file parses, dispatches, and turns exceptions into a message and an exit code.
#include <cstdio>
#include <exception>
#include <vector>

#include "commands.h"
#include "gpu/context.h"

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
      if (c.app->parsed()) return c.run();
  } catch (const std::exception& e) {
    return fail(std::string("internal error: ") + e.what(), kExitFailure);
  }
  return kExitOk;
}
