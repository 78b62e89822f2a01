#include "gpu/live_objects.h"

#include <array>
#include <atomic>

namespace wrinkle {
namespace {

// The core object types are 0 (unknown) to 25 (command pool); the extensions' (surface,
// swapchain, messenger...) share one slot.
constexpr std::size_t kOtherSlot = 26;
std::array<std::atomic<std::int64_t>, kOtherSlot + 1> live{};

constexpr const char* kNames[kOtherSlot + 1] = {
    "unknown",         "instance",          "physical_device",  "device",
    "queue",           "semaphore",         "command_buffer",   "fence",
    "device_memory",   "buffer",            "image",            "event",
    "query_pool",      "buffer_view",       "image_view",       "shader_module",
    "pipeline_cache",  "pipeline_layout",   "render_pass",      "pipeline",
    "descriptor_set_layout", "sampler",     "descriptor_pool",  "descriptor_set",
    "framebuffer",     "command_pool",      "extension_object"};

std::size_t slot(VkObjectType type) {
  const auto t = std::size_t(type);
  return t < kOtherSlot ? t : kOtherSlot;
}

}  // namespace

void countVulkanObject(VkObjectType type, int delta) {
  live[slot(type)].fetch_add(delta, std::memory_order_relaxed);
}

std::int64_t liveVulkanObjects() {
  std::int64_t total = 0;
  for (const auto& n : live) total += n.load(std::memory_order_relaxed);
  return total;
}

std::string liveVulkanObjectsSummary() {
  std::string parts;
  for (std::size_t i = 0; i < live.size(); ++i) {
    const std::int64_t n = live[i].load(std::memory_order_relaxed);
    if (n == 0) continue;
    parts += (parts.empty() ? "" : ", ") + std::string(kNames[i]) + " " + std::to_string(n);
  }
  return std::to_string(liveVulkanObjects()) + " (" + parts + ")";
}

}  // namespace wrinkle
