// Move-only owner of a VkBuffer and its memory (one allocation per buffer: wrinkle's scenes hold
// a handful of buffers, so a sub-allocator would be code without a purpose).
#pragma once

#include <cstddef>
#include <functional>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include "core/error.h"
#include "gpu/device_handle.h"

#include <vulkan/vulkan.h>

namespace wrinkle {

class Context;

enum class MemoryUsage {
  DeviceLocal,  // written by transfers only
  Upload,       // host-visible, coherent, persistently mapped: staging and uniforms
  Readback,     // host-visible, cached where available, persistently mapped
  HostWritten,  // device-local and host-visible, coherent, persistently mapped (a CPU device's)
};

class Buffer {
 public:
  Buffer() = default;
  Buffer(const Context& ctx, VkDeviceSize size, VkBufferUsageFlags usage, MemoryUsage memory,
         const std::string& name);
  Buffer(Buffer&& other) noexcept;
  Buffer& operator=(Buffer&& other) noexcept;
  Buffer(const Buffer&) = delete;
  Buffer& operator=(const Buffer&) = delete;

  VkBuffer handle() const { return buffer_.get(); }
  VkDeviceSize size() const { return size_; }
  /// Host pointer for Upload and Readback buffers; nullptr for DeviceLocal.
  void* mapped() const { return mapped_; }
  /// Makes device writes visible to the host (no-op on coherent memory).
  void invalidate() const;

 private:
  VkDevice device_ = VK_NULL_HANDLE;
  // Members are destroyed in reverse order: the buffer, then its memory (which unmaps it).
  UniqueMemory memory_;
  UniqueBuffer buffer_;
  VkDeviceSize size_ = 0;
  void* mapped_ = nullptr;
  bool coherent_ = true;
};

/// Collects uploads into device-local buffers and images and submits them together: one staging
/// buffer per upload, one submit for all (a submit and fence wait per buffer costs more than the
/// copies on lavapipe). Where the device allows it (Capabilities::hostWrittenBuffers), a buffer's
/// bytes are written into the buffer itself instead, at once.
class UploadBatch {
 public:
  explicit UploadBatch(Context& ctx) : ctx_(ctx) {}

  /// A device-local buffer that holds `bytes` once submit() has returned.
  Buffer buffer(std::span<const std::byte> bytes, VkBufferUsageFlags usage, const std::string& name);
  /// How many buffers wait for submit()'s copy from their staging buffer (none where written in
  /// place).
  std::size_t stagedBuffers() const { return buffers_.size(); }

  struct ImageRegion {
    VkDeviceSize offset;  // into `bytes`
    std::uint32_t mipLevel, width, height;
  };
  /// Staging memory of `size` bytes (mapped, not initialized) that the caller fills; submit()
  /// copies it into the given mip levels of `image` (UNDEFINED before, SHADER_READ_ONLY after).
  /// Handed out rather than copied from a span: a texture's texels are written once, in place.
  std::span<std::byte> image(VkImage image, std::uint32_t mipLevels, VkDeviceSize size,
                             std::vector<ImageRegion> regions, const std::string& name);

  /// An image whose texels the host has written (LINEAR tiling, PREINITIALIZED; no copy):
  /// submit() moves its `mipLevels` levels to SHADER_READ_ONLY_OPTIMAL.
  void hostWrittenImage(VkImage image, std::uint32_t mipLevels);

  /// What a fill() item measured of its work: the time its image decode took (wall and CPU).
  struct FillTimes {
    double decodeMs = 0, decodeCpuMs = 0;
  };
  /// Host work that writes memory handed out above (a texture's level 0 decoded into its own
  /// memory, then its mip chain): submit() runs every item at once, on the process's workers
  /// (core/workers.h), before it records anything, and returns the first item's Error.
  void fill(std::function<Status(FillTimes&)> work);
  /// The fill items' figures once submit() has run them: how many decoded an image, their decode
  /// times summed (one core's worth, wall and CPU), and the fill's wall time, start to end.
  struct FillReport {
    int decodes = 0;
    double decodeSumMs = 0, decodeCpuMs = 0, wallMs = 0;
  };
  const FillReport& fillReport() const { return fillReport_; }

  /// Runs the fill() items, then records every copy into one command buffer, submits it and
  /// waits. Staging is freed after.
  Status submit();

 private:
  struct PendingImage {
    VkImage image;
    std::uint32_t mipLevels;
    std::size_t staging;  // index into staging_
    std::vector<ImageRegion> regions;
  };
  struct PendingBuffer {
    VkBuffer buffer;
    std::size_t staging;
    VkDeviceSize size;
  };
  Buffer& stage(VkDeviceSize size, const std::string& name);
  Context& ctx_;
  std::vector<Buffer> staging_;
  std::vector<PendingBuffer> buffers_;
  std::vector<PendingImage> images_;
  std::vector<std::pair<VkImage, std::uint32_t>> hostWritten_;  // image, mip levels
  std::vector<std::function<Status(FillTimes&)>> fills_;
  FillReport fillReport_;
};

/// A device-local buffer filled with `bytes` through a staging buffer (one submit, waited on).
Buffer uploadBuffer(Context& ctx, std::span<const std::byte> bytes, VkBufferUsageFlags usage,
                    const std::string& name);

}  // namespace wrinkle
