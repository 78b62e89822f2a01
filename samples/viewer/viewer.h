// wrinkle-viewer: the engine's scene in a window. Every frame is rendered by the engine into its
// OffscreenTarget (the same RGBA8 sRGB target `wrinkle render` writes) and blitted 1:1 onto the
// swapchain image by the Presenter on the GPU, so the window is byte for byte the offscreen render.
#pragma once

#include <chrono>
#include <deque>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <glm/glm.hpp>

#include "cli/scene_options.h"
#include "command_line.h"
#include "gpu/device_handle.h"
#include "gpu/offscreen.h"
#include "gpu/shader_compiler.h"
#include "presenter.h"
#include "render/angle_stats.h"
#include "render/renderer.h"
#include "scene/height.h"
#include "scene/procedural_scene.h"
#include "window.h"

namespace wrinkle::samples {

/// What the panel edits; a change rebuilds the GpuScene.
struct SceneSettings {
  ShapeKind shape = ShapeKind::Sphere;  // the procedural scene, when no glTF file is shown
  bool showGltf = false;
  std::string gltfPath;
  std::string method = "normal-map";
  HeightFunction height = HeightFunction::Bumps;
  float amplitude = ProceduralSceneDesc{}.height.amplitude;
  float frequency = ProceduralSceneDesc{}.height.frequency;
  NormalMapFormat normalMapFormat = NormalMapFormat::Rgb8;
  DebugView debugView = DebugView::None;  // what the frame shows instead of the lit colour
  float debugScale = Material{}.debugScaleDeg;
  // The method's options (as `wrinkle render` names them). For a glTF scene the method, the
  // sampling and the normal-map scale replace the file's own only when set.
  bool methodSet = false;
  std::optional<TextureSampling> sampling;
  std::optional<float> normalScale;
  ShadingPrecision precision = ShadingPrecision::Fp32;
  HeightFilter heightFilter = HeightFilter::Central;
  Displacement displacement = Displacement::Mesh;
  int displacedSegments = ProceduralSceneDesc{}.displacedSegments;
  int normalMapSize = ProceduralSceneDesc{}.normalMapSize;
  // The split view: when set, the right side of the divider shows this method (the left `method`).
  std::string splitMethod;
  bool operator==(const SceneSettings&) const = default;
};

/// One scripted step for tests: at frame `frame`, resize the window, (de)iconify it, or set what
/// the panel or the mouse sets (Set: `key` is shape, method, height, amplitude, frequency,
/// normal-map-format, debug-view, debug-scale, sampling, precision, normal-scale, height-filter,
/// displacement, displaced-segments, normal-map-size, split (the right side's method, or off),
/// split-at (the divider, a fraction of the width), light (x,y,z), orbit (yaw,pitch in radians) or
/// zoom (a factor)).
struct ScriptStep {
  int frame = 0;
  enum class Action { Resize, Iconify, Restore, Set } action = Action::Resize;
  int width = 0, height = 0;
  std::string key, value;
};
/// "FRAME:WxH", "FRAME:iconify", "FRAME:restore" or "FRAME:KEY=VALUE", comma-separated
/// (script.cpp).
Result<std::vector<ScriptStep>> parseScript(const std::string& text);

struct ViewerOptions {
  SceneOptionValues given;  // the scene options as typed, for the equivalent command line
  SceneOptions base;        // every scene option as given (cli/scene_options.h)
  SceneSettings scene;      // the part of it the panel edits
  int frames = 0;           // 0: until the window closes
  std::string screenshot;
  std::vector<ScriptStep> script;
  bool showUi = true;
  int statsEvery = 0;  // > 0: a "stats:" line (live Vulkan objects) every N frames and at exit
};

/// The orbit camera: the eye moves on a sphere around the target. Until the user moves it, the
/// shape's default camera (the one `wrinkle render` uses) is shown unchanged.
struct OrbitCamera {
  bool explicitEye = false;
  glm::vec3 eye{0.0f, 0.0f, 3.2f};
  glm::vec3 target{0.0f};
  float fov = 40.0f;
  void orbit(float dYaw, float dPitch);
  void zoom(float factor);
};

/// What the panel shows besides the settings.
struct PanelInfo {
  std::string deviceName;
  std::string presentMode;
  std::vector<std::string> methods;
  double frameMs = 0, renderMs = 0;
  std::size_t validationMessages = 0;
  std::string message;  // the last error or notice
  std::string command;  // the `wrinkle render` command line of what is shown
  std::optional<AngleStats> angleError;  // the angle-error view's frame (render/angle_stats.h)
  std::string rightCommand;              // the split view's right side
  float splitAt = 0.5f;                  // the divider, a fraction of the width
};

/// One side of the split view, as its label shows it.
struct SplitSide {
  std::string method;
  double gpuMs = -1;                // mean GPU time of its whole frame (timestamps); < 0: none
  std::optional<AngleStats> error;  // against the exact normal, over its pixels
};

/// Draws the panel; returns true when `settings` changed. `light` and the divider may be dragged
/// too.
bool drawPanel(SceneSettings& settings, glm::vec3& light, float& splitAt, const PanelInfo& info);
/// The split view's divider and each side's label, over the frame (not in screenshots).
void drawSplitLabels(float dividerX, const SplitSide& left, const SplitSide& right);

class Viewer {
 public:
  Viewer(Window& window, Presenter& presenter, ViewerOptions options);
  /// Runs until the window closes or the scripted frames are done; returns the exit code.
  int run();
  /// Called from GLFW callbacks.
  void onScroll(double dy);
  void onCursor(double x, double y);
  void onKey(int key, int action);
  void onDrop(const std::string& path);

 private:
  Status rebuildScene();
  /// The scene options of `s` with `method` and `view` (one scene builder for every front end).
  Result<SceneOptions> sceneOptionsFor(const SceneSettings& s, const std::string& method, DebugView view) const;
  /// A GpuScene of `s` with `method` and `view`, for attachments of `formats`.
  Result<std::unique_ptr<GpuScene>> makeGpuScene(const SceneSettings& s, const std::string& method,
                                                 DebugView view, const TargetFormats& formats);
  /// The split view's scenes (right side; each side's angle error) for settings `s`.
  Status rebuildSplit(const SceneSettings& s);
  /// The divider's column in a frame `width` pixels wide: both sides at least one column.
  std::uint32_t dividerColumn(std::uint32_t width) const;
  /// Records the frame's draws into the begun pass of `target` (both sides when split).
  void recordSides(VkCommandBuffer cmd, const OffscreenTarget& target, const GpuScene& left,
                   const GpuScene* right) const;
  /// Records each side's whole frame into timingTarget_, between timestamps.
  void recordSideTimes(VkCommandBuffer cmd, glm::vec4 background) const;
  void readSideTimes();
  OffscreenDesc targetDesc(VkExtent2D size, bool normalAov) const;
  /// The target for frames of `size` with or without the normal AOV, made anew where it differs.
  void ensureTarget(VkExtent2D size, bool normalAov);
  /// Renders into target_ (left in TRANSFER_SRC_OPTIMAL for the presenter's blit); with
  /// `readback` also copies it into pixels_ (for a screenshot).
  Status renderFrame(VkExtent2D size, bool readback);
  void handleMouse();
  void makeCameraExplicit();
  void runScript();
  void applySetting(const std::string& key, const std::string& value);
  /// The `wrinkle render` command line that writes the frame shown now to `out`.
  /// With `rightSide`: the split view's right side's.
  std::string commandLine(const std::string& out, bool rightSide = false) const;
  Camera currentCamera(float aspect) const;
  bool saveScreenshot(const std::string& path);  // false (and reported) when it cannot be written

  Window& window_;
  Presenter& presenter_;
  ViewerOptions options_;
  ShaderCompiler compiler_;
  SceneSettings built_;  // what gpuScene_ was built from
  std::unique_ptr<Scene> scene_;
  std::unique_ptr<GpuScene> gpuScene_;
  std::unique_ptr<OffscreenTarget> target_;
  // The split view: the right side's scene, each side's angle-error scene (procedural scenes) and
  // the target they are drawn into; the target each side's frame is timed in, and the timestamps.
  std::unique_ptr<GpuScene> right_, errorLeft_, errorRight_;
  std::unique_ptr<OffscreenTarget> errorTarget_, timingTarget_;
  UniqueQueryPool queries_;
  bool timesWritten_ = false;
  std::deque<double> sideMs_[2];
  SplitSide sides_[2];
  float splitAt_ = 0.5f;
  bool draggingDivider_ = false;
  ImageData pixels_;      // the last frame read back (screenshots only)
  int pixelsFrame_ = -1;  // the frame pixels_ holds
  OrbitCamera camera_;
  glm::vec3 light_{0.0f};
  PanelInfo info_;
  bool cameraChosen_ = false;  // the camera is the user's (options, mouse, script), not the scene's
  bool uiVisible_ = true;
  bool screenshotRequested_ = false;
  int screenshotCount_ = 0;
  int frame_ = 0;
  double lastX_ = 0, lastY_ = 0;      // the cursor when the last frame handled it
  double cursorX_ = 0, cursorY_ = 0;  // the cursor as its callback last reported it
  std::deque<double> frameTimes_, renderTimes_;
  // When the panel's times last changed: they change 4 times a second, not every frame, so
  // they can be read and the panel is not drawn anew for every frame (panel_layer.h).
  std::chrono::steady_clock::time_point timesShown_{};
  std::vector<double> allFrameTimes_, allRenderTimes_;
};

}  // namespace wrinkle::samples
