// One owner per Vulkan object created from a VkDevice: a move-only holder that destroys its handle
// with the matching vkDestroy* / vkFree* call. A class that creates several objects keeps each in
// one of these members as soon as it exists, so a throw halfway through its constructor (a failed
// VK_CHECK) destroys what was created before it: members that are fully built are destroyed even
// when the constructor does not finish, the class's own destructor is not.
#pragma once

#include <utility>

#include <vulkan/vulkan.h>

namespace wrinkle {

template <class T, void (*Destroy)(VkDevice, T, const VkAllocationCallbacks*)>
class DeviceHandle {
 public:
  DeviceHandle() = default;
  DeviceHandle(VkDevice device, T handle) : device_(device), handle_(handle) {}
  ~DeviceHandle() { reset(); }
  DeviceHandle(DeviceHandle&& other) noexcept
      : device_(std::exchange(other.device_, VK_NULL_HANDLE)),
        handle_(std::exchange(other.handle_, VK_NULL_HANDLE)) {}
  DeviceHandle& operator=(DeviceHandle&& other) noexcept {
    if (this != &other) {
      reset();
      device_ = std::exchange(other.device_, VK_NULL_HANDLE);
      handle_ = std::exchange(other.handle_, VK_NULL_HANDLE);
    }
    return *this;
  }
  DeviceHandle(const DeviceHandle&) = delete;
  DeviceHandle& operator=(const DeviceHandle&) = delete;

  T get() const { return handle_; }
  explicit operator bool() const { return handle_ != VK_NULL_HANDLE; }

  /// Destroys the object held (if any) and returns where a vkCreate* call writes the new one,
  /// which this then owns: VK_CHECK(vkCreateBuffer(device, &info, nullptr,
  /// buffer.receive(device))).
  T* receive(VkDevice device) {
    reset();
    device_ = device;
    return &handle_;
  }

  /// Gives the object up without destroying it (work in flight that never ends still uses it).
  T release() {
    device_ = VK_NULL_HANDLE;
    return std::exchange(handle_, VK_NULL_HANDLE);
  }

  void reset() {
    if (handle_ != VK_NULL_HANDLE) Destroy(device_, handle_, nullptr);
    handle_ = VK_NULL_HANDLE;
  }

 private:
  VkDevice device_ = VK_NULL_HANDLE;
  T handle_ = VK_NULL_HANDLE;
};

using UniqueBuffer = DeviceHandle<VkBuffer, vkDestroyBuffer>;
using UniqueMemory = DeviceHandle<VkDeviceMemory, vkFreeMemory>;
using UniqueImage = DeviceHandle<VkImage, vkDestroyImage>;
using UniqueImageView = DeviceHandle<VkImageView, vkDestroyImageView>;
using UniqueSampler = DeviceHandle<VkSampler, vkDestroySampler>;
using UniqueShaderModule = DeviceHandle<VkShaderModule, vkDestroyShaderModule>;
using UniquePipelineLayout = DeviceHandle<VkPipelineLayout, vkDestroyPipelineLayout>;
using UniquePipeline = DeviceHandle<VkPipeline, vkDestroyPipeline>;
using UniqueQueryPool = DeviceHandle<VkQueryPool, vkDestroyQueryPool>;

}  // namespace wrinkle
