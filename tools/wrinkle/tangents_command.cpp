// wrinkle tangents IN OUT: a copy of a glTF asset with generated TANGENT accessors, so users can
// bake with the same (MikkTSpace-compatible) frame wrinkle renders with.
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "cli/inputs.h"
#include "cli/outputs.h"
#include "cli/text_values.h"
#include "commands.h"
#include "gltf/import.h"

namespace fs = std::filesystem;

namespace wrinkle::cli {
namespace {

struct TangentsArgs {
  std::string in;
  std::string out;
  bool keepTangents = false;
  bool force = false;
  bool quiet = false;
  std::string memoryBudget;
};

int runTangents(const TangentsArgs& a) {
  if (Status s = checkInputFile("IN", a.in); !s) return fail(s.error().message);
  if (Status s = applyMemoryBudget(a.memoryBudget); !s) return fail(s.error().message);
  const fs::path out(a.out);
  if (Status s = checkOutputPath("OUT", out, {".gltf", ".glb"}); !s) return fail(s.error().message);
  if (Status s = checkNotInput("OUT", out, "IN", a.in, a.force); !s) return fail(s.error().message);

  const auto t0 = std::chrono::steady_clock::now();
  std::vector<std::string> warnings;
  TangentsFailure failure = TangentsFailure::BadInput;
  Status s = writeGltfWithTangents(a.in, a.out, {.keepTangents = a.keepTangents}, &warnings, &failure);
  for (const std::string& w : warnings) warn(w);
  if (!s) return fail(s.error().message, failure == TangentsFailure::Write ? kExitFailure : kExitBadInput);
  const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  if (!a.quiet) std::printf("wrote %s in %.1f ms (load, generate, write)\n", fs::absolute(out).c_str(), ms);
  return kExitOk;
}

}  // namespace

Command addTangentsCommand(CLI::App& app) {
  auto a = std::make_shared<TangentsArgs>();
  CLI::App* cmd = app.add_subcommand(
      "tangents", "Write a copy of a glTF asset with generated (MikkTSpace-compatible) TANGENTs");
  cmd->footer("\nExample:\n  wrinkle tangents model.gltf model-with-tangents.glb");
  cmd->add_option("IN", a->in, "Input .gltf or .glb")->required();
  cmd->add_option("OUT", a->out, "Output .gltf (with a .bin beside it) or .glb")->required();
  cmd->add_flag("--keep-tangents", a->keepTangents,
                "Leave primitives that already have TANGENT as they are (default: regenerate them, "
                "with a warning)");
  addMemoryBudgetOption(*cmd, a->memoryBudget);
  cmd->add_flag("--force", a->force, "Allow OUT to be IN (replaced once the new file is complete)");
  cmd->add_flag("--quiet", a->quiet, "Print nothing on success");
  return {cmd, [a] { return runTangents(*a); }};
}

}  // namespace wrinkle::cli
