// One owner per Vulkan object created from a VkDevice: a move-only holder that destroys its handle
// with the matching vkDestroy* / vkFree* call. A class that creates several objects keeps each in
// one of these members as soon as it exists, so a throw halfway through its constructor (a failed
// VK_CHECK) destroys what was created before it: members that are fully built are destroyed even
// when the constructor does not finish, the class's own destructor is not. Each live handle is
// counted (gpu/live_objects.h).
#pragma once

#include <utility>

#include <vulkan/vulkan.h>

#include "gpu/live_objects.h"

namespace wrinkle {

template <class T, void (*Destroy)(VkDevice, T, const VkAllocationCallbacks*), VkObjectType Type>
class DeviceHandle {
 public:
  DeviceHandle() = default;
  DeviceHandle(VkDevice device, T handle) : device_(device), handle_(handle) {
    if (handle_ != VK_NULL_HANDLE) countVulkanObject(Type, +1);
  }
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

  /// Where a vkCreate* call writes the handle, for the length of that call; counts it once
  /// written (at the end of the full expression).
  class Receiver {
   public:
    explicit Receiver(T* slot) : slot_(slot) {}
    ~Receiver() {
      if (*slot_ != VK_NULL_HANDLE) countVulkanObject(Type, +1);
    }
    Receiver(const Receiver&) = delete;
    Receiver& operator=(const Receiver&) = delete;
    operator T*() const { return slot_; }  // NOLINT(google-explicit-constructor)

   private:
    T* slot_;
  };

  /// Destroys the object held (if any) and returns where a vkCreate* call writes the new one,
  /// which this then owns: VK_CHECK(vkCreateBuffer(device, &info, nullptr,
  /// buffer.receive(device))).
  Receiver receive(VkDevice device) {
    reset();
    device_ = device;
    return Receiver(&handle_);
  }

  /// Gives the object up without destroying it (work in flight that never ends still uses it);
  /// it still counts as live.
  T release() {
    device_ = VK_NULL_HANDLE;
    return std::exchange(handle_, VK_NULL_HANDLE);
  }

  void reset() {
    if (handle_ != VK_NULL_HANDLE) {
      Destroy(device_, handle_, nullptr);
      countVulkanObject(Type, -1);
    }
    handle_ = VK_NULL_HANDLE;
  }

 private:
  VkDevice device_ = VK_NULL_HANDLE;
  T handle_ = VK_NULL_HANDLE;
};

using UniqueBuffer = DeviceHandle<VkBuffer, vkDestroyBuffer, VK_OBJECT_TYPE_BUFFER>;
using UniqueMemory = DeviceHandle<VkDeviceMemory, vkFreeMemory, VK_OBJECT_TYPE_DEVICE_MEMORY>;
using UniqueImage = DeviceHandle<VkImage, vkDestroyImage, VK_OBJECT_TYPE_IMAGE>;
using UniqueImageView = DeviceHandle<VkImageView, vkDestroyImageView, VK_OBJECT_TYPE_IMAGE_VIEW>;
using UniqueSampler = DeviceHandle<VkSampler, vkDestroySampler, VK_OBJECT_TYPE_SAMPLER>;
using UniqueShaderModule = DeviceHandle<VkShaderModule, vkDestroyShaderModule, VK_OBJECT_TYPE_SHADER_MODULE>;
using UniquePipelineLayout =
    DeviceHandle<VkPipelineLayout, vkDestroyPipelineLayout, VK_OBJECT_TYPE_PIPELINE_LAYOUT>;
using UniquePipeline = DeviceHandle<VkPipeline, vkDestroyPipeline, VK_OBJECT_TYPE_PIPELINE>;
using UniqueRenderPass = DeviceHandle<VkRenderPass, vkDestroyRenderPass, VK_OBJECT_TYPE_RENDER_PASS>;
using UniqueFramebuffer =
    DeviceHandle<VkFramebuffer, vkDestroyFramebuffer, VK_OBJECT_TYPE_FRAMEBUFFER>;
using UniqueQueryPool = DeviceHandle<VkQueryPool, vkDestroyQueryPool, VK_OBJECT_TYPE_QUERY_POOL>;
using UniqueCommandPool =
    DeviceHandle<VkCommandPool, vkDestroyCommandPool, VK_OBJECT_TYPE_COMMAND_POOL>;

}  // namespace wrinkle
