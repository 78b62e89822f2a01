// wrinkle-viewer: the engine's scenes in a window with an orbit camera and a Dear ImGui panel.
// Options mirror `wrinkle render`, so the same command line shows in the window what the CLI
// writes to a file; `--frames N --screenshot FILE` makes that a test.
#include <cstdio>
#include <optional>
#include <string>

#include <CLI/CLI.hpp>

#include "cli/command_line.h"
#include "cli/front_end.h"
#include "cli/scene_options.h"
#include "core/temporaries.h"
#include "options.h"
#include "presenter.h"
#include "viewer.h"
#include "window.h"

using namespace wrinkle;
using namespace wrinkle::samples;

namespace {

struct Args {
  SceneOptionValues scene;
  bool noVsync = false;
  std::string present = "auto";
  int frames = 0;
  std::string screenshot;
  std::string script;
  bool hideUi = false;
  int stats = 0;
};

PresentPath presentPath(const std::string& name) {  // one of --present's words
  if (name == "swapchain") return PresentPath::Swapchain;
  return name == "x11-shm" ? PresentPath::X11Shm : PresentPath::Auto;
}

// The scene options the viewer honours: all of `wrinkle render`'s but --ortho (the orbit camera
// is a perspective one).
constexpr unsigned kViewerSceneOptions = kAllSceneOptions & ~kOrthoOption;

int runViewer(const Args& a) {
  ViewerOptions o;
  auto scene = checkSceneOptions(a.scene);
  if (!scene) return fail(scene.error().message);
  const auto size = std::pair{scene->width, scene->height};
  if (a.frames < 0) return fail("--frames must be 0 (run until closed) or more");
  if (!a.screenshot.empty() && a.frames == 0)
    return fail("--screenshot needs --frames N (the screenshot is of frame N)");
  // Before the window opens: a run that cannot save its screenshot fails now, not after it.
  if (!a.screenshot.empty())
    if (Status s = checkPngOutput("--screenshot", a.screenshot); !s) return fail(s.error().message);
  o.given = a.scene;
  o.base = *scene;
  o.scene.shape = scene->procedural.shape;
  if (!scene->gltfPath.empty()) {
    o.scene.showGltf = true;
    o.scene.gltfPath = scene->gltfPath;
  }
  o.scene.method = a.scene.method;
  o.scene.height = scene->procedural.height.function;
  o.scene.amplitude = scene->procedural.height.amplitude;
  o.scene.frequency = scene->procedural.height.frequency;
  o.scene.normalMapFormat = scene->procedural.normalMapFormat;
  o.scene.debugView = scene->procedural.debugView;
  o.scene.debugScale = scene->procedural.debugScaleDeg;
  o.scene.methodSet = scene->methodGiven;
  if (scene->samplingGiven) o.scene.sampling = scene->procedural.bumpSampling;
  if (scene->normalScaleGiven) o.scene.normalScale = scene->normalScale;
  o.scene.precision = scene->procedural.precision;
  o.scene.heightFilter = scene->procedural.heightFilter;
  o.scene.displacement = scene->procedural.displacement;
  o.scene.displacedSegments = scene->procedural.displacedSegments;
  o.scene.normalMapSize = scene->procedural.normalMapSize;
  o.frames = a.frames;
  o.screenshot = a.screenshot;
  if (a.stats < 0) return fail("--stats must be 0 (none) or more");
  o.statsEvery = a.stats;
  if (!a.script.empty()) {
    auto steps = parseScript(a.script);
    if (!steps) return fail(steps.error().message);
    o.script = *steps;
  }
  // A scripted screenshot is of the scene alone, as `wrinkle render` writes it.
  o.showUi = !a.hideUi && a.screenshot.empty();

  if (!initGlfwOrExplain("wrinkle-viewer", "wrinkle render --out FILE.png (same options)"))
    return kExitNoDisplay;
  int code = 0;
  {
    auto window = Window::create({.width = int(size.first),
                                  .height = int(size.second),
                                  .title = "wrinkle-viewer",
                                  .context = {.validation = scene->context.validation,
                                              .device = scene->context.device,
                                              .appName = "wrinkle-viewer"}});
    if (!window) {
      glfwTerminate();
      return fail(window.error().message, kExitFailure);
    }
    GLFWwindow* w = (*window)->handle();
    std::unique_ptr<Viewer> viewer;
    // Set before ImGui's backend installs its own, which then chains to these.
    glfwSetWindowUserPointer(w, &viewer);
    glfwSetScrollCallback(w, [](GLFWwindow* win, double, double dy) {
      if (auto* v = static_cast<std::unique_ptr<Viewer>*>(glfwGetWindowUserPointer(win)); v && *v)
        (*v)->onScroll(dy);
    });
    glfwSetCursorPosCallback(w, [](GLFWwindow* win, double x, double y) {
      if (auto* v = static_cast<std::unique_ptr<Viewer>*>(glfwGetWindowUserPointer(win)); v && *v)
        (*v)->onCursor(x, y);
    });
    glfwSetKeyCallback(w, [](GLFWwindow* win, int key, int, int action, int) {
      if (auto* v = static_cast<std::unique_ptr<Viewer>*>(glfwGetWindowUserPointer(win)); v && *v)
        (*v)->onKey(key, action);
    });
    glfwSetDropCallback(w, [](GLFWwindow* win, int count, const char** paths) {
      if (auto* v = static_cast<std::unique_ptr<Viewer>*>(glfwGetWindowUserPointer(win));
          v && *v && count > 0)
        (*v)->onDrop(paths[0]);
    });
    auto presenter = Presenter::create((*window)->context(), w, (*window)->surface(),
                                       {.vsync = !a.noVsync, .path = presentPath(a.present)});
    if (!presenter) {
      glfwTerminate();
      return fail(presenter.error().message, kExitFailure);
    }
    viewer = std::make_unique<Viewer>(**window, **presenter, o);
    code = viewer->run();
    viewer.reset();
    presenter->reset();
    window->reset();
  }
  glfwTerminate();
  return code;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "wrinkle-viewer: the engine's bump-mapped scenes in a window.\n"
      "Drag to orbit, wheel to zoom, right-drag or arrow keys to move the light,\n"
      "H to hide the panel, P or F12 for a screenshot."};
  Args a;
  app.add_option("gltf", a.scene.scene,
                 "glTF scene file to show (or drop one on the window; as --scene)");
  addSceneOptions(app, a.scene, kViewerSceneOptions, "Initial window size WIDTHxHEIGHT");
  app.add_flag("--no-vsync", a.noVsync,
               "Present without vsync: MAILBOX or IMMEDIATE, or for a CPU device X11 shared "
               "memory (see --present)");
  app.add_option("--present", a.present,
                 "How frames reach the window: swapchain (Vulkan's), x11-shm (X11 shared memory "
                 "images, MIT-SHM, not paced by vsync), or auto: x11-shm for a CPU device (lavapipe) "
                 "with --no-vsync where the X server has MIT-SHM, else swapchain")
      ->check(CLI::IsMember({"auto", "swapchain", "x11-shm"}))
      ->capture_default_str();
  app.add_option("--frames", a.frames, "Render this many frames, then exit (0: until closed)");
  app.add_option("--screenshot", a.screenshot,
                 "With --frames: save the last frame (no panel) as PNG");
  app.add_option("--script", a.script,
                 "Test steps, comma-separated: FRAME:WxH, FRAME:iconify, FRAME:restore, or "
                 "FRAME:KEY=VALUE with KEY shape, method, height, amplitude, frequency, "
                 "normal-map-format, debug-view, debug-scale, sampling, precision, normal-scale, "
                 "height-filter, displacement, displaced-segments, normal-map-size, split (the right "
                 "side's method, or off), split-at (0 to 1), light (x,y,z), orbit (yaw,pitch "
                 "radians) or zoom (factor)");
  app.add_flag("--hide-ui", a.hideUi, "Start with the panel hidden");
  app.add_option("--stats", a.stats,
                 "Print the live Vulkan objects every N frames and at exit (a soak's figure)");
  if (std::optional<int> code = parseCommandLine(app, argc, argv)) return *code;
  installInterruptHandler();  // SIGINT, SIGTERM: a screenshot being written goes, the old file stays
  try {
    return runViewer(a);
  } catch (const std::exception& e) {
    return fail(std::string("internal error: ") + e.what(), kExitFailure);
  }
}
