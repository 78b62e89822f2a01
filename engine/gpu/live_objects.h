// How many Vulkan objects this process holds now, counted where the engine creates and destroys
// them: every DeviceHandle (buffers, memory, images, views, shader modules, pipeline layouts,
// pipelines, query pools), samplers, descriptor set layouts and pools, and each Context's
// instance, debug messenger, device, command pool and fence. Objects made by others (the samples'
// swapchain and presenter, Dear ImGui's backend, the driver itself) are not counted. Cheap (one
// relaxed atomic add per creation), so a front end can print it every frame and a soak can check
// that it stays flat.
#pragma once

#include <cstdint>
#include <string>

#include <vulkan/vulkan.h>

namespace wrinkle {

/// +1 after a creation succeeded, -1 at its destruction.
void countVulkanObject(VkObjectType type, int delta);

/// The objects alive now, all types together.
std::int64_t liveVulkanObjects();

/// "N (buffer 3, device_memory 4, ...)": the total and each type with a live object.
std::string liveVulkanObjectsSummary();

}  // namespace wrinkle
