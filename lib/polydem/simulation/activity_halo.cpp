// Activity-aware stepping's side of a System spread over processes
// (simulation/halo.hpp): which records a refresh must send, and the awake
// list following the ghosts' flags as their owners change them. The
// decisions themselves are activity.cpp's, the same on one process.
#include "polydem/simulation/activity_state.hpp"

#include <algorithm>
#include <cmath>

namespace polydem {

// Spread over processes: the ghosts' refresh (what changed since the last
// one: System::record_due()), then the awake list follows the flags it
// changed.
void System::halo_refresh() {
  halo_->refresh(*this);
  if (!act_) return;
  Activity& a = *act_;
  if (a.ready) {
    std::fill(a.changed.begin(), a.changed.end(), 0);
    a.refresh_all = false;
    a.refresh_awake = true;
    activity_ghosts_changed();
  }
}

bool System::record_due(std::size_t i) const {
  const Activity* a = act_.get();
  if (!a || !a->ready || a->refresh_all) return true;
  return a->changed[i] || (a->refresh_awake && a->awake[i] == Activity::kAwake);
}

// Spread over processes, after a refresh: the ghosts whose flag it changed
// leave or join the awake list (or the woken, to join at the step's end).
void System::activity_ghosts_changed() {
  Activity& a = *act_;
  if (a.flips.empty()) return;
  std::vector<std::uint32_t> joined;
  bool left = false;
  for (const auto& [g, before] : a.flips) {
    const std::uint8_t now = a.awake[g];
    left = left || before != Activity::kAsleep;
    if (now == Activity::kAwake) joined.push_back(g);
    if (now == Activity::kWaking) a.woken.push_back(g);
  }
  a.flips.clear();
  if (left) {
    // Whoever is no longer what the list says leaves it.
    auto drop = [&](std::vector<std::uint32_t>& v, std::uint8_t flag) {
      v.erase(std::remove_if(v.begin(), v.end(), [&](std::uint32_t i) { return a.awake[i] != flag; }), v.end());
    };
    drop(a.active, Activity::kAwake);
    drop(a.woken, Activity::kWaking);
  }
  if (!joined.empty()) {
    std::sort(joined.begin(), joined.end());
    const std::size_t mid = a.active.size();
    a.active.insert(a.active.end(), joined.begin(), joined.end());
    std::inplace_merge(a.active.begin(), a.active.begin() + static_cast<std::ptrdiff_t>(mid), a.active.end());
    a.active.erase(std::unique(a.active.begin(), a.active.end()), a.active.end());
  }
  std::sort(a.woken.begin(), a.woken.end());
  a.woken.erase(std::unique(a.woken.begin(), a.woken.end()), a.woken.end());
}

// Spread over processes, after the slots were made anew (System::
// redistribute(), before they are sorted): the awake list and the woken
// from the flags, the wake-ups of this process's sleepers from wake_at.
void System::activity_reslot() {
  Activity& a = *act_;
  const std::size_t n = s_.p.size();
  a.active.clear();
  a.woken.clear();
  a.heap.clear();
  for (std::uint32_t i = 0; i < n; ++i) {
    if (a.awake[i] == Activity::kAwake) a.active.push_back(i);
    if (a.awake[i] == Activity::kWaking) a.woken.push_back(i);
    if (a.awake[i] == Activity::kAsleep && !s_.ghost[i] && std::isfinite(a.wake_at[i]))
      a.heap.push_back({a.wake_at[i], i, a.epoch[i]});
  }
  std::make_heap(a.heap.begin(), a.heap.end(), Activity::later);
  a.flips.clear();
}

// The awake particles this process owns (the awake list holds its awake
// ghosts too).
std::size_t System::owned_awake() const {
  std::size_t n = act_->active.size();
  if (halo_)
    for (const std::uint32_t i : act_->active) n -= s_.ghost[i];
  return n;
}

}  // namespace polydem
