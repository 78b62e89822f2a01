// wrinkle-playground: the pieces main.cpp (--once) and window.cpp (the window) share.
#pragma once

#include <sys/types.h>

#include <chrono>
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "cli/front_end.h"
#include "cli/scene_options.h"
#include "core/error.h"
#include "gpu/shader_compiler.h"
#include "worker.h"
#include "worker_client.h"

namespace wrinkle::playground {

// The front ends' exit codes (cli/front_end.h) by what they mean here.
using wrinkle::kExitOk;
constexpr int kExitRenderFailed = kExitFailure;
constexpr int kExitCompileError = kExitBadInput;  // also bad options and no display

/// The scene options the playground honours (cli/scene_options.h): its scene is the user's height
/// on a plane, a sphere or a torus, so no method, height, glTF or normal-map options.
constexpr unsigned kPlaygroundSceneOptions = kShapeOptions | kCameraOptions | kOrthoOption |
                                             kLightOptions | kSizeOption | kDeviceOptions |
                                             kValidationOptions;

struct Args {
  std::string file;
  SceneOptionValues scene{.shape = "plane", .size = "512x512"};
  int deadlineMs = 2000;
  bool once = false;
  std::string out;
  std::string watchOut;
  int frames = 0;
  bool noVsync = false;
  bool worker = false;
  bool stats = false;  // window: a "stats:" line after each render (a soak's figure)
};

/// The user's file wrapped into playground.frag and compiled, plus mesh.vert for the shapes.
/// Compile errors come back as "error: FILE:LINE: message" lines with FILE as the user gave it.
class ShaderBuilder {
 public:
  explicit ShaderBuilder(std::filesystem::path userFile);
  Status build();  // on success vertexSpirv()/fragmentSpirv() hold the new shaders
  const std::vector<std::uint32_t>& vertexSpirv() const { return vertex_; }
  const std::vector<std::uint32_t>& fragmentSpirv() const { return fragment_; }
  const std::filesystem::path& userFile() const { return userFile_; }

 private:
  std::filesystem::path userFile_;
  ShaderCompiler compiler_;
  std::vector<std::uint32_t> vertex_, fragment_;
};

/// Turns the parsed options into a request (size, shape, camera, light), or an Error for bad ones.
Result<RenderRequest> makeRequest(const Args& args);

/// Prints one parseable line on stdout (flushed at once: tests read it while the program runs).
void report(const std::string& line);

/// What the window's panel shows besides the options.
struct PanelState {
  std::string status = "starting";
  std::string error;  // the last compile error, timeout or failure, whole
  int renders = 0;
  double renderMs = 0;
};

/// Draws the window's panel (panel.cpp) inside an ImGui frame.
void drawPanel(const Args& args, const PanelState& state, pid_t workerPid);

/// Runs the window; returns the exit code.
int runWindow(const Args& args, const RenderRequest& request);

}  // namespace wrinkle::playground
