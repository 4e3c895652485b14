// The Python module's guard against a System used from two threads: run()
// releases the GIL while it steps, so another thread could call into the
// same System mid-step. Every binding that touches a System calls
// not_running() first (with the GIL held, so the check and the call cannot
// be interleaved with a run's start or end); run_steps() marks the System
// running for its whole length.
#pragma once

#include "polydem/simulation/system.hpp"

#include <pybind11/pybind11.h>

#include <algorithm>
#include <chrono>
#include <cstdint>
#include <stdexcept>
#include <unordered_set>

namespace polydem::python {

// The Systems a run() is stepping with the GIL released. Read and written
// only with the GIL held, so that a second thread's call on a running
// System is refused before it touches the state (not_running()).
inline std::unordered_set<const System*>& running() {
  static std::unordered_set<const System*> set;
  return set;
}

inline void not_running(const System& s) {
  if (running().count(&s))
    throw std::runtime_error(
        "System: another thread is running this System (run() releases the GIL); wait for its run() to return "
        "(Thread.join()) before using the System, or give each thread its own System");
}

// Marks a System running for the scope of a run (the GIL held at both ends).
class Running {
 public:
  explicit Running(const System& s) : s_(&s) {
    not_running(s);
    running().insert(s_);
  }
  ~Running() { running().erase(s_); }
  Running(const Running&) = delete;
  Running& operator=(const Running&) = delete;

 private:
  const System* s_;
};

// A System method bound with the check that no other thread runs it.
template <class R, class... A>
auto checked(R (System::*f)(A...)) {
  return [f](System& s, A... a) -> R {
    not_running(s);
    return (s.*f)(a...);
  };
}
template <class R, class... A>
auto checked(R (System::*f)(A...) const) {
  return [f](const System& s, A... a) -> R {
    not_running(s);
    return (s.*f)(a...);
  };
}

// Runs `steps` steps without the GIL, in chunks of about 50 ms, checking for
// Ctrl-C between them. Chunking changes no result (System::run).
inline void run_steps(System& system, std::uint64_t steps) {
  const Running busy(system);
  std::uint64_t chunk = 64;
  while (steps > 0) {
    const std::uint64_t n = std::min(chunk, steps);
    const auto t0 = std::chrono::steady_clock::now();
    {
      pybind11::gil_scoped_release release;
      system.run(n);
    }
    steps -= n;
    if (PyErr_CheckSignals() != 0) throw pybind11::error_already_set();
    const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    if (s < 0.05) chunk = std::min<std::uint64_t>(chunk * 2, std::uint64_t{1} << 30);
  }
}

}  // namespace polydem::python
