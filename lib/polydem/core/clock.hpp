// The monotonic clock in seconds, for the timings that steer how work is
// shared out (never for results).
#pragma once

#include <chrono>

namespace polydem {

/// A monotonic clock's reading [s] (for timing, never for results).
inline double seconds_now() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

}  // namespace polydem
