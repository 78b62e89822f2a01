// The one clock of stage tables and timings: the steady clock, in milliseconds.
#pragma once

#include <time.h>

#include <chrono>

namespace wrinkle {

using Clock = std::chrono::steady_clock;

/// Milliseconds on the steady clock since `start`.
inline double msSince(Clock::time_point start) {
  return std::chrono::duration<double, std::milli>(Clock::now() - start).count();
}

/// The calling thread's CPU time in milliseconds, user and system (its page faults included): the
/// work a step did, without the time it waited for a core that another thread held.
inline double threadCpuMs() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return double(ts.tv_sec) * 1e3 + double(ts.tv_nsec) * 1e-6;
}

}  // namespace wrinkle
