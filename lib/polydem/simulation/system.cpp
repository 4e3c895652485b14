#include "polydem/simulation/system.hpp"

#include "polydem/core/binary_io.hpp"
#include "polydem/core/clock.hpp"
#include "polydem/core/error.hpp"
#include "polydem/core/permute.hpp"
#include "polydem/contact/contact_force.hpp"
#include "polydem/geometry/overlap_wall.hpp"
#include "polydem/simulation/activity_state.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>
#include <utility>

namespace polydem {

System::System(const SystemParams& params)
    : executor_(std::clamp(params.threads, 1, 1024), std::max(params.team_probe_every, 0)),
      integrator_(make_integrator(params.integrator)) {
  s_.params = params;
  require(std::isfinite(params.max_overlap_fraction) && params.max_overlap_fraction >= 0.0, "SystemParams",
          "max_overlap_fraction must be finite and >= 0");
  require(params.threads >= 1 && params.threads <= 1024, "SystemParams",
          "threads = " + std::to_string(params.threads) + " must be 1 to 1024");
  require(std::isfinite(params.dt) && params.dt > 0.0, "SystemParams",
          "dt = " + format_number(params.dt) + " s must be finite and > 0");
  require(params.guard_interval >= 0, "SystemParams", "guard_interval must be >= 0 steps");
  require(params.reorder_every >= 0, "SystemParams", "reorder_every must be >= 0 list builds (0: never)");
  require(std::isfinite(params.energy_tolerance) && params.energy_tolerance >= 0.0, "SystemParams",
          "energy_tolerance must be finite and >= 0");
  require(std::isfinite(params.energy_tolerance_area) && params.energy_tolerance_area >= 0.0, "SystemParams",
          "energy_tolerance_area must be finite and >= 0");
  require(std::isfinite(params.peak_speed) && params.peak_speed > 0.0, "SystemParams",
          "peak_speed = " + format_number(params.peak_speed) + " m/s must be finite and > 0");
  params.contact.validate();
  require(params.team_balance_every >= 0, "SystemParams",
          "team_balance_every = " + std::to_string(params.team_balance_every) + " must be >= 0 steps (0: equal shares)");
  require(params.team_probe_every >= 0, "SystemParams",
          "team_probe_every = " + std::to_string(params.team_probe_every) +
              " must be >= 0 windows (0: always the team when it is used; 1: the team and one thread alternate)");
  require(params.team_window >= 1, "SystemParams",
          "team_window = " + std::to_string(params.team_window) + " must be >= 1 steps");
  team_.resize(static_cast<std::size_t>(params.threads));
  require(std::isfinite(params.skin) && params.skin >= 0.0, "SystemParams", "skin must be finite and >= 0 m");
  if (params.stepping == Stepping::activity) {
    require(std::isfinite(params.activity_skin) && params.activity_skin >= 0.0, "SystemParams",
            "activity_skin = " + format_number(params.activity_skin) + " m must be finite and >= 0 (0: automatic)");
    require(params.wake_margin_steps >= 2 && params.wake_margin_steps <= 1000, "SystemParams",
            "wake_margin_steps = " + std::to_string(params.wake_margin_steps) + " must be 2 to 1000");
    require(params.min_sleep_steps >= 1 && params.min_sleep_steps <= 1000000, "SystemParams",
            "min_sleep_steps = " + std::to_string(params.min_sleep_steps) + " must be 1 to 1e6");
    act_ = std::make_unique<Activity>();
  } else {
    s_.pairs = PairList(params.skin);
  }
}

const char* to_string(Stepping s) { return s == Stepping::activity ? "activity" : "brute_force"; }

const ActivityStats& System::activity_stats() const {
  static const ActivityStats none;
  return act_ ? act_->stats : none;
}

System::~System() = default;
System::System(System&&) noexcept = default;
System& System::operator=(System&&) noexcept = default;

std::uint32_t System::add_shape(const Shape& shape, double areal_density) {
  require(std::isfinite(areal_density) && areal_density > 0.0, "System::add_shape",
          "areal density " + format_number(areal_density) + " kg/m^2 must be finite and > 0");
  s_.shapes.push_back(shape);
  s_.shape_mass.push_back(areal_density * shape.area());
  s_.shape_inertia.push_back(areal_density * shape.second_moment());
  s_.prepared = false;
  return static_cast<std::uint32_t>(s_.shapes.size() - 1);
}

std::size_t System::add_particle(std::uint32_t shape, const Pose& pose, const Vec2& v, double omega) {
  require(shape < s_.shapes.size(), "System::add_particle",
          "shape index " + std::to_string(shape) + " is not registered (" +
              std::to_string(s_.shapes.size()) + " shapes)");
  require(pose.position.allFinite() && std::isfinite(pose.angle) && v.allFinite() && std::isfinite(omega),
          "System::add_particle", "position, angle and velocities must be finite");
  s_.p.push_back(shape, s_.shape_mass[shape], s_.shape_inertia[shape], pose.position.x(), pose.position.y(),
               pose.angle, v.x(), v.y(), omega);
  s_.slot_of.push_back(static_cast<std::uint32_t>(s_.p.size() - 1));
  s_.radius.push_back(s_.shapes[shape].bounding_radius());
  s_.size.push_back(std::sqrt(s_.shapes[shape].area()));
  if (s_.params.box.is_periodic()) {
    const std::size_t i = s_.p.size() - 1;
    s_.params.box.wrap(s_.p.x[i], s_.p.y[i], s_.p.image_x[i], s_.p.image_y[i]);
  }
  s_.prepared = false;
  return s_.p.size() - 1;
}

std::size_t System::index_of(std::uint32_t id) const {
  require(id < s_.slot_of.size(), "System::index_of",
          "id " + std::to_string(id) + " is not a particle (" + std::to_string(s_.slot_of.size()) + " particles)");
  return s_.slot_of[id];
}

bool System::reorder_due() const {
  return s_.params.reorder_every > 0 && s_.p.size() >= s_.params.reorder_min_particles &&
         s_.pairs.builds() >= s_.next_reorder_build;
}

void System::reorder() {
  const std::size_t n = s_.p.size();
  s_.next_reorder_build = s_.pairs.builds() + static_cast<std::uint64_t>(s_.params.reorder_every);
  if (n < 2) return;
  // Sleepers where they are now, so that the order depends on the state
  // only (not on whether someone looked at the particles since).
  if (s_.stale) materialize();
  // Cells of the neighbour search's size, in rows; slots follow the cells,
  // and within a cell keep their previous order (a stable counting sort), so
  // the order depends on the state only.
  double rmax = 0.0;
  for (double r : s_.radius) rmax = std::max(rmax, r);
  const double cell = 2.0 * rmax + s_.pairs.skin();
  double x0 = s_.p.x[0], x1 = x0, y0 = s_.p.y[0], y1 = y0;
  for (std::size_t k = 1; k < n; ++k) {
    x0 = std::min(x0, s_.p.x[k]); x1 = std::max(x1, s_.p.x[k]);
    y0 = std::min(y0, s_.p.y[k]); y1 = std::max(y1, s_.p.y[k]);
  }
  auto cells_along = [&](double len) { return static_cast<std::size_t>(std::clamp(std::floor(len / cell), 1.0, 65536.0)); };
  std::size_t nx = cells_along(x1 - x0), ny = cells_along(y1 - y0);
  // A few particles far out (an open box) would ask for a huge grid: no
  // more than about 4 cells per particle (coarser cells, the same order).
  const double most = 4.0 * static_cast<double>(n) + 64.0, asked = static_cast<double>(nx) * static_cast<double>(ny);
  if (asked > most) {
    const double shrink = std::sqrt(most / asked);
    nx = std::max<std::size_t>(1, static_cast<std::size_t>(static_cast<double>(nx) * shrink));
    ny = std::max<std::size_t>(1, static_cast<std::size_t>(static_cast<double>(ny) * shrink));
  }
  const double cx = static_cast<double>(nx) / std::max(x1 - x0, 1e-300), cy = static_cast<double>(ny) / std::max(y1 - y0, 1e-300);
  std::vector<std::size_t> key(n), start(nx * ny + 1, 0);
  for (std::size_t k = 0; k < n; ++k) {
    const auto ix = std::min(nx - 1, static_cast<std::size_t>(std::max(0.0, (s_.p.x[k] - x0) * cx)));
    const auto iy = std::min(ny - 1, static_cast<std::size_t>(std::max(0.0, (s_.p.y[k] - y0) * cy)));
    // Rows run alternately left and right (a boustrophedon), so that the
    // end of one row is next to the start of the next.
    key[k] = iy * nx + (iy % 2 == 0 ? ix : nx - 1 - ix);
    ++start[key[k] + 1];
  }
  for (std::size_t c = 1; c < start.size(); ++c) start[c] += start[c - 1];
  std::vector<std::uint32_t> order(n);
  for (std::size_t k = 0; k < n; ++k) order[start[key[k]]++] = static_cast<std::uint32_t>(k);

  s_.for_each_slot_array([&](auto& v, SystemState::Kept) { permute_slots(v, order); });
  integrator_->permute(order);
  s_.pairs.permute(order);
  if (act_) activity_permute(order);  // after the pair list: its adjacency is rebuilt from it
  s_.xf_stamp.assign(n, 0);  // stale: recomputed on first use
  for (std::size_t k = 0; k < n; ++k) s_.slot_of[s_.p.id[k]] = static_cast<std::uint32_t>(k);
}

namespace {
constexpr std::uint64_t kStateMagic = 0x31455441'5453'4450ull;  // "PDSTATE1" (little-endian)
}

void System::save_state(std::ostream& out) const {
  if (s_.stale) materialize();  // the same bytes whether or not someone looked
  using namespace binary;
  put(out, kStateMagic);
  put(out, static_cast<std::uint64_t>(s_.p.size()));
  put(out, static_cast<std::uint64_t>(s_.shapes.size()));
  put(out, static_cast<std::uint8_t>(s_.params.integrator));
  put(out, s_.params.box.size.x());
  put(out, s_.params.box.size.y());
  put(out, s_.prepared);
  put(out, s_.time);
  put(out, s_.steps);
  put(out, s_.collisions);
  put(out, s_.params.dt);
  put(out, s_.guard_energy);
  put(out, s_.guard_time);
  put(out, s_.next_reorder_build);
  put(out, s_.stats);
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
  get(in, s_.prepared);
  get(in, s_.time);
  get(in, s_.steps);
  get(in, s_.collisions);
  get(in, s_.params.dt);
  get(in, s_.guard_energy);
  get(in, s_.guard_time);
  get(in, s_.next_reorder_build);
  get(in, s_.stats);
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
    s_.p.mass[k] = s_.shape_mass[s];
    s_.p.inertia[k] = s_.shape_inertia[s];
    s_.p.inv_mass[k] = 1.0 / s_.shape_mass[s];
    s_.p.inv_inertia[k] = 1.0 / s_.shape_inertia[s];
    s_.radius[k] = s_.shapes[s].bounding_radius();
    s_.size[k] = std::sqrt(s_.shapes[s].area());
    s_.slot_of[id] = static_cast<std::uint32_t>(k);
  }
  s_.xf.resize(n);
  s_.xf_stamp.assign(n, 0);
  s_.xf_epoch = 1;
  reset_move_bounds();  // certificates are not saved
}

void System::set_velocity(std::size_t i, const Vec2& v, double omega) {
  require(i < s_.p.size(), "System::set_velocity", "particle index out of range");
  require(v.allFinite() && std::isfinite(omega), "System::set_velocity", "velocities must be finite");
  if (s_.stale) materialize();  // a sleeper's free flight so far used the old velocity
  s_.p.vx[i] = v.x();
  s_.p.vy[i] = v.y();
  s_.p.omega[i] = omega;
  s_.prepared = false;  // the next step restarts the integrator's history
}

StepAdvice System::step_advice() const {
  double m_min = INFINITY, m_max = 0.0, longest = 0.0;
  for (std::size_t k = 0; k < s_.shapes.size(); ++k) {
    m_min = std::min(m_min, s_.shape_mass[k]);
    m_max = std::max(m_max, s_.shape_mass[k]);
    const Shape& s = s_.shapes[k];
    if (s.kind() == ShapeKind::polygon) {
      const auto& poly = s.polygon();
      for (int e = 0; e < poly.size(); ++e)
        longest = std::max(longest, (poly.vertex((e + 1) % poly.size()) - poly.vertex(e)).norm());
    } else {
      longest = std::max(longest, 2.0 * s.disc().radius());
    }
  }
  if (s_.shapes.empty()) return advise_step(1.0, 1.0, 0.0, "no shapes");
  LawContext c;
  c.lightest_mass = m_min;
  c.heaviest_mass = m_max;
  c.longest_edge = longest;
  c.peak_speed = s_.params.peak_speed;
  return s_.params.contact.advice(c);
}

// The activity list's skin: wide, since it bounds how long a sleeper may go
// unchecked; clipped so that one image stays nearest in a periodic box.
double System::activity_list_skin() const {
  if (s_.params.activity_skin > 0.0) return s_.params.activity_skin;
  const double rmax = largest_bounding_radius();
  double skin = 2.0 * rmax;
  if (s_.params.box.is_periodic())
    skin = std::min(skin, 0.5 * std::min(s_.params.box.size.x(), s_.params.box.size.y()) - 2.0 * rmax - 1e-9 * rmax);
  return std::max(skin, s_.params.skin);
}

double System::largest_bounding_radius() const {
  double rmax = 0.0;
  for (const Shape& s : s_.shapes) rmax = std::max(rmax, s.bounding_radius());
  return rmax;
}

// Statistics of a force pass that found nothing (the stored elastic energy
// is undefined, NaN, for laws without a potential).
ContactStats System::no_contacts() const {
  ContactStats st;
  if (!s_.params.contact.has_potential()) st.elastic_energy = std::nan("");
  return st;
}

void System::prepare() {
  if (s_.stale) materialize();
  executor_.warm_up();
  const double rmax = largest_bounding_radius();
  if (act_ && s_.pairs.builds() == 0) s_.pairs = PairList(activity_list_skin());
  s_.params.box.require_minimum_image(2.0 * rmax + s_.pairs.skin());
  const StepAdvice a = step_advice();
  if (!s_.params.allow_unstable_dt && s_.params.dt > a.limit_dt) {
    std::ostringstream m;
    m << "dt = " << s_.params.dt << " s exceeds the stability limit " << a.limit_dt << " s for the stiffest contact ("
      << a.stiffest << ", k = " << a.stiffness << " N/m, m_eff = " << a.effective_mass
      << " kg, collision time " << a.collision_time << " s); use dt <= " << a.limit_dt << " s (advised "
      << a.recommended_dt << " s; a program may set SystemParams::allow_unstable_dt to run it anyway)";
    throw InvalidArgument(m.str());
  }
  integrator_->reset(s_.p);
  if (reorder_due()) reorder();
  s_.xf.resize(s_.p.size());
  s_.xf_stamp.assign(s_.p.size(), 0);
  // Forces at the starting positions: Verlet's first kick and Gear's second
  // derivative need them. Springs are restored afterwards so that this extra
  // pass does not advance them.
  reset_move_bounds();
  if (s_.pairs.needs_rebuild(s_.params.box, s_.p.x, s_.p.y)) build_pairs();
  std::vector<double> springs;
  for (const CandidatePair& c : s_.pairs.pairs()) springs.push_back(c.spring);
  const auto wall_springs = s_.wall_spring;
  ++s_.xf_epoch;  // transforms are computed on first use in a force pass
  executor_.run_serial([&](Team& team) { compute_forces(team); });
  for (std::size_t k = 0; k < springs.size(); ++k) s_.pairs.pairs()[k].spring = springs[k];
  // A restored spring on a pair certified apart would outlive the pair's
  // next pass (a passed-over pair keeps its spring): no certificates yet.
  drop_certificates();
  s_.wall_spring = wall_springs;
  integrator_->initialize(s_.p, s_.params.dt, s_.params.rotation);
  // The energy guard's first reference is the start, so that a blow-up
  // before the first periodic check is caught too.
  s_.guard_energy = translational_energy() + rotational_energy() + s_.stats.elastic_bound;
  s_.guard_time = s_.time;
  if (act_) activity_prepare();
  s_.prepared = true;
}

// One listed pair: its contact, force on j, torques and energy terms into
// `out`, its spring advanced; returns whether it touches.
template <class Normal, class Tangential>
bool System::pair_force(CandidatePair& c, ContactResult& out, const typename Normal::Params& np,
                        const typename Tangential::Params& tp, std::size_t cache_begin, std::size_t cache_end) {
  const bool rotation = s_.params.rotation;
  const std::uint32_t i = c.i, j = c.j;
  // Certified apart at an earlier pass, and neither body can have closed
  // the gap since: not touching, as the narrow phase would find (its
  // spring is already 0). Exact, so results do not change.
  const double moved = s_.moved[i] + s_.moved[j];
  if (moved < c.apart) return false;
  Vec2 d(s_.p.x[j] - s_.p.x[i], s_.p.y[j] - s_.p.y[i]);
  if (s_.params.box.is_periodic()) d = s_.params.box.minimum_image(d);  // j's image nearest to i
  const double reach = s_.radius[i] + s_.radius[j];
  const bool was_touching = c.in_contact;
  c.in_contact = false;
  // A pair found apart by `gap` [m] (a lower bound on the distance) stays
  // apart while its bodies' move bounds grow by less than the gap in all;
  // the margin (1e-9 of the reach) covers the narrow phase's round-off.
  auto certify = [&](double gap) { c.apart = gap - 1e-9 * reach - moved; };
  const double d2 = d.squaredNorm();
  if (d2 >= reach * reach) {
    c.spring = 0.0;
    certify(std::sqrt(d2) - reach);
    return false;
  }
  // The lazy cache of transforms holds the bodies in [cache_begin,
  // cache_end): a thread of a team caches only the particles it owns (no
  // two threads write the same entry) and computes the others' rotations
  // itself (the same values).
  auto cached = [&](std::uint32_t k) { return k >= cache_begin && k < cache_end; };
  const Transform xi = cached(i) ? s_.transform(i) : Transform(Vec2(s_.p.x[i], s_.p.y[i]), Rot::from_angle(s_.p.angle[i]));
  const Transform xj(xi.position + d, cached(j) ? s_.transform(j).rotation : Rot::from_angle(s_.p.angle[j]));
  const ContactGeometry g =
      collide(s_.shapes[s_.p.shape[i]], xi, s_.shapes[s_.p.shape[j]], xj, s_.params.tolerances, Normal::needs_area);
  if (!g.touching) {
    c.spring = 0.0;
    certify(g.gap);
    return false;
  }
  c.in_contact = true;
  const double mi = s_.p.mass[i], mj = s_.p.mass[j];
  const double m_eff = mi * mj / (mi + mj);
  // Velocity of each body's material point at the contact: v + omega x arm.
  Vec2 vrel(s_.p.vx[j] - s_.p.vx[i], s_.p.vy[j] - s_.p.vy[i]);
  if (rotation) vrel += s_.p.omega[j] * perp_ccw(g.arm_j) - s_.p.omega[i] * perp_ccw(g.arm_i);
  out = contact_force<Normal, Tangential>(np, tp, g, m_eff, vrel, c.spring, s_.params.dt, rotation,
                                          std::min(s_.size[i], s_.size[j]));
  out.started = !was_touching;
  return true;
}

// A touching pair's contribution to the statistics.
template <class Normal>
void System::tally(ContactStats& st, const CandidatePair& c, const ContactResult& r) {
  ++st.contacts;
  if (r.depth_ratio > st.max_depth_ratio) {
    st.max_depth_ratio = r.depth_ratio;
    st.deepest_i = c.i;
    st.deepest_j = c.j;
  }
  st.sliding += r.sliding;
  st.started += r.started;
  st.elastic_bound += r.elastic_bound;
  if constexpr (Normal::has_potential) st.elastic_energy += r.elastic_energy;
}

// A touching pair's force and torques, added to those of its two particles
// that lie in the slots [begin, end).
void System::apply(const CandidatePair& c, const ContactResult& r, std::size_t begin, std::size_t end) {
  const std::uint32_t i = c.i, j = c.j;
  if (j >= begin && j < end) {
    s_.p.fx[j] += r.force.x();
    s_.p.fy[j] += r.force.y();
    if (s_.params.rotation) s_.p.torque[j] += r.torque_j;
  }
  if (i >= begin && i < end) {
    s_.p.fx[i] -= r.force.x();
    s_.p.fy[i] -= r.force.y();
    if (s_.params.rotation) s_.p.torque[i] += r.torque_i;
  }
}

// Adds a touching pair's result to the particles and the statistics.
template <class Normal>
void System::accumulate(ContactStats& st, const CandidatePair& c, const ContactResult& r) {
  tally<Normal>(st, c, r);
  apply(c, r, 0, s_.p.size());
}

// The pair forces in two stages. A (shared out over the pairs): each listed
// pair computes its contact, advancing its own spring; a touching pair's
// result (force on j, torques, energy terms) goes to its thread's list. B:
// every thread goes through all the lists, thread after thread (the
// threads' runs of the pair list are consecutive and ascending, so this is
// the order of the pair list), and adds each result to those of the pair's
// particles whose slots it owns (TeamSlot::own_*: the blocks it predicted
// and will correct); the first thread also adds up the statistics. Each
// particle's sum therefore runs in the order of the pair list whatever the
// thread count and the shares (bit-identical results), no thread waits for
// another after stage A, and a particle's forces stay with the thread that
// integrates it.
// Walled boxes: one thread adds everything and the walls' contacts (B and
// the wall pass serial, with a barrier after).
template <class Normal, class Tangential>
void System::force_pass(Team& tm, const typename Normal::Params& np, const typename Tangential::Params& tp) {
  auto& list = s_.pairs.pairs();
  const std::size_t npairs = list.size();
  const std::size_t team = tm.size();
  const std::size_t me = tm.rank();
  std::vector<Touch>& mine = team_[me].touches;
  mine.clear();
  ContactResult r;
  const std::size_t begin = team == 1 ? 0 : team_[me].own_begin, end = team == 1 ? s_.p.size() : team_[me].own_end;
  tm.mark();
  const auto [k0, k1] = tm.slice(executor_.pair_share(), npairs);  // consecutive, ascending runs in thread order
  for (std::size_t k = k0; k < k1; ++k)
    if (pair_force<Normal, Tangential>(list[k], r, np, tp, begin, end)) mine.push_back({k, r});
  tm.charge_pairs();
  tm.barrier();
  tm.mark();
  if (s_.params.box.kind == BoundaryKind::walls) {
    tm.once([&] {
      ContactStats st = no_contacts();
      st.candidates = npairs;
      for (std::size_t t = 0; t < team; ++t)
        for (const Touch& x : team_[t].touches) accumulate<Normal>(st, list[x.k], x.r);
      wall_pass<Normal, Tangential>(np, tp, st, nullptr, s_.p.size());
      s_.collisions += st.started;
      s_.stats = st;
    });
    team_[me].deepest = s_.stats.max_depth_ratio;  // read after once()'s barrier
    return;
  }
  ContactStats st = no_contacts();
  double deepest = 0.0;  // every thread's own copy of the pass's deepest overlap (no barrier needed to read it)
  for (std::size_t t = 0; t < team; ++t)
    for (const Touch& x : team_[t].touches) {
      const CandidatePair& c = list[x.k];
      if (me == 0) tally<Normal>(st, c, x.r);
      deepest = std::max(deepest, x.r.depth_ratio);
      apply(c, x.r, begin, end);
    }
  team_[me].deepest = deepest;
  if (me == 0) {
    st.candidates = npairs;
    s_.collisions += st.started;
    s_.stats = st;
  }
}

// Rigid walls: the box's four sides as immobile half-planes. A wall is body
// j of infinite mass (m_eff = m_i, zero velocity); its spring per particle
// and side lives in s_.wall_spring.
template <class Normal, class Tangential>
void System::wall_pass(const typename Normal::Params& np, const typename Tangential::Params& tp, ContactStats& st,
                       const std::uint32_t* which, std::size_t count) {
  const Box& b = s_.params.box;
  const Vec2 normals[4] = {Vec2(-1, 0), Vec2(1, 0), Vec2(0, -1), Vec2(0, 1)};
  const double offsets[4] = {-b.lower.x(), b.lower.x() + b.size.x(), -b.lower.y(), b.lower.y() + b.size.y()};
  const bool rotation = s_.params.rotation;
  s_.wall_spring.resize(s_.p.size());
  for (std::size_t k = 0; k < count; ++k) {
    const std::uint32_t i = which ? which[k] : static_cast<std::uint32_t>(k);
    const double r = s_.radius[i];
    const double reach[4] = {b.lower.x() + r - s_.p.x[i], s_.p.x[i] + r - offsets[1], b.lower.y() + r - s_.p.y[i],
                             s_.p.y[i] + r - offsets[3]};
    for (int w = 0; w < 4; ++w) {
      if (reach[w] <= 0.0) {
        s_.wall_spring[i][static_cast<std::size_t>(w)] = 0.0;
        continue;
      }
      const ContactGeometry g = overlap_wall(s_.shapes[s_.p.shape[i]], s_.transform(i), normals[w], offsets[w], Normal::needs_area);
      if (!g.touching) {
        s_.wall_spring[i][static_cast<std::size_t>(w)] = 0.0;
        continue;
      }
      if (act_) act_touch(i);
      Vec2 vrel(-s_.p.vx[i], -s_.p.vy[i]);  // the wall's contact point is at rest
      if (rotation) vrel -= s_.p.omega[i] * perp_ccw(g.arm_i);
      const ContactResult r = contact_force<Normal, Tangential>(np, tp, g, s_.p.mass[i], vrel,
                                                                s_.wall_spring[i][static_cast<std::size_t>(w)],
                                                                s_.params.dt, rotation, s_.size[i]);
      CandidatePair wall;  // the statistics' view: particle i against the wall
      wall.i = i;
      wall.j = ContactStats::kWall;
      tally<Normal>(st, wall, r);
      s_.p.fx[i] -= r.force.x();
      s_.p.fy[i] -= r.force.y();
      if (rotation) s_.p.torque[i] += r.torque_i;
    }
  }
}

// A new pair list: the build positions are the move bounds' origin (no
// pair has a certificate yet).
void System::build_pairs() {
  s_.pairs.build(s_.params.box, s_.p.x, s_.p.y, s_.radius);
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


// Runs f(i) for this thread's share of the particles: the integrator's
// blocks as predict() and correct() share them out (no barrier), recorded
// as the slots whose forces this thread sums.
template <class F>
void System::for_own_particles(Team& team, F&& f) {
  const auto [begin, end] = own_particles(team);
  for (std::size_t i = begin; i < end; ++i) f(i);
}

// This thread's run of slots (its run of the integrator's blocks), recorded.
std::pair<std::size_t, std::size_t> System::own_particles(Team& team) {
  const std::size_t n = s_.p.size(), block = integrator_->block(), blocks = (n + block - 1) / block;
  const auto [b0, b1] = team.slice(executor_.particle_share(), blocks);  // the integrator's runs
  const std::size_t begin = std::min(n, b0 * block), end = std::max(begin, std::min(n, b1 * block));
  TeamSlot& t = team_[team.rank()];
  t.own_begin = begin;
  t.own_end = end;
  return {begin, end};
}

// Called by every thread of step()'s parallel region, or serially.
void System::compute_forces(Team& team, bool cleared) {
  const bool rotation = s_.params.rotation;
  if (!cleared) {
    for_own_particles(team, [&](std::size_t i) {
      s_.p.fx[i] = 0.0;
      s_.p.fy[i] = 0.0;
      if (rotation) s_.p.torque[i] = 0.0;
    });
  }
  // The one dispatch on the scene's laws: a template per combination.
  visit_laws(s_.params.contact, [&](auto n, const auto& np, auto t, const auto& tp) {
    force_pass<decltype(n), decltype(t)>(team, np, tp);
  });
}

// Activity-aware stepping's force pass: the pairs of two awake particles,
// visited from the lower slot in the order of the list (its run of pairs
// (i, j > i), so each particle's sum runs in the order of the brute-force
// pass). A team shares out the awake list in contiguous runs, the same runs
// as the integrator's and stage 2's loops, so that each thread works on the
// particles it has just predicted; with the slots in cell order (reorder())
// a run is a band of the box and most neighbours are its own. One thread
// then adds the touching pairs' results, thread by thread: the serial order.
template <class Normal, class Tangential>
void System::activity_force_pass(Team& tm, const typename Normal::Params& np, const typename Tangential::Params& tp) {
  Activity& a = *act_;
  auto& list = s_.pairs.pairs();
  const std::size_t me = tm.rank();
  std::vector<Touch>& mine = team_[me].touches;
  mine.clear();
  std::size_t candidates = 0;
  ContactResult r;
  // This thread's run of the awake list, the same slice as in every loop of the step.
  const auto [k0, k1] = tm.slice(a.active.size());
  for (std::size_t k = k0; k < k1; ++k) {
    const std::uint32_t i = a.active[k];
    for (std::uint32_t e = a.own_start[i]; e < a.own_start[i + 1]; ++e) {  // the pairs (i, j > i)
      CandidatePair& c = list[e];
      if (a.awake[c.j] != Activity::kAwake) continue;  // asleep, or one woken in this step
      ++candidates;
      if (pair_force<Normal, Tangential>(c, r, np, tp)) mine.push_back({e, r});
    }
  }
  team_[me].candidates = candidates;
  const std::size_t team = tm.size();
  tm.barrier();
  // Every touching pair's result, thread after thread (schedule(static):
  // thread t's run follows thread t - 1's), added to its particles in the
  // slots [begin, end); with `statistics` also to the pass's statistics.
  auto add_touches = [&](std::size_t begin, std::size_t end, bool statistics) {
    ContactStats st = no_contacts();
    for (std::size_t t = 0; t < team; ++t) {
      if (statistics) st.candidates += team_[t].candidates;
      for (const Touch& x : team_[t].touches) {
        const CandidatePair& c = list[x.k];
        if (statistics) tally<Normal>(st, c, x.r);
        apply(c, x.r, begin, end);
        if (c.i >= begin && c.i < end) a.touching[c.i] = 1;
        if (c.j >= begin && c.j < end) a.touching[c.j] = 1;
      }
    }
    return st;
  };
  auto publish = [&](const ContactStats& st) {
    s_.collisions += st.started;
    s_.stats = st;
  };
  if (s_.params.box.kind == BoundaryKind::walls) {
    tm.once([&] {
      ContactStats st = add_touches(0, s_.p.size(), true);
      wall_pass<Normal, Tangential>(np, tp, st, a.active.data(), a.active.size());
      publish(st);
    });
    return;
  }
  const std::size_t begin = k0 == k1 ? 0 : a.active[k0];
  const std::size_t end = k0 == k1 ? 0 : std::size_t{a.active[k1 - 1]} + 1;
  const ContactStats st = add_touches(begin, end, me == 0);
  if (me == 0) publish(st);
}

void System::act_touch(std::uint32_t i) {
  if (i < act_->touching.size()) act_->touching[i] = 1;  // not sized yet in prepare()'s first force pass
}

// Called by every thread of activity_stages(), after stage 2 has cleared
// the awake particles' forces and contacts.
void System::activity_forces(Team& team) {
  visit_laws(s_.params.contact, [&](auto n, const auto& np, auto t, const auto& tp) {
    activity_force_pass<decltype(n), decltype(t)>(team, np, tp);
  });
}

void System::check_finite() const {
  // NaN and infinities propagate through a sum: one vectorisable pass, and
  // the particle-by-particle search only when it fails.
  double sum = 0.0;
  if (act_) {  // sleepers keep the finite values they fell asleep with
    // Each thread summed its own run of the awake list after its
    // correction (activity_stages(), stage 6a): the serial sum would pull
    // every awake particle's state to this thread at every step, and the
    // next predict would have to fetch it back.
    bool finite = true;
    for (const TeamSlot& t : team_) finite = finite && t.finite;
    if (finite) return;
    for (const std::uint32_t i : act_->active)
      sum += finiteness_term(s_.p, i);
  } else {
    for (std::size_t i = 0; i < s_.p.size(); ++i)
      sum += finiteness_term(s_.p, i);
  }
  if (std::isfinite(sum)) return;
  const std::size_t i = first_non_finite(0, s_.p.size());
  if (i < s_.p.size()) throw_non_finite(i);
}

// The first slot in [begin, end) whose position or velocity is not finite
// (end if none).
std::size_t System::first_non_finite(std::size_t begin, std::size_t end) const {
  for (std::size_t i = begin; i < end; ++i)
    if (!(std::isfinite(s_.p.x[i]) && std::isfinite(s_.p.y[i]) && std::isfinite(s_.p.vx[i]) &&
          std::isfinite(s_.p.vy[i]) && std::isfinite(s_.p.angle[i]) && std::isfinite(s_.p.omega[i])))
      return i;
  return end;
}

void System::throw_non_finite(std::size_t i) const {
  std::ostringstream m;
  m << "particle id " << s_.p.id[i] << " has a non-finite position or velocity at t = " << s_.time << " s (step " << s_.steps
    << "); its contacts:";
  for (const CandidatePair& c : s_.pairs.pairs())
    if (c.in_contact && (c.i == i || c.j == i)) m << ' ' << s_.p.id[c.i == i ? c.j : c.i];
  const StepAdvice a = step_advice();
  m << ". Likely cause: dt = " << s_.params.dt << " s is too large for the stiffest contact (limit " << a.limit_dt
    << " s)" << damping_advice() << " or an overlap grew deep enough to turn the force law unstable";
  throw SimulationError(m.str());
}

// Strong damping: Gear PC5 is stable for a damped mode only while its rate
// times dt stays below about 0.16 (the scheme's linear analysis; 0.14-0.16
// for omega0 dt = 0.3-0.05). A particle pressed by several neighbours in a
// cluster has modes several times faster than one contact's gamma_N: in the
// paper's gas at gamma_N = 3000 1/s, dt = 2.4e-5 s (gamma_N dt = 0.07) blew
// up once clusters formed in 6 runs of 6, 1.2e-5 s (0.036) in 3 of 4, and
// 6e-6 s (0.018) ran. Hence the hint for gamma_N dt > 0.018 (empty
// otherwise; the paper's strong damping runs at 0.024, which is one of the
// possible causes then, not the likely one).
std::string System::damping_advice() const {
  const double gamma = s_.params.contact.damping_rate();
  if (!(gamma * s_.params.dt > 0.018)) return "";
  char m[320];
  std::snprintf(m, sizeof m,
                ", or too large for damping this strong (gamma_N dt = %.3g; in a cluster the fastest modes are several "
                "times gamma_N and Gear PC5 needs their rate x dt below about 0.16: try dt <= 0.018 / gamma_N = %.3g s)",
                gamma * s_.params.dt, 0.018 / gamma);
  return m;
}

void System::check_energy() {
  const double e = translational_energy() + rotational_energy();
  const double bound = e + s_.stats.elastic_bound;
  // Without external forces, kinetic energy can only come from elastic
  // energy already stored, which elastic force x depth bounds from above.
  const double tolerance = s_.params.contact.has_potential() ? s_.params.energy_tolerance : s_.params.energy_tolerance_area;
  if (s_.guard_energy >= 0.0 && e > (1.0 + tolerance) * s_.guard_energy + 1e-300) {
    std::ostringstream m;
    m << "kinetic energy grew to " << e << " J at t = " << s_.time << " s, more than " << 100.0 * tolerance
      << "% above the bound " << s_.guard_energy << " J (energy plus stored elastic energy) at t = " << s_.guard_time
      << " s. Likely cause: dt = " << s_.params.dt << " s too large ";
    const double advised = step_advice().recommended_dt;
    if (s_.params.dt > advised * (1.0 + 1e-12)) m << "(advised " << advised << " s)";
    else m << "for this state, though it is the step advised for one contact (" << advised << " s): set a smaller dt";
    m << damping_advice() << ", or overlaps so deep that the contact geometry jumps";
    throw SimulationError(m.str());
  }
  s_.guard_energy = bound;
  s_.guard_time = s_.time;
}

void System::step() {
  if (!s_.prepared) prepare();
  else if (reorder_due()) reorder();
  if (act_) {
    activity_step();
  } else {
    // Stages 1-5 on a team (threads > 1: the team splits the particles and
    // the pairs) or on this thread; the guards, which may throw, run after.
    integrator_->prepare_step(s_.p, s_.params.dt, false);
    if (team_pays()) executor_.run_team([&](Team& team) { step_stages(team); });
    else executor_.run_serial([&](Team& team) { step_stages(team); });
  }
  s_.time += s_.params.dt;
  ++s_.steps;
  after_step();
}

// 6. guards
void System::after_step() {
  check_finite();
  if (s_.params.max_overlap_fraction > 0.0 && s_.stats.max_depth_ratio > s_.params.max_overlap_fraction) {
    std::ostringstream m;
    if (s_.stats.deepest_j == ContactStats::kWall)
      m << "the overlap of particle (id) " << s_.p.id[s_.stats.deepest_i] << " and a wall reached "
        << 100.0 * s_.stats.max_depth_ratio << "% of the particle's size";
    else
      m << "the overlap of particles (ids) " << s_.p.id[s_.stats.deepest_i] << " and " << s_.p.id[s_.stats.deepest_j]
        << " reached " << 100.0 * s_.stats.max_depth_ratio << "% of the smaller one's size";
    m << " at t = " << s_.time << " s (limit " << 100.0 * s_.params.max_overlap_fraction
      << "%). Likely cause: an impact too fast for k_n (or k_n too soft for the speeds); raise k_n or "
         "max_overlap_fraction";
    throw SimulationError(m.str());
  }
  if (s_.params.guard_interval > 0 && s_.steps % static_cast<std::uint64_t>(s_.params.guard_interval) == 0) check_energy();
}

// Two barriers with a team (plus the region's end): after the particle
// loop (every thread needs every predicted position and the same decision
// to rebuild the list) and after the pair loop (every thread needs every
// touching pair). Predict, the particle loop, the force sums and correct
// share out the same blocks of particles and need none between them.
void System::step_stages(Team& team) {
  const double moved = predict_stages(team);
  force_stages(team, team.max(moved));
}

// 1-2: predict, and the particle loop; returns the calling thread's
// largest squared move since the list was built [m^2].
double System::predict_stages(Team& team) {
  const double dt = s_.params.dt;
  const bool rotation = s_.params.rotation;
  const std::size_t n = s_.p.size();
  team.mark();
  // Each thread predicts its own run of blocks and goes on with the
  // particles it has just predicted (no barrier).
  const auto [begin, end] = own_particles(team);
  // 1. predict
  integrator_->predict(s_.p, Selection::run(begin, end), dt, rotation);
  // 2. wrap, clear the forces, and find the largest move since the list was built
  const Box& box = s_.params.box;
  const bool periodic = box.is_periodic(), tracked = s_.pairs.tracks(n);
  double moved = 0.0;  // [m^2]
  {
    // Raw pointers and the box's bounds in locals: the stores below could
    // otherwise alias them, and they would be reloaded for every particle.
    double *x = s_.p.x.data(), *y = s_.p.y.data(), *fx = s_.p.fx.data(), *fy = s_.p.fy.data(), *tq = s_.p.torque.data();
    double* bound = s_.moved.data();
    const double *angle = s_.p.angle.data(), *angle0 = s_.angle0.data(), *radius = s_.radius.data();
    const double *x0 = s_.pairs.build_x().data(), *y0 = s_.pairs.build_y().data();
    const double lx = box.lower.x(), ux = lx + box.size.x(), ly = box.lower.y(), uy = ly + box.size.y();
    const double sx = box.size.x(), sy = box.size.y();
    if (periodic)
      for (std::size_t i = begin; i < end; ++i)
        if (!(x[i] >= lx && x[i] < ux && y[i] >= ly && y[i] < uy)) box.wrap_outside(x[i], y[i], s_.p.image_x[i], s_.p.image_y[i]);
    for (std::size_t i = begin; i < end; ++i) {
      fx[i] = 0.0;
      fy[i] = 0.0;
    }
    if (rotation)
      for (std::size_t i = begin; i < end; ++i) tq[i] = 0.0;
    if (tracked) {
      // PairList::moved() without branches (vectorisable): between builds
      // a particle moves less than skin/2, so its nearest image differs
      // from its own by one side at most.
      const double hx = periodic ? 0.5 * sx : INFINITY, hy = periodic ? 0.5 * sy : INFINITY;
      for (std::size_t i = begin; i < end; ++i) {
        double dx = x[i] - x0[i], dy = y[i] - y0[i];
        dx -= std::abs(dx) > hx ? std::copysign(sx, dx) : 0.0;
        dy -= std::abs(dy) > hy ? std::copysign(sy, dy) : 0.0;
        moved = std::max(moved, dx * dx + dy * dy);
        bound[i] = s_.move_bound(dx, dy, radius[i], angle[i] - angle0[i]);
      }
    }
  }
  // Transforms are computed on first use in this step's force pass (by the
  // threads owning the particles; stale from here, before the barrier).
  if (team.rank() == 0) ++s_.xf_epoch;
  team.charge_particles();
  return moved;
}

// 3-5, after the barrier that follows the particle loop; worst: the
// team's largest squared move [m^2].
void System::force_stages(Team& team, double worst) {
  // 3. neighbours: every thread has the same largest move, so all or none enter
  if (!s_.pairs.tracks(s_.p.size()) || s_.pairs.moved_beyond_skin(worst)) team.once([&] { build_pairs(); });
  // 4. forces
  compute_forces(team, true);
  // 5. correct
  const TeamSlot& own = team_[team.rank()];
  integrator_->correct(s_.p, Selection::run(own.own_begin, own.own_end), s_.params.dt, s_.params.rotation);
}

bool System::team_pays() const {
  return s_.params.threads > 1 && s_.p.size() >= s_.params.team_min_particles;
}

void System::set_dt(double dt) {
  require(std::isfinite(dt) && dt > 0.0, "System::set_dt", "dt = " + format_number(dt) + " s must be finite and > 0");
  if (dt > s_.params.dt && !s_.params.allow_unstable_dt && dt > step_advice().limit_dt)
    throw InvalidArgument("System::set_dt: dt = " + format_number(dt) + " s exceeds the stability limit " +
                          format_number(step_advice().limit_dt) + " s");
  s_.params.dt = dt;
}

// Brute force with a team: many steps in one parallel region, so that the
// team is not started and stopped at every step, and two barriers a step:
// one thread's correct of a step runs on into its predict and particle
// loop of the next (its own blocks), so the end of a step needs no
// barrier of its own. Every thread takes the same decision to go on or to
// leave the region from the same data: after a step's pair loop, the
// counts (n steps, the energy check or a reorder due) and the deepest
// overlap of the pass (which every thread reads from all the touches);
// at the next step's first barrier, whether the state the step left is
// finite (each thread sums its own particles' state after correct, a NaN
// or an infinity survives the sum, and notes its first non-finite slot
// before it predicts on). The serial after_step() then runs for the last
// step taken: the guards that tripped, the energy check, a reorder.
// A non-finite state is reported from the slot noted (the state itself
// has been predicted on), as check_finite() would have found it.
// Returns the steps taken; the last of them has not been through
// after_step().
std::uint64_t System::team_steps(std::uint64_t n) {
  integrator_->prepare_step(s_.p, s_.params.dt, false);
  const double dt = s_.params.dt, limit = s_.params.max_overlap_fraction;
  const auto interval = static_cast<std::uint64_t>(s_.params.guard_interval);
  const std::uint64_t first = s_.steps;
  std::uint64_t taken = 0;
  std::size_t bad = SIZE_MAX;  // the first non-finite slot found at a step's first barrier
  // The shares follow the threads' speeds, measured over `balance` steps at
  // a time (the measurements restart with each region).
  const auto balance = static_cast<std::uint64_t>(s_.params.team_balance_every);
  executor_.set_timing(balance > 0);
  for (TeamSlot& t : team_) t.first_bad = SIZE_MAX;  // after_step() has checked the state the region starts from
  executor_.run_team([&](Team& tm) {
    const std::size_t me = tm.rank();
    const std::size_t team = tm.size();
    TeamSlot& t = team_[me];
    for (std::uint64_t k = 1;; ++k) {
      const double worst = tm.max(predict_stages(tm));  // a barrier: every thread's state after step k - 1 is seen
      std::size_t bad_slot = SIZE_MAX;  // of the state step k - 1 left
      for (std::size_t u = 0; u < team && bad_slot == SIZE_MAX; ++u) bad_slot = team_[u].first_bad;  // runs ascend
      if (bad_slot != SIZE_MAX) {
        if (me == 0) {
          taken = k - 1;
          bad = bad_slot;
        }
        break;
      }
      force_stages(tm, worst);
      double sum = 0.0;
      for (std::size_t i = t.own_begin; i < t.own_end; ++i)
        sum += finiteness_term(s_.p, i);
      if (!std::isfinite(sum)) {  // a finite state whose sum overflows goes on, as in check_finite()
        const std::size_t i = first_non_finite(t.own_begin, t.own_end);
        t.first_bad = i < t.own_end ? i : SIZE_MAX;
      }
      if (me == 0) {
        s_.time += dt;
        ++s_.steps;
      }
      tm.charge_particles();  // since the pair loop's barrier: sums and correct
      const bool leave = k == n || (limit > 0.0 && t.deepest > limit) || (interval > 0 && (first + k) % interval == 0) ||
                         reorder_due();
      if (leave) {
        if (me == 0) taken = k;
        break;
      }
      if (executor_.timing() && k % balance == 0) {
        tm.barrier();  // every thread is done with this step's shares
        tm.once([&] { executor_.rebalance(); });
      }
    }
  });
  executor_.set_timing(false);
  if (bad != SIZE_MAX) throw_non_finite(bad);
  return taken;
}

// Brute force on one thread, at most n steps: the serial step() without
// its team, stopping before a reorder (run()'s loop does it).
std::uint64_t System::one_thread_steps(std::uint64_t n) {
  std::uint64_t taken = 0;
  while (taken < n) {
    integrator_->prepare_step(s_.p, s_.params.dt, false);
    executor_.run_serial([&](Team& team) { step_stages(team); });
    s_.time += s_.params.dt;
    ++s_.steps;
    ++taken;
    after_step();
    if (reorder_due()) break;
  }
  return taken;
}

void System::run(std::uint64_t n) {
  if (!act_ && team_pays()) {
    // Windows of team_window steps, each to the team or to one thread
    // (TeamChoice: whichever was faster lately); the same bits either way.
    for (std::uint64_t k = 0; k < n;) {
      if (!s_.prepared) prepare();
      else if (reorder_due()) reorder();
      const std::uint64_t window = std::min<std::uint64_t>(n - k, static_cast<std::uint64_t>(s_.params.team_window));
      const bool team = executor_.choose_team();
      const double start = seconds_now();
      std::uint64_t taken = 0;
      if (team) {
        taken = team_steps(window);
        after_step();
        executor_.use().team += taken;
      } else {
        taken = one_thread_steps(window);
        executor_.use().one_thread += taken;
      }
      // A window cut short (run(1), a guard, a reorder) times mostly what
      // every window pays once: not a measure of either mode.
      if (2 * taken >= std::min<std::uint64_t>(static_cast<std::uint64_t>(s_.params.team_window), 64))
        executor_.record(team, static_cast<double>(taken), seconds_now() - start);
      k += taken;
    }
    return;
  }
  for (std::uint64_t k = 0; k < n;) {
    if (act_ && s_.prepared && act_->active.empty()) {
      // Nobody awake: nothing happens until the next wake-up or list
      // expiry, so the clock ticks on alone (exactly as the steps would).
      const double next = std::min(act_->heap.empty() ? INFINITY : act_->heap.front().time, act_->list_expiry);
      const double dt = s_.params.dt;
      std::uint64_t skipped = 0;
      if (s_.time + dt < next) s_.stats = no_contacts();
      while (k < n && s_.time + dt < next) {
        s_.time += dt;
        ++s_.steps;
        ++k;
        ++skipped;
        if (s_.params.guard_interval > 0 && s_.steps % static_cast<std::uint64_t>(s_.params.guard_interval) == 0)
          check_energy();
      }
      if (skipped > 0) {
        act_->stats.skipped_steps += skipped;
        s_.stale = true;
        continue;
      }
    }
    step();
    ++k;
  }
}

double System::translational_energy() const {
  double e = 0.0;
  for (std::size_t i = 0; i < s_.p.size(); ++i) e += 0.5 * s_.p.mass[i] * (s_.p.vx[i] * s_.p.vx[i] + s_.p.vy[i] * s_.p.vy[i]);
  return e;
}

double System::rotational_energy() const {
  double e = 0.0;
  for (std::size_t i = 0; i < s_.p.size(); ++i) e += 0.5 * s_.p.inertia[i] * s_.p.omega[i] * s_.p.omega[i];
  return e;
}

Vec2 System::momentum() const {
  Vec2 m = Vec2::Zero();
  for (std::size_t i = 0; i < s_.p.size(); ++i) m += s_.p.mass[i] * Vec2(s_.p.vx[i], s_.p.vy[i]);
  return m;
}

double System::angular_momentum() const {
  if (s_.stale) materialize();
  double l = 0.0;
  for (std::size_t i = 0; i < s_.p.size(); ++i)
    l += s_.p.mass[i] * (s_.p.x[i] * s_.p.vy[i] - s_.p.y[i] * s_.p.vx[i]) + s_.p.inertia[i] * s_.p.omega[i];
  return l;
}

}  // namespace polydem
