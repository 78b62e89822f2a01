#include "gpu/context.h"

#include <sys/utsname.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cctype>
#include <cstdio>
#include <cstdlib>
#include <cstring>

#include "gpu/live_objects.h"
#include "gpu/vk_check.h"

// GCC defines __SANITIZE_ADDRESS__ under ASan, clang only answers __has_feature.
#if defined(__SANITIZE_ADDRESS__)
#define WRINKLE_ASAN 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
#define WRINKLE_ASAN 1
#endif
#endif
#if defined(WRINKLE_ASAN)
#include <sanitizer/lsan_interface.h>
#endif

namespace wrinkle {
namespace {

constexpr const char* kValidationLayer = "VK_LAYER_KHRONOS_validation";

std::string lower(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return std::tolower(c); });
  return s;
}

std::string versionString(std::uint32_t v) {
  return std::to_string(VK_API_VERSION_MAJOR(v)) + "." + std::to_string(VK_API_VERSION_MINOR(v)) +
         "." + std::to_string(VK_API_VERSION_PATCH(v));
}

bool hasLayer(const char* name) {
  std::uint32_t count = 0;
  vkEnumerateInstanceLayerProperties(&count, nullptr);
  std::vector<VkLayerProperties> layers(count);
  vkEnumerateInstanceLayerProperties(&count, layers.data());
  return std::any_of(layers.begin(), layers.end(),
                     [&](const VkLayerProperties& l) { return std::strcmp(l.layerName, name) == 0; });
}

std::string deviceList(const std::vector<PhysicalDeviceSummary>& devices) {
  std::string s;
  for (const auto& d : devices)
    s += std::string(s.empty() ? " " : "; ") + std::to_string(d.index) + ": " + d.name + " (" + deviceTypeName(d.type) + ")";
  return s;
}

std::vector<VkPhysicalDevice> physicalDevices(VkInstance instance) {
  std::uint32_t count = 0;
  vkEnumeratePhysicalDevices(instance, &count, nullptr);
  std::vector<VkPhysicalDevice> devices(count);
  vkEnumeratePhysicalDevices(instance, &count, devices.data());
  return devices;
}

std::vector<PhysicalDeviceSummary> summarize(const std::vector<VkPhysicalDevice>& devices) {
  std::vector<PhysicalDeviceSummary> out;
  for (std::uint32_t i = 0; i < devices.size(); ++i) {
    VkPhysicalDeviceProperties p;
    vkGetPhysicalDeviceProperties(devices[i], &p);
    out.push_back({i, p.deviceName, p.deviceType, p.apiVersion});
  }
  return out;
}

// "" -> lavapipe (the CPU device) if present, else device 0; digits -> that index; otherwise the
// first device whose name contains the text, ignoring case.
Result<std::uint32_t> chooseDevice(const std::vector<PhysicalDeviceSummary>& devices,
                                   const std::string& wanted) {
  if (devices.empty())
    return Error{"no Vulkan device found: install mesa-vulkan-drivers for lavapipe (tools/setup-debian12.sh)"};
  if (wanted.empty()) {
    for (const auto& d : devices)
      if (d.type == VK_PHYSICAL_DEVICE_TYPE_CPU) return d.index;
    return 0u;
  }
  if (std::all_of(wanted.begin(), wanted.end(), [](unsigned char c) { return std::isdigit(c); })) {
    unsigned long index = std::stoul(wanted);
    if (index < devices.size()) return static_cast<std::uint32_t>(index);
    return Error{"--device " + wanted + ": no device with that index; devices are:" + deviceList(devices)};
  }
  for (const auto& d : devices)
    if (lower(d.name).find(lower(wanted)) != std::string::npos) return d.index;
  return Error{"--device " + wanted + ": no device name contains it; devices are:" + deviceList(devices)};
}

}  // namespace

const char* deviceTypeName(VkPhysicalDeviceType type) {
  switch (type) {
    case VK_PHYSICAL_DEVICE_TYPE_INTEGRATED_GPU: return "integrated GPU";
    case VK_PHYSICAL_DEVICE_TYPE_DISCRETE_GPU: return "discrete GPU";
    case VK_PHYSICAL_DEVICE_TYPE_VIRTUAL_GPU: return "virtual GPU";
    case VK_PHYSICAL_DEVICE_TYPE_CPU: return "CPU";
    default: return "other";
  }
}

VKAPI_ATTR VkBool32 VKAPI_CALL Context::debugCallback(
    VkDebugUtilsMessageSeverityFlagBitsEXT severity, VkDebugUtilsMessageTypeFlagsEXT,
    const VkDebugUtilsMessengerCallbackDataEXT* data, void* user) {
  auto* self = static_cast<Context*>(user);
  const char* level = severity >= VK_DEBUG_UTILS_MESSAGE_SEVERITY_ERROR_BIT_EXT ? "error" : "warning";
  std::string text = std::string("validation ") + level + ": " + (data->pMessage ? data->pMessage : "");
  std::fprintf(stderr, "%s\n", text.c_str());
  if (self->onValidationMessage_) self->onValidationMessage_(text);
  std::lock_guard lock(self->messagesMutex_);
  self->messages_.push_back(std::move(text));
  return VK_FALSE;
}

Result<std::vector<PhysicalDeviceSummary>> Context::listDevices() {
  VkApplicationInfo app{.sType = VK_STRUCTURE_TYPE_APPLICATION_INFO, .apiVersion = VK_API_VERSION_1_3};
  VkInstanceCreateInfo info{.sType = VK_STRUCTURE_TYPE_INSTANCE_CREATE_INFO, .pApplicationInfo = &app};
  VkInstance instance = VK_NULL_HANDLE;
  if (VkResult r = vkCreateInstance(&info, nullptr, &instance); r != VK_SUCCESS)
    return Error{std::string("cannot create a Vulkan instance (") + vkResultName(r) +
                 "): install libvulkan1 and mesa-vulkan-drivers"};
  auto out = summarize(physicalDevices(instance));
  vkDestroyInstance(instance, nullptr);
  return out;
}

namespace {

constexpr const char* kDriverFiles = "VK_DRIVER_FILES";
std::atomic<bool> loaderLimitSet{false};  // by limitLoaderToDefaultDriver, not by the user

std::string envOr(const char* name, const std::string& fallback) {
  const char* v = std::getenv(name);
  return v != nullptr && *v != '\0' ? std::string(v) : fallback;
}

// lavapipe's manifests (lvp_icd.json, lvp_icd.<machine>.json, as Mesa names them) in the folders
// the loader searches on Linux, in its order, joined with ':' as VK_DRIVER_FILES takes them.
std::string lavapipeManifests() {
  const std::string home = envOr("HOME", "");
  std::vector<std::string> roots = {envOr("XDG_CONFIG_HOME", home + "/.config")};
  auto addAll = [&](const std::string& list) {
    for (std::size_t at = 0; at <= list.size();) {
      const std::size_t colon = std::min(list.find(':', at), list.size());
      if (colon > at) roots.push_back(list.substr(at, colon - at));
      at = colon + 1;
    }
  };
  addAll(envOr("XDG_CONFIG_DIRS", "/etc/xdg"));
  roots.push_back("/etc");
  roots.push_back(envOr("XDG_DATA_HOME", home + "/.local/share"));
  addAll(envOr("XDG_DATA_DIRS", "/usr/local/share:/usr/share"));
  utsname machine{};
  uname(&machine);
  const std::string names[] = {"lvp_icd.json", std::string("lvp_icd.") + machine.machine + ".json"};
  std::string files;
  for (const std::string& root : roots)
    for (const std::string& name : names) {
      const std::string path = root + "/vulkan/icd.d/" + name;
      if (access(path.c_str(), R_OK) == 0) files += (files.empty() ? "" : ":") + path;
    }
  return files;
}

// Whether a memory type has every one of `flags`.
bool hasMemoryType(VkPhysicalDevice device, VkMemoryPropertyFlags flags) {
  VkPhysicalDeviceMemoryProperties mem;
  vkGetPhysicalDeviceMemoryProperties(device, &mem);
  for (std::uint32_t i = 0; i < mem.memoryTypeCount; ++i)
    if ((mem.memoryTypes[i].propertyFlags & flags) == flags) return true;
  return false;
}

}  // namespace

bool limitLoaderToDefaultDriver(const ContextOptions& options) {
  if (!options.device.empty()) {  // any driver's device may be asked for: the limit is lifted
    if (loaderLimitSet.exchange(false)) unsetenv(kDriverFiles);
    return false;
  }
  if (loaderLimitSet) return true;
  for (const char* v : {kDriverFiles, "VK_ICD_FILENAMES", "VK_ADD_DRIVER_FILES", "VK_LOADER_DRIVERS_SELECT",
                        "VK_LOADER_DRIVERS_DISABLE"})
    if (std::getenv(v) != nullptr) return false;
  // The manifests' paths, not VK_LOADER_DRIVERS_SELECT: with that, the loader reports each driver
  // it leaves out as a warning through the validation layer's messenger.
  const std::string files = lavapipeManifests();
  if (files.empty() || setenv(kDriverFiles, files.c_str(), 0) != 0) return false;
  loaderLimitSet = true;
  return true;
}

Result<std::unique_ptr<Context>> Context::create(const ContextOptions& options) {
  limitLoaderToDefaultDriver(options);
  auto ctx = createOnce(options);
  if (!ctx && loaderLimitSet.exchange(false)) {
    // No lavapipe after all (or another failure, which the retry reports as it is): every driver,
    // and the first device of any, as without the limit.
    unsetenv(kDriverFiles);
    ctx = createOnce(options);
  }
  return ctx;
}

Result<std::unique_ptr<Context>> Context::createOnce(const ContextOptions& options) {
  std::unique_ptr<Context> ctx(new Context());
  ctx->onValidationMessage_ = options.onValidationMessage;
  if (Status s = ctx->createInstance(options); !s) return s.error();
  if (Status s = ctx->choosePhysicalDevice(options); !s) return s.error();
  ctx->createDevice(options);
  ctx->createCommandObjects();
  return ctx;
}

Status Context::createInstance(const ContextOptions& options) {
  if (options.validation && !hasLayer(kValidationLayer))
    return Error{std::string(kValidationLayer) +
                 " is not installed: apt-get install vulkan-validationlayers, or run without validation"};

  std::vector<const char*> extensions = options.instanceExtensions;
  std::vector<const char*> layers;
  if (options.validation) {
    extensions.push_back(VK_EXT_DEBUG_UTILS_EXTENSION_NAME);
    layers.push_back(kValidationLayer);
  }
  VkDebugUtilsMessengerCreateInfoEXT messengerInfo{
      .sType = VK_STRUCTURE_TYPE_DEBUG_UTILS_MESSENGER_CREATE_INFO_EXT,
      .messageSeverity = VK_DEBUG_UTILS_MESSAGE_SEVERITY_WARNING_BIT_EXT |
                         VK_DEBUG_UTILS_MESSAGE_SEVERITY_ERROR_BIT_EXT,
      .messageType = VK_DEBUG_UTILS_MESSAGE_TYPE_GENERAL_BIT_EXT |
                     VK_DEBUG_UTILS_MESSAGE_TYPE_VALIDATION_BIT_EXT |
                     VK_DEBUG_UTILS_MESSAGE_TYPE_PERFORMANCE_BIT_EXT,
      .pfnUserCallback = &Context::debugCallback,
      .pUserData = this};
  VkApplicationInfo app{.sType = VK_STRUCTURE_TYPE_APPLICATION_INFO,
                        .pApplicationName = options.appName.c_str(),
                        .pEngineName = "wrinkle",
                        .apiVersion = VK_API_VERSION_1_3};
  VkInstanceCreateInfo instanceInfo{
      .sType = VK_STRUCTURE_TYPE_INSTANCE_CREATE_INFO,
      // Chained so that instance creation and destruction are validated too.
      .pNext = options.validation ? &messengerInfo : nullptr,
      .pApplicationInfo = &app,
      .enabledLayerCount = static_cast<std::uint32_t>(layers.size()),
      .ppEnabledLayerNames = layers.data(),
      .enabledExtensionCount = static_cast<std::uint32_t>(extensions.size()),
      .ppEnabledExtensionNames = extensions.data()};
  if (VkResult r = vkCreateInstance(&instanceInfo, nullptr, &instance_); r != VK_SUCCESS)
    return Error{std::string("cannot create a Vulkan 1.3 instance (") + vkResultName(r) +
                 "): install libvulkan1 and mesa-vulkan-drivers (tools/setup-debian12.sh)"};
  countVulkanObject(VK_OBJECT_TYPE_INSTANCE, +1);
  if (options.validation) {
    auto createMessenger = reinterpret_cast<PFN_vkCreateDebugUtilsMessengerEXT>(
        vkGetInstanceProcAddr(instance_, "vkCreateDebugUtilsMessengerEXT"));
    VK_CHECK(createMessenger(instance_, &messengerInfo, nullptr, &messenger_));
    countVulkanObject(VK_OBJECT_TYPE_DEBUG_UTILS_MESSENGER_EXT, +1);
  }

  return {};
}

// The device the options name (lavapipe by default), checked for what wrinkle requires, and
// the optional features it has.
Status Context::choosePhysicalDevice(const ContextOptions& options) {
  auto handles = physicalDevices(instance_);
  auto devices = summarize(handles);
  auto chosen = chooseDevice(devices, options.device);
  if (!chosen) return chosen.error();
  physicalDevice_ = handles[*chosen];
  summary_ = devices[*chosen];
  vkGetPhysicalDeviceProperties(physicalDevice_, &properties_);
  if (properties_.apiVersion < VK_API_VERSION_1_3)
    return Error{"device '" + summary_.name + "' supports Vulkan " +
                 versionString(properties_.apiVersion) + "; wrinkle needs 1.3"};

  VkPhysicalDeviceVulkan13Features has13{.sType = VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_VULKAN_1_3_FEATURES};
  VkPhysicalDeviceVulkan12Features has12{.sType = VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_VULKAN_1_2_FEATURES,
                                         .pNext = &has13};
  VkPhysicalDeviceFeatures2 has{.sType = VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_FEATURES_2, .pNext = &has12};
  vkGetPhysicalDeviceFeatures2(physicalDevice_, &has);
  if (!has13.dynamicRendering || !has13.synchronization2)
    return Error{"device '" + summary_.name + "' lacks dynamicRendering or synchronization2"};

  std::uint32_t familyCount = 0;
  vkGetPhysicalDeviceQueueFamilyProperties(physicalDevice_, &familyCount, nullptr);
  std::vector<VkQueueFamilyProperties> families(familyCount);
  vkGetPhysicalDeviceQueueFamilyProperties(physicalDevice_, &familyCount, families.data());
  auto family = std::find_if(families.begin(), families.end(), [](const VkQueueFamilyProperties& f) {
    return (f.queueFlags & VK_QUEUE_GRAPHICS_BIT) != 0;
  });
  if (family == families.end()) return Error{"device '" + summary_.name + "' has no graphics queue"};
  queueFamily_ = static_cast<std::uint32_t>(family - families.begin());

  Capabilities& caps = caps_;
  caps.tessellationShader = has.features.tessellationShader;
  caps.fillModeNonSolid = has.features.fillModeNonSolid;
  caps.samplerAnisotropy = has.features.samplerAnisotropy;
  caps.maxSamplerAnisotropy = properties_.limits.maxSamplerAnisotropy;
  caps.shaderFloat16 = has12.shaderFloat16;
  caps.timestamps = family->timestampValidBits > 0;
  caps.timestampPeriodNs = properties_.limits.timestampPeriod;
  caps.hostWrittenTextures = summary_.type == VK_PHYSICAL_DEVICE_TYPE_CPU && !options.stagedTextures;
  caps.hostWrittenBuffers = summary_.type == VK_PHYSICAL_DEVICE_TYPE_CPU &&
                            !options.stagedBuffers &&
                            hasMemoryType(physicalDevice_, kHostWrittenMemory);
  VkPhysicalDeviceMaintenance4Properties m4{
      .sType = VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_MAINTENANCE_4_PROPERTIES};
  VkPhysicalDeviceMaintenance3Properties m3{
      .sType = VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_MAINTENANCE_3_PROPERTIES, .pNext = &m4};
  VkPhysicalDeviceProperties2 props2{.sType = VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_PROPERTIES_2,
                                     .pNext = &m3};
  vkGetPhysicalDeviceProperties2(physicalDevice_, &props2);
  caps.maxMemoryAllocationSize = m3.maxMemoryAllocationSize;
  caps.maxBufferSize = m4.maxBufferSize;
  VkPhysicalDeviceMemoryProperties memory;
  vkGetPhysicalDeviceMemoryProperties(physicalDevice_, &memory);
  for (std::uint32_t i = 0; i < memory.memoryHeapCount; ++i)
    if (memory.memoryHeaps[i].flags & VK_MEMORY_HEAP_DEVICE_LOCAL_BIT)
      caps.largestDeviceLocalHeap =
          std::max(caps.largestDeviceLocalHeap, memory.memoryHeaps[i].size);

  return {};
}

bool Context::hasDeviceExtension(const std::string& name) const {
  return std::find(deviceExtensions_.begin(), deviceExtensions_.end(), name) != deviceExtensions_.end();
}

// Exactly what is required plus the optional features (and extensions) the device has.
void Context::createDevice(const ContextOptions& options) {
  VkPhysicalDeviceVulkan13Features use13{.sType = VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_VULKAN_1_3_FEATURES,
                                         .synchronization2 = VK_TRUE,
                                         .dynamicRendering = VK_TRUE};
  VkPhysicalDeviceVulkan12Features use12{.sType = VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_VULKAN_1_2_FEATURES,
                                         .pNext = &use13,
                                         .shaderFloat16 = caps_.shaderFloat16};
  VkPhysicalDeviceFeatures2 use{.sType = VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_FEATURES_2, .pNext = &use12};
  use.features.tessellationShader = caps_.tessellationShader;
  use.features.fillModeNonSolid = caps_.fillModeNonSolid;
  use.features.samplerAnisotropy = caps_.samplerAnisotropy;

  std::vector<const char*> extensions = options.deviceExtensions;
  if (!options.optionalDeviceExtensions.empty()) {
    std::uint32_t n = 0;
    VK_CHECK(vkEnumerateDeviceExtensionProperties(physicalDevice_, nullptr, &n, nullptr));
    std::vector<VkExtensionProperties> supported(n);
    VK_CHECK(vkEnumerateDeviceExtensionProperties(physicalDevice_, nullptr, &n, supported.data()));
    for (const char* name : options.optionalDeviceExtensions) {
      auto same = [&](const VkExtensionProperties& e) { return std::strcmp(e.extensionName, name) == 0; };
      if (std::any_of(supported.begin(), supported.end(), same)) extensions.push_back(name);
    }
  }
  deviceExtensions_.assign(extensions.begin(), extensions.end());

  float priority = 1.0f;
  VkDeviceQueueCreateInfo queueInfo{.sType = VK_STRUCTURE_TYPE_DEVICE_QUEUE_CREATE_INFO,
                                    .queueFamilyIndex = queueFamily_,
                                    .queueCount = 1,
                                    .pQueuePriorities = &priority};
  VkDeviceCreateInfo deviceInfo{
      .sType = VK_STRUCTURE_TYPE_DEVICE_CREATE_INFO,
      .pNext = &use,
      .queueCreateInfoCount = 1,
      .pQueueCreateInfos = &queueInfo,
      .enabledExtensionCount = static_cast<std::uint32_t>(extensions.size()),
      .ppEnabledExtensionNames = extensions.data()};
  VK_CHECK(vkCreateDevice(physicalDevice_, &deviceInfo, nullptr, &device_));
  countVulkanObject(VK_OBJECT_TYPE_DEVICE, +1);
  vkGetDeviceQueue(device_, queueFamily_, 0, &queue_);
  if (options.validation)
    setObjectName_ = reinterpret_cast<PFN_vkSetDebugUtilsObjectNameEXT>(
        vkGetDeviceProcAddr(device_, "vkSetDebugUtilsObjectNameEXT"));

}

void Context::createCommandObjects() {
  VkCommandPoolCreateInfo poolInfo{.sType = VK_STRUCTURE_TYPE_COMMAND_POOL_CREATE_INFO,
                                   .flags = VK_COMMAND_POOL_CREATE_RESET_COMMAND_BUFFER_BIT,
                                   .queueFamilyIndex = queueFamily_};
  VK_CHECK(vkCreateCommandPool(device_, &poolInfo, nullptr, &commandPool_));
  countVulkanObject(VK_OBJECT_TYPE_COMMAND_POOL, +1);
  VkCommandBufferAllocateInfo cbInfo{.sType = VK_STRUCTURE_TYPE_COMMAND_BUFFER_ALLOCATE_INFO,
                                     .commandPool = commandPool_,
                                     .level = VK_COMMAND_BUFFER_LEVEL_PRIMARY,
                                     .commandBufferCount = 1};
  VK_CHECK(vkAllocateCommandBuffers(device_, &cbInfo, &commandBuffer_));
  VkFenceCreateInfo fenceInfo{.sType = VK_STRUCTURE_TYPE_FENCE_CREATE_INFO};
  VK_CHECK(vkCreateFence(device_, &fenceInfo, nullptr, &fence_));
  countVulkanObject(VK_OBJECT_TYPE_FENCE, +1);
  setName(commandPool_, VK_OBJECT_TYPE_COMMAND_POOL, "context.commandPool");
  setName(commandBuffer_, VK_OBJECT_TYPE_COMMAND_BUFFER, "context.commandBuffer");
  setName(fence_, VK_OBJECT_TYPE_FENCE, "context.fence");
}

namespace {

// What timed-out work still reads, kept for the rest of the process. The list is reachable from a
// global, so leak checkers do not report what is kept on purpose.
std::vector<std::shared_ptr<void>>& hungResources() {
  static auto* kept = new std::vector<std::shared_ptr<void>>;
  return *kept;
}

std::atomic<bool> anyContextHung{false};

}  // namespace

void Context::keepWhileHung(std::shared_ptr<void> resources) {
  hungResources().push_back(std::move(resources));
}

}  // namespace wrinkle

// LeakSanitizer's suppressions from the program, the one definition for every wrinkle executable
// (no effect without -fsanitize). LSan asks for them when it first checks (at exit, or in
// exitCodeAfterGpuWork: checked with gcc 12 and clang 14), so the second line holds only in a
// process whose GPU work timed out.
//  - OpenImageIO 2.4.7 leaks one error string per truncated PNG: PNGInput's libpng read callback
//    copies geterror() into a std::string and libpng then longjmps past its destructor. OIIO has
//    no frame pointers, so the fast unwinder's stack ends at geterror, the only frame to name.
//  - After a timeout the lost work's objects are kept on purpose (keepWhileHung), its pipeline
//    too, and LSan reports the 48 bytes lavapipe's vkCreateGraphicsPipelines allocated for it
//    although they are reachable: an empty Mesa ralloc context (malloc of the 48-byte header; the
//    pointer ralloc hands out, which the pipeline keeps, is the header's end, and LSan counts only
//    pointers into a block). A pipeline destroyed normally frees it. lavapipe is stripped, so its
//    module is the only name the report has (docs/platform.md).
// The table of suppressions used is not printed: a run's stderr stays its own messages (the e2e
// tests count its lines, also in the asan build). The suppressions are the ones above.
extern "C" const char* __lsan_default_options() { return "print_suppressions=0"; }

extern "C" const char* __lsan_default_suppressions() {
  return wrinkle::anyContextHung ? "leak:OpenImageIO_v2_4::ImageInput::geterror\nleak:libvulkan_lvp.so\n"
                                 : "leak:OpenImageIO_v2_4::ImageInput::geterror\n";
}

namespace wrinkle {

int exitCodeAfterGpuWork(int code) {
  if (!anyContextHung) return code;
  std::fflush(nullptr);
#if defined(WRINKLE_ASAN)
  __lsan_do_leak_check();
#endif
  _exit(code);
}

Context::~Context() {
  if (hung_) {
    // The timed-out work is still running: waiting here would hang with it, and destroying the
    // device or instance under it crashes (docs/platform.md, "A shader that never finishes"). Both stay, reachable from the
    // loader, until the process exits. The messenger goes: its user data is this object.
    if (messenger_) {
      auto destroy = reinterpret_cast<PFN_vkDestroyDebugUtilsMessengerEXT>(
          vkGetInstanceProcAddr(instance_, "vkDestroyDebugUtilsMessengerEXT"));
      destroy(instance_, messenger_, nullptr);
      countVulkanObject(VK_OBJECT_TYPE_DEBUG_UTILS_MESSENGER_EXT, -1);
    }
    return;
  }
  if (device_) {
    vkDeviceWaitIdle(device_);
    if (fence_) vkDestroyFence(device_, fence_, nullptr), countVulkanObject(VK_OBJECT_TYPE_FENCE, -1);
    if (commandPool_)
      vkDestroyCommandPool(device_, commandPool_, nullptr), countVulkanObject(VK_OBJECT_TYPE_COMMAND_POOL, -1);
    vkDestroyDevice(device_, nullptr);
    countVulkanObject(VK_OBJECT_TYPE_DEVICE, -1);
  }
  if (messenger_) {
    auto destroy = reinterpret_cast<PFN_vkDestroyDebugUtilsMessengerEXT>(
        vkGetInstanceProcAddr(instance_, "vkDestroyDebugUtilsMessengerEXT"));
    destroy(instance_, messenger_, nullptr);
    countVulkanObject(VK_OBJECT_TYPE_DEBUG_UTILS_MESSENGER_EXT, -1);
  }
  if (instance_) vkDestroyInstance(instance_, nullptr), countVulkanObject(VK_OBJECT_TYPE_INSTANCE, -1);
}

std::vector<std::string> Context::validationMessages() const {
  std::lock_guard lock(messagesMutex_);
  return messages_;
}

std::size_t Context::validationMessageCount() const {
  std::lock_guard lock(messagesMutex_);
  return messages_.size();
}

void Context::resetValidationMessages() {
  std::lock_guard lock(messagesMutex_);
  messages_.clear();
}

Status Context::submitAndWait(const std::function<void(VkCommandBuffer)>& record,
                              std::chrono::milliseconds timeout) {
  if (hung_) return Error{"the device is still busy with work that timed out earlier"};
  VK_CHECK(vkResetCommandBuffer(commandBuffer_, 0));
  VkCommandBufferBeginInfo begin{.sType = VK_STRUCTURE_TYPE_COMMAND_BUFFER_BEGIN_INFO,
                                 .flags = VK_COMMAND_BUFFER_USAGE_ONE_TIME_SUBMIT_BIT};
  VK_CHECK(vkBeginCommandBuffer(commandBuffer_, &begin));
  record(commandBuffer_);
  VK_CHECK(vkEndCommandBuffer(commandBuffer_));

  VkCommandBufferSubmitInfo cbSubmit{.sType = VK_STRUCTURE_TYPE_COMMAND_BUFFER_SUBMIT_INFO,
                                     .commandBuffer = commandBuffer_};
  VkSubmitInfo2 submit{.sType = VK_STRUCTURE_TYPE_SUBMIT_INFO_2,
                       .commandBufferInfoCount = 1,
                       .pCommandBufferInfos = &cbSubmit};
  VK_CHECK(vkResetFences(device_, 1, &fence_));
  VK_CHECK(vkQueueSubmit2(queue_, 1, &submit, fence_));
  auto ns = std::chrono::duration_cast<std::chrono::nanoseconds>(timeout).count();
  VkResult r = vkWaitForFences(device_, 1, &fence_, VK_TRUE, static_cast<std::uint64_t>(ns));
  if (r == VK_TIMEOUT) {
    hung_ = true;
    anyContextHung = true;
    return Error{"GPU work did not finish within " + std::to_string(timeout.count()) + " ms on '" +
                 summary_.name + "'"};
  }
  VK_CHECK(r);
  return {};
}

std::uint32_t Context::findMemoryType(std::uint32_t typeBits, VkMemoryPropertyFlags required,
                                      VkMemoryPropertyFlags preferred) const {
  VkPhysicalDeviceMemoryProperties mem;
  vkGetPhysicalDeviceMemoryProperties(physicalDevice_, &mem);
  std::uint32_t fallback = UINT32_MAX;
  for (std::uint32_t i = 0; i < mem.memoryTypeCount; ++i) {
    if (!(typeBits & (1u << i))) continue;
    VkMemoryPropertyFlags flags = mem.memoryTypes[i].propertyFlags;
    if ((flags & required) != required) continue;
    if ((flags & preferred) == preferred) return i;
    if (fallback == UINT32_MAX) fallback = i;
  }
  if (fallback == UINT32_MAX)
    throw VulkanError(VK_ERROR_OUT_OF_DEVICE_MEMORY, "no memory type with the required properties");
  return fallback;
}

void Context::setName(VkObjectType type, std::uint64_t handle, const std::string& name) const {
  if (!setObjectName_ || handle == 0) return;
  VkDebugUtilsObjectNameInfoEXT info{.sType = VK_STRUCTURE_TYPE_DEBUG_UTILS_OBJECT_NAME_INFO_EXT,
                                     .objectType = type,
                                     .objectHandle = handle,
                                     .pObjectName = name.c_str()};
  setObjectName_(device_, &info);
}

}  // namespace wrinkle
