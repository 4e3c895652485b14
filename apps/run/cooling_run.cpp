// CoolingRun's run loop: the warm-up, then steps to each sample and
// snapshot time, checkpoints by wall time, and finish() at the end.
#include "cooling_run.hpp"
#include "run_detail.hpp"

#include "polydem/core/build_info.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <limits>
#include <sstream>

namespace polydem::run {

using namespace detail;

namespace {
constexpr double kInf = std::numeric_limits<double>::infinity();
}  // namespace

CoolingRun::CoolingRun(const Scene& scene, files::OutputFolder folder, std::unique_ptr<Gas> gas, Restored)
    : scene_(scene), folder_(std::move(folder)), gas_(std::move(gas)) {
  energy_.columns = {"time_s", "E_over_E0", "R_over_R0", "E_per_particle_J", "R_per_particle_J", "R_over_E", "contacts",
                     "collisions_per_particle"};
  clusters_.columns = {"time_s", "clusters_of_2_or_more", "largest", "mean_size_of_clusters", "fraction_in_clusters"};
  nematic_.columns = {"time_s", "S", "fraction_with_contacts"};
  start_ = last_checkpoint_ = std::chrono::steady_clock::now();
}

CoolingRun::CoolingRun(const Scene& scene, files::OutputFolder folder, System system, const std::string& start_text)
    : CoolingRun(scene, std::move(folder), std::make_unique<Gas>(std::move(system)), start_text) {}

CoolingRun::CoolingRun(const Scene& scene, files::OutputFolder folder, std::unique_ptr<Gas> gas, const std::string& start_text)
    : CoolingRun(scene, std::move(folder), std::move(gas), Restored{}) {
  if (!scene_.start.empty()) {
    folder_.write(kStartFile, start_text);
    scene_.start = (folder_.path() / kStartFile).string();
  }
  folder_.set_identity(scene_identity(scene_));
  folder_.write("scene.toml", scene_file_text(scene_));
  record_provenance("started");
  if (scene_.trajectory_frames > 0) start_trajectory();
}

void check_trajectory_room(const Scene& scene, std::size_t n, const fs::path& out) {
  if (scene.trajectory_frames <= 0) return;
  const double bytes = (scene.trajectory_frames + 1.0) * Trajectory::frame_bytes(n, scene.trajectory_double);
  fs::path at = fs::absolute(out);
  std::error_code ec;
  while (!fs::exists(at, ec) && at.has_parent_path() && at != at.parent_path()) at = at.parent_path();
  const fs::space_info room = fs::space(at, ec);
  // Unknown, or a pseudo file system such as /proc (no blocks): the writes
  // will say what is wrong.
  if (ec || room.capacity == 0) return;
  if (bytes > 0.9 * static_cast<double>(room.available))
    throw InvalidArgument("scene: trajectory.frames = " + std::to_string(scene.trajectory_frames) + " would write about " +
                          fmt(bytes * 1e-9, 3) + " GB of trajectory.gsd (" + std::to_string(n) + " particles x about " +
                          (scene.trajectory_double ? "96" : "56") + " bytes x " +
                          std::to_string(scene.trajectory_frames + 1) + " frames); the disk holding '" + out.string() +
                          "' has " + fmt(static_cast<double>(room.available) * 1e-9, 3) +
                          " GB free: lower trajectory.frames (or free room)");
}

void CoolingRun::start_trajectory() {
  folder_.record(kTrajectoryFile);
  trajectory_.emplace(GsdWriter::create(folder_.path() / kTrajectoryFile, Trajectory::names(scene_.trajectory_double),
                                        build_line(), "hoomd", 1, 4),
                      scene_.trajectory_double);
}

void CoolingRun::record_provenance(const std::string& event) {
  std::string text;
  if (event != "started") {
    std::ifstream in(folder_.path() / kProvenanceFile, std::ios::binary);
    std::ostringstream s;
    s << in.rdbuf();
    text = s.str();
  }
  const std::string by = build_line();
  // A resume by another build than the last one that wrote here: said so.
  const std::size_t last = text.rfind(" by polydem ");
  const std::string before = last == std::string::npos ? "" : text.substr(last + 4, text.find(';', last) - last - 4);
  const std::string line =
      files::provenance_line(event, std::to_string(scene_.threads) + " thread(s) x " + std::to_string(gas_->ranks()) +
                                        " rank(s), " + to_string(scene_.stepping) +
                                        (!before.empty() && before != by ? "; another build than the last (" + before + ")" : ""));
  text += line + "\n";
  folder_.add_provenance(line);
  folder_.write(kProvenanceFile, text);
}

double CoolingRun::series_time(int k, int count, Sampling sampling) const {
  if (k == 0) return 0.0;
  if (sampling == Sampling::linear) return scene_.end_time * k / count;
  const double dt = gas_->last().params().dt;
  const double t_first = std::max(10.0 * dt, scene_.end_time * 1e-3);
  if (t_first >= scene_.end_time || count == 1) return scene_.end_time * k / count;
  return t_first * std::pow(scene_.end_time / t_first, static_cast<double>(k - 1) / (count - 1));
}

void CoolingRun::run(const std::function<void(const std::string&)>& progress) {
  start_ = last_checkpoint_ = std::chrono::steady_clock::now();
  const double dt = gas_->last().params().dt;
  auto last_print = start_;
  std::uint64_t k = 0;
  const std::uint64_t steps_at_start = gas_->steps();
  auto tick = [&](std::uint64_t steps) {
    k += steps;
    if (k < 256) return;
    k = 0;
    const auto now = std::chrono::steady_clock::now();
    if (scene_.checkpoint_every > 0.0 &&
        std::chrono::duration<double>(now - last_checkpoint_).count() >= scene_.checkpoint_every)
      write_checkpoint();
    if (progress && now - last_print > std::chrono::milliseconds(500)) {
      last_print = now;
      const double wall = std::chrono::duration<double>(now - start_).count();
      const double rate = static_cast<double>(gas_->last().total_particles()) * static_cast<double>(gas_->steps() - steps_at_start) / wall;
      const double frac = warmed_ ? time() / scene_.end_time : 0.0;
      const double e = e0_ > 0 ? gas_->totals().translational / e0_ : 1.0;
      char line[256];
      std::snprintf(line, sizeof line, "%s t = %9.3f s (%5.1f%%)  %.3g particle-steps/s  ETA %7.0f s  E/E0 = %.3e",
                    warmed_ ? "" : "[warm-up]", time(), 100.0 * frac, rate,
                    frac > 0 ? wall * (1.0 / frac - 1.0) : 0.0, e);
      progress(line);
    }
  };
  if (!warmed_) {
    const double n = static_cast<double>(gas_->last().total_particles());
    const double target = scene_.warmup_collisions * 0.5 * n;
    while (static_cast<double>(gas_->collisions()) < target) {
      if (gas_->time() > 100.0 * scene_.end_time)
        throw SimulationError("warm-up: only " + fmt(2.0 * static_cast<double>(gas_->collisions()) / n) +
                              " collisions per particle in " + fmt(gas_->time()) + " s (asked for " +
                              fmt(scene_.warmup_collisions) + "); lower run.warmup_collisions");
      gas_->run(64);  // activity-aware stepping passes over idle steps within a call
      tick(64);
    }
    t_offset_ = gas_->time();
    warmed_ = true;
  }
  while (!done_) {
    const double t_sample = next_sample_ <= scene_.samples ? series_time(next_sample_, scene_.samples, scene_.sampling) : kInf;
    const double t_snap = next_snapshot_ < scene_.snapshot_times.size() ? scene_.snapshot_times[next_snapshot_] : kInf;
    const double t_frame = trajectory_ && next_frame_ <= scene_.trajectory_frames
                               ? series_time(next_frame_, scene_.trajectory_frames, scene_.trajectory_sampling)
                               : kInf;
    const double target = std::min({t_sample, t_snap, t_frame});
    if (target == kInf) break;
    while (time() < target - 0.5 * dt) {
      // Steps up to the target in calls of at most 256, the last ones one
      // by one, so that it is reached as step by step.
      const double left = std::ceil((target - 0.5 * dt - time()) / dt) - 1.0;
      const std::uint64_t n = left > 1.0 ? static_cast<std::uint64_t>(std::min(left, 256.0)) : 1;
      gas_->run(n);
      tick(n);
    }
    if (t_frame == target) {
      // Log-spaced times closer than a step fall on one step: one frame.
      if (trajectory_->frames() == 0 || frame_step_ != gas_->steps()) {
        trajectory_->write(gas_->whole(), time(), gas_->steps());
        frame_step_ = gas_->steps();
      }
      ++next_frame_;
    }
    if (t_snap == target) {
      snapshot(time());
      ++next_snapshot_;
    }
    if (t_sample == target) {
      sample();
      ++next_sample_;
      if (scene_.end_energy_ratio > 0.0 && energy_.rows.back()[1] < scene_.end_energy_ratio) done_ = true;
    }
  }
  finish();
}

void CoolingRun::mark_stopped(const std::string& why) {
  folder_.write("stopped.txt", why + "\n");
  folder_.set_state("stopped");
}

}  // namespace polydem::run
