#include "gpu/huge_page_memory.h"

#include <cstdint>

#include "core/heap.h"
#include "core/huge_pages.h"
#include "gpu/context.h"
#include "gpu/vk_check.h"

namespace wrinkle {
namespace {

constexpr VkDeviceSize kPlaceFrom = VkDeviceSize{1} << 20;

VkDeviceSize roundUp(VkDeviceSize v, VkDeviceSize to) { return (v + to - 1) / to * to; }

bool hostVisible(const Context& ctx, std::uint32_t type) {
  VkPhysicalDeviceMemoryProperties props;
  vkGetPhysicalDeviceMemoryProperties(ctx.physicalDevice(), &props);
  return (props.memoryTypes[type].propertyFlags & VK_MEMORY_PROPERTY_HOST_VISIBLE_BIT) != 0;
}

// Memory of `size` as asked, kept where the driver took it from the process's heap on huge pages
// (core/heap.h: wrinkle render and golden put it there): padding would only spread the heap, whose
// every touched 2 MiB is fresh memory. Elsewhere (a mapping of its own) it is given back.
bool allocatedOnHugePageHeap(VkDevice device, VkDeviceSize size, std::uint32_t type,
                             UniqueMemory& memory) {
  VkMemoryAllocateInfo alloc{.sType = VK_STRUCTURE_TYPE_MEMORY_ALLOCATE_INFO,
                             .allocationSize = size,
                             .memoryTypeIndex = type};
  if (vkAllocateMemory(device, &alloc, nullptr, memory.receive(device)) != VK_SUCCESS) return false;
  void* p = nullptr;
  VK_CHECK(vkMapMemory(device, memory.get(), 0, VK_WHOLE_SIZE, 0, &p));
  const bool onHeap = onHugePageHeap(p, std::size_t(size));
  vkUnmapMemory(device, memory.get());
  if (!onHeap) memory.reset();
  return onHeap;
}

}  // namespace

VkDeviceSize allocateOnHugePages(const Context& ctx, const VkMemoryRequirements& req, std::uint32_t type,
                                 UniqueMemory& memory) {
  const VkDevice device = ctx.device();
  const VkDeviceSize huge = kHugePageBytes, span = roundUp(req.size, huge);
  const VkDeviceSize padded = span + huge;
  const VkDeviceSize limit = ctx.capabilities().maxMemoryAllocationSize;
  VkMemoryAllocateInfo alloc{.sType = VK_STRUCTURE_TYPE_MEMORY_ALLOCATE_INFO,
                             .allocationSize = padded,
                             .memoryTypeIndex = type};
  const bool place = req.size >= kPlaceFrom && (limit == 0 || padded <= limit) && hostVisible(ctx, type);
  if (place && hugePageHeapAdvised() && allocatedOnHugePageHeap(device, req.size, type, memory))
    return 0;
  if (place && vkAllocateMemory(device, &alloc, nullptr, memory.receive(device)) == VK_SUCCESS) {
    void* p = nullptr;
    VK_CHECK(vkMapMemory(device, memory.get(), 0, VK_WHOLE_SIZE, 0, &p));
    const auto at = reinterpret_cast<std::uintptr_t>(p);
    const VkDeviceSize offset = roundUp(at, huge) - at;
    const bool aligned = req.alignment == 0 || offset % req.alignment == 0;
    if (aligned) adviseHugePages(static_cast<std::byte*>(p) + offset, std::size_t(span));
    vkUnmapMemory(device, memory.get());
    if (aligned) return offset;
  }
  // As asked: small, not host memory, past the limits, or the padded block refused.
  alloc.allocationSize = req.size;
  VK_CHECK(vkAllocateMemory(device, &alloc, nullptr, memory.receive(device)));
  return 0;
}

}  // namespace wrinkle
