// System: building it (shapes, particles), the public queries, the
// time-step advice and the conserved quantities. The step itself is in
// step.cpp, its stages in contact_pass.cpp, guards.cpp and activity.cpp,
// the state's reordering and checkpoints in system_state.cpp.
#include "polydem/simulation/system.hpp"

#include "polydem/core/error.hpp"
#include "polydem/simulation/activity_state.hpp"

#include <algorithm>
#include <cmath>

namespace polydem {

System::System(const SystemParams& params)
    : executor_(std::clamp(params.threads.count, 1, 1024), std::max(params.threads.probe_every, 0)),
      integrator_(make_integrator(params.integrator)) {
  s_.params = params;
  require(std::isfinite(params.guards.max_overlap_fraction) && params.guards.max_overlap_fraction >= 0.0, "SystemParams",
          "guards.max_overlap_fraction must be finite and >= 0");
  require(params.threads.count >= 1 && params.threads.count <= 1024, "SystemParams",
          "threads.count = " + std::to_string(params.threads.count) + " must be 1 to 1024");
  require(std::isfinite(params.dt) && params.dt > 0.0, "SystemParams",
          "dt = " + format_number(params.dt) + " s must be finite and > 0");
  require(params.guards.interval >= 0, "SystemParams", "guards.interval must be >= 0 steps");
  require(params.neighbours.reorder_every >= 0, "SystemParams", "neighbours.reorder_every must be >= 0 list builds (0: never)");
  require(std::isfinite(params.guards.energy_tolerance) && params.guards.energy_tolerance >= 0.0, "SystemParams",
          "guards.energy_tolerance must be finite and >= 0");
  require(std::isfinite(params.guards.energy_tolerance_area) && params.guards.energy_tolerance_area >= 0.0, "SystemParams",
          "guards.energy_tolerance_area must be finite and >= 0");
  require(std::isfinite(params.peak_speed) && params.peak_speed > 0.0, "SystemParams",
          "peak_speed = " + format_number(params.peak_speed) + " m/s must be finite and > 0");
  params.contact.validate();
  require(params.threads.balance_every >= 0, "SystemParams",
          "threads.balance_every = " + std::to_string(params.threads.balance_every) + " must be >= 0 steps (0: equal shares)");
  require(params.threads.probe_every >= 0, "SystemParams",
          "threads.probe_every = " + std::to_string(params.threads.probe_every) +
              " must be >= 0 windows (0: always the team when it is used; 1: the team and one thread alternate)");
  require(params.threads.window >= 1, "SystemParams",
          "threads.window = " + std::to_string(params.threads.window) + " must be >= 1 steps");
  team_.resize(static_cast<std::size_t>(params.threads.count));
  require(std::isfinite(params.neighbours.skin) && params.neighbours.skin >= 0.0, "SystemParams", "neighbours.skin must be finite and >= 0 m");
  if (params.stepping == Stepping::activity) {
    require(std::isfinite(params.activity.skin) && params.activity.skin >= 0.0, "SystemParams",
            "activity.skin = " + format_number(params.activity.skin) + " m must be finite and >= 0 (0: automatic)");
    require(params.activity.wake_margin_steps >= 2 && params.activity.wake_margin_steps <= 1000, "SystemParams",
            "activity.wake_margin_steps = " + std::to_string(params.activity.wake_margin_steps) + " must be 2 to 1000");
    require(params.activity.min_sleep_steps >= 1 && params.activity.min_sleep_steps <= 1000000, "SystemParams",
            "activity.min_sleep_steps = " + std::to_string(params.activity.min_sleep_steps) + " must be 1 to 1e6");
    act_ = std::make_unique<Activity>();
  } else {
    s_.pairs = PairList(params.neighbours.skin);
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
  require(!halo_, "System::add_particle", "a System spread over processes takes no new particles");
  s_.slot_of.push_back(static_cast<std::uint32_t>(s_.p.size() - 1));
  s_.key.push_back(s_.p.id.back());
  s_.ghost.push_back(0);
  s_.total = s_.p.size();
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
  // The messages are built only on failure: the halo asks for every ghost
  // at every step.
  if (id >= s_.slot_of.size())
    require(false, "System::index_of",
            "id " + std::to_string(id) + " is not a particle (" + std::to_string(s_.slot_of.size()) + " particles)");
  if (s_.slot_of[id] == SystemState::kNotHere)
    require(false, "System::index_of", "id " + std::to_string(id) + " is held by another process");
  return s_.slot_of[id];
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

void System::check_pose(const Pose& pose) const {
  const char* where = "System::set_pose";
  require(pose.position.allFinite() && std::isfinite(pose.angle), where, "the pose must be finite");
  const Box& box = s_.params.box;
  const double x = pose.position.x(), y = pose.position.y();
  if (box.is_periodic()) {
    require(std::abs(x - box.lower.x()) < 1e6 * box.size.x() && std::abs(y - box.lower.y()) < 1e6 * box.size.y(), where,
            "the position is more than 1e6 box lengths from the box");
  } else if (box.kind == BoundaryKind::walls) {
    require(x >= box.lower.x() && x <= box.lower.x() + box.size.x() && y >= box.lower.y() &&
                y <= box.lower.y() + box.size.y(),
            where, "position (" + format_number(x) + ", " + format_number(y) + ") m is outside the walls");
  }
}

void System::set_pose(std::size_t i, const Pose& pose) {
  require(i < s_.p.size(), "System::set_pose", "particle index out of range");
  check_pose(pose);
  const Box& box = s_.params.box;
  double x = pose.position.x(), y = pose.position.y();
  std::int32_t ix = 0, iy = 0;
  if (box.is_periodic()) box.wrap(x, y, ix, iy);
  if (s_.stale) materialize();  // sleepers' free flight up to now
  s_.p.x[i] = x;
  s_.p.y[i] = y;
  s_.p.angle[i] = pose.angle;
  s_.p.image_x[i] = ix;
  s_.p.image_y[i] = iy;
  s_.prepared = false;  // the next step restarts the history and rebuilds the neighbours as needed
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
  return for_scheme(s_.params.contact.advice(c), s_.params.integrator);
}

// The activity list's skin: wide, since it bounds how long a sleeper may go
// unchecked; clipped so that one image stays nearest in a periodic box.
double System::activity_list_skin() const {
  if (s_.params.activity.skin > 0.0) return s_.params.activity.skin;
  const double rmax = largest_bounding_radius();
  double skin = 2.0 * rmax;
  if (s_.params.box.is_periodic())
    skin = std::min(skin, 0.5 * std::min(s_.params.box.size.x(), s_.params.box.size.y()) - 2.0 * rmax - 1e-9 * rmax);
  return std::max(skin, s_.params.neighbours.skin);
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

void System::set_dt(double dt) {
  require(std::isfinite(dt) && dt > 0.0, "System::set_dt", "dt = " + format_number(dt) + " s must be finite and > 0");
  if (dt > s_.params.dt && !s_.params.allow_unstable_dt && dt > step_advice().limit_dt)
    throw InvalidArgument("System::set_dt: dt = " + format_number(dt) + " s exceeds the stability limit " +
                          format_number(step_advice().limit_dt) + " s");
  s_.params.dt = dt;
}

// The conserved quantities sum the particles this process owns (a ghost is
// another's) and, spread over processes, add up the processes' sums. The
// sums are exact (ExactSum) and rounded once, so that they do not depend on
// the particles' order or on the processes: one process and any number give
// the same bits.
double System::owned_sum(double local) const { return halo_ ? halo_->sum(local) : local; }

double System::owned_sum(const ExactSum& local) const { return (halo_ ? halo_->sum(local) : local).value(); }

double System::translational_energy() const {
  ExactSum e;
  for (std::size_t i = 0; i < s_.p.size(); ++i)
    if (!s_.ghost[i]) e.add(0.5 * s_.p.mass[i] * (s_.p.vx[i] * s_.p.vx[i] + s_.p.vy[i] * s_.p.vy[i]));
  return owned_sum(e);
}

double System::rotational_energy() const {
  ExactSum e;
  for (std::size_t i = 0; i < s_.p.size(); ++i)
    if (!s_.ghost[i]) e.add(0.5 * s_.p.inertia[i] * s_.p.omega[i] * s_.p.omega[i]);
  return owned_sum(e);
}

Vec2 System::momentum() const {
  ExactSum mx, my;
  for (std::size_t i = 0; i < s_.p.size(); ++i)
    if (!s_.ghost[i]) {
      mx.add(s_.p.mass[i] * s_.p.vx[i]);
      my.add(s_.p.mass[i] * s_.p.vy[i]);
    }
  return Vec2(owned_sum(mx), owned_sum(my));
}

double System::angular_momentum() const {
  if (s_.stale) materialize();
  ExactSum l;
  for (std::size_t i = 0; i < s_.p.size(); ++i)
    if (!s_.ghost[i]) l.add(s_.p.mass[i] * (s_.p.x[i] * s_.p.vy[i] - s_.p.y[i] * s_.p.vx[i]) + s_.p.inertia[i] * s_.p.omega[i]);
  return owned_sum(l);
}

}  // namespace polydem
