// Scene: everything a free-cooling run needs, as plain data with units and
// defaults (paper section 3). A scene file (scene_file.hpp) fills one; a
// program may fill one in code. build_system() turns it into a System with
// its initial gas.
#pragma once

#include "polydem/core/error.hpp"
#include "polydem/simulation/system.hpp"

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace polydem {

/// A species' kind of shape (scene files: particles.shape).
enum class SpeciesShape : std::uint8_t { rectangle, voronoi, disc, polygon };
/// Its name as in scene files.
const char* to_string(SpeciesShape s);

/// One kind of particle in the gas.
struct Species {
  SpeciesShape shape = SpeciesShape::rectangle;  ///< which of the shapes below
  double aspect = 5.0;         ///< rectangle, voronoi: length / width (width 1 m, paper section 2)
  double irregularity = 0.25;  ///< voronoi: a in [0, 1/2] (paper: 1/4 and 1/2)
  double radius = 0.5;         ///< disc [m]
  std::vector<Vec2> vertices;  ///< polygon: counter-clockwise [m]
  double fraction = 1.0;       ///< share of the particles (the shares are normalised)
  std::uint64_t shape_seed = 1;  ///< voronoi: the cell pattern's seed
  int variants = 8;            ///< voronoi: distinct cells drawn from the pattern
};

/// The spacing of the time series' samples (scene files: run.sampling).
enum class Sampling : std::uint8_t { log, linear };
/// What a run measures (scene files: observe.quantities).
enum class Observable : std::uint8_t { energy, speeds, clusters, structure, nematic, fields, snapshots };

/// Everything a free-cooling run needs, in SI units; the keys of a scene file
/// (data/scenes/README.md has each one's range and meaning).
struct Scene {
  std::string name = "scene";               ///< title of plots and summaries (one line of UTF-8)
  std::vector<Species> species{Species{}};  ///< the kinds of particle, at least one
  // gas
  /// A state file (state_file.hpp) to start from instead of a random gas:
  /// its particles (species, poses, velocities, spins) and box stand for
  /// n, area_fraction, box_aspect, periodic, seed, velocity_sigma and
  /// spin_sigma, which are then not used; energy_per_particle, if set,
  /// scales its velocities and spins. A path as given (a scene file's
  /// relative path is resolved against the file's folder). Empty: a random
  /// gas.
  std::string start;
  std::size_t n = 300;              ///< particles
  double area_fraction = 0.07;      ///< paper: 0.07
  double box_aspect = 1.0;          ///< Lx / Ly
  bool periodic = true;             ///< periodic box (paper) or walls
  std::uint64_t seed = 1;           ///< placement, orientations, velocities
  double velocity_sigma = 0.5;      ///< per component [m/s] (not used when energy_per_particle is set)
  /// The initial translational kinetic energy per particle, exactly [J]:
  /// velocities are drawn with sigma = sqrt(E / mean mass) per component
  /// and then scaled (spins too, by the same factor) so that the gas's
  /// translational energy is n E to round-off. Empty: velocity_sigma.
  std::optional<double> energy_per_particle;
  /// Std. deviation of the angular velocity [rad/s]; empty: equipartition,
  /// sigma_v sqrt(m / I) of the mean particle (mean area over mean polar
  /// second moment), so that spin and each velocity component start with
  /// the same mean energy.
  std::optional<double> spin_sigma;
  // contact: the paper's laws from a damping rate (the preset), or laws given in full
  bool paper_preset = true;         ///< the paper's area law and friction (paper::contact_model), paper::areal_density()
  double gamma_n = 1e3;             ///< preset: the normal damping rate [1/s] (gamma_T = gamma_N / 3)
  bool friction = true;             ///< preset: the Cundall-Strack friction on or off
  /// Preset: clip the normal force at zero (empty: no, as the paper).
  std::optional<bool> clamp_repulsive;
  /// Without the preset: the normal and tangential laws with their
  /// parameters (a scene file's law, k_n, gamma_n, rho, dissipation,
  /// clamp_repulsive, friction, k_t, gamma_t, mu).
  ContactModel contact;
  double areal_density = 0.0;       ///< [kg/m^2]; 0: the preset's
  // integration
  IntegratorKind integrator = IntegratorKind::gear_pc5;  ///< Gear PC5 (paper), velocity Verlet or Euler
  std::optional<double> dt;         ///< [s]; empty: advised (t_c / 50)
  bool rotation = true;             ///< integrate angles and torques
  double skin = 0.5;                ///< [m]
  int threads = 1;                  ///< threads (results do not depend on them)
  /// brute force with threads > 1: fewer particles are stepped by one thread
  std::size_t team_min_particles = 2000;  ///< [particles]
  /// activity-aware (sleepers in exact free flight; serial) or brute force
  Stepping stepping = Stepping::activity;
  // run
  double end_time = 45.0;           ///< [s] after the warm-up
  double end_energy_ratio = 0.0;    ///< stop once E/E0 falls below (0: never)
  double warmup_collisions = 0.0;   ///< collisions per particle before t = 0
  int samples = 60;                 ///< samples of the time series after t = 0
  /// Their spacing: log (from max(10 dt, end_time / 1000) to end_time) or
  /// linear (end_time / samples apart).
  Sampling sampling = Sampling::log;
  double checkpoint_every = 30.0;   ///< wall-clock seconds between checkpoints (0: none)
  // observables: time series at every sample, snapshot kinds at `snapshot_times`
  std::vector<Observable> observe{Observable::energy};  ///< what is measured
  std::vector<double> snapshot_times;  ///< [s] for speeds, structure, fields, snapshots
  int field_cells = 24;             ///< coarse-grained cells along x
  double r_max = 15.0;              ///< G(r), Q(r) range [m]
  int r_bins = 150;                 ///< G(r), Q(r) bins
  // trajectory (trajectory.gsd, HOOMD-blue's GSD format)
  /// Frames after the one at t = 0 (0: no trajectory); spaced as the
  /// samples are (trajectory_sampling).
  int trajectory_frames = 0;
  Sampling trajectory_sampling = Sampling::log;  ///< the frames' spacing, as `sampling`
  /// Also each frame's positions, angles and velocities in double precision
  /// (the schema's own are float32, for the viewers).
  bool trajectory_double = false;

  /// Whether `observe` holds o.
  bool observes(Observable o) const;
  /// The normal damping rate [1/s]: the preset's gamma_n, or the normal
  /// law's (0 for Hertz).
  double damping_rate() const { return paper_preset ? gamma_n : contact.damping_rate(); }
};

/// A small version of the paper's gas (the main job's default scene): 300
/// rectangles 1 x 5 at area fraction 0.07, periodic, paper preset at
/// gamma_N = 1e3 1/s, 45 s, every observable.
Scene default_scene();

/// The scene's contact laws with their parameters (the paper preset, or
/// Scene::contact), not yet checked.
ContactModel contact_model(const Scene& scene);

/// Checks every field (ranges, consistency); throws InvalidArgument naming
/// the field and its allowed range.
void validate(const Scene& scene);

/// Why `name` cannot name a scene or sweep ("" when it can): 1 to 256 bytes
/// of UTF-8 with no control characters (no line breaks or tabs), so that it
/// can be written into every file and title as it is.
std::string name_problem(const std::string& name);

/// "t0045.000": the time [s] in the names of snapshot files, to the
/// millisecond (validate() refuses snapshot times that share one).
std::string snapshot_tag(double t);

/// A polygon's refusal (ConvexPolygon's InvalidArgument) in a scene's words.
std::string polygon_problem(const InvalidArgument& e);

/// validate(), and the checks of the whole scene that build_system() makes
/// before it places the gas (run length, memory, softness, box, dt): for a
/// program that wants to refuse a scene before it runs anything (a sweep
/// checks every member so). Throws InvalidArgument.
void check_run(const Scene& scene);

/// What a run of the scene would cost, estimated before anything is
/// allocated; build_system refuses a scene whose estimate is absurd, with the estimate and the key to change.
struct RunEstimate {
  double dt = 0.0;              ///< the step the run will take [s]
  double steps = 0.0;           ///< end_time / dt
  double particle_steps = 0.0;  ///< n x steps
  double memory_bytes = 0.0;    ///< the System's state, estimated
  double peak_speed = 0.0;      ///< a rare fast pair's impact speed, 4 sqrt(2) sigma [m/s]
  double deepest_fraction = 0.0;  ///< its overlap depth / the thinnest width (from the stiffest contact)
  double snapshot_cells = 0.0;  ///< coarse-grained cells per snapshot
  std::size_t particles = 0;    ///< gas.n, or the start file's particles
};
/// The estimate (builds the shapes and a System without particles).
RunEstimate estimate_run(const Scene& scene);

/// The System of the scene with its initial gas (and nothing stepped yet).
System build_system(const Scene& scene);

/// The System of the scene holding none of its particles: one process's
/// part of the scene's gas spread over processes, before
/// polydem::parallel::DomainSystem hands it its share from rank 0, which
/// builds the whole with build_system() (so that no other process ever
/// holds the whole gas). The same settings, shapes and time step as
/// build_system() gives, and the same refusals of the scene (a start file
/// is read and checked here too); no gas is placed. Throws InvalidArgument.
System build_system_part(const Scene& scene);

}  // namespace polydem
