// The determinism scenes: a few small systems that exercise every contact
// law, boundary and shape kind, shared by the fixed-hash test
// (tests/simulation/test_determinism.cpp) and the MPI ranks test
// (tests/parallel/test_domain.cpp).
#pragma once

#include "polydem/geometry/shapes.hpp"
#include "polydem/geometry/voronoi.hpp"
#include "polydem/simulation/system.hpp"
#include "support/random_pairs.hpp"

#include <cmath>
#include <stdexcept>
#include <vector>

namespace polydem::testing {

enum class Scene { mixed_periodic, discs_walls, hertz_discs };

inline const char* name(Scene s) {
  switch (s) {
    case Scene::mixed_periodic: return "mixed_periodic";
    case Scene::discs_walls: return "discs_walls";
    case Scene::hertz_discs: return "hertz_discs";
  }
  return "?";
}

// Team settings that make a team of `threads` take every step it can.
inline void force_team(SystemParams& sp, int threads) {
  sp.threads.count = threads;
  sp.threads.min_particles = 0;
  sp.threads.min_awake = 1;
  sp.threads.probe_every = 0;  // always the team, never timed against one thread
}

// A dense gas on a loose grid, random velocities and spins from `seed`.
inline void add_grid_gas(System& s, const std::vector<std::uint32_t>& shapes, int n, int cols, double pitch, double speed,
                  std::uint64_t seed) {
  Rng rng(seed);
  for (int k = 0; k < n; ++k) {
    const double x = pitch * (k % cols) + 0.5 * pitch, y = pitch * (k / cols) + 0.5 * pitch;
    s.add_particle(shapes[static_cast<std::size_t>(k) % shapes.size()], Pose(x, y, rng.uniform(-M_PI, M_PI)),
                   Vec2(rng.uniform(-speed, speed), rng.uniform(-speed, speed)), rng.uniform(-2, 2));
  }
}

// What make() may change in a scene (the defaults: the scene as it is).
struct Variant {
  bool part = false;               // a part with none of the particles (System::make_part)
  std::size_t reorder_min = 0;     // neighbours.reorder_min_particles (0: the scene's)
};

// activity_skin: the activity-aware stepper's list skin [m] (0: its own
// choice, wide enough that these short runs seldom rebuild).
inline System make(Scene scene, IntegratorKind integ, Stepping stepping, int threads, double activity_skin = 0.0,
                   const Variant& variant = {}) {
  // The gas, or with variant.part only its count.
  auto gas = [&variant](System& s, const std::vector<std::uint32_t>& shapes, int n, int cols, double pitch, double speed,
                        std::uint64_t seed) {
    if (variant.part) s.make_part(static_cast<std::size_t>(n));
    else add_grid_gas(s, shapes, n, cols, pitch, speed, seed);
  };
  SystemParams sp;
  sp.integrator = integ;
  sp.stepping = stepping;
  sp.activity.skin = activity_skin;
  force_team(sp, threads);
  sp.guards.interval = 50;
  const auto reorder_min = [&variant](SystemParams& q) {
    if (variant.reorder_min > 0) q.neighbours.reorder_min_particles = variant.reorder_min;
  };
  switch (scene) {
    case Scene::mixed_periodic: {
      // The paper's laws on rectangles, a Voronoi cell and a disc; slots
      // reordered every two list builds.
      sp.box = Box::periodic(32.0, 24.0);
      AreaLaw::Params law;
      law.k_n = 4e2;
      law.gamma_n = 50.0;
      sp.contact.normal = law;
      sp.contact.tangential = CundallStrack::Params{40.0, 50.0 / 3.0, 0.25};
      sp.dt = 2e-4;
      sp.neighbours.skin = 0.3;
      sp.neighbours.reorder_every = 2;
      sp.neighbours.reorder_min_particles = 0;
      reorder_min(sp);
      System s(sp);
      VoronoiParams vp;
      vp.seed = 7;
      const auto cells = voronoi_polygons(vp);
      const std::vector<std::uint32_t> shapes{s.add_shape(paper_rectangle(1.0), 0.1),
                                              s.add_shape(paper_rectangle(3.0), 0.1), s.add_shape(cells[3], 0.1),
                                              s.add_shape(Disc(0.6), 0.1)};
      gas(s, shapes, 48, 8, 3.6, 6.0, 11);
      return s;
    }
    case Scene::discs_walls: {
      // Linear spring-dashpot discs of two sizes in a walled box, with friction.
      sp.box = Box::walls(12.0, 12.0);
      LinearDepthLaw::Params law;
      law.k_n = 1e3;
      law.gamma_n = 20.0;
      sp.contact.normal = law;
      sp.contact.tangential = CundallStrack::Params{300.0, 5.0, 0.4};
      sp.dt = 1e-4;
      reorder_min(sp);
      System s(sp);
      const std::vector<std::uint32_t> shapes{s.add_shape(Disc(0.5), 1.0), s.add_shape(Disc(0.35), 1.0)};
      gas(s, shapes, 36, 6, 1.3, 4.0, 23);
      return s;
    }
    case Scene::hertz_discs: {
      // Viscoelastic Hertz discs, frictionless, periodic.
      sp.box = Box::periodic(10.0, 10.0);
      HertzLaw::Params law;
      law.rho = 1e5;
      law.dissipation = 1e-3;
      sp.contact.normal = law;
      sp.dt = 5e-5;
      sp.peak_speed = 5.0;
      reorder_min(sp);
      System s(sp);
      const std::vector<std::uint32_t> shapes{s.add_shape(Disc(0.5), 1.0)};
      gas(s, shapes, 25, 5, 1.15, 3.0, 31);
      return s;
    }
  }
  throw std::logic_error("unknown scene");
}

}  // namespace polydem::testing
