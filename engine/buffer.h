// Move-only owner of a VkBuffer and its memory (one allocation per buffer: wrinkle's scenes hold
// a handful of buffers, so a sub-allocator would be code without a purpose).
#pragma once

#include <cstddef>
#include <span>
#include <string>

#include <vulkan/vulkan.h>

namespace wrinkle {

class Context;

enum class MemoryUsage {
  DeviceLocal,  // written by transfers only
  Upload,       // host-visible, coherent, persistently mapped: staging and uniforms
  Readback,     // host-visible, cached where available, persistently mapped
};

class Buffer {
 public:
  Buffer() = default;
  Buffer(const Context& ctx, VkDeviceSize size, VkBufferUsageFlags usage, MemoryUsage memory,
         const std::string& name);
  ~Buffer();
  Buffer(Buffer&& other) noexcept;
  Buffer& operator=(Buffer&& other) noexcept;
  Buffer(const Buffer&) = delete;
  Buffer& operator=(const Buffer&) = delete;

  VkBuffer handle() const { return buffer_; }
  VkDeviceSize size() const { return size_; }
  /// Host pointer for Upload and Readback buffers; nullptr for DeviceLocal.
  void* mapped() const { return mapped_; }
  /// Makes device writes visible to the host (no-op on coherent memory).
  void invalidate() const;

 private:
  void release();
  VkDevice device_ = VK_NULL_HANDLE;
  VkBuffer buffer_ = VK_NULL_HANDLE;
  VkDeviceMemory memory_ = VK_NULL_HANDLE;
  VkDeviceSize size_ = 0;
  void* mapped_ = nullptr;
  bool coherent_ = true;
};

/// A device-local buffer filled with `bytes` through a staging buffer (one submit, waited on).
Buffer uploadBuffer(Context& ctx, std::span<const std::byte> bytes, VkBufferUsageFlags usage,
                    const std::string& name);

}  // namespace wrinkle
