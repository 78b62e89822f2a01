// Large arrays on transparent huge pages. A fresh 4 KiB page costs a page fault (~5 ms per MB
// here, on a VM); with THP in madvise mode, MADV_HUGEPAGE makes that one fault per 2 MiB. Used by
// the tangent generator and the glTF reader and writer, whose 1M-triangle arrays are ~100 MB.
// Internal: not part of the engine's API.
#pragma once

#include <sys/mman.h>

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <new>
#include <vector>

namespace wrinkle {

inline constexpr std::size_t kHugePageBytes = std::size_t{2} << 20;

/// madvise(MADV_COLLAPSE) (Linux 6.1, <linux/mman.h>): makes a huge page of a 2 MiB region that
/// has 4 KiB pages already. glibc 2.36's headers lack it.
#ifdef MADV_COLLAPSE
inline constexpr int kMadvCollapse = MADV_COLLAPSE;
#else
inline constexpr int kMadvCollapse = 25;
#endif

/// Asks for huge pages on the whole pages inside [p, p + bytes); call before touching them.
inline void adviseHugePages(const void* p, std::size_t bytes) {
  if (bytes < kHugePageBytes) return;
  constexpr std::uintptr_t kPage = 4096;
  const auto at = reinterpret_cast<std::uintptr_t>(p);
  const std::uintptr_t begin = (at + kPage - 1) & ~(kPage - 1), end = (at + bytes) & ~(kPage - 1);
  if (end > begin) ::madvise(reinterpret_cast<void*>(begin), end - begin, MADV_HUGEPAGE);
}

/// Where a block of `bytes` from malloc() should start its huge pages: glibc serves a block of
/// 128 KiB or more from an mmap of its own, of the block and a 16-byte header rounded up to whole
/// pages, and Linux (6.7 on) places an anonymous mapping whose length is a whole number of huge
/// pages on a huge-page boundary. So asking for that length less the header puts the block's
/// first huge page at the mapping's start. Smaller blocks, and sizes from 1 MiB up, only.
inline std::size_t hugeReservationBytes(std::size_t bytes) {
  constexpr std::size_t kHeader = 32;  // glibc's 16 bytes and its rounding, with room to spare
  if (bytes < (kHugePageBytes >> 1)) return bytes;
  return (bytes + kHeader + kHugePageBytes - 1) / kHugePageBytes * kHugePageBytes - kHeader;
}

/// Huge pages for a block [p, p + bytes) that malloc() has just returned, before it is filled:
/// every 2 MiB-aligned region from the block's first page that the block covers at least half of.
/// The first page was written already (malloc's header), so a region that holds it has a page table
/// of 4 KiB pages, which later faults keep using: that region is collapsed into a huge page now
/// (MADV_COLLAPSE, Linux 6.1), one copy of a page instead of 511 faults (~20 us each on a VM).
/// A hint only: where THP is off or a call fails, the block is an ordinary one.
inline void adviseHugeBlock(const void* p, std::size_t bytes) {
  constexpr std::uintptr_t kPage = 4096, kHuge = kHugePageBytes;
  const auto at = reinterpret_cast<std::uintptr_t>(p);
  const std::uintptr_t first = at & ~(kPage - 1);
  const std::uintptr_t begin = (first + kHuge - 1) & ~(kHuge - 1);
  const std::uintptr_t end = (at + bytes + kHuge / 2) & ~(kHuge - 1);
  if (end <= begin) return;
  if (::madvise(reinterpret_cast<void*>(begin), end - begin, MADV_HUGEPAGE) != 0) return;
  if (begin == first) ::madvise(reinterpret_cast<void*>(begin), kHuge, kMadvCollapse);
}

/// reserve() whose fresh pages come as huge pages (for vectors with std::allocator, which glibc
/// serves from a fresh mmap above its threshold), the first one included: the capacity is
/// rounded up so that the block starts a huge page (hugeReservationBytes). Call on an empty
/// vector, before filling it.
template <class T, class A>
void reserveHuge(std::vector<T, A>& v, std::size_t n) {
  if (n <= v.capacity()) return;
  v.reserve(std::max(n, hugeReservationBytes(n * sizeof(T)) / sizeof(T)));
  adviseHugeBlock(v.data(), n * sizeof(T));
}

/// An allocator for scratch arrays: 2 MiB-aligned mmap with MADV_HUGEPAGE from 2 MiB up, and
/// default-initialising construct() so that resize() leaves ints and floats unwritten (mmap gives
/// zeros anyway; small blocks come from operator new and are not zeroed: fill what you read).
template <class T>
struct HugeAllocator {
  using value_type = T;
  HugeAllocator() = default;
  template <class U>
  HugeAllocator(const HugeAllocator<U>&) noexcept {}  // NOLINT(google-explicit-constructor)

  static std::size_t mappedBytes(std::size_t n) {
    return (n * sizeof(T) + kHugePageBytes - 1) & ~(kHugePageBytes - 1);
  }
  T* allocate(std::size_t n) {
    if (n * sizeof(T) < kHugePageBytes) return static_cast<T*>(::operator new(n * sizeof(T)));
    const std::size_t bytes = mappedBytes(n), span = bytes + kHugePageBytes;
    void* p = ::mmap(nullptr, span, PROT_READ | PROT_WRITE, MAP_PRIVATE | MAP_ANONYMOUS, -1, 0);
    if (p == MAP_FAILED) throw std::bad_alloc();
    const auto raw = reinterpret_cast<std::uintptr_t>(p);
    const std::uintptr_t aligned = (raw + kHugePageBytes - 1) & ~(kHugePageBytes - 1);
    if (aligned > raw) ::munmap(p, aligned - raw);
    if (raw + span > aligned + bytes) {
      ::munmap(reinterpret_cast<void*>(aligned + bytes), raw + span - aligned - bytes);
    }
    ::madvise(reinterpret_cast<void*>(aligned), bytes, MADV_HUGEPAGE);
    return reinterpret_cast<T*>(aligned);
  }
  void deallocate(T* p, std::size_t n) noexcept {
    if (n * sizeof(T) < kHugePageBytes) {
      ::operator delete(p);
    } else {
      ::munmap(p, mappedBytes(n));
    }
  }
  template <class U, class... Args>
  void construct(U* p, Args&&... args) {
    if constexpr (sizeof...(Args) == 0) {
      ::new (static_cast<void*>(p)) U;  // default-init: no zeroing pass
    } else {
      ::new (static_cast<void*>(p)) U(static_cast<Args&&>(args)...);
    }
  }
  friend bool operator==(const HugeAllocator&, const HugeAllocator&) { return true; }
};

template <class T>
using HugeVector = std::vector<T, HugeAllocator<T>>;

}  // namespace wrinkle
