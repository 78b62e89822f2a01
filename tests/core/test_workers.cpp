// The process's workers (core/workers.h): every item runs once, on two threads at once where the
// machine has two cores, also while another thread is in dlopen, from several callers and from
// inside a task, and a task's exception reaches the caller.
#include <dlfcn.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <mutex>
#include <stdexcept>
#include <thread>
#include <vector>

#include <gtest/gtest.h>

#include "core/workers.h"

namespace wrinkle {
namespace {

TEST(Workers, EveryItemRunsOnce) {
  std::vector<std::atomic<int>> runs(1000);
  forEachInParallel(runs.size(), [&](std::size_t i) { ++runs[i]; });
  for (std::size_t i = 0; i < runs.size(); ++i) ASSERT_EQ(runs[i].load(), 1) << "item " << i;
  forEachInParallel(0, [&](std::size_t) { FAIL() << "an item of an empty loop ran"; });
}

// Each of two items waits for the other: both end only if they run at the same time. The wait is
// bounded, so a serial run fails instead of hanging.
TEST(Workers, TwoItemsRunAtOnce) {
  startWorkers();
  ASSERT_GE(std::thread::hardware_concurrency(), 2u) << "this machine has one core";
  ASSERT_GE(parallelThreads(), 2u);
  std::mutex m;
  std::condition_variable cv;
  int arrived = 0;
  std::atomic<int> met{0};
  std::vector<std::thread::id> ids(2);
  forEachInParallel(2, [&](std::size_t i) {
    ids[i] = std::this_thread::get_id();
    std::unique_lock lock(m);
    ++arrived;
    cv.notify_all();
    if (cv.wait_for(lock, std::chrono::seconds(20), [&] { return arrived == 2; })) ++met;
  });
  EXPECT_EQ(met.load(), 2);
  EXPECT_NE(ids[0], ids[1]);
}

// Runs two items that each wait (20 s at most) for the other; how many met.
int itemsThatMet(const std::function<bool()>& alsoTrue) {
  std::mutex m;
  std::condition_variable cv;
  int arrived = 0;
  std::atomic<int> met{0};
  forEachInParallel(2, [&](std::size_t) {
    std::unique_lock lock(m);
    ++arrived;
    cv.notify_all();
    if (cv.wait_for(lock, std::chrono::seconds(20), [&] { return arrived == 2; }) && alsoTrue())
      ++met;
  });
  return met.load();
}

// wrinkle render builds its scene while the main thread loads the driver. A thread started during
// a dlopen waits for its relocation to end (glibc's pthread_create takes the loader's TLS lock), so
// a loop that started its own threads ran on one core until then. The workers were started before:
// both items run while the loader is still held in the library's relocation (tests/support/
// slow_relocation.cpp, released only after the loop).
TEST(Workers, TwoItemsRunAtOnceWhileAnotherThreadIsInDlopen) {
#if !defined(__x86_64__)
  GTEST_SKIP() << "the test library's resolver makes its system calls in x86-64 assembly";
#endif
  startWorkers();
  ASSERT_GE(parallelThreads(), 2u);
  int entered[2], release[2];
  ASSERT_EQ(pipe(entered), 0);
  ASSERT_EQ(pipe(release), 0);
  ASSERT_EQ(dup2(entered[1], 1000), 1000);  // where the library's resolver looks
  ASSERT_EQ(dup2(release[0], 1001), 1001);
  std::atomic<bool> loading{true};
  void* library = nullptr;
  std::thread loader([&] {
    library = dlopen(WRINKLE_TEST_SLOW_RELOCATION_LIBRARY, RTLD_NOW | RTLD_LOCAL);
    loading = false;
    close(1000);  // the read below ends (with no byte) where the resolver never ran
    close(entered[1]);
  });
  char byte = 0;
  const bool inRelocation =
      read(entered[0], &byte, 1) == 1;  // the resolver runs: the loader is held
  const int met = inRelocation ? itemsThatMet([&] { return loading.load(); }) : -1;
  (void)!write(release[1], &byte, 1);
  loader.join();
  for (int fd : {entered[0], release[0], release[1], 1001}) close(fd);
  ASSERT_NE(library, nullptr) << dlerror();
  dlclose(library);
  ASSERT_TRUE(inRelocation);
  EXPECT_EQ(met, 2) << "the loop's items did not both run during the other thread's dlopen";
}

TEST(Workers, SeveralCallersAndNestedLoops) {
  std::atomic<long> sum{0};
  auto caller = [&] {
    forEachInParallel(50, [&](std::size_t i) {
      forEachInParallel(10, [&](std::size_t j) { sum += long(i * 10 + j); });
    });
  };
  std::vector<std::thread> callers;
  for (int t = 0; t < 3; ++t) callers.emplace_back(caller);
  caller();
  for (std::thread& t : callers) t.join();
  EXPECT_EQ(sum.load(), 4 * (499L * 500 / 2));  // four callers, each 0 + 1 + ... + 499
}

TEST(Workers, ATasksExceptionReachesTheCaller) {
  std::atomic<int> running{0}, maxRunningAfter{0};
  EXPECT_THROW(forEachInParallel(64,
                                 [&](std::size_t i) {
                                   ++running;
                                   std::this_thread::sleep_for(std::chrono::microseconds(200));
                                   --running;
                                   if (i == 3) throw std::runtime_error("item 3");
                                 }),
               std::runtime_error);
  maxRunningAfter = running.load();
  EXPECT_EQ(maxRunningAfter.load(), 0) << "the call returned while items were still running";
  // The pool serves the next loop as before.
  std::atomic<int> runs{0};
  forEachInParallel(8, [&](std::size_t) { ++runs; });
  EXPECT_EQ(runs.load(), 8);
}

}  // namespace
}  // namespace wrinkle
