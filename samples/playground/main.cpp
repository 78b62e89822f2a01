// wrinkle-playground: write `float height(vec2 uv)` in a GLSL file and see it bump a plane, a
// sphere or a torus, lit like the engine's forward pass. The window redraws on every save; a
// compile error keeps the last good image and names FILE:LINE; a shader that never finishes is
// killed at a deadline (it renders in a worker process). `--once --out FILE` does one render, no
// window.
//
// Exit codes: 0 success; 1 a render failed or timed out (or validation messages); 2 a compile
// error, bad options or no display.
#include <cstdio>
#include <optional>

#include <CLI/CLI.hpp>

#include "cli/command_line.h"
#include "cli/inputs.h"
#include "core/temporaries.h"
#include "image/image_data.h"
#include "options.h"
#include "playground.h"
#include "window.h"

using namespace wrinkle;
using namespace wrinkle::playground;

namespace {

int runOnce(const Args& a, const RenderRequest& request) {
  ShaderBuilder builder(a.file);
  if (Status s = builder.build(); !s) {
    std::fprintf(stderr, "%s\n", s.error().message.c_str());
    return kExitCompileError;
  }
  WorkerClient worker({.deadline = std::chrono::milliseconds(a.deadlineMs),
                       .validation = a.scene.validation,
                       .device = a.scene.device});
  RenderOutcome outcome = worker.render(request, builder.vertexSpirv(), builder.fragmentSpirv());
  if (outcome.kind == RenderOutcome::Kind::TimedOut) {
    report("timeout: " + outcome.message + "; killed worker pid " +
           std::to_string(outcome.killedPid));
    return kExitRenderFailed;
  }
  if (outcome.kind == RenderOutcome::Kind::Failed) {
    std::fprintf(stderr, "wrinkle-playground: render failed: %s\n", outcome.message.c_str());
    return kExitRenderFailed;
  }
  if (Status s = writeImage(a.out, outcome.pixels); !s) {
    std::fprintf(stderr, "wrinkle-playground: %s\n", s.error().message.c_str());
    return kExitRenderFailed;
  }
  char line[160];
  std::snprintf(line, sizeof(line), "rendered 1 (%ux%u, %.1f ms in the worker)", request.width,
                request.height, outcome.renderMs);
  report(line);
  if (worker.validationMessages() > 0) {
    std::fprintf(stderr, "wrinkle-playground: %u validation messages\n",
                 worker.validationMessages());
    return kExitRenderFailed;
  }
  return kExitOk;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "wrinkle-playground: a height function in GLSL, bump-mapped live.\n"
      "FILE defines `float height(vec2 uv)` (surface units); it may #define\n"
      "PLAYGROUND_BASE_COLOR and define `vec3 baseColor(vec2 uv)` (linear rgb)."};
  Args a;
  app.add_option("file", a.file, "The GLSL file to watch");
  addSceneOptions(app, a.scene, kPlaygroundSceneOptions, "Render and window size WIDTHxHEIGHT");
  app.add_option("--deadline-ms", a.deadlineMs, "Kill a render that takes longer")
      ->capture_default_str();
  app.add_flag("--once", a.once, "Render once without a window (needs --out)");
  app.add_option("--out", a.out, "With --once: the PNG to write");
  app.add_option("--watch-out", a.watchOut, "Window: write each new image to this PNG");
  app.add_option("--frames", a.frames, "Window: exit after this many frames (0: until closed)");
  app.add_flag("--no-vsync", a.noVsync, "Present with MAILBOX or IMMEDIATE instead of FIFO");
  app.add_flag("--stats", a.stats,
               "Window: after each render, print the live Vulkan objects of the worker and the window");
  app.add_flag("--worker", a.worker, "(internal) run as the render worker on fds 3 and 4")
      ->group("");
  if (std::optional<int> code = parseCommandLine(app, argc, argv)) return *code;
  try {
    if (a.worker) return runWorker(3, 4, a.scene.validation, a.scene.device);
    installInterruptHandler();  // SIGINT, SIGTERM: an image being written goes, the old file stays
    if (a.file.empty()) return fail("give the GLSL file to watch");
    if (Status s = checkInputFile("FILE", a.file, /*allowEmpty=*/true); !s) return fail(s.error().message);
    auto request = makeRequest(a);
    if (!request) return fail(request.error().message);
    // The images it writes follow `wrinkle render --out`'s rule: PNG only, checked up front.
    for (auto [option, file] :
         {std::pair{"--out", &a.out}, std::pair{"--watch-out", &a.watchOut}}) {
      if (file->empty()) continue;
      if (Status s = samples::checkPngOutput(option, *file); !s) return fail(s.error().message);
    }
    if (a.once) {
      if (a.out.empty()) return fail("--once needs --out FILE.png");
      return runOnce(a, *request);
    }
    if (!samples::initGlfwOrExplain("wrinkle-playground",
                                    "wrinkle-playground FILE --once --out FILE.png"))
      return samples::kExitNoDisplay;
    const int code = runWindow(a, *request);
    glfwTerminate();
    return code;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "wrinkle-playground: internal error: %s\n", e.what());
    return kExitRenderFailed;
  }
}
