// Scenes back to TOML (to_toml): every field with every digit, so that the
// text parses back to the same scene (a run's scene.toml, the identity its
// checkpoints are checked against).
#include "polydem/scene/scene_file.hpp"

#include "polydem/core/error.hpp"

#include <iomanip>
#include <sstream>
#include <string>
#include <type_traits>
#include <variant>

namespace polydem {

std::string to_toml(const Scene& s) {
  std::ostringstream o;
  o << std::setprecision(17);
  // A TOML basic string: quote and backslash escaped, control characters as
  // \uXXXX (validate() refuses them in names; a scene built in code may
  // still hold them, and its TOML must parse back all the same).
  auto str = [](const std::string& x) {
    std::string q = "\"";
    for (const char c : x) {
      const auto u = static_cast<unsigned char>(c);
      if (c == '"' || c == '\\') {
        q += '\\';
        q += c;
      } else if (u < 0x20 || u == 0x7f) {
        char b[8];
        std::snprintf(b, sizeof b, "\\u%04X", u);
        q += b;
      } else {
        q += c;
      }
    }
    return q + "\"";
  };
  o << "name = " << str(s.name) << "\n";
  for (const Species& sp : s.species) {
    o << "\n[[particles]]\nshape = \"" << to_string(sp.shape) << "\"\nfraction = " << sp.fraction << "\n";
    switch (sp.shape) {
      case SpeciesShape::rectangle: o << "aspect = " << sp.aspect << "\n"; break;
      case SpeciesShape::voronoi:
        o << "aspect = " << sp.aspect << "\nirregularity = " << sp.irregularity << "\nvariants = " << sp.variants
          << "\nseed = " << sp.shape_seed << "\n";
        break;
      case SpeciesShape::disc: o << "radius = " << sp.radius << "\n"; break;
      case SpeciesShape::polygon:
        o << "vertices = [";
        for (std::size_t k = 0; k < sp.vertices.size(); ++k)
          o << (k ? ", " : "") << "[" << sp.vertices[k].x() << ", " << sp.vertices[k].y() << "]";
        o << "]\n";
        break;
    }
  }
  if (!s.start.empty()) {
    // The state file gives the particles, box and velocities.
    o << "\n[gas]\nstart = " << str(s.start) << "\n";
    if (s.energy_per_particle) o << "energy_per_particle = " << *s.energy_per_particle << "\n";
  } else {
    o << "\n[gas]\nn = " << s.n << "\narea_fraction = " << s.area_fraction << "\nbox_aspect = " << s.box_aspect
      << "\nboundary = \"" << (s.periodic ? "periodic" : "walls") << "\"\nseed = " << s.seed << "\n";
    if (s.energy_per_particle) o << "energy_per_particle = " << *s.energy_per_particle;
    else o << "velocity_sigma = " << s.velocity_sigma;
    o << "\nspin_sigma = ";
    if (s.spin_sigma) o << *s.spin_sigma; else o << "\"equipartition\"";
    o << "\n";
  }
  o << "\n[contact]\npreset = \"" << (s.paper_preset ? "paper" : "none") << "\"\n";
  if (s.paper_preset) {
    o << "gamma_n = " << s.gamma_n << "\n";
    if (s.clamp_repulsive) o << "clamp_repulsive = " << (*s.clamp_repulsive ? "true" : "false") << "\n";
    o << "friction = " << (s.friction ? "true" : "false") << "\n";
  } else {
    auto flag = [](bool b) { return b ? "true" : "false"; };
    std::visit([&](const auto& law) {
      using P = std::decay_t<decltype(law)>;
      if constexpr (std::is_same_v<P, AreaLaw::Params> || std::is_same_v<P, LinearDepthLaw::Params>) {
        o << "law = \"" << (std::is_same_v<P, AreaLaw::Params> ? "area" : "linear") << "\"\nk_n = " << law.k_n
          << "\ngamma_n = " << law.gamma_n << "\nclamp_repulsive = " << flag(law.clamp_repulsive) << "\n";
      } else if constexpr (std::is_same_v<P, HertzLaw::Params>) {
        o << "law = \"hertz\"\nrho = " << law.rho << "\ndissipation = " << law.dissipation
          << "\nclamp_repulsive = " << flag(law.clamp_repulsive) << "\n";
      } else {
        throw InvalidArgument("scene: a user-defined normal law cannot be written to a scene file");
      }
    }, s.contact.normal);
    std::visit([&](const auto& law) {
      using P = std::decay_t<decltype(law)>;
      if constexpr (std::is_same_v<P, CundallStrack::Params>) {
        o << "friction = true\nk_t = " << law.k_t << "\ngamma_t = " << law.gamma_t << "\nmu = " << law.mu << "\n";
      } else if constexpr (std::is_same_v<P, Frictionless::Params>) {
        o << "friction = false\n";
      } else {
        throw InvalidArgument("scene: a user-defined tangential law cannot be written to a scene file");
      }
    }, s.contact.tangential);
    o << "areal_density = " << s.areal_density << "\n";
  }
  o << "\n[integration]\nintegrator = \"" << short_name(s.integrator) << "\"\ndt = ";
  if (s.dt) o << *s.dt; else o << "\"auto\"";
  o << "\nrotation = " << (s.rotation ? "true" : "false") << "\nskin = " << s.skin << "\nthreads = " << s.threads
    << "\nteam_min_particles = " << s.team_min_particles << "\nstepping = \"" << to_string(s.stepping) << "\"\n";
  o << "\n[run]\nend_time = " << s.end_time << "\nend_energy_ratio = " << s.end_energy_ratio
    << "\nwarmup_collisions = " << s.warmup_collisions << "\nsamples = " << s.samples << "\nsampling = \""
    << (s.sampling == Sampling::log ? "log" : "linear") << "\""
    << "\ncheckpoint_every = " << s.checkpoint_every << "\n";
  const char* names[] = {"energy", "speeds", "clusters", "structure", "nematic", "fields", "snapshots"};
  o << "\n[observe]\nquantities = [";
  for (std::size_t k = 0; k < s.observe.size(); ++k) o << (k ? ", " : "") << '"' << names[static_cast<int>(s.observe[k])] << '"';
  o << "]\ntimes = [";
  for (std::size_t k = 0; k < s.snapshot_times.size(); ++k) o << (k ? ", " : "") << s.snapshot_times[k];
  o << "]\nfield_cells = " << s.field_cells << "\nr_max = " << s.r_max << "\nr_bins = " << s.r_bins << "\n";
  // Only when asked for: the text (and so the identity) of a scene without
  // a trajectory is what it was before trajectories existed.
  if (s.trajectory_frames > 0)
    o << "\n[trajectory]\nframes = " << s.trajectory_frames << "\nsampling = \""
      << (s.trajectory_sampling == Sampling::log ? "log" : "linear") << "\"\ndouble_precision = "
      << (s.trajectory_double ? "true" : "false") << "\n";
  return o.str();
}

}  // namespace polydem
