// The process's malloc heap on transparent huge pages, for a short process whose threads allocate
// fresh memory at every step: lavapipe's queue thread (its draw's bins, the vertex shader's
// outputs, LLVM's code generation), the loader, the bake. A fresh 4 KiB page costs a fault,
// ~20 us on a VM (core/huge_pages.h): a 1024^2 render took ~3,000 of them for memory that glibc's
// per-thread arenas and separate mappings hand out fresh. With one heap that grows in large steps
// on huge pages, those blocks come from memory faulted 2 MiB at a time, or reused.
#pragma once

#include <cstddef>

namespace wrinkle {

/// Every thread allocates from the main heap (one arena), blocks up to 32 MiB included, and the
/// heap grows by `padBytes` at a time on huge pages (MADV_HUGEPAGE); it grows once now. Call
/// before starting threads. glibc only; elsewhere, and where THP is off, it changes nothing but
/// where blocks come from. Returns whether the heap's new part was advised.
bool preferHugePageHeap(std::size_t padBytes = std::size_t{64} << 20);

/// Whether [p, p + bytes) lies in the part of the heap that preferHugePageHeap advised: memory on
/// huge pages already, which needs no placing of its own (gpu/huge_page_memory.h). False before
/// it, or where it returned false.
bool onHugePageHeap(const void* p, std::size_t bytes);
/// Whether preferHugePageHeap advised a part of the heap in this process.
bool hugePageHeapAdvised();

}  // namespace wrinkle
