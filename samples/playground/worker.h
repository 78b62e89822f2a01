// The playground's render worker: a separate process with its own Vulkan instance and device,
// so a shader that never finishes can be ended with SIGKILL without any Vulkan teardown
// (lavapipe cannot cancel a draw, and a stuck device blocks vkDestroyDevice; docs/platform.md).
//
// The parent runs glslang first (and reports compile errors itself); the worker gets the user's
// file and the method, builds the scene with the engine (scene/procedural_scene.h, a shader
// height), renders it and the exact reference offscreen (render/renderer.h), and sends back the
// RGBA8 image, the angle error's heat map and statistics, and the method's GPU time.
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
  std::uint32_t shape = 0;  // a ShapeKind: plane, sphere, torus or cone
  // The camera and light, as the parent's scene options (cli/scene_options.h) resolved them.
  float view[16] = {}, projection[16] = {};
  float light[3] = {-3.0f, 4.0f, 5.0f};
  std::uint32_t lightDirectional = 0;  // 1: light is the direction towards the light
  std::uint32_t blinnPhong = 0;
  // The method and its options, as ProceduralSceneDesc has them (enum values).
  std::uint32_t method = 0;  // a BumpMethod
  std::uint32_t normalMapSize = 256, normalMapFormat = 0, displacedSegments = 256;
  std::uint32_t heightFilter = 1, bumpSampling = 0, precision = 0;
  float step = 1.0f / 4096.0f, referenceStep = 1.0f / 512.0f;  // HeightDesc's
  float errorScale = 1.0f;       // degrees at the heat map's white
  std::uint32_t timedFrames = 3;  // GPU-timed frames after one warm-up
  std::uint32_t wantNormals = 0;  // 1: the reply carries both normal images
  std::uint32_t fileBytes = 0;    // payload: the user's file, an absolute path
};

struct RenderReply {
  std::uint32_t magic = kReplyMagic;
  // 1: payload = image and heat map (width * height * 4 bytes each), then, when asked, the
  // method's and the reference's normals (width * height * 16 bytes each); 0: a message follows.
  std::uint32_t ok = 0;
  std::uint32_t width = 0, height = 0;
  std::uint32_t messageBytes = 0;
  std::uint32_t validationMessages = 0;  // seen by the worker so far
  float renderMs = 0;                    // wall time of the whole request in the worker
  float gpuMs = 0;                       // median of the timed frames (timestamps); NaN without
  // The angle to the reference normal over the covered pixels, in degrees.
  std::uint32_t errorPixels = 0;
  float errorMean = 0, errorP95 = 0, errorMax = 0;
  std::uint32_t hasNormals = 0;
  std::uint32_t liveObjects = 0;  // the worker's live Vulkan objects after the render (live_objects.h)
  std::uint32_t heapKiB = 0;      // the worker's malloc heap in use then (heapInUseKiB)
  std::uint32_t residentKiB = 0;  // and its resident memory and open file descriptors then
  std::uint32_t openFds = 0;
};

/// The worker's main loop on file descriptors `in` (requests) and `out` (replies); returns the
/// process exit code when the parent closes the request pipe.
int runWorker(int in, int out, bool validation, const std::string& device);

/// This process's malloc heap in use, in KiB (glibc's mallinfo2: every arena and mmapped block).
/// Unlike resident memory it counts a leak at once: freed pages a leak can reuse stay resident.
std::uint32_t heapInUseKiB();
/// This process's resident memory in KiB (/proc/self/statm) and its open file descriptors
/// (/proc/self/fd, not counting the one that lists them); 0 where /proc cannot be read.
std::uint32_t residentKiB();
std::uint32_t openFds();

/// Reads or writes exactly `size` bytes (retrying on EINTR and short transfers); false on EOF
/// or error.
bool readAll(int fd, void* data, std::size_t size);
bool writeAll(int fd, const void* data, std::size_t size);

}  // namespace wrinkle::playground
