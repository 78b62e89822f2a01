// The one clock of stage tables and timings: the steady clock, in milliseconds.
#pragma once

#include <chrono>

namespace wrinkle {

using Clock = std::chrono::steady_clock;

/// Milliseconds on the steady clock since `start`.
inline double msSince(Clock::time_point start) {
  return std::chrono::duration<double, std::milli>(Clock::now() - start).count();
}

}  // namespace wrinkle
