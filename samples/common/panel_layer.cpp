#include "panel_layer.h"

#include <algorithm>
#include <cstring>

#include <imgui.h>
#include <imgui_impl_vulkan.h>

#include "gpu/context.h"
#include "gpu/shader_compiler.h"
#include "gpu/vk_check.h"
#include "options.h"

namespace wrinkle::samples {
namespace {

// One triangle over the whole target (the scissor keeps it to the panel); each pixel takes the
// layer's texel at the same place.
constexpr const char* kVertexShader = R"(#version 450
void main() {
  vec2 p = vec2((gl_VertexIndex << 1) & 2, gl_VertexIndex & 2);
  gl_Position = vec4(p * 2.0 - 1.0, 0.0, 1.0);
}
)";
constexpr const char* kFragmentShader = R"(#version 450
layout(set = 0, binding = 0) uniform sampler2D panel;
layout(location = 0) out vec4 color;
void main() { color = texelFetch(panel, ivec2(gl_FragCoord.xy), 0); }
)";

// ImGui's draws into the layer: cleared to (0, 0, 0, 0), then read by the composite's shader.
UniqueRenderPass makePass(const Context& ctx) {
  VkAttachmentDescription color{.format = PanelLayer::kFormat,
                                .samples = VK_SAMPLE_COUNT_1_BIT,
                                .loadOp = VK_ATTACHMENT_LOAD_OP_CLEAR,
                                .storeOp = VK_ATTACHMENT_STORE_OP_STORE,
                                .stencilLoadOp = VK_ATTACHMENT_LOAD_OP_DONT_CARE,
                                .stencilStoreOp = VK_ATTACHMENT_STORE_OP_DONT_CARE,
                                .initialLayout = VK_IMAGE_LAYOUT_UNDEFINED,
                                .finalLayout = VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL};
  VkAttachmentReference ref{0, VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL};
  VkSubpassDescription subpass{.pipelineBindPoint = VK_PIPELINE_BIND_POINT_GRAPHICS,
                               .colorAttachmentCount = 1,
                               .pColorAttachments = &ref};
  // In: the composites recorded before it (earlier frames, maybe still running) have read the
  // layer before the clear writes it. Out: the writes reach the next composite's reads.
  VkSubpassDependency deps[2] = {
      {.srcSubpass = VK_SUBPASS_EXTERNAL,
       .dstSubpass = 0,
       .srcStageMask = VK_PIPELINE_STAGE_FRAGMENT_SHADER_BIT,
       .dstStageMask = VK_PIPELINE_STAGE_COLOR_ATTACHMENT_OUTPUT_BIT,
       .srcAccessMask = 0,
       .dstAccessMask = VK_ACCESS_COLOR_ATTACHMENT_READ_BIT | VK_ACCESS_COLOR_ATTACHMENT_WRITE_BIT},
      {.srcSubpass = 0,
       .dstSubpass = VK_SUBPASS_EXTERNAL,
       .srcStageMask = VK_PIPELINE_STAGE_COLOR_ATTACHMENT_OUTPUT_BIT,
       .dstStageMask = VK_PIPELINE_STAGE_FRAGMENT_SHADER_BIT,
       .srcAccessMask = VK_ACCESS_COLOR_ATTACHMENT_WRITE_BIT,
       .dstAccessMask = VK_ACCESS_SHADER_READ_BIT}};
  VkRenderPassCreateInfo info{.sType = VK_STRUCTURE_TYPE_RENDER_PASS_CREATE_INFO,
                              .attachmentCount = 1,
                              .pAttachments = &color,
                              .subpassCount = 1,
                              .pSubpasses = &subpass,
                              .dependencyCount = 2,
                              .pDependencies = deps};
  UniqueRenderPass pass;
  VK_CHECK(vkCreateRenderPass(ctx.device(), &info, nullptr, pass.receive(ctx.device())));
  ctx.setName(pass.get(), VK_OBJECT_TYPE_RENDER_PASS, "window.panel.pass");
  return pass;
}

template <class T>
void appendBytes(std::vector<std::byte>& out, const T* data, std::size_t count) {
  const std::size_t at = out.size(), size = count * sizeof(T);
  out.resize(at + size);
  if (size > 0) std::memcpy(out.data() + at, data, size);
}

}  // namespace

std::vector<std::byte> drawDataBytes(const ImDrawData& ui) {
  static unsigned callbackDraws = 0;
  std::vector<std::byte> out;
  const float frame[6] = {ui.DisplayPos.x,  ui.DisplayPos.y,       ui.DisplaySize.x,
                          ui.DisplaySize.y, ui.FramebufferScale.x, ui.FramebufferScale.y};
  appendBytes(out, frame, 6);
  for (int i = 0; i < ui.CmdListsCount; ++i) {
    const ImDrawList& list = *ui.CmdLists[i];
    const int sizes[3] = {list.VtxBuffer.Size, list.IdxBuffer.Size, list.CmdBuffer.Size};
    appendBytes(out, sizes, 3);
    appendBytes(out, list.VtxBuffer.Data, std::size_t(list.VtxBuffer.Size));
    appendBytes(out, list.IdxBuffer.Data, std::size_t(list.IdxBuffer.Size));
    for (const ImDrawCmd& c : list.CmdBuffer) {
      // Field by field: the struct has padding, whose bytes are not the draw's.
      const float clip[4] = {c.ClipRect.x, c.ClipRect.y, c.ClipRect.z, c.ClipRect.w};
      const unsigned ranges[3] = {c.VtxOffset, c.IdxOffset, c.ElemCount};
      appendBytes(out, clip, 4);
      appendBytes(out, &c.TextureId, 1);
      appendBytes(out, ranges, 3);
      // A callback draws what these bytes cannot say: such a panel is never the one drawn last.
      if (c.UserCallback) out.push_back(std::byte(++callbackDraws));
    }
  }
  return out;
}

VkRect2D drawDataBounds(const ImDrawData& ui, VkExtent2D extent) {
  float x0 = float(extent.width), y0 = float(extent.height), x1 = 0, y1 = 0;
  const ImVec2 at = ui.DisplayPos, scale = ui.FramebufferScale;
  for (int i = 0; i < ui.CmdListsCount; ++i) {
    const ImDrawList& list = *ui.CmdLists[i];
    for (const ImDrawCmd& c : list.CmdBuffer) {
      // The command's triangles' bounding box, within its clip rectangle (which may be the
      // whole display).
      ImVec2 lo(c.ClipRect.z, c.ClipRect.w), hi(c.ClipRect.x, c.ClipRect.y);
      for (unsigned k = 0; k < c.ElemCount; ++k) {
        const ImVec2 p =
            list.VtxBuffer[int(c.VtxOffset + list.IdxBuffer[int(c.IdxOffset + k)])].pos;
        lo = ImVec2(std::min(lo.x, p.x), std::min(lo.y, p.y));
        hi = ImVec2(std::max(hi.x, p.x), std::max(hi.y, p.y));
      }
      lo = ImVec2(std::max(lo.x, c.ClipRect.x), std::max(lo.y, c.ClipRect.y));
      hi = ImVec2(std::min(hi.x, c.ClipRect.z), std::min(hi.y, c.ClipRect.w));
      if (hi.x <= lo.x || hi.y <= lo.y) continue;
      x0 = std::min(x0, (lo.x - at.x) * scale.x);
      y0 = std::min(y0, (lo.y - at.y) * scale.y);
      x1 = std::max(x1, (hi.x - at.x) * scale.x);
      y1 = std::max(y1, (hi.y - at.y) * scale.y);
    }
  }
  auto clamp = [](float v, std::uint32_t hi) {
    return std::uint32_t(std::clamp(v, 0.0f, float(hi)));
  };
  // Outwards to whole pixels, and one more: ImGui's backend maps the display onto a viewport of
  // int(DisplaySize * scale) pixels, a fraction of a pixel short of DisplaySize * scale where the
  // scale is not 1.
  const std::uint32_t left = clamp(std::floor(x0) - 1, extent.width);
  const std::uint32_t top = clamp(std::floor(y0) - 1, extent.height);
  const std::uint32_t right = clamp(std::ceil(x1) + 1, extent.width);
  const std::uint32_t bottom = clamp(std::ceil(y1) + 1, extent.height);
  if (right <= left || bottom <= top) return {};
  return {{int(left), int(top)}, {right - left, bottom - top}};
}

Result<PanelLayer> PanelLayer::create(Context& ctx, VkFormat windowFormat) {
  ShaderCompiler compiler(ShaderCompilerOptions{.diskCacheDir = defaultCacheDir(),
                                                .memoryCacheBytes = std::size_t(1) << 16});
  auto vert = compiler.compileSource(kVertexShader, "panel_layer.vert", ShaderStage::Vertex);
  if (!vert) return vert.error();
  auto frag = compiler.compileSource(kFragmentShader, "panel_layer.frag", ShaderStage::Fragment);
  if (!frag) return frag.error();

  PanelLayer layer;
  layer.ctx_ = &ctx;
  layer.pass_ = makePass(ctx);
  VkSamplerCreateInfo samplerInfo{.sType = VK_STRUCTURE_TYPE_SAMPLER_CREATE_INFO,
                                  .magFilter = VK_FILTER_NEAREST,
                                  .minFilter = VK_FILTER_NEAREST,
                                  .addressModeU = VK_SAMPLER_ADDRESS_MODE_CLAMP_TO_EDGE,
                                  .addressModeV = VK_SAMPLER_ADDRESS_MODE_CLAMP_TO_EDGE,
                                  .addressModeW = VK_SAMPLER_ADDRESS_MODE_CLAMP_TO_EDGE};
  VK_CHECK(
      vkCreateSampler(ctx.device(), &samplerInfo, nullptr, layer.sampler_.receive(ctx.device())));
  layer.setLayout_ = DescriptorSetLayout(
      ctx, {{0, VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER, VK_SHADER_STAGE_FRAGMENT_BIT}},
      "window.panel.setLayout");
  layer.pool_ = DescriptorPool(ctx, 1, 1, "window.panel.pool");
  layer.set_ = layer.pool_.allocate(layer.setLayout_);
  layer.pipeline_ = Pipeline(ctx, {.vertexSpirv = &vert->spirv,
                                   .fragmentSpirv = &frag->spirv,
                                   .colorFormats = {windowFormat},
                                   .cullMode = VK_CULL_MODE_NONE,
                                   .depthTest = false,
                                   .depthWrite = false,
                                   .premultipliedOver = true,
                                   .setLayouts = {layer.setLayout_.handle()},
                                   .name = "window.panel.composite"});
  return layer;
}

PanelLayer::~PanelLayer() = default;

void PanelLayer::resize(VkExtent2D extent) {
  if (image_.width() == extent.width && image_.height() == extent.height) return;
  framebuffer_.reset();
  image_ = Image(*ctx_, {.width = extent.width,
                         .height = extent.height,
                         .format = kFormat,
                         .usage = VK_IMAGE_USAGE_COLOR_ATTACHMENT_BIT | VK_IMAGE_USAGE_SAMPLED_BIT,
                         .name = "window.panel.image"});
  VkImageView view = image_.view();
  VkFramebufferCreateInfo fb{.sType = VK_STRUCTURE_TYPE_FRAMEBUFFER_CREATE_INFO,
                             .renderPass = pass_.get(),
                             .attachmentCount = 1,
                             .pAttachments = &view,
                             .width = extent.width,
                             .height = extent.height,
                             .layers = 1};
  VK_CHECK(vkCreateFramebuffer(ctx_->device(), &fb, nullptr, framebuffer_.receive(ctx_->device())));
  writeCombinedImageSampler(ctx_->device(), set_, 0, view, sampler_.get());
  drawn_.clear();  // a new image holds no panel
}

void PanelLayer::redraw(VkCommandBuffer cmd, ImDrawData* ui, VkRect2D bounds) {
  VkClearValue clear{};  // (0, 0, 0, 0): nothing drawn lets the frame through
  // Cleared and drawn within the panel's rectangle only: the composite reads no other texel.
  VkRenderPassBeginInfo rp{.sType = VK_STRUCTURE_TYPE_RENDER_PASS_BEGIN_INFO,
                           .renderPass = pass_.get(),
                           .framebuffer = framebuffer_.get(),
                           .renderArea = bounds,
                           .clearValueCount = 1,
                           .pClearValues = &clear};
  vkCmdBeginRenderPass(cmd, &rp, VK_SUBPASS_CONTENTS_INLINE);
  ImGui_ImplVulkan_RenderDrawData(ui, cmd);
  vkCmdEndRenderPass(cmd);
  ++redraws_;
}

void PanelLayer::record(VkCommandBuffer cmd, ImDrawData* ui, VkImageView target,
                        VkExtent2D extent) {
  if (image_.width() != extent.width || image_.height() != extent.height) {
    // Frames in flight may still read the old image through the one descriptor set.
    VK_CHECK(vkDeviceWaitIdle(ctx_->device()));
    resize(extent);
  }
  const VkRect2D bounds = drawDataBounds(*ui, extent);
  if (bounds.extent.width == 0) return;  // nothing drawn
  std::vector<std::byte> now = drawDataBytes(*ui);
  if (now != drawn_) {
    redraw(cmd, ui, bounds);
    drawn_ = std::move(now);
  }
  VkRenderingAttachmentInfo color{.sType = VK_STRUCTURE_TYPE_RENDERING_ATTACHMENT_INFO,
                                  .imageView = target,
                                  .imageLayout = VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL,
                                  .loadOp = VK_ATTACHMENT_LOAD_OP_LOAD,
                                  .storeOp = VK_ATTACHMENT_STORE_OP_STORE};
  VkRenderingInfo rendering{.sType = VK_STRUCTURE_TYPE_RENDERING_INFO,
                            .renderArea = bounds,
                            .layerCount = 1,
                            .colorAttachmentCount = 1,
                            .pColorAttachments = &color};
  vkCmdBeginRendering(cmd, &rendering);
  VkViewport viewport{0, 0, float(extent.width), float(extent.height), 0, 1};
  vkCmdSetViewport(cmd, 0, 1, &viewport);
  vkCmdSetScissor(cmd, 0, 1, &bounds);
  vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, pipeline_.handle());
  vkCmdBindDescriptorSets(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, pipeline_.layout(), 0, 1, &set_, 0,
                          nullptr);
  vkCmdDraw(cmd, 3, 1, 0, 0);
  vkCmdEndRendering(cmd);
  ++composites_;
}

}  // namespace wrinkle::samples
