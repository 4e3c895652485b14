#include "polydem/scene/scene.hpp"

#include "polydem/core/error.hpp"
#include "polydem/core/text.hpp"
#include "polydem/geometry/shapes.hpp"
#include "polydem/geometry/voronoi.hpp"
#include "polydem/observe/contacts.hpp"
#include "polydem/scene/state_file.hpp"
#include "polydem/simulation/initial_state.hpp"
#include "polydem/simulation/presets.hpp"

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <optional>
#include <random>

namespace polydem {

const char* to_string(SpeciesShape s) {
  switch (s) {
    case SpeciesShape::rectangle: return "rectangle";
    case SpeciesShape::voronoi: return "voronoi";
    case SpeciesShape::disc: return "disc";
    case SpeciesShape::polygon: return "polygon";
  }
  return "?";
}

bool Scene::observes(Observable o) const { return std::find(observe.begin(), observe.end(), o) != observe.end(); }

Scene default_scene() {
  Scene s;
  s.name = "default: 300 rectangles 1 x 5, phi 0.07, gamma_N 1e3 1/s";
  s.observe = {Observable::energy,    Observable::speeds, Observable::clusters, Observable::structure,
               Observable::nematic,   Observable::fields, Observable::snapshots};
  s.snapshot_times = {0.0, 5.0, 45.0};
  // A trajectory for the viewers and for open_run: 100 log-spaced frames
  // after t = 0, with the exact values (about 3 MB).
  s.trajectory_frames = 100;
  s.trajectory_double = true;
  return s;
}

namespace {

// Caps that keep a run's cost and output within reason (the messages give
// the estimate and the key to change).
constexpr double kMaxFieldCells = 1e6;     // cells per snapshot
constexpr double kMaxSteps = 1e10;         // steps of one run
constexpr double kMaxParticleSteps = 1e15; // about half a year of one core
constexpr double kBytesPerParticle = 1000.0;  // the System's state, checkpoints included (measured 350-550)
constexpr double kMaxDepthFraction = 0.25;    // the fastest pair's overlap / the thinner particle's width

// An estimate, to three digits (format_number gives every digit of a value a
// user typed).
std::string approx(double v) { return format_significant(v, 3); }


void check(bool ok, const std::string& field, const std::string& allowed, double value) {
  if (!ok) throw InvalidArgument("scene: " + field + " = " + format_number(value) + " is out of range; allowed: " + allowed);
}

}  // namespace

std::string snapshot_tag(double t) {
  char b[40];
  std::snprintf(b, sizeof b, "t%08.3f", t);
  return b;
}

std::string polygon_problem(const InvalidArgument& e) {
  const std::string what = e.what(), prefix = "ConvexPolygon: ";
  return what.rfind(prefix, 0) == 0 ? what.substr(prefix.size()) : what;
}

std::string name_problem(const std::string& name) {
  if (name.empty()) return "must not be empty";
  if (name.size() > 256) return "is " + std::to_string(name.size()) + " bytes long; allowed: at most 256";
  const std::string why = text_problem(name, false);
  if (!why.empty()) return why + "; a name must be one line of UTF-8 text (no line breaks, tabs or other control characters)";
  return "";
}

ContactModel contact_model(const Scene& s) {
  if (!s.paper_preset) return s.contact;
  ContactModel m = paper::contact_model(s.gamma_n);
  if (s.clamp_repulsive) std::get<AreaLaw::Params>(m.normal).clamp_repulsive = *s.clamp_repulsive;
  if (!s.friction) m.tangential = Frictionless::Params{};
  return m;
}

void validate(const Scene& s) {
  if (const std::string why = name_problem(s.name); !why.empty())
    throw InvalidArgument("scene: name " + why);
  require(!s.species.empty(), "scene", "particles: at least one species is needed");
  require(s.species.size() <= 64, "scene", "particles: " + std::to_string(s.species.size()) + " species; allowed: at most 64");
  for (std::size_t k = 0; k < s.species.size(); ++k) {
    const Species& sp = s.species[k];
    const std::string at = "particles[" + std::to_string(k) + "].";
    check(std::isfinite(sp.fraction) && sp.fraction > 0.0, at + "fraction", "finite and > 0", sp.fraction);
    switch (sp.shape) {
      case SpeciesShape::rectangle:
        check(std::isfinite(sp.aspect) && sp.aspect >= 1.0 && sp.aspect <= 100.0, at + "aspect", "1 to 100", sp.aspect);
        break;
      case SpeciesShape::voronoi:
        check(std::isfinite(sp.aspect) && sp.aspect >= 1.0 && sp.aspect <= 100.0, at + "aspect", "1 to 100", sp.aspect);
        check(std::isfinite(sp.irregularity) && sp.irregularity >= 0.0 && sp.irregularity < 1.0, at + "irregularity",
              "0 <= a < 1 (paper: 1/4 to 1/2)", sp.irregularity);
        check(sp.variants >= 1 && sp.variants <= 1024, at + "variants", "1 to 1024", sp.variants);
        break;
      case SpeciesShape::disc:
        check(std::isfinite(sp.radius) && sp.radius >= 1e-3 && sp.radius <= 1e3, at + "radius", "1e-3 to 1000 m",
              sp.radius);
        break;
      case SpeciesShape::polygon: {
        std::optional<ConvexPolygon> made;
        try {
          made.emplace(sp.vertices);
        } catch (const InvalidArgument& e) {
          throw InvalidArgument("scene: " + at + "vertices: " + polygon_problem(e));
        }
        const ConvexPolygon& poly = *made;
        check(poly.bounding_radius() >= 1e-3 && poly.bounding_radius() <= 1e3, at + "vertices",
              "a polygon whose bounding radius is 1e-3 to 1000 m (this one's)", poly.bounding_radius());
        break;
      }
    }
  }
  if (!s.start.empty()) {
    // Written into scene.toml as a TOML string, which must be UTF-8.
    if (const std::string why = text_problem(s.start, false); !why.empty())
      throw InvalidArgument("scene: gas.start: the path " + why + "; allowed: a path of UTF-8 text without control characters");
    if (s.start.size() > 4096)
      throw InvalidArgument("scene: gas.start: the path is " + std::to_string(s.start.size()) + " bytes; allowed: at most 4096");
  }
  check(s.n >= 2 && s.n <= 100000000, "gas.n", "2 to 1e8", static_cast<double>(s.n));
  check(std::isfinite(s.area_fraction) && s.area_fraction >= 1e-6 && s.area_fraction <= 0.5, "gas.area_fraction",
        "1e-6 to 0.5 (random placement jams beyond)", s.area_fraction);
  check(std::isfinite(s.box_aspect) && s.box_aspect >= 0.01 && s.box_aspect <= 100.0, "gas.box_aspect", "0.01 to 100",
        s.box_aspect);
  // Below 1 micrometre per second nothing moves within any run, and the
  // energies (of order sigma^2) would reach the denormal range.
  check(std::isfinite(s.velocity_sigma) && s.velocity_sigma >= 1e-6 && s.velocity_sigma <= 1e3, "gas.velocity_sigma",
        "1e-6 to 1000 m/s", s.velocity_sigma);
  if (s.energy_per_particle)
    check(std::isfinite(*s.energy_per_particle) && *s.energy_per_particle > 0.0 && *s.energy_per_particle <= 1e12,
          "gas.energy_per_particle", "> 0 and <= 1e12 J (or velocity_sigma instead)", *s.energy_per_particle);
  if (s.spin_sigma)
    check(std::isfinite(*s.spin_sigma) && (*s.spin_sigma == 0.0 || (*s.spin_sigma >= 1e-6 && *s.spin_sigma <= 1e4)),
          "gas.spin_sigma", "0, or 1e-6 to 1e4 rad/s, or \"equipartition\"", *s.spin_sigma);
  // The laws check their own parameters (the same ranges and words as for a
  // program that builds a ContactModel itself).
  contact_model(s).validate("scene: contact.");
  if (!s.paper_preset) {
    check(std::isfinite(s.areal_density) && s.areal_density >= 1e-6 && s.areal_density <= 1e9, "contact.areal_density",
          "1e-6 to 1e9 kg/m^2 (required without a preset)", s.areal_density);
    // The depth laws are for discs: a polygon's depth has no potential and
    // ignores the overlap's shape.
    const bool depth_law = std::holds_alternative<LinearDepthLaw::Params>(s.contact.normal) ||
                           std::holds_alternative<HertzLaw::Params>(s.contact.normal);
    if (depth_law)
      for (const Species& sp : s.species)
        require(sp.shape == SpeciesShape::disc, "scene",
                "contact.law = linear or hertz works between discs only; particles include a " +
                    std::string(to_string(sp.shape)) + " (use law = \"area\")");
  }
  if (s.dt) check(std::isfinite(*s.dt) && *s.dt > 0.0 && *s.dt <= 1.0, "integration.dt", "> 0 and <= 1 s, or \"auto\"", *s.dt);
  check(std::isfinite(s.skin) && s.skin >= 0.0 && s.skin <= 100.0, "integration.skin", "0 to 100 m", s.skin);
  check(s.threads >= 1 && s.threads <= 1024, "integration.threads", "1 to 1024", s.threads);
  check(std::isfinite(s.end_time) && s.end_time > 0.0 && s.end_time <= 1e9, "run.end_time", "> 0 and <= 1e9 s", s.end_time);
  check(std::isfinite(s.end_energy_ratio) && s.end_energy_ratio >= 0.0 && s.end_energy_ratio < 1.0,
        "run.end_energy_ratio", "0 (never) to < 1", s.end_energy_ratio);
  check(std::isfinite(s.warmup_collisions) && s.warmup_collisions >= 0.0 && s.warmup_collisions <= 1000.0,
        "run.warmup_collisions", "0 to 1000 per particle", s.warmup_collisions);
  check(s.samples >= 2 && s.samples <= 1000000, "run.samples", "2 to 1e6", s.samples);
  check(std::isfinite(s.checkpoint_every) && (s.checkpoint_every == 0.0 || (s.checkpoint_every >= 0.01 && s.checkpoint_every <= 1e6)),
        "run.checkpoint_every", "0 (none), or 0.01 to 1e6 s of wall time", s.checkpoint_every);
  check(s.field_cells >= 1 && s.field_cells <= 4096, "observe.field_cells", "1 to 4096", s.field_cells);
  {
    // The fields' CSV holds one row per cell (about 80 bytes) at each snapshot.
    const double cells = static_cast<double>(s.field_cells) * std::max(1.0, std::round(s.field_cells / s.box_aspect));
    if (cells > kMaxFieldCells && (s.observes(Observable::fields) || s.observes(Observable::snapshots)))
      throw InvalidArgument("scene: observe.field_cells = " + std::to_string(s.field_cells) + " gives " +
                            format_number(cells) + " cells per snapshot (about " + approx(cells * 80e-6) +
                            " MB of fields_*.csv each) in a box of aspect " + format_number(s.box_aspect) +
                            "; allowed: at most " + format_number(kMaxFieldCells) + " cells: lower observe.field_cells");
  }
  check(std::isfinite(s.r_max) && s.r_max > 0.0 && s.r_max <= 1e6, "observe.r_max", "> 0 and <= 1e6 m", s.r_max);
  check(s.r_bins >= 1 && s.r_bins <= 100000, "observe.r_bins", "1 to 1e5", s.r_bins);
  check(s.trajectory_frames >= 0 && s.trajectory_frames <= 100000, "trajectory.frames", "0 (none) to 1e5",
        s.trajectory_frames);
  if (s.snapshot_times.empty()) {
    const std::pair<Observable, const char*> at_snapshots[] = {
        {Observable::speeds, "speeds"}, {Observable::structure, "structure"}, {Observable::fields, "fields"},
        {Observable::snapshots, "snapshots"}};
    for (const auto& [o, name] : at_snapshots)
      if (s.observes(o))
        throw InvalidArgument(std::string("scene: observe.quantities has \"") + name +
                              "\", written at the snapshot times, but observe.times is empty; give the times [s] "
                              "(for example [0.0, 5.0]) or leave \"" + name + "\" out");
  }
  for (std::size_t k = 0; k < s.snapshot_times.size(); ++k) {
    const double t = s.snapshot_times[k];
    check(std::isfinite(t) && t >= 0.0 && t <= s.end_time, "observe.times[" + std::to_string(k) + "]",
          "0 to run.end_time = " + format_number(s.end_time) + " s", t);
    if (k > 0) check(t > s.snapshot_times[k - 1], "observe.times[" + std::to_string(k) + "]", "increasing times", t);
    // Snapshot files are named by the time to the millisecond.
    if (k > 0 && snapshot_tag(t) == snapshot_tag(s.snapshot_times[k - 1]))
      throw InvalidArgument("scene: observe.times[" + std::to_string(k) + "] = " + format_number(t) + " is within 1 ms of observe.times[" +
                            std::to_string(k - 1) + "] = " + format_number(s.snapshot_times[k - 1]) +
                            " s; snapshot files are named by the time in ms, so times must differ by at least 1 ms");
  }
}

namespace {

// Everything of a scene's System but its particles.
struct Plan {
  SystemParams params;
  double sigma = 0.0;  // the velocities' standard deviation per component [m/s]
  double density = 0.0;
  std::vector<Shape> shapes;
  std::vector<std::vector<std::uint32_t>> of_species;  // shape indices of each species
  std::vector<std::size_t> counts;                     // particles of each species
  double solid = 0.0;                                  // their total area [m^2]
  std::size_t n = 0;                                   // particles
  std::optional<GasState> start;                       // Scene::start's contents
};

// The start file's particles checked against the scene's species; their
// counts, area and speeds into the plan (instead of the random gas's).
void plan_start(const Scene& s, Plan& p) {
  try {
    p.start = read_state_file(s.start);
  } catch (const InvalidArgument& e) {
    throw InvalidArgument(std::string("scene: gas.start: ") + e.what());
  }
  const GasState& g = *p.start;
  p.counts.assign(s.species.size(), 0);
  double v2 = 0.0;
  for (std::size_t id = 0; id < g.particles.size(); ++id) {
    const ParticleState& q = g.particles[id];
    if (q.species >= s.species.size() || q.variant >= p.of_species[q.species].size())
      throw InvalidArgument("scene: gas.start: " + s.start + ": particle " + std::to_string(id) + " is of species " +
                            std::to_string(q.species) + " variant " + std::to_string(q.variant) + ", which this scene does not have (" +
                            std::to_string(s.species.size()) + " species in [[particles]]); the scene must list the species "
                            "of the run that wrote the file, in the same order");
    ++p.counts[q.species];
    p.solid += p.shapes[p.of_species[q.species][q.variant]].area();
    v2 += q.vx * q.vx + q.vy * q.vy;
  }
  p.n = g.particles.size();
  // The velocities' spread per component, for the fastest pair's estimate.
  p.sigma = std::sqrt(v2 / (2.0 * static_cast<double>(p.n)));
  if (s.energy_per_particle) {
    const double e = p.density * p.solid / static_cast<double>(p.n) * p.sigma * p.sigma;  // mean m sigma^2 (two components)
    if (!(e > 0.0))
      throw InvalidArgument("scene: gas.energy_per_particle cannot scale the velocities of gas.start " + s.start +
                            ": its particles are at rest");
    p.sigma *= std::sqrt(*s.energy_per_particle / e);
  }
  if (!(p.sigma <= 1e3))
    throw InvalidArgument("scene: gas.start: " + s.start + ": the velocities' spread " + approx(p.sigma) +
                          " m/s per component; allowed: at most 1000 m/s (as gas.velocity_sigma)");
  p.params.box = g.box;
}

Plan plan(const Scene& s) {
  Plan p;
  SystemParams& sp = p.params;
  p.density = s.areal_density;
  sp.contact = contact_model(s);
  if (s.paper_preset && p.density == 0.0) p.density = paper::areal_density();
  sp.integrator = s.integrator;
  sp.rotation = s.rotation;
  sp.neighbours.skin = s.skin;
  sp.threads.min_particles = s.team_min_particles;
  sp.threads.count = s.threads;
  sp.stepping = s.stepping;
  sp.dt = s.dt.value_or(1e-9);  // replaced by the advice when "auto"

  // Shapes of each species (Voronoi species: several cells of one pattern).
  p.of_species.resize(s.species.size());
  for (std::size_t k = 0; k < s.species.size(); ++k) {
    const Species& spc = s.species[k];
    auto add = [&](const Shape& sh) {
      p.of_species[k].push_back(static_cast<std::uint32_t>(p.shapes.size()));
      p.shapes.push_back(sh);
    };
    switch (spc.shape) {
      case SpeciesShape::rectangle: add(paper_rectangle(spc.aspect)); break;
      case SpeciesShape::disc: add(Disc(spc.radius)); break;
      case SpeciesShape::polygon: add(ConvexPolygon(spc.vertices)); break;
      case SpeciesShape::voronoi: {
        VoronoiParams vp;
        vp.aspect_ratio = spc.aspect;
        vp.irregularity = spc.irregularity;
        vp.columns = vp.rows = std::max(3, static_cast<int>(std::ceil(std::sqrt(spc.variants))));
        vp.seed = spc.shape_seed;
        const auto cells = voronoi_polygons(vp);
        for (int v = 0; v < spc.variants; ++v) add(cells[static_cast<std::size_t>(v)]);
        break;
      }
    }
  }
  if (!s.start.empty()) {
    plan_start(s, p);
    sp.peak_speed = 4.0 * p.sigma * std::sqrt(2.0);
    return p;
  }
  p.n = s.n;
  // Particle counts by share; the last species takes the remainder. Shares
  // whose sum overflows are scaled by the largest first.
  double largest = 0.0, total = 0.0;
  for (const Species& spc : s.species) largest = std::max(largest, spc.fraction);
  for (const Species& spc : s.species) total += spc.fraction;
  const double scale = std::isfinite(total) ? 1.0 : 1.0 / largest;
  if (scale != 1.0) {
    total = 0.0;
    for (const Species& spc : s.species) total += spc.fraction * scale;
  }
  std::size_t assigned = 0;
  for (std::size_t k = 0; k < s.species.size(); ++k) {
    std::size_t count = s.n - assigned;
    if (k + 1 < s.species.size())
      count = std::min(count, static_cast<std::size_t>(std::llround(s.species[k].fraction * scale / total * static_cast<double>(s.n))));
    if (count == 0)
      throw InvalidArgument("scene: particles[" + std::to_string(k) + "].fraction = " + format_number(s.species[k].fraction) +
                            " gives this species no particle of gas.n = " + std::to_string(s.n) +
                            "; allowed: shares that give every species at least one particle (raise its fraction or gas.n)");
    p.counts.push_back(count);
    assigned += count;
    // The solid area, summed particle by particle in the order the list is
    // built (the box's size, to the last bit, depends on the order).
    const auto& own = p.of_species[k];
    for (std::size_t m = 0; m < count; ++m) p.solid += p.shapes[own[m % own.size()]].area();
  }
  // The speeds: from velocity_sigma, or from the energy per particle
  // (E = m sigma^2 for two components, m the mean mass).
  p.sigma = s.velocity_sigma;
  if (s.energy_per_particle) {
    p.sigma = std::sqrt(*s.energy_per_particle / (p.density * p.solid / static_cast<double>(s.n)));
    if (!(p.sigma >= 1e-6 && p.sigma <= 1e3))
      throw InvalidArgument("scene: gas.energy_per_particle = " + format_number(*s.energy_per_particle) + " J gives " +
                            approx(p.sigma) + " m/s per velocity component for these particles; allowed: 1e-6 to 1000 m/s");
  }
  sp.peak_speed = 4.0 * p.sigma * std::sqrt(2.0);  // a rare fast pair at the start
  const double box_area = p.solid / s.area_fraction;
  const double lx = std::sqrt(box_area * s.box_aspect), ly = box_area / lx;
  if (!std::isfinite(lx) || !std::isfinite(ly) || !(lx > 0.0) || !(ly > 0.0) || lx > 1e12 || ly > 1e12)
    throw InvalidArgument("scene: the box would be " + format_number(lx) + " x " + format_number(ly) +
                          " m (gas.n, gas.area_fraction and gas.box_aspect); allowed: sides up to 1e12 m");
  sp.box = s.periodic ? Box::periodic(lx, ly) : Box::walls(lx, ly);
  return p;
}

// The thinnest width of a shape [m] (a polygon's least distance between
// two parallel support lines, attained at an edge; a disc's diameter).
double thinnest(const Shape& sh) {
  if (sh.kind() == ShapeKind::disc) return 2.0 * sh.disc().radius();
  const ConvexPolygon& poly = sh.polygon();
  double w = std::numeric_limits<double>::infinity();
  for (int e = 0; e < poly.size(); ++e) {
    const Vec2 a = poly.vertex(e), d = (poly.vertex((e + 1) % poly.size()) - a).normalized();
    double far = 0.0;
    for (int v = 0; v < poly.size(); ++v) far = std::max(far, std::abs(cross(d, poly.vertex(v) - a)));
    w = std::min(w, far);
  }
  return w;
}

System empty_system(const Scene& s, const Plan& p) {
  System system(p.params);
  for (const Shape& sh : p.shapes) system.add_shape(sh, p.density);
  // What System::prepare() would refuse at the first step, refused here in
  // the scene's words.
  if (p.params.box.is_periodic()) {
    double rmax = 0.0;
    for (const Shape& sh : p.shapes) rmax = std::max(rmax, sh.bounding_radius());
    const double need = 2.0 * (2.0 * rmax + s.skin);
    const Vec2 side = p.params.box.size;
    if (side.x() < need || side.y() < need)
      throw InvalidArgument("scene: the periodic box would be " + approx(side.x()) + " x " + approx(side.y()) +
                            " m (" + (s.start.empty() ? "from gas.n, gas.area_fraction and gas.box_aspect" : "gas.start's") +
                            "); each side must be at least " +
                            approx(need) + " m (twice the reach of the largest particle plus integration.skin) so that "
                            "a particle touches only the nearest image of another: raise gas.n, lower "
                            "gas.area_fraction, or bring gas.box_aspect nearer 1");
  }
  if (s.dt && *s.dt > system.step_advice().limit_dt) {
    const StepAdvice a = system.step_advice();
    throw InvalidArgument("scene: integration.dt = " + format_number(*s.dt) + " s exceeds the stability limit " +
                          approx(a.limit_dt) + " s of the stiffest contact (" + a.stiffest + ", collision time " +
                          approx(a.collision_time) + " s); allowed: dt <= " + approx(a.limit_dt) + " s (advised " +
                          approx(a.recommended_dt) + " s, or \"auto\")");
  }
  if (!s.dt) {
    const StepAdvice a = system.step_advice();
    const double advised = a.recommended_dt;
    if (!(advised > 1e-15) || !std::isfinite(advised)) {
      // Name the keys of the law that sets the step.
      const bool tangential = a.stiffest.find("tangential") != std::string::npos;
      throw InvalidArgument("scene: integration.dt = \"auto\" gives dt = " + approx(advised) +
                            " s from the stiffest contact (" + a.stiffest + ": stiffness " + approx(a.stiffness) +
                            " N/m, damping rate " + approx(a.damping) + " 1/s); allowed: dt >= 1e-15 s: " +
                            (tangential ? "contact.k_t or contact.gamma_t" : "contact.k_n, contact.rho or contact.gamma_n") +
                            " is beyond what an explicit step can integrate");
    }
    system.set_dt(advised);
  }
  // At most one sample per step: more would repeat times (and weigh them
  // in the fits).
  const double steps = std::floor(s.end_time / system.params().dt);
  if (static_cast<double>(s.samples) > steps)
    throw InvalidArgument("scene: run.samples = " + std::to_string(s.samples) + " exceeds the run's " + format_number(steps) +
                          " steps (run.end_time / dt = " + format_number(s.end_time) + " s / " +
                          format_number(system.params().dt) + " s); allowed: at most one sample per step, " +
                          format_number(steps) + " here");
  if (static_cast<double>(s.trajectory_frames) > steps)
    throw InvalidArgument("scene: trajectory.frames = " + std::to_string(s.trajectory_frames) + " exceeds the run's " +
                          format_number(steps) + " steps (run.end_time / dt); allowed: at most one frame per step");
  return system;
}

RunEstimate estimate(const Scene& s, const Plan& p, const System& system) {
  RunEstimate e;
  e.dt = system.params().dt;
  e.steps = s.end_time / e.dt;
  e.particles = p.n;
  e.particle_steps = e.steps * static_cast<double>(p.n);
  e.memory_bytes = kBytesPerParticle * static_cast<double>(p.n);
  const StepAdvice a = system.step_advice();
  double width = std::numeric_limits<double>::infinity();
  for (const Shape& sh : p.shapes) width = std::min(width, thinnest(sh));
  const double w0 = std::sqrt(a.stiffness / a.effective_mass);
  e.peak_speed = p.params.peak_speed;
  e.deepest_fraction = p.params.peak_speed / w0 / width;
  e.snapshot_cells = static_cast<double>(s.field_cells) * std::max(1.0, std::round(s.field_cells / s.box_aspect));
  return e;
}

void check_estimate(const Scene& s, const RunEstimate& e) {
  const std::string dt = "dt = " + approx(e.dt) + " s" + (s.dt ? "" : " (integration.dt = \"auto\")");
  if (!(e.steps <= kMaxSteps))
    throw InvalidArgument("scene: run.end_time = " + format_number(s.end_time) + " s at " + dt + " is " +
                          approx(e.steps) + " steps; allowed: at most " + format_number(kMaxSteps) +
                          ": shorten run.end_time, raise integration.dt, or soften the contacts (contact.k_n, k_t, "
                          "gamma_n set how small the advised dt is)");
  if (!(e.steps >= 10.0))
    throw InvalidArgument("scene: run.end_time = " + format_number(s.end_time) + " s is " + approx(e.steps) +
                          " steps of " + dt + "; allowed: at least 10 steps: lengthen run.end_time");
  if (!(e.particle_steps <= kMaxParticleSteps))
    throw InvalidArgument("scene: gas.n = " + std::to_string(e.particles) + " particles for " + approx(e.steps) +
                          " steps is " + approx(e.particle_steps) + " particle-steps (months of computing); "
                          "allowed: at most " + format_number(kMaxParticleSteps) + ": lower gas.n or run.end_time");
  const double pages = static_cast<double>(::sysconf(_SC_PHYS_PAGES)), page = static_cast<double>(::sysconf(_SC_PAGESIZE));
  const double memory = pages > 0 && page > 0 ? pages * page : 0.0;
  if (memory > 0.0 && e.memory_bytes > 0.8 * memory)
    throw InvalidArgument("scene: gas.n = " + std::to_string(e.particles) + " particles need about " +
                          approx(e.memory_bytes / 1e9) + " GB (about " +
                          format_number(kBytesPerParticle) + " bytes each); this machine has " +
                          approx(memory / 1e9) + " GB: lower gas.n");
  if (!(e.deepest_fraction <= kMaxDepthFraction))
    throw InvalidArgument("scene: the contacts are too soft for the gas's speeds: a pair meeting at " +
                          approx(e.peak_speed) + " m/s (4 sqrt(2) times the velocities' sigma) "
                          "would overlap by about " + approx(e.deepest_fraction * 100) +
                          "% of the thinnest particle's width; allowed: at most " +
                          format_number(kMaxDepthFraction * 100) + "%: stiffen the contacts (contact.k_n or rho) or lower "
                          "gas.velocity_sigma (or gas.energy_per_particle)");
}

}  // namespace

RunEstimate estimate_run(const Scene& s) {
  validate(s);
  const Plan p = plan(s);
  return estimate(s, p, empty_system(s, p));
}

void check_run(const Scene& s) {
  validate(s);
  const Plan p = plan(s);
  const System system = empty_system(s, p);
  check_estimate(s, estimate(s, p, system));
}

namespace {

// The random gas of a scene without a start file (initial_state.hpp).
void place_random_gas(const Scene& s, const Plan& p, System& system) {
  std::vector<std::uint32_t> list;
  list.reserve(s.n);
  for (std::size_t k = 0; k < s.species.size(); ++k)
    for (std::size_t m = 0; m < p.counts[k]; ++m) list.push_back(p.of_species[k][m % p.of_species[k].size()]);
  // Mix the species (deterministic Fisher-Yates on the standard mt19937_64).
  std::mt19937_64 rng(s.seed ^ 0x9e3779b97f4a7c15ull);
  for (std::size_t k = list.size(); k > 1; --k) std::swap(list[k - 1], list[rng() % k]);

  GasParams gp;
  gp.seed = s.seed;
  gp.velocity_sigma = p.sigma;
  if (s.spin_sigma) {
    gp.angular_velocity_sigma = *s.spin_sigma;
  } else {
    double area = 0.0, moment = 0.0;
    for (std::uint32_t k : list) {
      area += p.shapes[k].area();
      moment += p.shapes[k].second_moment();
    }
    gp.angular_velocity_sigma = p.sigma * std::sqrt(area / moment);
  }
  try {
    add_random_gas(system, list, gp);
  } catch (const InvalidArgument& e) {
    // The library names its function; a scene's user needs the keys.
    const std::string what = e.what();
    const std::size_t at = what.find(": ");
    throw InvalidArgument("scene: gas.area_fraction = " + format_number(s.area_fraction) + " with gas.n = " +
                          std::to_string(s.n) + ": the random placement failed (" +
                          (at == std::string::npos ? what : what.substr(at + 2)) + ")");
  }
}

}  // namespace

namespace {
// A start whose particles overlap deeper than a run may (the overlap
// guard's limit, as a share of the smaller particle's area) is refused
// before a step, naming the pairs and their lines in the file.
void check_start_overlaps(const Scene& s, const GasState& g, const System& system) {
  const double limit = system.params().guards.max_overlap_fraction;
  if (!(limit > 0.0)) return;
  const Particles& q = system.particles();
  std::size_t deep = 0;
  std::string first;
  for (const Contact& c : find_contacts(system, 1e-300)) {
    const double smaller = std::min(system.shape(q.shape[c.i]).area(), system.shape(q.shape[c.j]).area());
    const double share = c.area / smaller;
    if (!(share > limit)) continue;
    if (deep++ > 0) continue;
    const std::uint32_t a = std::min(q.id[c.i], q.id[c.j]), b = std::max(q.id[c.i], q.id[c.j]);
    auto line = [&](std::uint32_t id) { return id < g.lines.size() ? " (line " + std::to_string(g.lines[id]) + ")" : std::string(); };
    first = "particles " + std::to_string(a) + line(a) + " and " + std::to_string(b) + line(b) + " overlap by " +
            approx(100.0 * share) + "% of the smaller one's area";
  }
  if (deep > 0)
    throw InvalidArgument("scene: gas.start: " + s.start + ": " + first + (deep > 1 ? " (and " + std::to_string(deep - 1) + " more pairs)" : "") +
                          "; allowed: overlaps of at most " + approx(100.0 * limit) +
                          "% (the overlap guard's limit): the start must place the particles apart");
}
}  // namespace

System build_system(const Scene& s) {
  validate(s);
  const Plan p = plan(s);
  System system = empty_system(s, p);
  check_estimate(s, estimate(s, p, system));
  if (p.start) {
    // The start file's particles, in id order.
    for (const ParticleState& q : p.start->particles)
      system.add_particle(p.of_species[q.species][q.variant], Pose(q.x, q.y, q.angle), Vec2(q.vx, q.vy), q.spin);
    check_start_overlaps(s, *p.start, system);
  } else {
    place_random_gas(s, p, system);
  }
  if (s.energy_per_particle) {
    // The draw's (or the file's) energy, scaled to the asked one exactly (to round-off).
    const double scale = std::sqrt(*s.energy_per_particle * static_cast<double>(p.n) / system.translational_energy());
    const Particles& q = system.particles();
    for (std::size_t k = 0; k < q.size(); ++k)
      system.set_velocity(k, scale * Vec2(q.vx[k], q.vy[k]), scale * q.omega[k]);
  }
  return system;
}

System build_system_part(const Scene& s) {
  validate(s);
  const Plan p = plan(s);
  System system = empty_system(s, p);
  system.make_part(p.n);
  return system;
}

}  // namespace polydem
