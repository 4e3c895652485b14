// CoolingRun: one free-cooling run of a scene, sample by sample, with the
// scene's observables, output files and checkpoints.
//
// Time t = 0 is the end of the warm-up (if any). Time series are sampled at
// t = 0 and at `samples` log-spaced times up to end_time; snapshot kinds at
// the scene's `times`. The run stops at end_time or once E/E0 falls below
// end_energy_ratio (checked at samples). A checkpoint (checkpoint.bin) holds
// the scene, the series so far and the System state: resuming it continues
// bit-identically to an uninterrupted run. The checkpoint proves what it
// is: a header with its format, the length and checksum of its contents and
// the identity of its run (the folder's run id, the hash of the resolved
// scene); the previous one is kept as checkpoint.prev.bin, so one bad write
// loses nothing.
#pragma once

#include "../common/output_folder.hpp"
#include "gas.hpp"
#include "output_files.hpp"
#include "trajectory.hpp"
#include "polydem/scene/scene.hpp"

#include <chrono>
#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

namespace polydem::run {

/// The hash that identifies a run's scene (threads left out: they change no
/// result), stored in its checkpoints and manifest.
std::uint64_t scene_identity(const Scene& scene);
/// The text of a run folder's scene.toml.
std::string scene_file_text(const Scene& scene);
/// The name of a run's copy of its start file in its folder.
inline constexpr const char* kStartFile = "start_state.csv";
/// Throws InvalidArgument when the scene's trajectory would not fit on the
/// disk that holds `out` (an estimate for n particles), naming the frames,
/// the estimate and the room there.
void check_trajectory_room(const Scene& scene, std::size_t n, const fs::path& out);
/// The file that says which polydem started and resumed the run (one line
/// each: the date, the build, cores, threads, ranks and stepping).
inline constexpr const char* kProvenanceFile = "provenance.txt";
/// The snapshots' ParaView collection (.pvd of the particles_*.vtp files).
inline constexpr const char* kCollectionFile = "particles.pvd";
/// The snapshots' movie, NAME.mp4 (made with ffmpeg when it is installed).
inline constexpr const char* kMovieName = "snapshots";

class CoolingRun {
 public:
  /// A fresh run into a claimed folder, of the scene's System as
  /// build_system(scene) made it (built first, so that a scene that cannot
  /// be built is refused before any folder is touched).
  /// A scene with a start file (Scene::start) gives that file's text as
  /// `start_text`, read before the folder was claimed: it is kept in the
  /// folder as start_state.csv, which the folder's scene.toml then names.
  CoolingRun(const Scene& scene, files::OutputFolder folder, System system, const std::string& start_text = "");
  /// The same for a gas spread over MPI ranks (spread_gas(); rank 0 only).
  CoolingRun(const Scene& scene, files::OutputFolder folder, std::unique_ptr<Gas> gas, const std::string& start_text = "");
  /// Resumes from the folder's checkpoint (checkpoint.bin, or the previous
  /// one when that is damaged; the scene is the one stored in it, and the
  /// folder's scene.toml must still say the same; threads > 0 replaces its
  /// thread count, which changes no result). Throws InvalidArgument saying
  /// what is wrong with a damaged, foreign or contradicted checkpoint.
  static CoolingRun resume(files::OutputFolder folder, int threads = 0);
  /// Makes the Gas of a resumed run from its scene and its System, loaded
  /// from the checkpoint (over MPI ranks: spread_resumed()).
  using GasMaker = std::function<std::unique_ptr<Gas>(const Scene&, System)>;
  /// The same with a Gas of `make`'s.
  static CoolingRun resume(files::OutputFolder folder, int threads, const GasMaker& make);
  /// What `polydem-run --status` prints for the folder: the state, and how
  /// far the run got from its last checkpoint; reads only.
  static std::string status(const fs::path& out);

  /// Runs to the end. `progress` (may be empty) is called about twice a
  /// second with a status line.
  void run(const std::function<void(const std::string&)>& progress);
  /// Outputs that could not be written at the end (plots): empty when the
  /// results are complete. summary.txt lists them too.
  const std::vector<std::string>& missing() const { return missing_; }
  /// Marks the folder's run as stopped by its guard and writes the reason to
  /// stopped.txt (a resumed run that finishes removes it).
  void mark_stopped(const std::string& why);

  const Scene& scene() const { return scene_; }
  /// The folder the run writes into.
  const files::OutputFolder& folder() const { return folder_; }
  /// The whole system as of the last sample, snapshot or summary.
  const System& system() const { return gas_->last(); }
  /// The gas the run steps.
  Gas& gas() { return *gas_; }
  double time() const { return gas_->time() - t_offset_; }
  double wall_seconds() const { return wall_before_ + std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count(); }
  /// The summary text (also written to summary.txt by finish()).
  std::string summary() const;

 private:
  struct Restored {};  // the state comes next, from a checkpoint
  CoolingRun(const Scene& scene, files::OutputFolder folder, std::unique_ptr<Gas> gas, Restored);
  void sample();
  void snapshot(double t);
  void write_checkpoint();
  void finish();
  // Time k of a series of `count` after t = 0 (samples, trajectory frames):
  // linear, or log from max(10 dt, end_time / 1000) to end_time.
  double series_time(int k, int count, Sampling sampling) const;
  // Opens trajectory.gsd for a fresh run (check_trajectory_room() said
  // beforehand whether it fits).
  void start_trajectory();
  // Appends the line of this start or resume to provenance.txt: when, by
  // which build (build_line()), on how many cores, threads and ranks.
  void record_provenance(const std::string& event);

  Scene scene_;
  files::OutputFolder folder_;
  std::unique_ptr<Gas> gas_;
  double t_offset_ = 0.0, e0_ = 0.0, r0_ = 0.0;
  bool warmed_ = false, done_ = false;
  int next_sample_ = 0;           // 0 is t = 0
  std::size_t next_snapshot_ = 0;
  int next_frame_ = 0;            // the next trajectory frame time (0 is t = 0)
  std::uint64_t frame_step_ = 0;  // the step of the last frame written
  std::optional<Trajectory> trajectory_;
  Table energy_, clusters_, nematic_;
  double wall_before_ = 0.0;      // wall time of earlier sessions (resumed runs)
  std::uint64_t resumed_ = 0;     // times this run was resumed
  // The first sample with E/E0 <= 1e-1, 1e-2, 1e-3: its time [s] and the
  // run's wall time then [s] (the summary reports them; no result file does).
  std::vector<double> decade_t_, decade_wall_;
  std::vector<std::string> missing_;  // outputs that failed at the end
  std::string movie_note_;             // why no movie was made, when ffmpeg is missing
  std::chrono::steady_clock::time_point start_, last_checkpoint_;
};

}  // namespace polydem::run
