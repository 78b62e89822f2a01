#include "viewer.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include <imgui.h>
#include <imgui_impl_glfw.h>
#include <imgui_impl_vulkan.h>

#include "gltf/import.h"
#include "gpu/live_objects.h"
#include "gpu/vk_check.h"
#include "image/normal_map.h"
#include "options.h"
#include "scene/height.h"
#include "swapchain.h"

namespace wrinkle::samples {
namespace {

using Clock = std::chrono::steady_clock;

double median(std::vector<double> v) {
  if (v.empty()) return 0;
  std::nth_element(v.begin(), v.begin() + std::ptrdiff_t(v.size() / 2), v.end());
  return v[v.size() / 2];
}

double mean(const std::deque<double>& v) {
  double sum = 0;
  for (double x : v) sum += x;
  return v.empty() ? 0 : sum / double(v.size());
}

}  // namespace

void OrbitCamera::orbit(float dYaw, float dPitch) {
  const glm::vec3 d = eye - target;
  const float r = glm::length(d);
  float yaw = std::atan2(d.x, d.z);
  float pitch = std::asin(std::clamp(d.y / r, -1.0f, 1.0f));
  yaw += dYaw;
  pitch = std::clamp(pitch + dPitch, -1.5f, 1.5f);  // short of the poles, where up is undefined
  eye = target + r * glm::vec3(std::cos(pitch) * std::sin(yaw), std::sin(pitch),
                               std::cos(pitch) * std::cos(yaw));
}

void OrbitCamera::zoom(float factor) {
  const glm::vec3 d = eye - target;
  const float r = std::clamp(glm::length(d) * factor, 0.2f, 50.0f);
  eye = target + glm::normalize(d) * r;
}

Viewer::Viewer(Window& window, Presenter& presenter, ViewerOptions options)
    : window_(window),
      presenter_(presenter),
      options_(std::move(options)),
      compiler_(ShaderCompilerOptions{.diskCacheDir = defaultCacheDir()}),
      uiVisible_(options_.showUi) {
  info_.deviceName = window.context().deviceSummary().name;
  info_.presentMode = presentModeName(presenter.swapchain().presentMode());
  info_.methods = availableBumpMethods();
  if (options_.base.eye || options_.base.target) {
    // As `wrinkle render` does with --eye/--target: a perspective camera with --fov.
    camera_.explicitEye = true;
    camera_.eye = options_.base.eye.value_or(glm::vec3(0.0f, 0.0f, 3.2f));
    camera_.target = options_.base.target.value_or(glm::vec3(0.0f));
    camera_.fov = options_.base.fov;
    cameraChosen_ = true;
  }
}

Camera Viewer::currentCamera(float aspect) const {
  if (camera_.explicitEye)
    return perspectiveCamera(camera_.eye, camera_.target, camera_.fov, aspect);
  if (!built_.showGltf) return defaultCamera(built_.shape, aspect);
  return scene_ ? scene_->camera : defaultCamera(ShapeKind::Sphere, aspect);
}

Status Viewer::rebuildScene() {
  const SceneSettings& s = options_.scene;
  const VkExtent2D size = presenter_.framebufferSize();
  const float aspect = size.height ? float(size.width) / float(size.height) : 1.0f;
  // The options as given, with the panel's edits on top: one scene builder for every front end.
  SceneOptions o = options_.base;
  o.gltfPath = s.showGltf ? s.gltfPath : std::string();
  auto method = parseBumpMethod(s.method);
  if (!method) return method.error();
  o.procedural.shape = s.shape;
  o.procedural.method = *method;
  o.procedural.height = {.function = s.height, .amplitude = s.amplitude, .frequency = s.frequency};
  o.procedural.normalMapFormat = s.normalMapFormat;
  o.procedural.aspect = aspect;
  std::vector<std::string> warnings;
  auto scene = buildScene(o, &warnings);
  for (const std::string& w : warnings) warn(w);
  if (!scene) return scene.error();
  if (!target_) target_ = std::make_unique<OffscreenTarget>(window_.context(), targetDesc(size));
  auto gs = GpuScene::create(window_.context(), compiler_, *scene,
                             {target_->colorFormats(), kDepthFormat});
  if (!gs) return gs.error();
  const bool firstScene = !scene_;
  scene_ = std::make_unique<Scene>(std::move(*scene));
  gpuScene_ = std::move(*gs);
  built_ = s;
  if (firstScene) light_ = scene_->light.position;
  if (s.showGltf && !camera_.explicitEye) {
    // Orbit around a point in front of the file's camera, as far away as the camera's origin.
    const glm::mat4 world = glm::inverse(scene_->camera.view);
    camera_.eye = glm::vec3(world[3]);
    camera_.target = camera_.eye - glm::vec3(world[2]) * std::max(glm::length(camera_.eye), 1.0f);
    camera_.fov = glm::degrees(2.0f * std::atan(1.0f / scene_->camera.projection[1][1]));
    camera_.explicitEye = true;
  }
  return {};
}

OffscreenDesc Viewer::targetDesc(VkExtent2D size) const {
  // In the swapchain's own format (B8G8R8A8_SRGB or R8G8B8A8_SRGB), each frame reaches the
  // window by a copy, not a blit; the pixels (sRGB codes) are the same either way.
  return {
      .width = size.width, .height = size.height, .colorFormat = presenter_.swapchain().format()};
}

Status Viewer::renderFrame(VkExtent2D size, bool readback) {
  Context& ctx = window_.context();
  if (!target_ || target_->desc().width != size.width || target_->desc().height != size.height) {
    // The frames in flight may still blit from the old target.
    VK_CHECK(vkDeviceWaitIdle(ctx.device()));
    target_ = std::make_unique<OffscreenTarget>(ctx, targetDesc(size));
  }
  const float aspect = float(size.width) / float(size.height);
  Scene& scene = *scene_;
  Light light = scene.light;
  light.position = light_;
  gpuScene_->updateUniforms(currentCamera(aspect), light);
  // The offscreen pass is waited on here, so the uniforms are never in use when the next frame
  // writes them. The presenter's blit to the window follows in its own submission; the next
  // frame's pass waits for that blit before it clears the target (OffscreenTarget's barriers).
  Status s = ctx.submitAndWait([&](VkCommandBuffer cmd) {
    target_->beginRendering(cmd, scene.background);
    gpuScene_->record(cmd);
    target_->endRendering(cmd);
    if (readback) target_->copyToReadback(cmd);
  });
  if (!s) return s;
  if (readback) {
    pixels_ = target_->readColor();
    pixelsFrame_ = frame_;
  }
  return {};
}

void Viewer::makeCameraExplicit() {
  cameraChosen_ = true;  // called when the user moves the camera
  if (camera_.explicitEye) return;
  // Start from the default camera: its eye is the view matrix's inverse translation, its field
  // of view is in the projection's [1][1] = 1 / tan(fov / 2). Both shapes look at the origin.
  const VkExtent2D size = presenter_.framebufferSize();
  const Camera c = currentCamera(float(size.width) / float(std::max(size.height, 1u)));
  camera_.eye = glm::vec3(glm::inverse(c.view)[3]);
  camera_.target = glm::vec3(0.0f);
  camera_.fov = glm::degrees(2.0f * std::atan(1.0f / c.projection[1][1]));
  camera_.explicitEye = true;
}

void Viewer::handleMouse() {
  // From the cursor callback: glfwGetCursorPos would be a round trip to the X server.
  const double x = cursorX_, y = cursorY_;
  const float dx = float(x - lastX_), dy = float(y - lastY_);
  lastX_ = x;
  lastY_ = y;
  if (uiVisible_ && ImGui::GetIO().WantCaptureMouse) return;
  if (glfwGetMouseButton(window_.handle(), GLFW_MOUSE_BUTTON_LEFT) == GLFW_PRESS &&
      (dx != 0 || dy != 0)) {
    makeCameraExplicit();
    camera_.orbit(-dx * 0.01f, dy * 0.01f);
  }
  if (glfwGetMouseButton(window_.handle(), GLFW_MOUSE_BUTTON_RIGHT) == GLFW_PRESS &&
      (dx != 0 || dy != 0)) {
    OrbitCamera l{.eye = light_};  // the light orbits the origin the same way
    l.orbit(-dx * 0.01f, dy * 0.01f);
    light_ = l.eye;
  }
}

void Viewer::onCursor(double x, double y) {
  cursorX_ = x;
  cursorY_ = y;
}

void Viewer::onScroll(double dy) {
  if (uiVisible_ && ImGui::GetIO().WantCaptureMouse) return;
  makeCameraExplicit();
  camera_.zoom(std::pow(0.9f, float(dy)));
}

void Viewer::onKey(int key, int action) {
  if (action != GLFW_PRESS && action != GLFW_REPEAT) return;
  if (uiVisible_ && ImGui::GetIO().WantCaptureKeyboard) return;
  OrbitCamera l{.eye = light_};
  switch (key) {
    case GLFW_KEY_F12:
    case GLFW_KEY_P:
      screenshotRequested_ = true;
      break;
    case GLFW_KEY_H:
    case GLFW_KEY_F1:
      uiVisible_ = !uiVisible_;
      break;
    case GLFW_KEY_ESCAPE:
      glfwSetWindowShouldClose(window_.handle(), GLFW_TRUE);
      break;
    case GLFW_KEY_LEFT:
      l.orbit(-0.1f, 0.0f);
      break;
    case GLFW_KEY_RIGHT:
      l.orbit(0.1f, 0.0f);
      break;
    case GLFW_KEY_UP:
      l.orbit(0.0f, 0.1f);
      break;
    case GLFW_KEY_DOWN:
      l.orbit(0.0f, -0.1f);
      break;
    default:
      break;
  }
  light_ = l.eye;
}

void Viewer::onDrop(const std::string& path) {
  options_.scene.showGltf = true;
  options_.scene.gltfPath = path;
}

bool Viewer::saveScreenshot(const std::string& path) {
  if (Status s = writeImage(path, pixels_); !s) {
    info_.message = s.error().message;
    std::fprintf(stderr, "wrinkle-viewer: error: %s\n", s.error().message.c_str());
    return false;
  }
  info_.message = "saved " + path;
  std::printf("wrinkle-viewer: wrote %s (%dx%d)\n", path.c_str(), pixels_.width, pixels_.height);
  return true;
}

void Viewer::applySetting(const std::string& key, const std::string& value) {
  // parseScript checked every value.
  SceneSettings& s = options_.scene;
  if (key == "shape") {
    s.shape = *parseShape(value);
    s.showGltf = false;
  } else if (key == "method") {
    s.method = value;
  } else if (key == "height") {
    s.height = *parseHeightFunction(value);
  } else if (key == "normal-map-format") {
    s.normalMapFormat = *parseNormalMapFormat(value);
  } else if (key == "amplitude") {
    s.amplitude = std::stof(value);
  } else if (key == "frequency") {
    s.frequency = std::stof(value);
  } else if (key == "light") {
    light_ = *parseVec3("light", value);
  } else if (key == "orbit") {
    const glm::vec3 yawPitch = *parseVec3("orbit", value + ",0");
    makeCameraExplicit();
    camera_.orbit(yawPitch.x, yawPitch.y);
  } else if (key == "zoom") {
    makeCameraExplicit();
    camera_.zoom(std::stof(value));
  }
}

std::string Viewer::commandLine(const std::string& out) const {
  ViewState view;
  const VkExtent2D size = target_ ? VkExtent2D{target_->desc().width, target_->desc().height}
                                  : presenter_.framebufferSize();
  view.width = size.width;
  view.height = size.height;
  if (cameraChosen_ && camera_.explicitEye) {
    view.eye = camera_.eye;
    view.target = camera_.target;
    view.fov = camera_.fov;
  }
  // A procedural scene's light is always stated; a file's only when it was moved or given.
  const bool given =
      options_.given.given.count("--light") || options_.given.given.count("--light-dir");
  if (scene_ && (!built_.showGltf || given || light_ != scene_->light.position)) {
    view.light = light_;
    view.directionalLight = scene_->light.directional;
  }
  return renderCommandLine(options_.given, built_, view, out);
}

void Viewer::runScript() {
  for (const ScriptStep& step : options_.script) {
    if (step.frame != frame_) continue;
    switch (step.action) {
      case ScriptStep::Action::Resize:
        glfwSetWindowSize(window_.handle(), step.width, step.height);
        break;
      case ScriptStep::Action::Iconify:
        glfwIconifyWindow(window_.handle());
        break;
      case ScriptStep::Action::Restore:
        glfwRestoreWindow(window_.handle());
        break;
      case ScriptStep::Action::Set:
        applySetting(step.key, step.value);
        break;
    }
  }
}

// The soak's figure (tests/soak/viewer_soak.sh): flushed at once, a pipe reads it while this runs.
static void printStats(int frame) {
  std::printf("wrinkle-viewer: stats: frame %d, live Vulkan objects %s\n", frame,
              liveVulkanObjectsSummary().c_str());
  std::fflush(stdout);
}

int Viewer::run() {
  // The scene of the command line must load: a run that shows (or saves) another one would
  // pass for a success. Files dropped later are reported in the panel instead.
  if (Status s = rebuildScene(); !s) {
    std::fprintf(stderr, "wrinkle-viewer: error: %s\n", s.error().message.c_str());
    return 2;
  }
  GLFWwindow* w = window_.handle();
  int idle = 0;  // loop turns without a frame, to end a scripted run whose window never shows
  auto frameStart = Clock::now();
  while (!glfwWindowShouldClose(w)) {
    glfwPollEvents();
    runScript();
    const VkExtent2D size = presenter_.framebufferSize();
    if (size.width == 0 || size.height == 0) {
      // Minimized: nothing to render or present until the window comes back.
      glfwWaitEventsTimeout(0.05);
      if (options_.frames > 0 && ++idle > 200) break;
      if (options_.frames > 0 && idle % 20 == 0) ++frame_;  // let a script restore the window
      continue;
    }
    handleMouse();
    if (!(options_.scene == built_)) {
      if (Status s = rebuildScene(); !s) {
        info_.message = s.error().message;
        std::fprintf(stderr, "wrinkle-viewer: %s\n", s.error().message.c_str());
        options_.scene = built_;  // keep showing what was there
      } else {
        info_.message.clear();
      }
    }
    // Pixels on the CPU only for a screenshot: the window is fed on the GPU.
    const bool lastScripted = options_.frames > 0 && frame_ + 1 == options_.frames;
    const bool readback = screenshotRequested_ || (lastScripted && !options_.screenshot.empty());
    const auto renderStart = Clock::now();
    if (Status s = renderFrame(size, readback); !s) {
      std::fprintf(stderr, "wrinkle-viewer: error: %s\n", s.error().message.c_str());
      return 1;
    }
    const double renderMs = msSince(renderStart);

    ImGui_ImplVulkan_NewFrame();
    ImGui_ImplGlfw_NewFrame();
    ImGui::NewFrame();
    if (uiVisible_) {
      info_.renderMs = mean(renderTimes_);
      info_.frameMs = mean(frameTimes_);
      info_.validationMessages = window_.context().validationMessageCount();
      info_.command = commandLine("frame.png");
      glm::vec3 light = light_;
      drawPanel(options_.scene, light, info_);
      light_ = light;
    }
    ImGui::Render();
    const Presenter::GpuImage frame{target_->colorImage(), target_->desc().colorFormat, size.width,
                                    size.height};
    auto shown = presenter_.present(frame, uiVisible_ ? ImGui::GetDrawData() : nullptr);
    if (!shown) {
      std::fprintf(stderr, "wrinkle-viewer: error: %s\n", shown.error().message.c_str());
      return 1;
    }
    if (screenshotRequested_) {
      screenshotRequested_ = false;
      char name[64];
      std::snprintf(name, sizeof(name), "wrinkle-viewer-%03d.png", screenshotCount_++);
      saveScreenshot(name);
    }
    const double frameMs = msSince(frameStart);
    frameStart = Clock::now();
    for (auto [list, all, value] : {std::tuple{&frameTimes_, &allFrameTimes_, frameMs},
                                    std::tuple{&renderTimes_, &allRenderTimes_, renderMs}}) {
      list->push_back(value);
      if (list->size() > 30) list->pop_front();
      all->push_back(value);
    }
    ++frame_;
    idle = 0;
    if (options_.statsEvery > 0 && frame_ % options_.statsEvery == 0) printStats(frame_);
    if (options_.frames > 0 && frame_ >= options_.frames) break;
  }
  vkDeviceWaitIdle(window_.context().device());
  if (options_.statsEvery > 0) printStats(frame_);
  // A run that ended before its last scripted frame (a window that never came back from being
  // minimized) saves the last frame it rendered, read back now.
  if (!options_.screenshot.empty() && pixelsFrame_ != frame_ - 1 && target_) {
    if (Status s = renderFrame({target_->desc().width, target_->desc().height}, true); !s) {
      std::fprintf(stderr, "wrinkle-viewer: error: %s\n", s.error().message.c_str());
      return 1;
    }
  }
  // main() checked the folder before the window opened; a write that fails now is the run's.
  const bool saved = options_.screenshot.empty() || saveScreenshot(options_.screenshot);
  const VkExtent2D size = presenter_.framebufferSize();
  std::printf(
      "wrinkle-viewer: %d frames at %ux%u on %s, %s; median frame %.2f ms, offscreen render "
      "%.2f ms; %d swapchain (re)creations\n",
      frame_, size.width, size.height, info_.deviceName.c_str(), info_.presentMode.c_str(),
      median(allFrameTimes_), median(allRenderTimes_), presenter_.recreations());
  std::printf("wrinkle-viewer: the last frame offscreen: %s\n", commandLine("frame.png").c_str());
  const std::size_t messages = window_.context().validationMessageCount();
  if (messages > 0) {
    std::fprintf(stderr, "wrinkle-viewer: %zu validation messages (see above)\n", messages);
    return 1;
  }
  return saved ? 0 : 1;
}

}  // namespace wrinkle::samples
