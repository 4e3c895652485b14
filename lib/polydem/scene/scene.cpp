#include "polydem/scene/scene.hpp"

#include "polydem/core/error.hpp"
#include "polydem/geometry/shapes.hpp"
#include "polydem/geometry/voronoi.hpp"
#include "polydem/simulation/initial_state.hpp"
#include "polydem/simulation/presets.hpp"

#include <algorithm>
#include <cmath>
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
  return s;
}

namespace {

void check(bool ok, const std::string& field, const std::string& allowed, double value) {
  if (!ok) throw InvalidArgument("scene: " + field + " = " + format_number(value) + " is out of range; allowed: " + allowed);
}

}  // namespace

void validate(const Scene& s) {
  require(!s.species.empty(), "scene", "particles: at least one species is needed");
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
        check(std::isfinite(sp.radius) && sp.radius > 0.0 && sp.radius <= 1e3, at + "radius", "> 0 and <= 1000 m", sp.radius);
        break;
      case SpeciesShape::polygon:
        ConvexPolygon{sp.vertices};  // throws with the polygon's own diagnosis
        break;
    }
  }
  check(s.n >= 2 && s.n <= 100000000, "gas.n", "2 to 1e8", static_cast<double>(s.n));
  check(std::isfinite(s.area_fraction) && s.area_fraction > 0.0 && s.area_fraction <= 0.5, "gas.area_fraction",
        "> 0 and <= 0.5 (random placement jams beyond)", s.area_fraction);
  check(std::isfinite(s.box_aspect) && s.box_aspect >= 0.01 && s.box_aspect <= 100.0, "gas.box_aspect", "0.01 to 100",
        s.box_aspect);
  check(std::isfinite(s.velocity_sigma) && s.velocity_sigma > 0.0 && s.velocity_sigma <= 1e3, "gas.velocity_sigma",
        "> 0 and <= 1000 m/s", s.velocity_sigma);
  if (s.spin_sigma)
    check(std::isfinite(*s.spin_sigma) && *s.spin_sigma >= 0.0 && *s.spin_sigma <= 1e4, "gas.spin_sigma",
          ">= 0 and <= 1e4 rad/s, or \"equipartition\"", *s.spin_sigma);
  check(std::isfinite(s.gamma_n) && s.gamma_n >= 0.0 && s.gamma_n <= 1e9, "contact.gamma_n", "0 to 1e9 1/s", s.gamma_n);
  if (!s.paper_preset) {
    check(std::isfinite(s.k_n) && s.k_n > 0.0, "contact.k_n", "finite and > 0", s.k_n);
    check(std::isfinite(s.hertz_rho) && s.hertz_rho > 0.0, "contact.rho", "finite and > 0 N/m^1.5", s.hertz_rho);
    check(std::isfinite(s.hertz_dissipation) && s.hertz_dissipation >= 0.0, "contact.dissipation", "finite and >= 0 s",
          s.hertz_dissipation);
    check(std::isfinite(s.k_t) && s.k_t >= 0.0, "contact.k_t", "finite and >= 0 N/m", s.k_t);
    check(std::isfinite(s.gamma_t) && s.gamma_t >= 0.0, "contact.gamma_t", "finite and >= 0 1/s", s.gamma_t);
    check(std::isfinite(s.mu) && s.mu >= 0.0 && s.mu <= 100.0, "contact.mu", "0 to 100", s.mu);
    check(std::isfinite(s.areal_density) && s.areal_density > 0.0, "contact.areal_density",
          "finite and > 0 kg/m^2 (required without a preset)", s.areal_density);
    if (s.law != NormalLawKind::area)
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
  check(std::isfinite(s.checkpoint_every) && s.checkpoint_every >= 0.0, "run.checkpoint_every",
        ">= 0 s of wall time (0: none)", s.checkpoint_every);
  check(s.field_cells >= 1 && s.field_cells <= 4096, "observe.field_cells", "1 to 4096", s.field_cells);
  check(std::isfinite(s.r_max) && s.r_max > 0.0 && s.r_max <= 1e6, "observe.r_max", "> 0 and <= 1e6 m", s.r_max);
  check(s.r_bins >= 1 && s.r_bins <= 100000, "observe.r_bins", "1 to 1e5", s.r_bins);
  for (std::size_t k = 0; k < s.snapshot_times.size(); ++k) {
    const double t = s.snapshot_times[k];
    check(std::isfinite(t) && t >= 0.0 && t <= s.end_time, "observe.times[" + std::to_string(k) + "]",
          "0 to run.end_time = " + format_number(s.end_time) + " s", t);
    if (k > 0) check(t > s.snapshot_times[k - 1], "observe.times[" + std::to_string(k) + "]", "increasing times", t);
  }
}

System build_system(const Scene& s) {
  validate(s);
  SystemParams sp;
  double density = s.areal_density;
  if (s.paper_preset) {
    sp.contact = paper::contact_model(s.gamma_n);
    std::get<AreaLaw::Params>(sp.contact.normal).clamp_repulsive = s.clamp_repulsive;
    if (!s.friction) sp.contact.friction.reset();
    if (density == 0.0) density = paper::areal_density();
  } else {
    switch (s.law) {
      case NormalLawKind::area: {
        AreaLaw::Params a;
        a.k_n = s.k_n;
        a.gamma_n = s.gamma_n;
        a.clamp_repulsive = s.clamp_repulsive;
        sp.contact.normal = a;
        break;
      }
      case NormalLawKind::linear: {
        LinearDepthLaw::Params a;
        a.k_n = s.k_n;
        a.gamma_n = s.gamma_n;
        a.clamp_repulsive = s.clamp_repulsive;
        sp.contact.normal = a;
        break;
      }
      case NormalLawKind::hertz: {
        HertzLaw::Params h;
        h.rho = s.hertz_rho;
        h.dissipation = s.hertz_dissipation;
        h.clamp_repulsive = s.clamp_repulsive;
        sp.contact.normal = h;
        break;
      }
    }
    if (s.friction) sp.contact.friction = CundallStrack::Params{s.k_t, s.gamma_t, s.mu};
  }
  sp.integrator = s.integrator;
  sp.rotation = s.rotation;
  sp.skin = s.skin;
  sp.team_min_particles = s.team_min_particles;
  sp.threads = s.threads;
  sp.stepping = s.stepping;
  sp.peak_speed = 4.0 * s.velocity_sigma * std::sqrt(2.0);  // a rare fast pair at the start
  sp.dt = s.dt.value_or(1e-9);  // replaced by the advice below when "auto"

  // Shapes of each species (Voronoi species: several cells of one pattern).
  std::vector<Shape> shapes;
  std::vector<std::vector<std::uint32_t>> of_species(s.species.size());
  for (std::size_t k = 0; k < s.species.size(); ++k) {
    const Species& spc = s.species[k];
    auto add = [&](const Shape& sh) {
      of_species[k].push_back(static_cast<std::uint32_t>(shapes.size()));
      shapes.push_back(sh);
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
  // Particle counts by share; the last species takes the remainder.
  double total_share = 0.0;
  for (const Species& spc : s.species) total_share += spc.fraction;
  std::vector<std::uint32_t> list;
  double solid = 0.0;
  for (std::size_t k = 0; k < s.species.size(); ++k) {
    const std::size_t count = k + 1 == s.species.size() ? s.n - list.size()
                                                        : static_cast<std::size_t>(std::llround(s.species[k].fraction / total_share * static_cast<double>(s.n)));
    for (std::size_t m = 0; m < count && list.size() < s.n; ++m) {
      const std::uint32_t shape = of_species[k][m % of_species[k].size()];
      list.push_back(shape);
      solid += shapes[shape].area();
    }
  }
  // Mix the species (deterministic Fisher-Yates on the standard mt19937_64).
  std::mt19937_64 rng(s.seed ^ 0x9e3779b97f4a7c15ull);
  for (std::size_t k = list.size(); k > 1; --k) std::swap(list[k - 1], list[rng() % k]);

  const double box_area = solid / s.area_fraction;
  const double lx = std::sqrt(box_area * s.box_aspect), ly = box_area / lx;
  sp.box = s.periodic ? Box::periodic(lx, ly) : Box::walls(lx, ly);
  System system(sp);
  for (const Shape& sh : shapes) system.add_shape(sh, density);
  if (!s.dt) system.set_dt(system.step_advice().recommended_dt);
  GasParams gp;
  gp.seed = s.seed;
  gp.velocity_sigma = s.velocity_sigma;
  if (s.spin_sigma) {
    gp.angular_velocity_sigma = *s.spin_sigma;
  } else {
    double area = 0.0, moment = 0.0;
    for (std::uint32_t k : list) {
      area += shapes[k].area();
      moment += shapes[k].second_moment();
    }
    gp.angular_velocity_sigma = s.velocity_sigma * std::sqrt(area / moment);
  }
  add_random_gas(system, list, gp);
  return system;
}

}  // namespace polydem
