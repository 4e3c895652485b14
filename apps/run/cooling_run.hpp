// CoolingRun: one free-cooling run of a scene, sample by sample, with the
// scene's observables, output files and checkpoints.
//
// Time t = 0 is the end of the warm-up (if any). Time series are sampled at
// t = 0 and at `samples` log-spaced times up to end_time; snapshot kinds at
// the scene's `times`. The run stops at end_time or once E/E0 falls below
// end_energy_ratio (checked at samples). A checkpoint (checkpoint.bin) holds
// the scene, the series so far and the System state: resuming it continues
// bit-identically to an uninterrupted run.
#pragma once

#include "output_files.hpp"
#include "polydem/scene/scene.hpp"

#include <chrono>
#include <cstdint>
#include <functional>
#include <string>

namespace polydem::run {

class CoolingRun {
 public:
  /// A fresh run (builds the System and its gas).
  CoolingRun(const Scene& scene, fs::path out);
  /// Resumes from out/checkpoint.bin (the scene is the one stored in it;
  /// threads > 0 replaces its thread count, which changes no result).
  static CoolingRun resume(const fs::path& out, int threads = 0, bool count_resume = true);

  /// Runs to the end. `progress` (may be empty) is called about twice a
  /// second with a status line.
  void run(const std::function<void(const std::string&)>& progress);

  const Scene& scene() const { return scene_; }
  const System& system() const { return system_; }
  double time() const { return system_.time() - t_offset_; }
  double wall_seconds() const { return wall_before_ + std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count(); }
  /// The summary text (also written to summary.txt by finish()).
  std::string summary() const;

 private:
  CoolingRun(const Scene& scene, fs::path out, System system);
  void sample();
  void snapshot(double t);
  void write_checkpoint();
  void finish();
  double sample_time(int k) const;

  Scene scene_;
  fs::path out_;
  System system_;
  double t_offset_ = 0.0, e0_ = 0.0, r0_ = 0.0;
  bool warmed_ = false, done_ = false;
  int next_sample_ = 0;           // 0 is t = 0
  std::size_t next_snapshot_ = 0;
  Table energy_, clusters_, nematic_;
  double wall_before_ = 0.0;      // wall time of earlier sessions (resumed runs)
  std::uint64_t resumed_ = 0;     // times this run was resumed
  // The first sample with E/E0 <= 1e-1, 1e-2, 1e-3: its time [s] and the
  // run's wall time then [s] (the summary reports them; no result file does).
  std::vector<double> decade_t_, decade_wall_;
  std::chrono::steady_clock::time_point start_, last_checkpoint_;
};

}  // namespace polydem::run
