// The System's state as a whole: spatial reordering of the slots, the
// checkpoints (save_state, load_state), and the pair list's builds with
// the move bounds its certificates compare.
#include "polydem/simulation/system.hpp"

#include "polydem/core/binary_io.hpp"
#include "polydem/core/error.hpp"
#include "polydem/core/permute.hpp"
#include "polydem/simulation/activity_state.hpp"

#include <algorithm>
#include <cmath>

namespace polydem {

bool System::reorder_due() const {
  // The whole system's count: every process of a system spread over processes
  // decides alike (reorder() is collective there).
  return s_.params.neighbours.reorder_every > 0 && s_.total >= s_.params.neighbours.reorder_min_particles &&
         s_.pairs.builds() >= s_.next_reorder_build;
}

void System::reorder() {
  const std::size_t n = s_.p.size();
  s_.next_reorder_build = s_.pairs.builds() + static_cast<std::uint64_t>(s_.params.neighbours.reorder_every);
  if (s_.total < 2) return;
  // Sleepers where they are now, so that the order depends on the state
  // only (not on whether someone looked at the particles since).
  if (s_.stale) materialize();
  // Cells of the neighbour search's size, in rows, over the whole system's
  // particles (spread over processes: every process finds the same grid);
  // a particle's key is its cell, then its id, so that the order depends
  // on the state alone and every process that holds a particle (owner or
  // ghost) gives it the same key.
  const double rmax = owned_max(s_.radius.empty() ? 0.0 : *std::max_element(s_.radius.begin(), s_.radius.end()));
  const double cell = 2.0 * rmax + s_.pairs.skin();
  double x0 = INFINITY, x1 = -INFINITY, y0 = INFINITY, y1 = -INFINITY;
  for (std::size_t k = 0; k < n; ++k) {
    x0 = std::min(x0, s_.p.x[k]); x1 = std::max(x1, s_.p.x[k]);
    y0 = std::min(y0, s_.p.y[k]); y1 = std::max(y1, s_.p.y[k]);
  }
  x0 = -owned_max(-x0);
  x1 = owned_max(x1);
  y0 = -owned_max(-y0);
  y1 = owned_max(y1);
  auto cells_along = [&](double len) { return static_cast<std::size_t>(std::clamp(std::floor(len / cell), 1.0, 65536.0)); };
  std::size_t nx = cells_along(x1 - x0), ny = cells_along(y1 - y0);
  // A few particles far out (an open box) would ask for a huge grid: no
  // more than about 4 cells per particle (coarser cells, the same order).
  const double most = 4.0 * static_cast<double>(s_.total) + 64.0, asked = static_cast<double>(nx) * static_cast<double>(ny);
  if (asked > most) {
    const double shrink = std::sqrt(most / asked);
    nx = std::max<std::size_t>(1, static_cast<std::size_t>(static_cast<double>(nx) * shrink));
    ny = std::max<std::size_t>(1, static_cast<std::size_t>(static_cast<double>(ny) * shrink));
  }
  const double cx = static_cast<double>(nx) / std::max(x1 - x0, 1e-300), cy = static_cast<double>(ny) / std::max(y1 - y0, 1e-300);
  for (std::size_t k = 0; k < n; ++k) {
    const auto ix = std::min(nx - 1, static_cast<std::size_t>(std::max(0.0, (s_.p.x[k] - x0) * cx)));
    const auto iy = std::min(ny - 1, static_cast<std::size_t>(std::max(0.0, (s_.p.y[k] - y0) * cy)));
    // Rows run alternately left and right (a boustrophedon), so that the
    // end of one row is next to the start of the next.
    const std::uint64_t c = iy * nx + (iy % 2 == 0 ? ix : nx - 1 - ix);
    s_.key[k] = c << 32 | s_.p.id[k];
  }
  std::vector<std::uint32_t> order(n);
  for (std::size_t k = 0; k < n; ++k) order[k] = static_cast<std::uint32_t>(k);
  std::sort(order.begin(), order.end(), [&](std::uint32_t a, std::uint32_t b) { return s_.key[a] < s_.key[b]; });
  permute_all(order);
}

// Every per-slot array, the integrator's history, the pair list and the
// activity stepper's arrays follow `order` (new slot k holds old slot
// order[k]).
void System::permute_all(std::span<const std::uint32_t> order) {
  const std::size_t n = order.size();
  s_.for_each_slot_array([&](auto& v, SystemState::Kept) { permute_slots(v, order); });
  integrator_->permute(order);
  s_.pairs.permute(order);
  if (act_) activity_permute(order);  // after the pair list: its adjacency is rebuilt from it
  s_.xf.resize(n);
  s_.xf_stamp.assign(n, 0);  // stale: recomputed on first use
  for (std::size_t k = 0; k < n; ++k) s_.slot_of[s_.p.id[k]] = static_cast<std::uint32_t>(k);
}

// Slot k's values that follow from its shape: mass, inertia, their
// inverses, bounding radius and size.
void System::derive_from_shape(std::size_t k) {
  const std::uint32_t s = s_.p.shape[k];
  s_.p.mass[k] = s_.shape_mass[s];
  s_.p.inertia[k] = s_.shape_inertia[s];
  s_.p.inv_mass[k] = 1.0 / s_.shape_mass[s];
  s_.p.inv_inertia[k] = 1.0 / s_.shape_inertia[s];
  s_.radius[k] = s_.shapes[s].bounding_radius();
  s_.size[k] = std::sqrt(s_.shapes[s].area());
}

double System::owned_max(double local) const { return halo_ ? halo_->max(local) : local; }

namespace {
constexpr std::uint64_t kStateMagic = 0x31455441'5453'4450ull;  // "PDSTATE1" (little-endian)
}  // namespace

void System::save_state(std::ostream& out) const {
  if (s_.stale) materialize();  // the same bytes whether or not someone looked
  using namespace binary;
  put(out, kStateMagic);
  put(out, static_cast<std::uint64_t>(s_.p.size()));
  put(out, static_cast<std::uint64_t>(s_.shapes.size()));
  put(out, static_cast<std::uint8_t>(s_.params.integrator));
  put(out, s_.params.box.size.x());
  put(out, s_.params.box.size.y());
  s_.for_each_clock([&](const auto& v) { put(out, v); });
  s_.for_each_slot_array([&](const auto& v, SystemState::Kept kept) {
    if (kept != SystemState::Kept::derived) put(out, v);
  });
  s_.pairs.save(out);
  integrator_->save(out);
  if (act_) activity_save(out);
  put(out, kStateMagic);
  if (!out) throw InvalidArgument("System::save_state: writing failed (disk full?)");
}

void System::load_state(std::istream& in) {
  using namespace binary;
  std::uint64_t magic = 0, n = 0, nshapes = 0;
  get(in, magic);
  if (magic != kStateMagic) throw InvalidArgument("checkpoint: not a polydem state (bad magic number)");
  get(in, n);
  get(in, nshapes);
  std::uint8_t integ = 0;
  get(in, integ);
  double box_x = 0.0, box_y = 0.0;
  get(in, box_x);
  get(in, box_y);
  if (n != s_.p.size() || nshapes != s_.shapes.size() || integ != static_cast<std::uint8_t>(s_.params.integrator) ||
      box_x != s_.params.box.size.x() || box_y != s_.params.box.size.y())
    throw InvalidArgument("checkpoint: written for another system (" + std::to_string(n) + " particles, " +
                          std::to_string(nshapes) + " shapes; this one has " + std::to_string(s_.p.size()) + ", " +
                          std::to_string(s_.shapes.size()) + ")");
  s_.for_each_clock([&](auto& v) { get(in, v); });
  s_.for_each_slot_array([&](auto& v, SystemState::Kept kept) {
    if (kept == SystemState::Kept::derived) return;
    get(in, v, n);
    if (v.size() != n && !(kept == SystemState::Kept::saved_or_empty && v.empty()))
      throw InvalidArgument("checkpoint: particle data of the wrong length");
  });
  if (act_ && s_.pairs.builds() == 0) s_.pairs = PairList(activity_list_skin());
  s_.pairs.load(in, n);
  integrator_->load(in, n);
  if (act_) activity_load(in);
  get(in, magic);
  if (magic != kStateMagic) throw InvalidArgument("checkpoint: corrupted (bad end marker)");
  // What follows from the shapes and the slots.
  std::vector<bool> seen(n, false);
  for (std::size_t k = 0; k < n; ++k) {
    const std::uint32_t s = s_.p.shape[k], id = s_.p.id[k];
    if (s >= s_.shapes.size() || id >= n || seen[id]) throw InvalidArgument("checkpoint: corrupted particle labels");
    seen[id] = true;
    derive_from_shape(k);
    s_.slot_of[id] = static_cast<std::uint32_t>(k);
  }
  // The slots are in key order: their places are keys enough.
  s_.key.resize(n);
  for (std::size_t k = 0; k < n; ++k) s_.key[k] = k;
  s_.ghost.assign(n, 0);
  s_.total = n;
  s_.xf.resize(n);
  s_.xf_stamp.assign(n, 0);
  s_.xf_epoch = 1;
  reset_move_bounds();  // certificates are not saved
}

// A new pair list: the build positions are the move bounds' origin (no
// pair has a certificate yet).
void System::build_pairs() {
  if (halo_) halo_->rebuild(*this);  // particles to their owners, the ghosts anew
  s_.pairs.build(s_.params.box, s_.p.x, s_.p.y, s_.radius, halo_ ? std::span<const std::uint8_t>(s_.ghost) : std::span<const std::uint8_t>());
  reset_move_bounds();  // every bound 0: the positions are the build's
}

// The move bounds' rotation origin is now, and no pair keeps a
// certificate (after a build or a load, or before the first pass).
void System::reset_move_bounds() {
  const std::size_t n = s_.p.size();
  s_.angle0.assign(s_.p.angle.begin(), s_.p.angle.end());
  s_.moved.assign(n, 0.0);
  if (s_.pairs.tracks(n))
    for (std::size_t i = 0; i < n; ++i) s_.moved[i] = s_.move_bound(i, s_.pairs.moved(s_.params.box, i, s_.p.x[i], s_.p.y[i]));
  drop_certificates();
}

void System::drop_certificates() {
  for (CandidatePair& c : s_.pairs.pairs()) c.apart = -INFINITY;
}

}  // namespace polydem
