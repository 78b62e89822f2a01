// Device memory placed on transparent huge pages where it is host memory (lavapipe). Internal.
//
// lavapipe's device memory is fresh anonymous host memory from malloc, which nothing touches
// until the first copy or draw writes it: every 4 KiB page then costs a page fault, 7-11 ms per
// MB on this project's VM (core/huge_pages.h), and a 1024^2 render's attachments, readback and
// texture are ~14 MB of them. madvise(MADV_HUGEPAGE) helps only on the whole 2 MiB pages inside
// the block, and malloc's blocks are not 2 MiB-aligned: half of a 4 MB block stays on 4 KiB pages.
// So a block of 1 MiB or more is allocated 2 MiB larger (plus its rounding to 2 MiB) and the
// object is bound at the offset where its host address is 2 MiB-aligned: its pages are then all
// huge. The padding is address space that nothing touches. Memory that is not host-visible (a
// GPU's), a block under 1 MiB, or padding past the device's limits: allocated as asked, at 0.
// So is a block that the driver took from the process's heap on huge pages (core/heap.h, in
// wrinkle render and golden): it is on huge pages already, and padding there would only spread
// the heap, each of whose touched 2 MiB is fresh memory (a batch of 20 renders at 256^2 touched
// 90 MB of heap with the padding, 55 MB without).
#pragma once

#include <cstdint>

#include <vulkan/vulkan.h>

#include "gpu/device_handle.h"

namespace wrinkle {

class Context;

/// Allocates memory of type `type` for an object with requirements `req` into `memory`, and
/// returns the offset to bind the object at (a multiple of req.alignment). Throws as VK_CHECK.
VkDeviceSize allocateOnHugePages(const Context& ctx, const VkMemoryRequirements& req, std::uint32_t type,
                                 UniqueMemory& memory);

}  // namespace wrinkle
