// The playground's render worker: a separate process with its own Vulkan instance and device,
// so a shader that never finishes can be ended with SIGKILL without any Vulkan teardown
// (lavapipe cannot cancel a draw, and a stuck device blocks vkDestroyDevice; docs/platform.md).
//
// The parent runs glslang (and reports compile errors itself); the worker gets SPIR-V over a
// pipe, draws the plane, sphere or torus offscreen with the engine and sends the RGBA8 pixels back.
// Messages are a fixed header followed by a payload, in the host's byte order (same machine).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace wrinkle::playground {

constexpr std::uint32_t kRequestMagic = 0x57524b51;  // "WRKQ"
constexpr std::uint32_t kReplyMagic = 0x57524b50;    // "WRKP"
constexpr std::uint32_t kReadyMagic = 0x57524b59;    // "WRKY": sent once the device is up

struct RenderRequest {
  std::uint32_t magic = kRequestMagic;
  std::uint32_t width = 512, height = 512;
  std::uint32_t shape = 0;  // a ShapeKind: plane, sphere or torus
  // The camera and light, as the parent's scene options (cli/scene_options.h) resolved them.
  float view[16] = {}, projection[16] = {};
  float light[3] = {-3.0f, 4.0f, 5.0f};
  std::uint32_t lightDirectional = 0;  // 1: light is the direction towards the light
  std::uint32_t blinnPhong = 0;
  std::uint32_t vertexWords = 0, fragmentWords = 0;  // SPIR-V payload sizes, vertex first
};

struct RenderReply {
  std::uint32_t magic = kReplyMagic;
  std::uint32_t ok = 0;  // 1: pixels follow (width * height * 4 bytes); 0: a message follows
  std::uint32_t width = 0, height = 0;
  std::uint32_t messageBytes = 0;
  std::uint32_t validationMessages = 0;  // seen by the worker so far
  float renderMs = 0;
  std::uint32_t liveObjects = 0;  // the worker's live Vulkan objects after the render (live_objects.h)
};

/// The worker's main loop on file descriptors `in` (requests) and `out` (replies); returns the
/// process exit code when the parent closes the request pipe.
int runWorker(int in, int out, bool validation, const std::string& device);

/// Reads or writes exactly `size` bytes (retrying on EINTR and short transfers); false on EOF
/// or error.
bool readAll(int fd, void* data, std::size_t size);
bool writeAll(int fd, const void* data, std::size_t size);

}  // namespace wrinkle::playground
