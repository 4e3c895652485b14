// Slot permutations, as reordering uses them: `order` says that new slot k
// holds old slot order[k] (Particles::permute and every per-slot array that
// follows it).
#pragma once

#include <cstdint>
#include <span>
#include <vector>

namespace polydem {

/// v[k] becomes v[order[k]]. Arrays of another length (not sized yet) are
/// left alone. `scratch` is only working space.
template <class T>
void permute_slots(std::vector<T>& v, std::span<const std::uint32_t> order, std::vector<T>& scratch) {
  if (v.size() != order.size()) return;
  scratch.resize(v.size());
  for (std::size_t k = 0; k < order.size(); ++k) scratch[k] = v[order[k]];
  v.swap(scratch);
}

/// The same with a scratch vector of its own.
template <class T>
void permute_slots(std::vector<T>& v, std::span<const std::uint32_t> order) {
  std::vector<T> scratch;
  permute_slots(v, order, scratch);
}

/// The inverse: old slot -> new slot.
inline std::vector<std::uint32_t> new_slots(std::span<const std::uint32_t> order) {
  std::vector<std::uint32_t> slot(order.size());
  for (std::size_t k = 0; k < order.size(); ++k) slot[order[k]] = static_cast<std::uint32_t>(k);
  return slot;
}

}  // namespace polydem
