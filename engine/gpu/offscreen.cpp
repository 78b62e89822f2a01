#include "gpu/offscreen.h"

#include <cstdio>
#include <cstring>
#include <stdexcept>
#include <utility>
#include <string>
#include <vector>

#include "gpu/context.h"
#include "image/huge_image.h"

namespace wrinkle {
namespace {

constexpr VkPipelineStageFlags2 kCopyOrBlit = VK_PIPELINE_STAGE_2_COPY_BIT | VK_PIPELINE_STAGE_2_BLIT_BIT;

constexpr VkImageUsageFlags kAttachUsage =
    VK_IMAGE_USAGE_COLOR_ATTACHMENT_BIT | VK_IMAGE_USAGE_TRANSFER_SRC_BIT;

std::string gib(VkDeviceSize bytes) {
  char text[32];
  std::snprintf(text, sizeof text, "%.2f GiB", double(bytes) / double(1ull << 30));
  return text;
}

// What the device would allocate for one attachment, asked without creating it (Vulkan 1.3).
VkDeviceSize imageBytes(const Context& ctx, const OffscreenDesc& desc, VkFormat format,
                        VkImageUsageFlags usage) {
  VkImageCreateInfo info{.sType = VK_STRUCTURE_TYPE_IMAGE_CREATE_INFO,
                         .imageType = VK_IMAGE_TYPE_2D,
                         .format = format,
                         .extent = {desc.width, desc.height, 1},
                         .mipLevels = 1,
                         .arrayLayers = 1,
                         .samples = VK_SAMPLE_COUNT_1_BIT,
                         .tiling = VK_IMAGE_TILING_OPTIMAL,
                         .usage = usage};
  VkDeviceImageMemoryRequirements query{.sType = VK_STRUCTURE_TYPE_DEVICE_IMAGE_MEMORY_REQUIREMENTS,
                                        .pCreateInfo = &info};
  VkMemoryRequirements2 req{.sType = VK_STRUCTURE_TYPE_MEMORY_REQUIREMENTS_2};
  vkGetDeviceImageMemoryRequirements(ctx.device(), &query, &req);
  return req.memoryRequirements.size;
}

}  // namespace

Status checkOffscreenTarget(const Context& ctx, const OffscreenDesc& desc) {
  const std::string size = std::to_string(desc.width) + "x" + std::to_string(desc.height);
  const std::string device = "device '" + ctx.deviceSummary().name + "'";
  const std::uint32_t maxSide = ctx.properties().limits.maxImageDimension2D;
  if (desc.width > maxSide || desc.height > maxSide)
    return Error{"image size " + size + " exceeds " + device + "'s limit of " +
                 std::to_string(maxSide) + " pixels per side"};
  struct Allocation {
    const char* what;
    VkDeviceSize bytes;
    bool buffer;
  };
  const VkDeviceSize pixels = VkDeviceSize(desc.width) * desc.height;
  std::vector<Allocation> all = {
      {"the colour attachment (RGBA8)", imageBytes(ctx, desc, desc.colorFormat, kAttachUsage), false},
      {"the depth attachment (D32)",
       imageBytes(ctx, desc, kDepthFormat, VK_IMAGE_USAGE_DEPTH_STENCIL_ATTACHMENT_BIT), false},
      {"the colour readback buffer", pixels * 4, true}};
  if (desc.normalAov) {
    all.push_back({"the normal attachment (RGBA32F, for the normals output)",
                   imageBytes(ctx, desc, kNormalFormat, kAttachUsage), false});
    all.push_back({"the normal readback buffer (for the normals output)", pixels * 16, true});
  }
  const Capabilities& caps = ctx.capabilities();
  VkDeviceSize total = 0;
  for (const Allocation& a : all) {
    if (!a.buffer) total += a.bytes;  // readback buffers may live in host memory, another heap
    if (caps.maxMemoryAllocationSize && a.bytes > caps.maxMemoryAllocationSize)
      return Error{"image size " + size + ": " + a.what + " needs " + gib(a.bytes) + ", above " +
                   device + "'s largest allocation (maxMemoryAllocationSize " +
                   gib(caps.maxMemoryAllocationSize) + ")"};
    if (a.buffer && caps.maxBufferSize && a.bytes > caps.maxBufferSize)
      return Error{"image size " + size + ": " + a.what + " needs " + gib(a.bytes) + ", above " +
                   device + "'s largest buffer (maxBufferSize " + gib(caps.maxBufferSize) + ")"};
  }
  if (caps.largestDeviceLocalHeap && total > caps.largestDeviceLocalHeap)
    return Error{"image size " + size + ": the attachments need " + gib(total) +
                 " together, more than " + device + "'s memory (" +
                 gib(caps.largestDeviceLocalHeap) + ")"};
  return {};
}

OffscreenTarget::OffscreenTarget(const Context& ctx, const OffscreenDesc& desc) : desc_(desc) {
  if (desc.colorFormat != kColorFormat && desc.colorFormat != VK_FORMAT_B8G8R8A8_SRGB)
    throw std::invalid_argument("OffscreenTarget: colour format must be R8G8B8A8_SRGB or B8G8R8A8_SRGB");
  const VkImageUsageFlags attach = VK_IMAGE_USAGE_COLOR_ATTACHMENT_BIT | VK_IMAGE_USAGE_TRANSFER_SRC_BIT;
  color_ = Image(ctx, {.width = desc.width, .height = desc.height, .format = desc.colorFormat,
                       .usage = attach, .name = "offscreen.color"});
  depth_ = Image(ctx, {.width = desc.width, .height = desc.height, .format = kDepthFormat,
                       .usage = VK_IMAGE_USAGE_DEPTH_STENCIL_ATTACHMENT_BIT, .name = "offscreen.depth"});
  const VkDeviceSize pixels = VkDeviceSize(desc.width) * desc.height;
  colorReadback_ = Buffer(ctx, pixels * 4, VK_BUFFER_USAGE_TRANSFER_DST_BIT, MemoryUsage::Readback,
                          "offscreen.colorReadback");
  if (desc.normalAov) {
    normal_ = Image(ctx, {.width = desc.width, .height = desc.height, .format = kNormalFormat,
                          .usage = attach, .name = "offscreen.normal"});
    normalReadback_ = Buffer(ctx, pixels * 16, VK_BUFFER_USAGE_TRANSFER_DST_BIT,
                             MemoryUsage::Readback, "offscreen.normalReadback");
  }
}

std::vector<VkFormat> OffscreenTarget::colorFormats() const {
  if (desc_.normalAov) return {desc_.colorFormat, kNormalFormat};
  return {desc_.colorFormat};
}

void OffscreenTarget::beginRendering(VkCommandBuffer cmd, glm::vec4 clear, bool keepDepth) const {
  const auto colorStage = VK_PIPELINE_STAGE_2_COLOR_ATTACHMENT_OUTPUT_BIT;
  const auto colorWrite = VK_ACCESS_2_COLOR_ATTACHMENT_WRITE_BIT;
  // The previous contents are discarded (UNDEFINED): every frame clears. The source scope covers a
  // previous frame's copy or blit (the window's) out of the same image.
  auto toAttachment = [&](const Image& img) {
    transitionImage(cmd, img.handle(), VK_IMAGE_ASPECT_COLOR_BIT, VK_IMAGE_LAYOUT_UNDEFINED,
                    VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL, kCopyOrBlit,
                    VK_ACCESS_2_TRANSFER_READ_BIT, colorStage, colorWrite);
  };
  toAttachment(color_);
  if (desc_.normalAov) toAttachment(normal_);
  transitionImage(cmd, depth_.handle(), VK_IMAGE_ASPECT_DEPTH_BIT, VK_IMAGE_LAYOUT_UNDEFINED,
                  VK_IMAGE_LAYOUT_DEPTH_ATTACHMENT_OPTIMAL,
                  VK_PIPELINE_STAGE_2_EARLY_FRAGMENT_TESTS_BIT | VK_PIPELINE_STAGE_2_LATE_FRAGMENT_TESTS_BIT,
                  VK_ACCESS_2_DEPTH_STENCIL_ATTACHMENT_WRITE_BIT,
                  VK_PIPELINE_STAGE_2_EARLY_FRAGMENT_TESTS_BIT | VK_PIPELINE_STAGE_2_LATE_FRAGMENT_TESTS_BIT,
                  VK_ACCESS_2_DEPTH_STENCIL_ATTACHMENT_READ_BIT | VK_ACCESS_2_DEPTH_STENCIL_ATTACHMENT_WRITE_BIT);
  beginPass(cmd, &clear, keepDepth);
}

void OffscreenTarget::nextPass(VkCommandBuffer cmd) const {
  vkCmdEndRendering(cmd);
  // The attachments stay in their layouts; the next pass's loads (colour output, depth's early
  // tests), tests and writes come after the last pass's stores.
  constexpr VkPipelineStageFlags2 kAttachments = VK_PIPELINE_STAGE_2_COLOR_ATTACHMENT_OUTPUT_BIT |
                                                 VK_PIPELINE_STAGE_2_EARLY_FRAGMENT_TESTS_BIT |
                                                 VK_PIPELINE_STAGE_2_LATE_FRAGMENT_TESTS_BIT;
  VkMemoryBarrier2 barrier{.sType = VK_STRUCTURE_TYPE_MEMORY_BARRIER_2,
                           .srcStageMask = kAttachments,
                           .srcAccessMask = VK_ACCESS_2_COLOR_ATTACHMENT_WRITE_BIT |
                                            VK_ACCESS_2_DEPTH_STENCIL_ATTACHMENT_WRITE_BIT,
                           .dstStageMask = kAttachments,
                           .dstAccessMask = VK_ACCESS_2_COLOR_ATTACHMENT_READ_BIT |
                                            VK_ACCESS_2_COLOR_ATTACHMENT_WRITE_BIT |
                                            VK_ACCESS_2_DEPTH_STENCIL_ATTACHMENT_READ_BIT |
                                            VK_ACCESS_2_DEPTH_STENCIL_ATTACHMENT_WRITE_BIT};
  VkDependencyInfo dep{.sType = VK_STRUCTURE_TYPE_DEPENDENCY_INFO,
                       .memoryBarrierCount = 1,
                       .pMemoryBarriers = &barrier};
  vkCmdPipelineBarrier2(cmd, &dep);
  beginPass(cmd, nullptr, /*keepDepth=*/true);
}

void OffscreenTarget::beginPass(VkCommandBuffer cmd, const glm::vec4* clear, bool keepDepth) const {
  const VkAttachmentLoadOp load = clear ? VK_ATTACHMENT_LOAD_OP_CLEAR : VK_ATTACHMENT_LOAD_OP_LOAD;
  const glm::vec4 background = clear ? *clear : glm::vec4(0.0f);
  VkRenderingAttachmentInfo colors[2] = {
      {.sType = VK_STRUCTURE_TYPE_RENDERING_ATTACHMENT_INFO,
       .imageView = color_.view(),
       .imageLayout = VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL,
       .loadOp = load,
       .storeOp = VK_ATTACHMENT_STORE_OP_STORE,
       .clearValue = {.color = {{background.r, background.g, background.b, background.a}}}},
      {.sType = VK_STRUCTURE_TYPE_RENDERING_ATTACHMENT_INFO,
       .imageView = normal_.view(),
       .imageLayout = VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL,
       .loadOp = load,
       .storeOp = VK_ATTACHMENT_STORE_OP_STORE,
       .clearValue = {.color = {{0.0f, 0.0f, 0.0f, 0.0f}}}}};
  VkRenderingAttachmentInfo depth{
      .sType = VK_STRUCTURE_TYPE_RENDERING_ATTACHMENT_INFO,
      .imageView = depth_.view(),
      .imageLayout = VK_IMAGE_LAYOUT_DEPTH_ATTACHMENT_OPTIMAL,
      .loadOp = load,
      .storeOp = keepDepth ? VK_ATTACHMENT_STORE_OP_STORE : VK_ATTACHMENT_STORE_OP_DONT_CARE,
      .clearValue = {.depthStencil = {1.0f, 0}}};
  VkRenderingInfo info{.sType = VK_STRUCTURE_TYPE_RENDERING_INFO,
                       .renderArea = {{0, 0}, {desc_.width, desc_.height}},
                       .layerCount = 1,
                       .colorAttachmentCount = desc_.normalAov ? 2u : 1u,
                       .pColorAttachments = colors,
                       .pDepthAttachment = &depth};
  vkCmdBeginRendering(cmd, &info);

  const float w = static_cast<float>(desc_.width), h = static_cast<float>(desc_.height);
  VkViewport viewport{.x = 0, .y = h, .width = w, .height = -h, .minDepth = 0, .maxDepth = 1};
  VkRect2D scissor{{0, 0}, {desc_.width, desc_.height}};
  vkCmdSetViewport(cmd, 0, 1, &viewport);
  vkCmdSetScissor(cmd, 0, 1, &scissor);
}

void OffscreenTarget::endRenderingAndCopy(VkCommandBuffer cmd) const {
  endRendering(cmd);
  copyToReadback(cmd);
}

void OffscreenTarget::endRendering(VkCommandBuffer cmd) const {
  vkCmdEndRendering(cmd);
  auto toTransferSource = [&](const Image& img) {
    transitionImage(cmd, img.handle(), VK_IMAGE_ASPECT_COLOR_BIT, VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL,
                    VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL, VK_PIPELINE_STAGE_2_COLOR_ATTACHMENT_OUTPUT_BIT,
                    VK_ACCESS_2_COLOR_ATTACHMENT_WRITE_BIT, kCopyOrBlit, VK_ACCESS_2_TRANSFER_READ_BIT);
  };
  toTransferSource(color_);
  if (desc_.normalAov) toTransferSource(normal_);
}

void OffscreenTarget::copyToReadback(VkCommandBuffer cmd) const {
  auto copyOut = [&](const Image& img, const Buffer& dst) {
    VkBufferImageCopy region{.imageSubresource = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 0, 1},
                             .imageExtent = {desc_.width, desc_.height, 1}};
    vkCmdCopyImageToBuffer(cmd, img.handle(), VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL, dst.handle(), 1, &region);
  };
  copyOut(color_, colorReadback_);
  if (desc_.normalAov) copyOut(normal_, normalReadback_);
  // Make the copies visible to the host once the fence signals.
  barrierToHost(cmd, VK_PIPELINE_STAGE_2_COPY_BIT, VK_ACCESS_2_TRANSFER_WRITE_BIT);
}

ImageData OffscreenTarget::readColor() const {
  ImageData img = makeImageOnHugePages(int(desc_.width), int(desc_.height), 4, PixelType::U8);
  colorReadback_.invalidate();
  std::memcpy(img.pixels.data(), colorReadback_.mapped(), img.byteSize());
  if (desc_.colorFormat == VK_FORMAT_B8G8R8A8_SRGB)
    for (std::size_t i = 0; i + 3 < img.pixels.size(); i += 4) std::swap(img.pixels[i], img.pixels[i + 2]);
  return img;
}

ImageData OffscreenTarget::readNormals() const {
  if (!desc_.normalAov) return {};
  ImageData img = makeImageOnHugePages(int(desc_.width), int(desc_.height), 4, PixelType::F32);
  normalReadback_.invalidate();
  std::memcpy(img.pixels.data(), normalReadback_.mapped(), img.byteSize());
  return img;
}

}  // namespace wrinkle
