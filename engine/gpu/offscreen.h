// The offscreen render target: an RGBA8 sRGB colour attachment, an optional RGBA32F attachment
// holding the eye-space unit shading normal (xyz; alpha 1 where geometry covers the pixel, 0
// elsewhere), and a depth buffer; read back through host-visible buffers. Row 0 is the top.
#pragma once

#include <cstdint>

#include <glm/glm.hpp>
#include <vulkan/vulkan.h>

#include "gpu/buffer.h"
#include "core/error.h"
#include "image/image_data.h"
#include "gpu/texture.h"

namespace wrinkle {

class Context;

constexpr VkFormat kColorFormat = VK_FORMAT_R8G8B8A8_SRGB;
constexpr VkFormat kNormalFormat = VK_FORMAT_R32G32B32A32_SFLOAT;
constexpr VkFormat kDepthFormat = VK_FORMAT_D32_SFLOAT;

/// Largest width or height wrinkle renders: far above any test or benchmark, far below what
/// would exhaust memory (16384^2 RGBA8 + RGBA32F + depth is 5 GiB).
constexpr std::uint32_t kMaxTargetSize = 16384;

struct OffscreenDesc {
  std::uint32_t width = 0;
  std::uint32_t height = 0;
  bool normalAov = false;
  /// kColorFormat or VK_FORMAT_B8G8R8A8_SRGB (the window's swapchain format, so that the viewer
  /// copies its frames to the swapchain image instead of blitting them). The bytes of a pixel
  /// are the same sRGB codes in either order; readColor() returns them as RGBA.
  VkFormat colorFormat = kColorFormat;
};

/// Whether this device can hold every attachment and readback buffer of `desc`: each within
/// maxImageDimension2D, maxMemoryAllocationSize and maxBufferSize, the attachments together within
/// the largest device-local heap. Checked before anything is allocated; the error names the
/// attachment, what it needs and the limit.
Status checkOffscreenTarget(const Context& ctx, const OffscreenDesc& desc);

class OffscreenTarget {
 public:
  OffscreenTarget(const Context& ctx, const OffscreenDesc& desc);

  const OffscreenDesc& desc() const { return desc_; }
  /// Colour formats in attachment order (colour, then normal if enabled), for pipelines.
  std::vector<VkFormat> colorFormats() const;

  /// Transitions the attachments and begins dynamic rendering, clearing colour to `clear`
  /// (linear; stored sRGB-encoded), normals to 0 and depth to 1. Sets viewport (negative height,
  /// so +Y is up in clip space as in OpenGL/glTF and row 0 is the top) and scissor.
  /// With `keepDepth`, depth is stored at the pass's end (for nextPass), not discarded.
  void beginRendering(VkCommandBuffer cmd, glm::vec4 clear, bool keepDepth = false) const;
  /// Inside rendering begun with keepDepth: ends it and begins a pass that loads every attachment
  /// as the last stored it (depth included, and stored again), after a barrier that orders the
  /// last pass's attachment writes before the next pass's loads, tests and writes. Viewport and
  /// scissor as beginRendering sets them.
  void nextPass(VkCommandBuffer cmd) const;
  /// Ends rendering and copies the attachments into the readback buffers.
  void endRenderingAndCopy(VkCommandBuffer cmd) const;
  /// Ends rendering and leaves the attachments in TRANSFER_SRC_OPTIMAL, their writes available to
  /// copies and blits recorded after it (in this or a later submission): the window blits the
  /// colour image to its swapchain image without a trip through host memory.
  void endRendering(VkCommandBuffer cmd) const;
  /// After endRendering: copies the attachments into the readback buffers.
  void copyToReadback(VkCommandBuffer cmd) const;
  /// The colour attachment (desc().colorFormat, desc().width x desc().height).
  VkImage colorImage() const { return color_.handle(); }

  /// The pixels copied by the last endRenderingAndCopy (after its submit has completed).
  ImageData readColor() const;  // 4 x U8 RGBA, sRGB-encoded
  ImageData readNormals() const;  // 4 x F32; empty image when the AOV is off

 private:
  // Begins dynamic rendering, clearing to `*clear` (and normals to 0, depth to 1) or, with null,
  // loading every attachment; sets viewport and scissor.
  void beginPass(VkCommandBuffer cmd, const glm::vec4* clear, bool keepDepth) const;
  OffscreenDesc desc_;
  Image color_, normal_, depth_;
  Buffer colorReadback_, normalReadback_;
};

}  // namespace wrinkle
