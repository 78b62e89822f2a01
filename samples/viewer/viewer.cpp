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
  info_.presentMode = presenter.presentPathName();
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

Result<SceneOptions> Viewer::sceneOptionsFor(const SceneSettings& s, const std::string& methodName,
                                             DebugView view) const {
  const VkExtent2D size = presenter_.framebufferSize();
  // The options as given, with the panel's edits on top: one scene builder for every front end.
  SceneOptions o = options_.base;
  o.gltfPath = s.showGltf ? s.gltfPath : std::string();
  auto method = parseBumpMethod(methodName);
  if (!method) return method.error();
  ProceduralSceneDesc& d = o.procedural;
  d.shape = s.shape;
  d.method = *method;
  d.height = {.function = s.height, .amplitude = s.amplitude, .frequency = s.frequency};
  d.normalMapFormat = s.normalMapFormat;
  d.debugView = view;
  d.debugScaleDeg = s.debugScale;
  d.bumpSampling = s.sampling.value_or(TextureSampling::Trilinear);
  d.precision = s.precision;
  d.heightFilter = s.heightFilter;
  d.displacement = s.displacement;
  d.displacedSegments = s.displacedSegments;
  d.normalMapSize = s.normalMapSize;
  d.aspect = size.height ? float(size.width) / float(size.height) : 1.0f;
  o.methodGiven = s.methodSet;
  o.samplingGiven = s.sampling.has_value();
  o.normalScale = s.normalScale.value_or(1.0f);
  o.normalScaleGiven = s.normalScale.has_value();
  return o;
}

Result<std::unique_ptr<GpuScene>> Viewer::makeGpuScene(const SceneSettings& s, const std::string& method,
                                                       DebugView view, const TargetFormats& formats) {
  auto o = sceneOptionsFor(s, method, view);
  if (!o) return o.error();
  auto scene = buildScene(*o);
  if (!scene) return scene.error();
  return GpuScene::create(window_.context(), compiler_, *scene, formats);
}

Status Viewer::rebuildScene() {
  const SceneSettings& s = options_.scene;
  auto o = sceneOptionsFor(s, s.method, s.debugView);
  if (!o) return o.error();
  std::vector<std::string> warnings;
  auto scene = buildScene(*o, &warnings);
  for (const std::string& w : warnings) warn(w);
  if (!scene) return scene.error();
  // The angle-error view's numbers are read from its AOV (degrees per pixel).
  ensureTarget(presenter_.framebufferSize(), s.debugView == DebugView::AngleError);
  auto gs = GpuScene::create(window_.context(), compiler_, *scene, {target_->colorFormats(), kDepthFormat});
  if (!gs) return gs.error();
  if (Status st = rebuildSplit(s); !st) return st;
  const bool firstScene = !scene_;
  scene_ = std::make_unique<Scene>(std::move(*scene));
  gpuScene_ = std::move(*gs);
  built_ = s;
  info_.angleError.reset();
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

Status Viewer::rebuildSplit(const SceneSettings& s) {
  std::unique_ptr<GpuScene> right, errorLeft, errorRight;
  if (!s.splitMethod.empty()) {
    auto r = makeGpuScene(s, s.splitMethod, s.debugView, {target_->colorFormats(), kDepthFormat});
    if (!r) return Error{"split view, right side: " + r.error().message};
    right = std::move(*r);
    // Each side's error against the exact normal, from the angle-error view (procedural scenes).
    if (!s.showGltf) {
      if (!errorTarget_) {
        const VkExtent2D size = presenter_.framebufferSize();
        errorTarget_ = std::make_unique<OffscreenTarget>(
            window_.context(), OffscreenDesc{.width = size.width, .height = size.height, .normalAov = true});
      }
      const TargetFormats formats{errorTarget_->colorFormats(), kDepthFormat};
      auto l = makeGpuScene(s, s.method, DebugView::AngleError, formats);
      auto e = makeGpuScene(s, s.splitMethod, DebugView::AngleError, formats);
      if (!l) return Error{"split view, left side's error: " + l.error().message};
      if (!e) return Error{"split view, right side's error: " + e.error().message};
      errorLeft = std::move(*l);
      errorRight = std::move(*e);
    }
  }
  right_ = std::move(right);
  errorLeft_ = std::move(errorLeft);
  errorRight_ = std::move(errorRight);
  for (auto& times : sideMs_) times.clear();
  for (SplitSide& side : sides_) side = {};
  sides_[0].method = s.method;
  sides_[1].method = s.splitMethod;
  return {};
}

std::uint32_t Viewer::dividerColumn(std::uint32_t width) const {
  const auto column = std::uint32_t(std::lround(double(splitAt_) * width));
  return std::clamp<std::uint32_t>(column, 1, std::max(width, 2u) - 1);
}

OffscreenDesc Viewer::targetDesc(VkExtent2D size, bool normalAov) const {
  // In the swapchain's own format (B8G8R8A8_SRGB or R8G8B8A8_SRGB), each frame reaches the
  // window by a copy, not a blit; the pixels (sRGB codes) are the same either way.
  return {.width = size.width,
          .height = size.height,
          .normalAov = normalAov,
          .colorFormat = presenter_.format()};
}

void Viewer::ensureTarget(VkExtent2D size, bool normalAov) {
  const OffscreenDesc want = targetDesc(size, normalAov);
  if (target_ && target_->desc().width == want.width && target_->desc().height == want.height &&
      target_->desc().normalAov == want.normalAov)
    return;
  // The frames in flight may still copy from the old target.
  if (target_) VK_CHECK(vkDeviceWaitIdle(window_.context().device()));
  target_ = std::make_unique<OffscreenTarget>(window_.context(), want);
}

void Viewer::recordSides(VkCommandBuffer cmd, const OffscreenTarget& target, const GpuScene& left,
                         const GpuScene* right) const {
  if (!right) {
    left.record(cmd);
    return;
  }
  // The sides share the viewport (the whole frame) and split the scissor at the divider, so each
  // side's pixels are the ones its method's frame has there.
  const std::uint32_t w = target.desc().width, h = target.desc().height, d = dividerColumn(w);
  const VkRect2D sides[2] = {{{0, 0}, {d, h}}, {{std::int32_t(d), 0}, {w - d, h}}};
  const GpuScene* scenes[2] = {&left, right};
  for (std::uint32_t i = 0; i < 2; ++i) {
    vkCmdSetScissor(cmd, 0, 1, &sides[i]);
    scenes[i]->record(cmd);
  }
}

void Viewer::recordSideTimes(VkCommandBuffer cmd, glm::vec4 background) const {
  // Each side's whole frame in a pass of its own between timestamps, as renderOffscreen() times a
  // frame: timestamps between draws inside one pass do not see the rasterization (lavapipe bins
  // the draws and rasterizes them when the pass ends).
  vkCmdResetQueryPool(cmd, queries_.get(), 0, 4);
  const GpuScene* scenes[2] = {gpuScene_.get(), right_.get()};
  for (std::uint32_t i = 0; i < 2; ++i) {
    vkCmdWriteTimestamp2(cmd, VK_PIPELINE_STAGE_2_TOP_OF_PIPE_BIT, queries_.get(), 2 * i);
    timingTarget_->beginRendering(cmd, background);
    scenes[i]->record(cmd);
    timingTarget_->endRendering(cmd);
    vkCmdWriteTimestamp2(cmd, VK_PIPELINE_STAGE_2_BOTTOM_OF_PIPE_BIT, queries_.get(), 2 * i + 1);
  }
}

void Viewer::readSideTimes() {
  std::uint64_t ticks[4] = {};
  VK_CHECK(vkGetQueryPoolResults(window_.context().device(), queries_.get(), 0, 4, sizeof(ticks), ticks,
                                 sizeof(std::uint64_t), VK_QUERY_RESULT_64_BIT | VK_QUERY_RESULT_WAIT_BIT));
  const double period = window_.context().capabilities().timestampPeriodNs * 1e-6;
  for (int i = 0; i < 2; ++i) {
    sideMs_[i].push_back(double(ticks[2 * i + 1] - ticks[2 * i]) * period);
    if (sideMs_[i].size() > 10) sideMs_[i].pop_front();
    sides_[i].gpuMs = mean(sideMs_[i]);
  }
}

Status Viewer::renderFrame(VkExtent2D size, bool readback) {
  Context& ctx = window_.context();
  ensureTarget(size, built_.debugView == DebugView::AngleError);
  // The angle-error view's numbers: from its AOV, read back every tenth frame (and with pixels).
  const bool stats = target_->desc().normalAov && (readback || frame_ % 10 == 0 || !info_.angleError);
  readback = readback || stats;
  // The split view's errors, every tenth frame too, in a target of the frame's size.
  const bool errors = errorLeft_ && (readback || frame_ % 10 == 0 || !sides_[0].error);
  if (errors && (errorTarget_->desc().width != size.width || errorTarget_->desc().height != size.height)) {
    VK_CHECK(vkDeviceWaitIdle(ctx.device()));
    errorTarget_ = std::make_unique<OffscreenTarget>(
        ctx, OffscreenDesc{.width = size.width, .height = size.height, .normalAov = true});
  }
  // Each side's GPU time, every fifth frame, in a target like the frame's.
  const bool timed = right_ && ctx.capabilities().timestamps && frame_ % 5 == 0;
  if (timed && (!timingTarget_ || !(timingTarget_->desc().width == size.width &&
                                    timingTarget_->desc().height == size.height &&
                                    timingTarget_->desc().normalAov == target_->desc().normalAov))) {
    VK_CHECK(vkDeviceWaitIdle(ctx.device()));
    timingTarget_ = std::make_unique<OffscreenTarget>(ctx, target_->desc());
  }
  if (timed && !queries_) {
    VkQueryPoolCreateInfo qi{.sType = VK_STRUCTURE_TYPE_QUERY_POOL_CREATE_INFO,
                             .queryType = VK_QUERY_TYPE_TIMESTAMP,
                             .queryCount = 4};
    VK_CHECK(vkCreateQueryPool(ctx.device(), &qi, nullptr, queries_.receive(ctx.device())));
  }
  const float aspect = float(size.width) / float(size.height);
  Scene& scene = *scene_;
  Light light = scene.light;
  light.position = light_;
  const Camera camera = currentCamera(aspect);
  for (GpuScene* gs : {gpuScene_.get(), right_.get(), errorLeft_.get(), errorRight_.get()})
    if (gs) gs->updateUniforms(camera, light);
  // The offscreen pass is waited on here, so the uniforms are never in use when the next frame
  // writes them. The presenter's blit to the window follows in its own submission; the next
  // frame's pass waits for that blit before it clears the target (OffscreenTarget's barriers).
  Status s = ctx.submitAndWait([&](VkCommandBuffer cmd) {
    target_->beginRendering(cmd, scene.background);
    recordSides(cmd, *target_, *gpuScene_, right_.get());
    target_->endRendering(cmd);
    if (timed) recordSideTimes(cmd, scene.background);
    if (readback) target_->copyToReadback(cmd);
    if (errors) {
      errorTarget_->beginRendering(cmd, scene.background);
      recordSides(cmd, *errorTarget_, *errorLeft_, errorRight_.get());
      errorTarget_->endRenderingAndCopy(cmd);
    }
  });
  if (!s) return s;
  if (timed) readSideTimes();
  if (readback) {
    pixels_ = target_->readColor();
    pixelsFrame_ = frame_;
  }
  if (stats) info_.angleError = angleErrorStats(target_->readNormals());
  if (!target_->desc().normalAov) info_.angleError.reset();
  if (errors) {
    const ImageData degrees = errorTarget_->readNormals();
    const int d = int(dividerColumn(size.width));
    sides_[0].error = angleErrorStats(degrees, 0, d);
    sides_[1].error = angleErrorStats(degrees, d, int(size.width));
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
  const bool leftDown = glfwGetMouseButton(window_.handle(), GLFW_MOUSE_BUTTON_LEFT) == GLFW_PRESS;
  if (!leftDown) draggingDivider_ = false;
  if (uiVisible_ && ImGui::GetIO().WantCaptureMouse && !draggingDivider_) return;
  // The split view's divider moves with a drag that starts on it (within 6 pixels).
  int windowWidth = 0, windowHeight = 0;
  glfwGetWindowSize(window_.handle(), &windowWidth, &windowHeight);
  if (right_ && leftDown && windowWidth > 0) {
    if (!draggingDivider_ && std::abs(float(x) - splitAt_ * float(windowWidth)) <= 6.0f) draggingDivider_ = true;
    if (draggingDivider_) {
      splitAt_ = std::clamp(float(x) / float(windowWidth), 0.0f, 1.0f);
      return;
    }
  }
  if (leftDown && (dx != 0 || dy != 0)) {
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
    s.methodSet = true;
  } else if (key == "height") {
    s.height = *parseHeightFunction(value);
  } else if (key == "normal-map-format") {
    s.normalMapFormat = *parseNormalMapFormat(value);
  } else if (key == "sampling") {
    s.sampling = *parseTextureSampling(value);
  } else if (key == "precision") {
    s.precision = *parseShadingPrecision(value);
  } else if (key == "normal-scale") {
    s.normalScale = std::stof(value);
  } else if (key == "height-filter") {
    s.heightFilter = *parseHeightFilter(value);
  } else if (key == "displacement") {
    s.displacement = *parseDisplacement(value);
  } else if (key == "displaced-segments") {
    s.displacedSegments = std::stoi(value);
  } else if (key == "normal-map-size") {
    s.normalMapSize = std::stoi(value);
  } else if (key == "split") {
    s.splitMethod = value == "off" ? std::string() : value;
  } else if (key == "split-at") {
    splitAt_ = std::clamp(std::stof(value), 0.0f, 1.0f);
  } else if (key == "debug-view") {
    s.debugView = *parseDebugView(value);
  } else if (key == "debug-scale") {
    s.debugScale = std::stof(value);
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

std::string Viewer::commandLine(const std::string& out, bool rightSide) const {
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
  SceneSettings shown = built_;
  if (rightSide) {
    shown.method = built_.splitMethod;
    shown.methodSet = true;
  }
  return renderCommandLine(options_.given, shown, view, out);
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
      if (renderStart - timesShown_ >= std::chrono::milliseconds(250)) {
        info_.renderMs = mean(renderTimes_);
        info_.frameMs = mean(frameTimes_);
        timesShown_ = renderStart;
      }
      info_.validationMessages = window_.context().validationMessageCount();
      info_.command = commandLine("frame.png");
      info_.rightCommand = right_ ? commandLine("right.png", true) : std::string();
      glm::vec3 light = light_;
      drawPanel(options_.scene, light, splitAt_, info_);
      light_ = light;
      if (right_) {
        int windowWidth = 0, windowHeight = 0;
        glfwGetWindowSize(w, &windowWidth, &windowHeight);
        drawSplitLabels(splitAt_ * float(windowWidth), sides_[0], sides_[1]);
      }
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
  std::printf("wrinkle-viewer: the panel was shown on %d frames and drawn anew on %d of them\n",
              presenter_.panelFrames(), presenter_.panelRedraws());
  if (right_) {
    // The split view: the left side is the frame above, the right one this (columns from the divider).
    std::printf("wrinkle-viewer: the right side offscreen: %s\n", commandLine("right.png", true).c_str());
    std::printf("wrinkle-viewer: divider at column %u of %u\n", dividerColumn(target_->desc().width),
                target_->desc().width);
    for (const SplitSide& side : sides_)
      std::printf("wrinkle-viewer: split side %s: GPU %.3f ms (its whole frame, mean of the last 10 timings), error mean %.4f, "
                  "p95 %.4f degrees\n",
                  side.method.c_str(), side.gpuMs, side.error ? side.error->mean : NAN,
                  side.error ? side.error->p95 : NAN);
  }
  const std::size_t messages = window_.context().validationMessageCount();
  if (messages > 0) {
    std::fprintf(stderr, "wrinkle-viewer: %zu validation messages (see above)\n", messages);
    return 1;
  }
  return saved ? 0 : 1;
}

}  // namespace wrinkle::samples
