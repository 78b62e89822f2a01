// wrinkle-viewer: the engine's scenes in a window with an orbit camera and a Dear ImGui panel.
// Options mirror `wrinkle render`, so the same command line shows in the window what the CLI
// writes to a file; `--frames N --screenshot FILE` makes that a test.
#include <cstdio>
#include <string>

#include <CLI/CLI.hpp>

#include "options.h"
#include "presenter.h"
#include "viewer.h"
#include "window.h"

using namespace wrinkle;
using namespace wrinkle::samples;

namespace {

constexpr int kExitBadInput = 2;
constexpr int kExitFailure = 1;

int fail(const std::string& message, int code = kExitBadInput) {
  std::fprintf(stderr, "wrinkle-viewer: error: %s\n", message.c_str());
  return code;
}

struct Args {
  std::string gltf;
  std::string shape = "sphere";
  std::string method = "normal-map";
  std::string height = "bumps";
  float amplitude = ProceduralSceneDesc{}.height.amplitude;
  float frequency = ProceduralSceneDesc{}.height.frequency;
  std::string normalMapFormat = "rgb8";
  std::string size = "1024x1024";
  std::string eye, target, light;
  float fov = 40.0f;
  std::string device;
  bool validation = false;
  bool noVsync = false;
  int frames = 0;
  std::string screenshot;
  std::string script;
  bool hideUi = false;
};

int runViewer(const Args& a) {
  ViewerOptions o;
  auto shape = parseShape(a.shape);
  if (!shape) return fail("--shape: " + shape.error().message);
  if (!parseBumpMethod(a.method))
    return fail("--method: " + parseBumpMethod(a.method).error().message);
  auto height = parseHeightFunction(a.height);
  if (!height) return fail("--height: " + height.error().message);
  auto normalMapFormat = parseNormalMapFormat(a.normalMapFormat);
  if (!normalMapFormat) return fail("--normal-map-format: " + normalMapFormat.error().message);
  if (!std::isfinite(a.amplitude) || !std::isfinite(a.frequency) || a.frequency <= 0)
    return fail("--amplitude and --frequency must be finite, --frequency above 0");
  if (!(a.fov > 1.0f && a.fov < 179.0f)) return fail("--fov must be between 1 and 179 degrees");
  auto size = parseSize("--size", a.size);
  if (!size) return fail(size.error().message);
  if (a.frames < 0) return fail("--frames must be 0 (run until closed) or more");
  if (!a.screenshot.empty() && a.frames == 0)
    return fail("--screenshot needs --frames N (the screenshot is of frame N)");
  if (!a.screenshot.empty() && std::filesystem::path(a.screenshot).extension() != ".png")
    return fail("--screenshot '" + a.screenshot + "': the file name must end in .png");
  o.scene.shape = *shape;
  if (!a.gltf.empty()) {
    o.scene.showGltf = true;
    o.scene.gltfPath = a.gltf;
  }
  o.scene.method = a.method;
  o.scene.height = *height;
  o.scene.amplitude = a.amplitude;
  o.scene.frequency = a.frequency;
  o.scene.normalMapFormat = *normalMapFormat;
  for (auto [opt, text, dst] :
       {std::tuple{"--eye", &a.eye, &o.eye}, std::tuple{"--target", &a.target, &o.target},
        std::tuple{"--light", &a.light, &o.light}}) {
    if (text->empty()) continue;
    auto v = parseVec3(opt, *text);
    if (!v) return fail(v.error().message);
    *dst = *v;
  }
  o.fov = a.fov;
  o.frames = a.frames;
  o.screenshot = a.screenshot;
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
    auto window = Window::create(
        {.width = int(size->first),
         .height = int(size->second),
         .title = "wrinkle-viewer",
         .context = {.validation = a.validation, .device = a.device, .appName = "wrinkle-viewer"}});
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
    glfwSetKeyCallback(w, [](GLFWwindow* win, int key, int, int action, int) {
      if (auto* v = static_cast<std::unique_ptr<Viewer>*>(glfwGetWindowUserPointer(win)); v && *v)
        (*v)->onKey(key, action);
    });
    glfwSetDropCallback(w, [](GLFWwindow* win, int count, const char** paths) {
      if (auto* v = static_cast<std::unique_ptr<Viewer>*>(glfwGetWindowUserPointer(win));
          v && *v && count > 0)
        (*v)->onDrop(paths[0]);
    });
    auto presenter =
        Presenter::create((*window)->context(), w, (*window)->surface(), {.vsync = !a.noVsync});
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
  app.add_option("gltf", a.gltf, "glTF scene file to show (or drop one on the window)");
  app.add_option("--shape", a.shape, "Procedural shape: plane, sphere or torus")->capture_default_str();
  app.add_option("--method", a.method, "Bump method (as `wrinkle render --method`)")
      ->capture_default_str();
  app.add_option("--height", a.height, "Height function: sines, bumps or bricks")
      ->capture_default_str();
  app.add_option("--amplitude", a.amplitude, "Height amplitude, in surface units")
      ->capture_default_str();
  app.add_option("--frequency", a.frequency, "Height features per unit of UV")
      ->capture_default_str();
  app.add_option("--normal-map-format", a.normalMapFormat, "Baked normal map format: rgb8, rg8 or rgb16")
      ->capture_default_str();
  app.add_option("--size", a.size, "Initial window size WIDTHxHEIGHT")->capture_default_str();
  app.add_option("--eye", a.eye, "Camera position x,y,z (world)");
  app.add_option("--target", a.target, "Point the camera looks at, x,y,z (default 0,0,0)");
  app.add_option("--fov", a.fov, "Vertical field of view in degrees, with --eye")
      ->capture_default_str();
  app.add_option("--light", a.light, "Point light position x,y,z (world)");
  app.add_option("--device", a.device,
                 "Vulkan device by index or part of its name (default: lavapipe)");
  app.add_flag("--validation", a.validation,
               "Enable the Vulkan validation layer; any message fails the run");
  app.add_flag("--no-vsync", a.noVsync, "Present with MAILBOX or IMMEDIATE instead of FIFO");
  app.add_option("--frames", a.frames, "Render this many frames, then exit (0: until closed)");
  app.add_option("--screenshot", a.screenshot,
                 "With --frames: save the last frame (no panel) as PNG");
  app.add_option("--script", a.script,
                 "Test steps FRAME:WxH, FRAME:iconify, FRAME:restore, comma-separated");
  app.add_flag("--hide-ui", a.hideUi, "Start with the panel hidden");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : kExitBadInput;
  }
  try {
    return runViewer(a);
  } catch (const std::exception& e) {
    return fail(std::string("internal error: ") + e.what(), kExitFailure);
  }
}
