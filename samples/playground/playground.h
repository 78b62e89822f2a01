// wrinkle-playground: the pieces main.cpp (--once) and window.cpp (the window) share.
#pragma once

#include <chrono>
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "core/error.h"
#include "gpu/shader_compiler.h"
#include "worker.h"
#include "worker_client.h"

namespace wrinkle::playground {

constexpr int kExitOk = 0;
constexpr int kExitRenderFailed = 1;
constexpr int kExitCompileError = 2;  // also bad options and no display

struct Args {
  std::string file;
  std::string shape = "plane";
  std::string size = "512x512";
  std::string eye, light;
  int deadlineMs = 2000;
  bool once = false;
  std::string out;
  std::string watchOut;
  int frames = 0;
  bool validation = false;
  bool noVsync = false;
  std::string device;
  bool worker = false;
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

/// Turns the parsed options into a request (sizes, shape, eye, light), or an Error for bad ones.
Result<RenderRequest> makeRequest(const Args& args);

/// Prints one parseable line on stdout (flushed at once: tests read it while the program runs).
void report(const std::string& line);

/// Runs the window; returns the exit code.
int runWindow(const Args& args, const RenderRequest& request);

}  // namespace wrinkle::playground
