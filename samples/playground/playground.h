// wrinkle-playground: the pieces main.cpp (--once) and window.cpp (the window) share.
#pragma once

#include <sys/types.h>

#include <chrono>
#include <iterator>
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "cli/front_end.h"
#include "cli/scene_options.h"
#include "core/error.h"
#include "gpu/shader_compiler.h"
#include "image/normal_error.h"
#include "scene/procedural_scene.h"
#include "worker.h"
#include "worker_client.h"

namespace wrinkle::playground {

// The front ends' exit codes (cli/front_end.h) by what they mean here.
using wrinkle::kExitOk;
constexpr int kExitRenderFailed = kExitFailure;
constexpr int kExitCompileError = kExitBadInput;  // also bad options and no display

/// The scene options the playground honours (cli/scene_options.h): its scene is the user's height
/// on a procedural shape, drawn by any method of the ladder with its options; no height or glTF
/// options.
constexpr unsigned kPlaygroundSceneOptions = kShapeOptions | kMethodOptions | kCameraOptions |
                                             kOrthoOption | kLightOptions | kSizeOption |
                                             kDeviceOptions | kValidationOptions;

/// The ladder the playground runs the user's height through (the panel, `--compare all`),
/// cheapest first; the last, `exact`, is the reference each is measured against (its cost shows
/// what the ground truth takes).
constexpr BumpMethod kLadder[] = {BumpMethod::Flat,          BumpMethod::BlinnHeight,
                                  BumpMethod::BlinnAnalytic, BumpMethod::NormalMap,
                                  BumpMethod::NormalMapCotangent, BumpMethod::SurfaceGradient,
                                  BumpMethod::Displaced,     BumpMethod::Exact};

/// The SPIR-V the window's and the worker's compilers keep in memory. Every edit of the user's
/// file makes new keys, so an unbounded cache grew by each version's shaders for as long as the
/// playground ran; one version's whole ladder is 12 shaders of about 150 KB (ripples.glsl), so
/// this keeps the last several versions and forgets older ones (read from disk if they come back).
constexpr std::size_t kSpirvMemoryCacheBytes = std::size_t(1) << 20;

/// The heat map's colour where no geometry is.
constexpr glm::u8vec3 kHeatBackground{20, 20, 26};

struct Args {
  std::string file;
  SceneOptionValues scene{.shape = "plane",
                          .method = "blinn-height",
                          .normalMapSize = 256,
                          .displacement = "tessellation",
                          .size = "512x512"};
  // Per measurement: the method drawn 2 + --timed-frames times (a warm-up, the timed frames and
  // the first, whose pipelines lavapipe compiles) and the reference once; the displaced method at
  // 512x512 takes 2 to 3 s of that on two loaded cores.
  int deadlineMs = 10000;
  bool once = false;
  std::string out;
  std::string watchOut;
  std::string errorOut;    // --once: the heat map of the angle to the reference
  std::string normalsOut;  // --once: FOLDER for METHOD.exr and METHOD-reference.exr
  std::string compare;     // --once: more methods to measure ("all": the ladder)
  std::string view = "shaded";  // the window's image: shaded or error
  float errorScale = 1.0f;      // degrees at the heat map's white
  float step = HeightDesc{}.step, referenceStep = HeightDesc{}.referenceStep;
  int timedFrames = 3;
  int frames = 0;
  bool noVsync = false;
  bool worker = false;
  bool stats = false;  // window: a "stats:" line after each render (a soak's figure)
  int workerHeapBudgetMiB = 0;  // window: restart the idle worker past it; 0: from the warm-up
};

/// Compiles, in this process, every shader the worker will draw the user's height with: the
/// engine's variants for the methods' scenes and their references (render/renderer.h,
/// compileSceneShaders), the user's file behind an #include. Compile errors come back as
/// "error: FILE:LINE: message" lines with FILE as the user gave it.
class ShaderBuilder {
 public:
  explicit ShaderBuilder(std::filesystem::path userFile);
  Status build(const RenderRequest& request, const std::vector<BumpMethod>& methods);
  const std::filesystem::path& userFile() const { return userFile_; }
  /// The file as the engine includes it (absolute, normalized): what requests carry.
  std::string absoluteFile() const;

 private:
  std::filesystem::path userFile_;
  ShaderCompiler compiler_;
};

/// "all" (kLadder) or a comma-separated list of method names.
Result<std::vector<BumpMethod>> parseMethodList(const std::string& list);
/// The scene of a request: the user's height (HeightFunction::Shader, `file`) on the request's
/// shape with its method and options. A normal-map method's map is not in it yet: the worker
/// bakes it on the GPU.
ProceduralSceneDesc sceneDesc(const RenderRequest& request, const std::filesystem::path& file);
/// The reference of `desc`: the exact normal of the displaced surface, on the same geometry.
ProceduralSceneDesc referenceDesc(ProceduralSceneDesc desc);
bool readsNormalMap(BumpMethod method);

/// "error METHOD: mean A p95 B max C deg over N px; gpu T ms", the line --once prints per method.
std::string errorLine(BumpMethod method, const RenderOutcome& outcome);

/// Turns the parsed options into a request (size, shape, camera, light), or an Error for bad ones.
Result<RenderRequest> makeRequest(const Args& args);

/// Prints one parseable line on stdout (flushed at once: tests read it while the program runs).
void report(const std::string& line);

/// What one method measured last, for the panel's table.
struct MethodNumbers {
  bool measured = false;
  AngleStats error;
  double gpuMs = 0;
};

/// What the window's panel shows besides the options, and what it lets the user choose.
struct PanelState {
  std::string status = "starting";
  std::string error;  // the last compile error, timeout or failure, whole
  int renders = 0;
  double renderMs = 0;
  int method = 1;          // index into kLadder of the method shown
  bool errorView = false;  // the heat map instead of the shaded image
  float errorScale = 1.0f;
  MethodNumbers numbers[std::size(kLadder)];  // per kLadder entry, from the current file
};

/// Draws the window's panel (panel.cpp) inside an ImGui frame; true when the user picked another
/// method (which needs a new render).
bool drawPanel(const Args& args, PanelState& state, pid_t workerPid);

/// Runs the window; returns the exit code.
int runWindow(const Args& args, const RenderRequest& request);

}  // namespace wrinkle::playground
