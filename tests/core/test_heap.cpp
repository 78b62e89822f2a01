// The huge-page heap (core/heap.h): after it, a thread's fresh blocks come from the main heap on
// huge pages, one fault per 2 MiB instead of one per 4 KiB page of a fresh mapping.
#include <sys/mman.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <string>
#include <thread>
#include <vector>

#include <gtest/gtest.h>

#include "core/heap.h"
#include "huge_pages.h"

namespace wrinkle {
namespace {

// What a new thread sees: the minor page faults of writing 3.6 MB in fresh blocks of 900 KiB (above
// glibc's usual 128 KiB mmap threshold, below the heap's 1 MiB), and whether a small block of its
// own lies in the main heap (below the program break), not in an arena of its own (a mapping
// far above). Fresh: at or above `oldBreak`, the heap's end before; a free block that the process
// left lower down is reused first, as it should be, and is kept out of the count.
struct ThreadAllocation {
  long faults = -1;
  bool smallBlockInMainHeap = false;
};

ThreadAllocation allocateOnAThread(std::uintptr_t oldBreak) {
  ThreadAllocation out;
  std::thread worker([&] {
    void* small = std::malloc(64);
    out.smallBlockInMainHeap = reinterpret_cast<std::uintptr_t>(small) < reinterpret_cast<std::uintptr_t>(sbrk(0));
    std::free(small);
    constexpr std::size_t kBlock = std::size_t{900} << 10;
    std::vector<void*> blocks, fresh;
    while (fresh.size() < 4 && blocks.size() < 64) {
      blocks.push_back(std::malloc(kBlock));
      if (reinterpret_cast<std::uintptr_t>(blocks.back()) >= oldBreak) fresh.push_back(blocks.back());
    }
    rusage before{}, after{};
    getrusage(RUSAGE_THREAD, &before);
    for (void* b : fresh) std::memset(b, 1, kBlock);
    getrusage(RUSAGE_THREAD, &after);
    if (fresh.size() == 4) out.faults = after.ru_minflt - before.ru_minflt;
    for (void* b : blocks) std::free(b);
  });
  worker.join();
  return out;
}

// Leaves the heap as ASLR leaves it now and then: its free top starting below a 2 MiB boundary
// and the heap's end above it, with the pages on both sides touched (a block written and freed,
// which the top took back). Whether it got there.
bool endTheHeapPastAHugePageBoundary() {
  constexpr std::size_t kBlock = std::size_t{64} << 10;  // from the heap (below 128 KiB)
  constexpr std::uintptr_t kHuge = std::uintptr_t{2} << 20;
  for (int i = 0; i < 256; ++i) {
    void* block = std::malloc(kBlock);
    const auto at = reinterpret_cast<std::uintptr_t>(block);
    const std::uintptr_t boundary = (at + kBlock) & ~(kHuge - 1);
    if (at < boundary && at + kBlock > boundary) {
      std::memset(block, 1, kBlock);
      std::free(block);  // the last block: back into the top, which now starts at it
      void* again = std::malloc(64);
      const bool topBelow = reinterpret_cast<std::uintptr_t>(again) < boundary;
      std::free(again);
      return topBelow && reinterpret_cast<std::uintptr_t>(sbrk(0)) > boundary;
    }
  }
  return false;
}

// In a child process, whose malloc settings are its own; faults -2 where the heap was not advised,
// -3 where `straddle` asked for endTheHeapPastAHugePageBoundary() first and it did not get there.
ThreadAllocation allocateInAChild(bool hugeHeap, bool straddle = false) {
  ThreadAllocation out;
  int pipeEnds[2];
  if (pipe(pipeEnds) != 0) return out;
  const pid_t child = fork();
  if (child == 0) {
    ThreadAllocation seen{.faults = -2};
    if (straddle && !endTheHeapPastAHugePageBoundary()) seen.faults = -3;
    const auto oldBreak = reinterpret_cast<std::uintptr_t>(sbrk(0));
    if (seen.faults == -2 && (!hugeHeap || preferHugePageHeap())) seen = allocateOnAThread(oldBreak);
    (void)!write(pipeEnds[1], &seen, sizeof seen);
    _exit(0);
  }
  close(pipeEnds[1]);
  if (read(pipeEnds[0], &out, sizeof out) != sizeof out) out = {};
  close(pipeEnds[0]);
  int status = 0;
  waitpid(child, &status, 0);
  return out;
}

// The threads of this process now (/proc/self/status): a forked child inherits their malloc
// arenas, and glibc hands a child's new thread one of those, whatever preferHugePageHeap() says.
int threadsOfThisProcess() {
  std::ifstream status("/proc/self/status");
  for (std::string line; std::getline(status, line);)
    if (line.rfind("Threads:", 0) == 0) return std::stoi(line.substr(8));
  return -1;
}

TEST(HugePageHeap, AThreadsFreshBlocksComeFromTheMainHeapOnHugePages) {
  if (!test::hugePagePlacementTestable()) GTEST_SKIP() << "transparent huge pages are off on this machine (or malloc is not glibc's: ASan)";
  // ctest runs each test in a process of its own; a whole run of the binary has started the
  // workers (core/workers.h) in an earlier test.
  if (const int threads = threadsOfThisProcess(); threads != 1)
    GTEST_SKIP() << "this process has " << threads << " threads, whose malloc arenas a forked child would reuse: "
                 << "run this test alone (ctest does)";
  const ThreadAllocation plain = allocateInAChild(false), huge = allocateInAChild(true);
  ASSERT_GE(plain.faults, 0);
  ASSERT_NE(huge.faults, -2) << "preferHugePageHeap() found no heap to advise";
  ASSERT_GE(huge.faults, 0);
  EXPECT_FALSE(plain.smallBlockInMainHeap) << "glibc gives a new thread an arena of its own";
  EXPECT_TRUE(huge.smallBlockInMainHeap);
  EXPECT_GE(plain.faults, 800) << "3.6 MB of fresh 4 KiB pages: one fault each";
  EXPECT_LE(huge.faults, 16) << "3.6 MB on 2 MiB pages: a few faults";
}

// The heap's huge part starts past the huge page that holds the heap's old end, whose 4 KiB pages
// were touched: the free top reaching below it (about 5% of processes, by where ASLR put the heap)
// once left a thread's first fresh megabyte on 4 KiB pages (285 faults).
TEST(HugePageHeap, FreshBlocksAreOnHugePagesWhenTheHeapEndedPastAHugePageBoundary) {
  if (!test::hugePagePlacementTestable()) GTEST_SKIP() << "transparent huge pages are off on this machine (or malloc is not glibc's: ASan)";
  if (const int threads = threadsOfThisProcess(); threads != 1)
    GTEST_SKIP() << "this process has " << threads << " threads, whose malloc arenas a forked child would reuse: "
                 << "run this test alone (ctest does)";
  const ThreadAllocation huge = allocateInAChild(true, true);
  ASSERT_NE(huge.faults, -3) << "the heap could not be brought to end past a 2 MiB boundary";
  ASSERT_NE(huge.faults, -2) << "preferHugePageHeap() found no heap to advise";
  ASSERT_GE(huge.faults, 0);
  EXPECT_LE(huge.faults, 16) << "3.6 MB on 2 MiB pages: a few faults";
}

// What onHugePageHeap says in a child before and after preferHugePageHeap, as bits: 1 advised
// before, 2 a block then in the advised part, 4 a block of its own mapping in it, 8 advised after.
int heapPlacesInAChild() {
  int pipeEnds[2];
  if (pipe(pipeEnds) != 0) return -1;
  const pid_t child = fork();
  if (child == 0) {
    int seen = hugePageHeapAdvised() ? 1 : 0;
    void* early = std::malloc(64);
    if (preferHugePageHeap()) {
      constexpr std::size_t kBlock = std::size_t{3}
                                     << 20;  // above the 1 MiB threshold: from the top
      void* block = std::malloc(kBlock);
      seen |= onHugePageHeap(block, kBlock) ? 2 : 0;
      seen |= onHugePageHeap(block, std::size_t{1} << 30) ? 32 : 0;  // reaching past its end
      seen |= onHugePageHeap(early, 64) ? 64 : 0;                    // below it, from before
      void* own = mmap(nullptr, kBlock, PROT_READ | PROT_WRITE, MAP_PRIVATE | MAP_ANONYMOUS, -1, 0);
      seen |= own != MAP_FAILED && onHugePageHeap(own, kBlock) ? 4 : 0;
      seen |= hugePageHeapAdvised() ? 8 : 0;
    } else {
      seen = -2;
    }
    (void)!write(pipeEnds[1], &seen, sizeof seen);
    _exit(0);
  }
  close(pipeEnds[1]);
  int out = -1;
  if (read(pipeEnds[0], &out, sizeof out) != sizeof out) out = -1;
  close(pipeEnds[0]);
  int status = 0;
  waitpid(child, &status, 0);
  return out;
}

// gpu/huge_page_memory.cpp keeps a driver's block as it is where this says it is on the heap's
// huge pages, and places it on huge pages itself elsewhere.
TEST(HugePageHeap, SaysWhichBlocksLieInItsAdvisedPart) {
  if (!test::hugePagePlacementTestable())
    GTEST_SKIP()
        << "transparent huge pages are off on this machine (or malloc is not glibc's: ASan)";
  const int seen = heapPlacesInAChild();
  ASSERT_NE(seen, -2) << "preferHugePageHeap() found no heap to advise";
  ASSERT_GE(seen, 0);
  EXPECT_FALSE(seen & 1) << "advised before preferHugePageHeap()";
  EXPECT_TRUE(seen & 2) << "a block from the heap's top is not in the advised part";
  EXPECT_FALSE(seen & 4) << "a mapping of its own counted as the heap";
  EXPECT_TRUE(seen & 8);
  EXPECT_FALSE(seen & 32) << "a range past the advised part counted as in it";
  EXPECT_FALSE(seen & 64) << "a block from before the advised part counted as in it";
}

}  // namespace
}  // namespace wrinkle
