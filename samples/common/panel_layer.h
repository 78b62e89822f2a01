// The Dear ImGui panel as a cached layer. A panel is about 1,200 small blended triangles; on a
// CPU device (lavapipe) drawing them costs 3-5 ms a frame, though the panel rarely changes.
// So the panel is drawn into an image of its own only when its draw data differ from the last
// drawn, and each frame lays that image over the window with one draw limited to the panel's
// rectangle.
//
// Why one draw gives what ImGui's own draws over the frame would: ImGui blends colour with
// (SRC_ALPHA, ONE_MINUS_SRC_ALPHA) and alpha with (ONE, ONE_MINUS_SRC_ALPHA). Into an image
// cleared to (0, 0, 0, 0), a run of such draws leaves colour P (the sum of every draw's colour
// times its alpha and the transmittances of the draws above it) and alpha 1 - T (T: the product
// of every draw's 1 - alpha). Drawn directly over a frame F, the same draws leave P + T F. The
// layer is therefore a premultiplied image, laid over F with (ONE, ONE_MINUS_SRC_ALPHA). Both
// blend in linear light: the window's sRGB image decodes and encodes, and the layer is
// R16G16B16A16_SFLOAT, linear. The results differ only in rounding: the direct draws round to
// 8-bit sRGB after every draw, the layer to half floats, far more finely (window.panel_layer
// measures it).
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include <vulkan/vulkan.h>

#include "core/error.h"
#include "gpu/descriptors.h"
#include "gpu/device_handle.h"
#include "gpu/pipeline.h"
#include "gpu/texture.h"

struct ImDrawData;

namespace wrinkle {
class Context;
}

namespace wrinkle::samples {

class PanelLayer {
 public:
  /// The layer's image format, and the format of the render pass ImGui's Vulkan backend must be
  /// given (renderPass()).
  static constexpr VkFormat kFormat = VK_FORMAT_R16G16B16A16_SFLOAT;

  /// Makes the render pass, the layer's pipeline (drawn into `windowFormat` images by dynamic
  /// rendering) and its descriptors. The layer's image is made by resize() (or the first record()).
  static Result<PanelLayer> create(Context& ctx, VkFormat windowFormat);
  PanelLayer() = default;
  PanelLayer(PanelLayer&&) noexcept = default;
  PanelLayer& operator=(PanelLayer&&) noexcept = default;
  ~PanelLayer();

  /// The pass ImGui_ImplVulkan_Init() is given: the backend's pipeline is made for it.
  VkRenderPass renderPass() const { return pass_.get(); }

  /// Makes the layer's image for window images of `extent`, if it has none of that size. Frames
  /// in flight may read the image it replaces: the caller has waited for the device to be idle
  /// (the presenter does it where it makes its window images anew).
  void resize(VkExtent2D extent);

  /// Records the panel over `target` (a window image of `extent`, in COLOR_ATTACHMENT_OPTIMAL,
  /// whose earlier writes a barrier has made available to colour attachment reads and writes),
  /// first redrawing the layer if `ui` differs from the draw data it holds. `target` is left in
  /// COLOR_ATTACHMENT_OPTIMAL with the layer's writes done in the COLOR_ATTACHMENT_OUTPUT stage.
  /// Commands recorded earlier on the queue may still read the layer: the redraw waits for them.
  /// Without resize() to `extent` first, it waits for the device to be idle and makes the image.
  void record(VkCommandBuffer cmd, ImDrawData* ui, VkImageView target, VkExtent2D extent);

  /// Times the layer was drawn (a new panel) and laid over a frame, since create().
  int redraws() const { return redraws_; }
  int composites() const { return composites_; }

 private:
  void redraw(VkCommandBuffer cmd, ImDrawData* ui, VkRect2D bounds);

  Context* ctx_ = nullptr;
  UniqueRenderPass pass_;
  UniqueFramebuffer framebuffer_;
  UniqueSampler sampler_;
  DescriptorSetLayout setLayout_;
  DescriptorPool pool_;
  VkDescriptorSet set_ = VK_NULL_HANDLE;
  Pipeline pipeline_;
  Image image_;                   // the panel, premultiplied, linear
  std::vector<std::byte> drawn_;  // the draw data it holds (drawDataBytes)
  int redraws_ = 0, composites_ = 0;
};

/// Everything in `ui` that decides the pixels the panel draws (display rectangle and scale,
/// every list's vertices and indices, every command's clip rectangle, texture and ranges), as
/// bytes: equal bytes draw equal panels. A command with a callback (the panels have none) makes
/// the bytes differ from every earlier call's.
std::vector<std::byte> drawDataBytes(const ImDrawData& ui);

/// The rectangle of `extent` that `ui`'s commands may draw into (the union of their
/// triangles' bounding boxes within their clip rectangles, in framebuffer pixels, clamped);
/// empty when it draws nothing.
VkRect2D drawDataBounds(const ImDrawData& ui, VkExtent2D extent);

}  // namespace wrinkle::samples
