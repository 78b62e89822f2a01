// Large arrays on transparent huge pages. A fresh 4 KiB page costs a page fault (~5 ms per MB
// here, on a VM); with THP in madvise mode, MADV_HUGEPAGE makes that one fault per 2 MiB. Used by
// the tangent generator and the glTF reader and writer, whose 1M-triangle arrays are ~100 MB.
// Internal: not part of the engine's API.
#pragma once

#include <sys/mman.h>

#include <cstddef>
#include <cstdint>
#include <new>
#include <vector>

namespace wrinkle {

inline constexpr std::size_t kHugePageBytes = std::size_t{2} << 20;

/// Asks for huge pages on the whole pages inside [p, p + bytes); call before touching them.
inline void adviseHugePages(const void* p, std::size_t bytes) {
  if (bytes < kHugePageBytes) return;
  constexpr std::uintptr_t kPage = 4096;
  const auto at = reinterpret_cast<std::uintptr_t>(p);
  const std::uintptr_t begin = (at + kPage - 1) & ~(kPage - 1), end = (at + bytes) & ~(kPage - 1);
  if (end > begin) ::madvise(reinterpret_cast<void*>(begin), end - begin, MADV_HUGEPAGE);
}

/// reserve() whose fresh pages come as huge pages (for vectors with std::allocator, which glibc
/// serves from a fresh mmap above its threshold). Call on an empty vector, before filling it.
template <class T, class A>
void reserveHuge(std::vector<T, A>& v, std::size_t n) {
  if (n <= v.capacity()) return;
  v.reserve(n);
  adviseHugePages(v.data(), v.capacity() * sizeof(T));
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
