// polydem-example: the library from a user's own program, no scene file.
//
// Builds a mixture of Voronoi polygons and discs in code, lets it cool for
// two seconds, and reads observables from the library: energies, clusters
// and the nematic order at contact. It checks one invariant on the way (the
// total momentum of a free gas stays zero) and exits non-zero if it fails.
#include "polydem/observe/clusters.hpp"
#include "polydem/observe/structure.hpp"
#include "polydem/scene/scene.hpp"

#include <cmath>
#include <cstdio>
#include <exception>

int main() {
  using namespace polydem;
  try {
    Scene scene;
    scene.name = "example: Voronoi polygons and discs";
    Species cells;
    cells.shape = SpeciesShape::voronoi;
    cells.aspect = 2.0;        // mean cell 2 x 1 m
    cells.irregularity = 0.5;  // the paper's most irregular cells
    cells.fraction = 3.0;
    Species discs;
    discs.shape = SpeciesShape::disc;
    discs.radius = 0.6;        // m
    discs.fraction = 1.0;
    scene.species = {cells, discs};
    scene.n = 400;
    scene.area_fraction = 0.1;
    scene.gamma_n = 1e3;       // 1/s, the paper's strong damping (paper preset)
    System system = build_system(scene);

    const double e0 = system.translational_energy();
    const double p0 = system.momentum().norm();
    std::printf("%zu particles, dt = %.3g s\n", system.particles().size(), system.params().dt);
    for (int k = 1; k <= 4; ++k) {
      system.run(static_cast<std::uint64_t>(std::ceil(0.5 / system.params().dt)));
      const auto contacts = find_contacts(system);  // overlaps above 1e-6 m^2
      const Clusters clusters = find_clusters(system.particles().size(), contacts);
      std::printf("t = %4.2f s  E/E0 = %.4f  R/E = %.3f  contacts %3zu  clusters of 2+ %3zu  largest %2zu  S = %+.3f\n",
                  system.time(), system.translational_energy() / e0,
                  system.rotational_energy() / system.translational_energy(), contacts.size(), clusters.multi(),
                  clusters.largest, nematic_order_at_contact(system, contacts));
    }
    // Newton's third law: the momentum of a free gas stays at its start (zero).
    const double scale = std::sqrt(2.0 * e0 * system.particles().mass[0]) * std::sqrt(double(system.particles().size()));
    if (std::abs(system.momentum().norm() - p0) > 1e-10 * scale) {
      std::fprintf(stderr, "polydem-example: momentum drifted to %g kg m/s\n", system.momentum().norm());
      return 1;
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "polydem-example: %s\n", e.what());
    return 1;
  }
  return 0;
}
