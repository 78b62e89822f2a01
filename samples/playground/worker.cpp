#include "worker.h"

#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstring>
#include <map>
#include <memory>

#include "gpu/buffer.h"
#include "gpu/context.h"
#include "gpu/descriptors.h"
#include "gpu/live_objects.h"
#include "gpu/offscreen.h"
#include "gpu/pipeline.h"
#include "scene/procedural_scene.h"
#include "render/renderer.h"
#include "scene/shapes.h"
#include "wrinkle_shared.h"

namespace wrinkle::playground {

bool readAll(int fd, void* data, std::size_t size) {
  auto* p = static_cast<char*>(data);
  while (size > 0) {
    const ssize_t n = ::read(fd, p, size);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) return false;
    p += n;
    size -= std::size_t(n);
  }
  return true;
}

bool writeAll(int fd, const void* data, std::size_t size) {
  const auto* p = static_cast<const char*>(data);
  while (size > 0) {
    const ssize_t n = ::write(fd, p, size);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) return false;
    p += n;
    size -= std::size_t(n);
  }
  return true;
}

namespace {

struct PlaygroundUniforms {
  glm::vec4 surface;  // x = surface units per u, y = per v, z = difference step in uv
};

// One shape's GPU mesh: positions, normals, uvs and tangents (the streams mesh.vert reads with
// WRINKLE_UVS and WRINKLE_TANGENTS), plus the size of one unit of u and v on the surface.
struct GpuMesh {
  std::vector<Buffer> streams;
  Buffer indices;
  std::uint32_t indexCount = 0;
  glm::vec2 unitSize{1.0f};
};

template <class T>
std::span<const std::byte> bytesOf(const std::vector<T>& v) {
  return std::as_bytes(std::span(v));
}

GpuMesh uploadMesh(Context& ctx, ShapeKind shape) {
  // The same shapes and sizes makeProceduralScene() uses, so the slopes match the engine's bake.
  const ProceduralSceneDesc desc;
  constexpr float kTwoPi = 2.0f * 3.14159265f;
  MeshData mesh;
  GpuMesh m;
  switch (shape) {
    case ShapeKind::Plane:
      mesh = makePlane(desc.plane, true);
      m.unitSize = glm::vec2(desc.plane.width, desc.plane.height) / desc.plane.uvScale;
      break;
    case ShapeKind::Sphere:
      mesh = makeSphere(desc.sphere, true);
      m.unitSize = glm::vec2(kTwoPi * desc.sphere.radius, 0.5f * kTwoPi * desc.sphere.radius);
      break;
    case ShapeKind::Torus:  // surface units per unit of uv along the tube's centre line
      mesh = makeTorus(desc.torus, true);
      m.unitSize = kTwoPi * glm::vec2(desc.torus.majorRadius, desc.torus.minorRadius);
      break;
    case ShapeKind::Cone:  // around the base rim, along the slant
      mesh = makeCone(desc.cone, true);
      m.unitSize =
          glm::vec2(kTwoPi * desc.cone.radius, std::hypot(desc.cone.radius, desc.cone.height));
      break;
  }
  const VkBufferUsageFlags vb = VK_BUFFER_USAGE_VERTEX_BUFFER_BIT;
  m.streams.push_back(uploadBuffer(ctx, bytesOf(mesh.positions), vb, "playground.positions"));
  m.streams.push_back(uploadBuffer(ctx, bytesOf(mesh.normals), vb, "playground.normals"));
  m.streams.push_back(uploadBuffer(ctx, bytesOf(mesh.uvs), vb, "playground.uvs"));
  m.streams.push_back(uploadBuffer(ctx, bytesOf(mesh.tangents), vb, "playground.tangents"));
  m.indices = uploadBuffer(ctx, bytesOf(mesh.indices), VK_BUFFER_USAGE_INDEX_BUFFER_BIT,
                           "playground.indices");
  m.indexCount = std::uint32_t(mesh.indices.size());
  return m;
}

bool sendError(int out, const std::string& message, std::uint32_t validation) {
  RenderReply reply{.ok = 0,
                    .messageBytes = std::uint32_t(message.size()),
                    .validationMessages = validation,
                    .liveObjects = std::uint32_t(liveVulkanObjects())};
  return writeAll(out, &reply, sizeof(reply)) && writeAll(out, message.data(), message.size());
}

}  // namespace

int runWorker(int in, int out, bool validation, const std::string& device) {
  auto ctxResult = Context::create(
      {.validation = validation, .device = device, .appName = "wrinkle-playground-worker"});
  if (!ctxResult) {
    (void)sendError(out, ctxResult.error().message, 0);
    return 1;
  }
  Context& ctx = **ctxResult;
  const std::uint32_t ready = kReadyMagic;
  if (!writeAll(out, &ready, sizeof(ready))) return 1;

  DescriptorSetLayout layout(ctx,
                             {{WRINKLE_BINDING_FRAME, VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER,
                               VK_SHADER_STAGE_VERTEX_BIT | VK_SHADER_STAGE_FRAGMENT_BIT},
                              {1, VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER, VK_SHADER_STAGE_FRAGMENT_BIT}},
                             "playground.setLayout");
  DescriptorPool pool(ctx, 1, 2, "playground.pool");
  VkDescriptorSet set = pool.allocate(layout);
  Buffer frameUniforms(ctx, sizeof(gpu::FrameUniforms), VK_BUFFER_USAGE_UNIFORM_BUFFER_BIT,
                       MemoryUsage::Upload, "playground.frame");
  Buffer playgroundUniforms(ctx, sizeof(PlaygroundUniforms), VK_BUFFER_USAGE_UNIFORM_BUFFER_BIT,
                            MemoryUsage::Upload, "playground.params");
  writeUniformBuffer(ctx.device(), set, WRINKLE_BINDING_FRAME, frameUniforms.handle(),
                     sizeof(gpu::FrameUniforms));
  writeUniformBuffer(ctx.device(), set, 1, playgroundUniforms.handle(), sizeof(PlaygroundUniforms));
  std::map<ShapeKind, GpuMesh> meshes;
  std::unique_ptr<OffscreenTarget> target;
  const std::vector<VertexStream> streams = {
      {WRINKLE_LOCATION_POSITION, VK_FORMAT_R32G32B32_SFLOAT, 12},
      {WRINKLE_LOCATION_NORMAL, VK_FORMAT_R32G32B32_SFLOAT, 12},
      {WRINKLE_LOCATION_UV, VK_FORMAT_R32G32_SFLOAT, 8},
      {WRINKLE_LOCATION_TANGENT, VK_FORMAT_R32G32B32A32_SFLOAT, 16}};

  for (;;) {
    RenderRequest req;
    if (!readAll(in, &req, sizeof(req))) return 0;  // the parent closed the pipe: done
    if (req.magic != kRequestMagic || req.vertexWords > (1u << 24) ||
        req.fragmentWords > (1u << 24))
      return 1;
    std::vector<std::uint32_t> vs(req.vertexWords), fs(req.fragmentWords);
    if (!readAll(in, vs.data(), vs.size() * 4) || !readAll(in, fs.data(), fs.size() * 4)) return 0;
    const auto start = std::chrono::steady_clock::now();
    if (Status s = checkTargetSize(req.width, req.height); !s) {
      if (!sendError(out, s.error().message, std::uint32_t(ctx.validationMessageCount()))) return 1;
      continue;
    }
    if (!target || target->desc().width != req.width || target->desc().height != req.height)
      target = std::make_unique<OffscreenTarget>(ctx, OffscreenDesc{req.width, req.height});
    const auto shape = ShapeKind(req.shape);
    if (!meshes.count(shape)) meshes.emplace(shape, uploadMesh(ctx, shape));
    const GpuMesh& mesh = meshes.at(shape);
    Pipeline pipeline(ctx, {.vertexSpirv = &vs,
                            .fragmentSpirv = &fs,
                            .vertexStreams = streams,
                            .colorFormats = target->colorFormats(),
                            .depthFormat = kDepthFormat,
                            .setLayouts = {layout.handle()},
                            .pushConstantSize = sizeof(gpu::DrawConstants),
                            .name = "playground.pipeline"});

    // Camera, light and material as the engine's built-in scene has them.
    Camera camera;
    std::memcpy(&camera.view, req.view, sizeof(req.view));
    std::memcpy(&camera.projection, req.projection, sizeof(req.projection));
    const Material material{.baseColor = {0.75f, 0.55f, 0.35f}, .blinnPhong = req.blinnPhong != 0};
    const Light light{.position = {req.light[0], req.light[1], req.light[2]},
                      .directional = req.lightDirectional != 0};
    gpu::FrameUniforms u{};
    u.clipFromView = camera.projection;
    // Positions move with the view matrix; a direction (w = 0) only rotates.
    const float w = light.directional ? 0.0f : 1.0f;
    u.lightPositionView = glm::vec4(glm::vec3(camera.view * glm::vec4(light.position, w)), w);
    u.lightColor = glm::vec4(light.color, 0.0f);
    u.ambientColor = glm::vec4(light.ambient, 0.0f);
    u.baseColor = glm::vec4(material.baseColor, 1.0f);
    u.phong = {material.ka, material.kd, material.ks, material.shininess};
    u.options = {material.blinnPhong ? 1.0f : 0.0f, 1.0f, 0.0f, 0.0f};
    std::memcpy(frameUniforms.mapped(), &u, sizeof(u));
    // A step of about half a texel of a 1024 map: small against any feature worth drawing, large
    // enough that float32 differences keep ~4 digits.
    const PlaygroundUniforms p{.surface = {mesh.unitSize.x, mesh.unitSize.y, 1.0f / 2048.0f, 0.0f}};
    std::memcpy(playgroundUniforms.mapped(), &p, sizeof(p));
    const glm::mat3 normalFromView = glm::transpose(glm::inverse(glm::mat3(camera.view)));
    const gpu::DrawConstants pc{.viewFromModel = camera.view,
                                .normalFromModel0 = glm::vec4(normalFromView[0], 0.0f),
                                .normalFromModel1 = glm::vec4(normalFromView[1], 0.0f),
                                .normalFromModel2 = glm::vec4(normalFromView[2], 0.0f),
                                .params = {1.0f, 0.0f, 0.0f, 0.0f}};

    // No timeout of its own worth having: the parent owns the deadline and kills this process.
    Status s = ctx.submitAndWait(
        [&](VkCommandBuffer cmd) {
          target->beginRendering(cmd, Scene{}.background);
          vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, pipeline.handle());
          vkCmdBindDescriptorSets(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, pipeline.layout(), 0, 1,
                                  &set, 0, nullptr);
          vkCmdPushConstants(cmd, pipeline.layout(),
                             VK_SHADER_STAGE_VERTEX_BIT | VK_SHADER_STAGE_FRAGMENT_BIT, 0,
                             sizeof(pc), &pc);
          std::vector<VkBuffer> buffers;
          for (const Buffer& b : mesh.streams) buffers.push_back(b.handle());
          std::vector<VkDeviceSize> offsets(buffers.size(), 0);
          vkCmdBindVertexBuffers(cmd, 0, std::uint32_t(buffers.size()), buffers.data(),
                                 offsets.data());
          vkCmdBindIndexBuffer(cmd, mesh.indices.handle(), 0, VK_INDEX_TYPE_UINT32);
          vkCmdDrawIndexed(cmd, mesh.indexCount, 1, 0, 0, 0);
          target->endRenderingAndCopy(cmd);
        },
        std::chrono::hours(1));
    if (!s) {
      (void)sendError(out, s.error().message, std::uint32_t(ctx.validationMessageCount()));
      return 1;
    }
    const ImageData pixels = target->readColor();
    const RenderReply reply{.ok = 1,
                            .width = req.width,
                            .height = req.height,
                            .validationMessages = std::uint32_t(ctx.validationMessageCount()),
                            .renderMs = float(std::chrono::duration<double, std::milli>(
                                                  std::chrono::steady_clock::now() - start)
                                                  .count()),
                            .liveObjects = std::uint32_t(liveVulkanObjects())};
    if (!writeAll(out, &reply, sizeof(reply)) ||
        !writeAll(out, pixels.pixels.data(), pixels.byteSize()))
      return 1;
  }
}

}  // namespace wrinkle::playground
