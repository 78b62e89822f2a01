#include "core/heap.h"

#include "core/huge_pages.h"

#include <sys/mman.h>
#include <unistd.h>

#include <algorithm>
#include <cstdint>
#include <cstdlib>

#if defined(__GLIBC__)
#include <malloc.h>
#endif

namespace wrinkle {
namespace {

void* heapFiller = nullptr;  // kept for the process (reachable: no leak report)
std::uintptr_t advisedBegin = 0, advisedEnd = 0;  // what preferHugePageHeap advised (about)

}  // namespace

bool preferHugePageHeap(std::size_t padBytes) {
#if defined(__GLIBC__)
  constexpr std::uintptr_t kHuge = kHugePageBytes;
  constexpr std::size_t kFromHeapBelow = std::size_t{1} << 20;
  if (padBytes < kHuge || padBytes > (std::size_t{1} << 30)) return false;
  mallopt(M_ARENA_MAX, 1);  // no per-thread arenas: one heap, which freed blocks go back to
  mallopt(M_TOP_PAD, int(padBytes));  // each growth of the heap (and what a trim keeps) is this much more
  mallopt(M_MMAP_THRESHOLD, 32 << 20);  // the probe and the filler below come from the heap
  // A block larger than any free one comes from the top of the heap, which grows now: its address
  // is where the top starts, and malloc wrote the top's header after its end (a trim later keeps
  // the pad).
  constexpr std::size_t kProbe = std::size_t{8} << 20;
  // Below the heap's end now its pages may have been touched (4 KiB pages), up to the end's own
  // huge page, which the free top may reach into from below.
  const auto heapEnd = reinterpret_cast<std::uintptr_t>(sbrk(0));
  void* probe = std::malloc(kProbe);
  if (probe == nullptr) return false;
  const auto top = reinterpret_cast<std::uintptr_t>(probe);
  // The huge pages that hold the top's start and the heap's old end may have 4 KiB pages already
  // (blocks below them, and freed blocks the top took back), which faults there would keep using.
  // So the probe shrinks in place (glibc splits it, and the rest goes back into the top) to a
  // block that is never freed and covers the rest of those: the next blocks start on a huge page
  // of their own. Its memory is never touched but for its header, and the top's new header lands
  // just below that huge page.
  constexpr std::uintptr_t kHeader = 16;  // glibc's chunk header, before each block
  const std::uintptr_t begin = (std::max(top + 4 * kHeader, heapEnd) + kHuge - 1) & ~(kHuge - 1);
  heapFiller = std::realloc(probe, begin - top - 2 * kHeader);
  if (heapFiller != probe) return false;  // moved: not glibc's in-place split
  // From now on blocks below 1 MiB come from the heap, not a fresh mmap each; larger ones keep
  // their own mapping, which reserveHuge() and the Vulkan memory place on huge pages themselves.
  mallopt(M_MMAP_THRESHOLD, int(kFromHeapBelow));
  const auto end = reinterpret_cast<std::uintptr_t>(sbrk(0)) & ~(kHuge - 1);
  // Not contiguous (the heap moved to mmap when brk failed): the pad is elsewhere; left as it is.
  if (end <= begin || end - begin > padBytes + kHuge) return false;
  if (madvise(reinterpret_cast<void*>(begin), end - begin, MADV_HUGEPAGE) != 0) return false;
  // The first block after the filler starts a header before `begin`: its bytes from there on are
  // on huge pages, its first 16 on the filler's last 4 KiB page.
  advisedBegin = begin - 2 * kHeader;
  advisedEnd = end;
  // The probe's end header was written in a huge page of the pad, which is collapsed now (Linux 6.1)
  // so that it is one huge page like the rest: one copy of a page, not 511 faults later.
  const std::uintptr_t written = (top + kProbe) & ~(kHuge - 1);
  if (written >= begin && written + kHuge <= end) madvise(reinterpret_cast<void*>(written), kHuge, kMadvCollapse);
  return true;
#else
  (void)padBytes;
  return false;
#endif
}

bool hugePageHeapAdvised() { return advisedEnd > advisedBegin; }

bool onHugePageHeap(const void* p, std::size_t bytes) {
  const auto at = reinterpret_cast<std::uintptr_t>(p);
  return advisedEnd > advisedBegin && at >= advisedBegin && at <= advisedEnd &&
         bytes <= advisedEnd - at;
}

}  // namespace wrinkle
