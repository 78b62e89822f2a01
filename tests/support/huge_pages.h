// How much of a block of memory the kernel backs with transparent huge pages, from
// /proc/self/smaps: the tests of the engine's huge-page placement (core/huge_pages.h), which
// cuts a fresh 4 MB image's page faults from ~1,000 to 2 (~20 us each on a VM).
#pragma once

#include <cstddef>
#include <cstdint>
#include <fstream>
#include <sstream>
#include <string>

namespace wrinkle::test {

#if defined(__SANITIZE_ADDRESS__)
#define WRINKLE_TEST_ASAN 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
#define WRINKLE_TEST_ASAN 1
#endif
#endif

/// Whether this machine hands out transparent huge pages where a program asks (madvise or
/// always mode); "never" turns the placement into a no-op, which tests then cannot see. Nor can
/// they under AddressSanitizer, whose allocator replaces glibc's (whose layout the placement uses).
inline bool hugePagePlacementTestable() {
#if defined(WRINKLE_TEST_ASAN)
  return false;
#endif
  std::ifstream in("/sys/kernel/mm/transparent_hugepage/enabled");
  std::string modes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  return !modes.empty() && modes.find("[never]") == std::string::npos;
}

/// Bytes on huge pages (AnonHugePages) in the mappings that overlap [p, p + bytes).
inline std::size_t hugePageBytesAround(const void* p, std::size_t bytes) {
  const auto lo = reinterpret_cast<std::uintptr_t>(p), hi = lo + bytes;
  std::ifstream smaps("/proc/self/smaps");
  std::string line;
  bool inside = false;
  std::size_t huge = 0;
  while (std::getline(smaps, line)) {
    std::uintptr_t start = 0, end = 0;
    char dash = 0;
    std::istringstream head(line);
    if (head >> std::hex >> start >> dash >> end && dash == '-') {  // a mapping's first line
      inside = start < hi && end > lo;
      continue;
    }
    std::size_t kb = 0;
    if (inside && line.rfind("AnonHugePages:", 0) == 0 && std::istringstream(line.substr(14)) >> kb)
      huge += kb * 1024;
  }
  return huge;
}

}  // namespace wrinkle::test
