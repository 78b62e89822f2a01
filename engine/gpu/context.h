// The Vulkan instance, one physical device, one logical device and one queue; no window.
//
// lavapipe is chosen by default so results are reproducible anywhere; `device` picks another by
// index or by a case-insensitive part of its name. Only Vulkan 1.3 core features that lavapipe has
// are required (dynamic rendering, synchronization2); optional ones are reported in Capabilities.
// With validation on, a debug messenger counts and prints every warning and error, and tests fail
// on any.
#pragma once

#include <chrono>
#include <cstdint>
#include <functional>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include <vulkan/vulkan.h>

#include "core/error.h"

namespace wrinkle {

struct ContextOptions {
  bool validation = false;
  std::string device;  // "": lavapipe if present, else the first device; "2"; or "nvidia"
  std::string appName = "wrinkle";
  std::vector<const char*> instanceExtensions;  // e.g. a window sample's surface extensions
  std::vector<const char*> deviceExtensions;    // e.g. VK_KHR_swapchain
  // Enabled where the device has them (hasDeviceExtension() says which were).
  std::vector<const char*> optionalDeviceExtensions;
  // Every texture through a staging buffer, also on a CPU device where Texture::create writes
  // them in place (Capabilities::hostWrittenTextures): the fallback path, for tests comparing both.
  bool stagedTextures = false;
  // Every buffer through a staging buffer and a copy, also on a CPU device where UploadBatch
  // writes them in place (Capabilities::hostWrittenBuffers): the fallback path, for tests.
  bool stagedBuffers = false;
  // With validation: also called with every message, including those printed while the context is
  // destroyed (the object tracker's list of objects never destroyed, at vkDestroyDevice), which
  // validationMessages() can no longer be asked for. From the thread that made the Vulkan call.
  std::function<void(const std::string&)> onValidationMessage;
};

/// The memory properties of a buffer the host writes and the device reads in place
/// (Capabilities::hostWrittenBuffers, MemoryUsage::HostWritten).
inline constexpr VkMemoryPropertyFlags kHostWrittenMemory = VK_MEMORY_PROPERTY_DEVICE_LOCAL_BIT |
                                                            VK_MEMORY_PROPERTY_HOST_VISIBLE_BIT |
                                                            VK_MEMORY_PROPERTY_HOST_COHERENT_BIT;

/// Optional features, enabled when the device has them; code that needs one checks here.
struct Capabilities {
  bool tessellationShader = false;
  bool fillModeNonSolid = false;
  bool samplerAnisotropy = false;
  float maxSamplerAnisotropy = 1.0f;
  bool shaderFloat16 = false;
  bool timestamps = false;  // timestampValidBits > 0 on the queue
  float timestampPeriodNs = 1.0f;
  // A CPU device (lavapipe), unless ContextOptions::stagedTextures: Texture::create writes a
  // texture's texels straight into a mapped LINEAR image where the format allows it with the
  // texture's mip count (gpu/texture.h). On a GPU, optimal tiling samples faster.
  bool hostWrittenTextures = false;
  // A CPU device with a device-local, host-visible and coherent memory type (lavapipe's only
  // one), unless ContextOptions::stagedBuffers: UploadBatch::buffer writes the bytes straight into
  // the buffer's mapped memory. No staging buffer, no copy: on lavapipe both are fresh memory.
  bool hostWrittenBuffers = false;
  // Size limits, for checking a render's allocations before any is made.
  VkDeviceSize maxMemoryAllocationSize = 0;  // one vkAllocateMemory (Vulkan 1.1)
  VkDeviceSize maxBufferSize = 0;            // one buffer (Vulkan 1.3)
  VkDeviceSize largestDeviceLocalHeap = 0;   // bytes
};

struct PhysicalDeviceSummary {
  std::uint32_t index = 0;
  std::string name;
  VkPhysicalDeviceType type = VK_PHYSICAL_DEVICE_TYPE_OTHER;
  std::uint32_t apiVersion = 0;
};

const char* deviceTypeName(VkPhysicalDeviceType type);

/// Called before a process's first Vulkan call (Context::create calls it too, but a front end
/// that starts threads first calls it before them: it sets an environment variable). For the
/// default device (`options.device` empty, lavapipe), has the loader load lavapipe's driver alone
/// (VK_DRIVER_FILES set to lavapipe's manifests, lvp_icd.*.json, where the loader would find
/// them): the other drivers (radv, anv, hasvk on Debian 12) are not used, and dynamically linking
/// them costs ~40 ms of CPU per process here. A user's own choice through the loader's variables
/// (VK_DRIVER_FILES, VK_ICD_FILENAMES, VK_ADD_DRIVER_FILES, VK_LOADER_DRIVERS_SELECT,
/// VK_LOADER_DRIVERS_DISABLE) is left alone, and so is a loader without lavapipe's manifest.
/// Returns true when the limit is set; Context::create lifts it and retries when it then fails.
bool limitLoaderToDefaultDriver(const ContextOptions& options);

/// What a front end's main() returns through: `code`, or, once a submit of any Context in this
/// process has timed out, the process ends here with `code` via _exit. The driver's threads still
/// run the lost work then, and a normal exit's static destructors (LLVM's, which lavapipe compiles
/// with) free what they use: a double free or a segfault. stdio is flushed first, and under
/// LeakSanitizer the leak check runs first (what the lost work holds is reachable, kept on
/// purpose).
int exitCodeAfterGpuWork(int code);

class Context {
 public:
  /// Expected failures (no Vulkan driver, no matching device, a device below 1.3, validation
  /// layer not installed) come back as an Error saying what to install or choose.
  static Result<std::unique_ptr<Context>> create(const ContextOptions& options);
  ~Context();
  Context(const Context&) = delete;
  Context& operator=(const Context&) = delete;

  VkInstance instance() const { return instance_; }
  VkPhysicalDevice physicalDevice() const { return physicalDevice_; }
  VkDevice device() const { return device_; }
  VkQueue queue() const { return queue_; }
  std::uint32_t queueFamily() const { return queueFamily_; }
  const PhysicalDeviceSummary& deviceSummary() const { return summary_; }
  const VkPhysicalDeviceProperties& properties() const { return properties_; }
  const Capabilities& capabilities() const { return caps_; }
  bool validationEnabled() const { return messenger_ != VK_NULL_HANDLE; }
  /// Whether `name` was enabled on the device (required, or optional and supported).
  bool hasDeviceExtension(const std::string& name) const;
  /// True after a submit timed out: the device may still be reading every resource it was given.
  bool hung() const { return hung_; }
  /// Keeps `resources` (the objects the timed-out work uses) alive for the rest of the process:
  /// destroying them under running work is a use after free in the driver.
  void keepWhileHung(std::shared_ptr<void> resources);

  /// Validation warnings and errors seen since creation (or the last reset), as printed.
  std::vector<std::string> validationMessages() const;
  std::size_t validationMessageCount() const;
  void resetValidationMessages();

  /// Records with `record` into a one-time command buffer, submits it and waits on a fence.
  /// A wait longer than `timeout` returns an Error instead of hanging; the context is then
  /// unusable for further submits (lavapipe cannot cancel work in flight), and hung() is true.
  Status submitAndWait(const std::function<void(VkCommandBuffer)>& record,
                       std::chrono::milliseconds timeout = std::chrono::seconds(30));

  /// A memory type with all of `required` among `typeBits`; prefers one that also has `preferred`.
  std::uint32_t findMemoryType(std::uint32_t typeBits, VkMemoryPropertyFlags required,
                               VkMemoryPropertyFlags preferred = 0) const;

  /// Names a Vulkan object for validation messages and debuggers (no-op without debug utils).
  void setName(VkObjectType type, std::uint64_t handle, const std::string& name) const;
  template <class Handle>
  void setName(Handle handle, VkObjectType type, const std::string& name) const {
    setName(type, reinterpret_cast<std::uint64_t>(handle), name);
  }

  /// The devices the loader reports, for --list-devices and error messages.
  static Result<std::vector<PhysicalDeviceSummary>> listDevices();

 private:
  Context() = default;
  // create() with the loader as it is set; its steps, in order.
  static Result<std::unique_ptr<Context>> createOnce(const ContextOptions& options);
  Status createInstance(const ContextOptions& options);
  Status choosePhysicalDevice(const ContextOptions& options);
  void createDevice(const ContextOptions& options);
  void createCommandObjects();
  static VKAPI_ATTR VkBool32 VKAPI_CALL debugCallback(
      VkDebugUtilsMessageSeverityFlagBitsEXT severity, VkDebugUtilsMessageTypeFlagsEXT types,
      const VkDebugUtilsMessengerCallbackDataEXT* data, void* user);

  VkInstance instance_ = VK_NULL_HANDLE;
  VkDebugUtilsMessengerEXT messenger_ = VK_NULL_HANDLE;
  VkPhysicalDevice physicalDevice_ = VK_NULL_HANDLE;
  VkDevice device_ = VK_NULL_HANDLE;
  VkQueue queue_ = VK_NULL_HANDLE;
  std::uint32_t queueFamily_ = 0;
  VkCommandPool commandPool_ = VK_NULL_HANDLE;
  VkCommandBuffer commandBuffer_ = VK_NULL_HANDLE;
  VkFence fence_ = VK_NULL_HANDLE;
  bool hung_ = false;
  PhysicalDeviceSummary summary_;
  std::vector<std::string> deviceExtensions_;  // enabled on device_
  VkPhysicalDeviceProperties properties_{};
  Capabilities caps_;
  PFN_vkSetDebugUtilsObjectNameEXT setObjectName_ = nullptr;

  std::function<void(const std::string&)> onValidationMessage_;
  mutable std::mutex messagesMutex_;
  std::vector<std::string> messages_;
};

}  // namespace wrinkle
