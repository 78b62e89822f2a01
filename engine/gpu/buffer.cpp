#include "gpu/buffer.h"

#include <algorithm>
#include <cstring>
#include <utility>

#include "core/clock.h"
#include "core/huge_pages.h"
#include "core/workers.h"
#include "gpu/context.h"
#include "gpu/huge_page_memory.h"
#include "gpu/texture.h"
#include "gpu/vk_check.h"

namespace wrinkle {

Buffer::Buffer(const Context& ctx, VkDeviceSize size, VkBufferUsageFlags usage, MemoryUsage memory,
               const std::string& name)
    : device_(ctx.device()), size_(size) {
  VkBufferCreateInfo info{.sType = VK_STRUCTURE_TYPE_BUFFER_CREATE_INFO,
                          .size = size,
                          .usage = usage,
                          .sharingMode = VK_SHARING_MODE_EXCLUSIVE};
  VK_CHECK(vkCreateBuffer(device_, &info, nullptr, buffer_.receive(device_)));
  ctx.setName(buffer_.get(), VK_OBJECT_TYPE_BUFFER, name);

  VkMemoryRequirements req;
  vkGetBufferMemoryRequirements(device_, buffer_.get(), &req);
  VkMemoryPropertyFlags required = 0, preferred = 0;
  switch (memory) {
    case MemoryUsage::DeviceLocal: required = VK_MEMORY_PROPERTY_DEVICE_LOCAL_BIT; break;
    case MemoryUsage::Upload:
      required = VK_MEMORY_PROPERTY_HOST_VISIBLE_BIT | VK_MEMORY_PROPERTY_HOST_COHERENT_BIT;
      break;
    case MemoryUsage::Readback:
      required = VK_MEMORY_PROPERTY_HOST_VISIBLE_BIT;
      preferred = VK_MEMORY_PROPERTY_HOST_CACHED_BIT;
      break;
    case MemoryUsage::HostWritten:
      required = kHostWrittenMemory;
      break;
  }
  std::uint32_t type = ctx.findMemoryType(req.memoryTypeBits, required, preferred);
  VkPhysicalDeviceMemoryProperties props;
  vkGetPhysicalDeviceMemoryProperties(ctx.physicalDevice(), &props);
  coherent_ = (props.memoryTypes[type].propertyFlags & VK_MEMORY_PROPERTY_HOST_COHERENT_BIT) != 0;

  // On lavapipe the memory is fresh anonymous memory that the caller or a copy fills page by page
  // (a staging buffer of a 2048^2 texture is 21 MB, a 1024^2 readback 4 MB): placed on huge pages,
  // that is a fault per 2 MiB (gpu/huge_page_memory.h).
  const VkDeviceSize offset = allocateOnHugePages(ctx, req, type, memory_);
  VK_CHECK(vkBindBufferMemory(device_, buffer_.get(), memory_.get(), offset));
  if (memory != MemoryUsage::DeviceLocal)
    VK_CHECK(vkMapMemory(device_, memory_.get(), offset, VK_WHOLE_SIZE, 0, &mapped_));
}

Buffer::Buffer(Buffer&& other) noexcept { *this = std::move(other); }

Buffer& Buffer::operator=(Buffer&& other) noexcept {
  if (this != &other) {
    buffer_ = std::move(other.buffer_);  // the buffer goes before its memory
    memory_ = std::move(other.memory_);
    device_ = std::exchange(other.device_, VK_NULL_HANDLE);
    size_ = std::exchange(other.size_, 0);
    mapped_ = std::exchange(other.mapped_, nullptr);
    coherent_ = other.coherent_;
  }
  return *this;
}

void Buffer::invalidate() const {
  if (coherent_ || !mapped_) return;
  VkMappedMemoryRange range{.sType = VK_STRUCTURE_TYPE_MAPPED_MEMORY_RANGE,
                            .memory = memory_.get(),
                            .offset = 0,
                            .size = VK_WHOLE_SIZE};
  VK_CHECK(vkInvalidateMappedMemoryRanges(device_, 1, &range));
}

Buffer& UploadBatch::stage(VkDeviceSize size, const std::string& name) {
  staging_.emplace_back(ctx_, std::max<VkDeviceSize>(size, 4), VK_BUFFER_USAGE_TRANSFER_SRC_BIT,
                        MemoryUsage::Upload, name + ".staging");
  return staging_.back();
}

Buffer UploadBatch::buffer(std::span<const std::byte> bytes, VkBufferUsageFlags usage,
                           const std::string& name) {
  const VkDeviceSize size = std::max<VkDeviceSize>(bytes.size(), 4);
  if (ctx_.capabilities().hostWrittenBuffers) {
    // The host's writes before the submit that reads them are visible to it (coherent memory).
    Buffer written(ctx_, size, usage, MemoryUsage::HostWritten, name);
    if (!bytes.empty()) std::memcpy(written.mapped(), bytes.data(), bytes.size());
    return written;
  }
  std::memcpy(stage(bytes.size(), name).mapped(), bytes.data(), bytes.size());
  Buffer buffer(ctx_, size, usage | VK_BUFFER_USAGE_TRANSFER_DST_BIT, MemoryUsage::DeviceLocal,
                name);
  buffers_.push_back({buffer.handle(), staging_.size() - 1, bytes.size()});
  return buffer;
}

std::span<std::byte> UploadBatch::image(VkImage image, std::uint32_t mipLevels, VkDeviceSize size,
                                        std::vector<ImageRegion> regions, const std::string& name) {
  Buffer& staging = stage(size, name);
  images_.push_back({image, mipLevels, staging_.size() - 1, std::move(regions)});
  return {static_cast<std::byte*>(staging.mapped()), std::size_t(size)};
}

void UploadBatch::hostWrittenImage(VkImage image, std::uint32_t mipLevels) {
  hostWritten_.emplace_back(image, mipLevels);
}

void UploadBatch::fill(std::function<Status(FillTimes&)> work) {
  fills_.push_back(std::move(work));
}

Status UploadBatch::submit() {
  if (!fills_.empty()) {
    std::vector<Status> done(fills_.size());
    std::vector<FillTimes> times(fills_.size());
    const auto start = Clock::now();
    forEachInParallel(fills_.size(), [&](std::size_t i) { done[i] = fills_[i](times[i]); });
    fillReport_.wallMs += msSince(start);
    for (const FillTimes& t : times) {
      fillReport_.decodes += t.decodeMs > 0 ? 1 : 0;
      fillReport_.decodeSumMs += t.decodeMs;
      fillReport_.decodeCpuMs += t.decodeCpuMs;
    }
    fills_.clear();
    for (Status& s : done)
      if (!s) return s;
  }
  if (buffers_.empty() && images_.empty() && hostWritten_.empty()) return {};
  Status s = ctx_.submitAndWait([&](VkCommandBuffer cmd) {
    for (const PendingBuffer& b : buffers_) {
      VkBufferCopy region{.size = b.size};
      if (b.size) vkCmdCopyBuffer(cmd, staging_[b.staging].handle(), b.buffer, 1, &region);
    }
    for (const PendingImage& img : images_) {
      transitionImage(cmd, img.image, VK_IMAGE_ASPECT_COLOR_BIT, VK_IMAGE_LAYOUT_UNDEFINED,
                      VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL, VK_PIPELINE_STAGE_2_NONE, VK_ACCESS_2_NONE,
                      VK_PIPELINE_STAGE_2_COPY_BIT, VK_ACCESS_2_TRANSFER_WRITE_BIT);
      std::vector<VkBufferImageCopy> copies;
      for (const ImageRegion& r : img.regions)
        copies.push_back({.bufferOffset = r.offset,
                          .imageSubresource = {VK_IMAGE_ASPECT_COLOR_BIT, r.mipLevel, 0, 1},
                          .imageExtent = {r.width, r.height, 1}});
      vkCmdCopyBufferToImage(cmd, staging_[img.staging].handle(), img.image,
                             VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL,
                             static_cast<std::uint32_t>(copies.size()), copies.data());
      transitionImage(cmd, img.image, VK_IMAGE_ASPECT_COLOR_BIT, VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL,
                      VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL, VK_PIPELINE_STAGE_2_COPY_BIT,
                      VK_ACCESS_2_TRANSFER_WRITE_BIT,
                      VK_PIPELINE_STAGE_2_VERTEX_SHADER_BIT | VK_PIPELINE_STAGE_2_FRAGMENT_SHADER_BIT,
                      VK_ACCESS_2_SHADER_SAMPLED_READ_BIT);
    }
    // The host's writes before the submit are visible to it (Vulkan's host write ordering); the
    // layout transition keeps them (PREINITIALIZED, not UNDEFINED).
    for (const auto& [image, mipLevels] : hostWritten_)
      transitionImage(cmd, image, VK_IMAGE_ASPECT_COLOR_BIT, VK_IMAGE_LAYOUT_PREINITIALIZED,
                      VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL, VK_PIPELINE_STAGE_2_HOST_BIT,
                      VK_ACCESS_2_HOST_WRITE_BIT,
                      VK_PIPELINE_STAGE_2_VERTEX_SHADER_BIT | VK_PIPELINE_STAGE_2_FRAGMENT_SHADER_BIT,
                      VK_ACCESS_2_SHADER_SAMPLED_READ_BIT, 0, mipLevels);
    // Vertex and index buffers are read by the vertex input stage of later submits; a global
    // barrier covers them all.
    VkMemoryBarrier2 barrier{.sType = VK_STRUCTURE_TYPE_MEMORY_BARRIER_2,
                             .srcStageMask = VK_PIPELINE_STAGE_2_COPY_BIT,
                             .srcAccessMask = VK_ACCESS_2_TRANSFER_WRITE_BIT,
                             .dstStageMask = VK_PIPELINE_STAGE_2_VERTEX_INPUT_BIT,
                             .dstAccessMask = VK_ACCESS_2_VERTEX_ATTRIBUTE_READ_BIT | VK_ACCESS_2_INDEX_READ_BIT};
    VkDependencyInfo dep{.sType = VK_STRUCTURE_TYPE_DEPENDENCY_INFO,
                         .memoryBarrierCount = 1,
                         .pMemoryBarriers = &barrier};
    vkCmdPipelineBarrier2(cmd, &dep);
  });
  staging_.clear();
  buffers_.clear();
  images_.clear();
  hostWritten_.clear();
  return s;
}

Buffer uploadBuffer(Context& ctx, std::span<const std::byte> bytes, VkBufferUsageFlags usage,
                    const std::string& name) {
  UploadBatch batch(ctx);
  Buffer buffer = batch.buffer(bytes, usage, name);
  if (Status s = batch.submit(); !s) throw VulkanError(VK_TIMEOUT, name + ": upload: " + s.error().message);
  return buffer;
}

}  // namespace wrinkle
