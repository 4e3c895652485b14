#include "cooling_run.hpp"

#include "picture.hpp"
#include "polydem/core/binary_io.hpp"
#include "polydem/observe/speeds.hpp"
#include "polydem/observe/structure.hpp"
#include "polydem/scene/scene_file.hpp"
#include "polydem/scene/state_file.hpp"
#include "vtk_file.hpp"

#include <gsl/gsl_fit.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <limits>
#include <optional>
#include <sstream>

namespace polydem::run {

namespace {

// "PDMRUN03" (little-endian): 02 added the decade times, 03 the header
// (contents' length and checksum, scene hash, run id). Earlier formats are
// recognised and refused by name.
constexpr std::uint64_t kRunMagic = 0x33304e5552'4d44'50ull;
constexpr std::uint64_t kRunMagicV2 = 0x32304e5552'4d44'50ull;
constexpr std::uint64_t kRunMagicV1 = 0x31304e5552'4d44'50ull;
constexpr const char* kCheckpoint = "checkpoint.bin";
constexpr const char* kCheckpointPrev = "checkpoint.prev.bin";
constexpr const char* kCheckpointNext = "checkpoint.next";
constexpr double kInf = std::numeric_limits<double>::infinity();

void put_table(std::ostream& o, const Table& t) {
  binary::put(o, static_cast<std::uint64_t>(t.rows.size()));
  for (const auto& r : t.rows) binary::put(o, r);
}

void get_table(std::istream& in, Table& t) {
  std::uint64_t n = 0;
  binary::get(in, n);
  if (n > (1u << 26)) throw InvalidArgument("checkpoint: corrupted table");
  t.rows.resize(static_cast<std::size_t>(n));
  for (auto& r : t.rows) {
    binary::get(in, r, t.columns.size());
    if (r.size() != t.columns.size()) throw InvalidArgument("checkpoint: corrupted table row");
  }
}

struct PowerLaw {
  double exponent = NAN, error = NAN, prefactor = NAN;  // y = prefactor t^exponent
  int points = 0;
};

// Least squares of log y on log t over [t0, t1] (GSL), with the slope's
// standard error from the residuals.
PowerLaw fit_power_law(const Table& t, std::size_t column, double t0, double t1) {
  std::vector<double> x, y;
  for (const auto& r : t.rows)
    if (r[0] >= t0 && r[0] <= t1 && r[0] > 0.0 && r[column] > 0.0) {
      x.push_back(std::log(r[0]));
      y.push_back(std::log(r[column]));
    }
  PowerLaw p;
  p.points = static_cast<int>(x.size());
  if (x.size() < 3) return p;
  double c0, c1, cov00, cov01, cov11, sumsq;
  gsl_fit_linear(x.data(), 1, y.data(), 1, x.size(), &c0, &c1, &cov00, &cov01, &cov11, &sumsq);
  p.exponent = c1;
  p.error = std::sqrt(cov11);
  p.prefactor = std::exp(c0);
  return p;
}

std::string fmt(double v, int prec = 4) {
  std::ostringstream o;
  o.precision(prec);
  o << v;
  return o.str();
}

}  // namespace

CoolingRun::CoolingRun(const Scene& scene, files::OutputFolder folder, System system, Restored)
    : scene_(scene), folder_(std::move(folder)), system_(std::move(system)) {
  energy_.columns = {"time_s", "E_over_E0", "R_over_R0", "E_per_particle_J", "R_per_particle_J", "R_over_E", "contacts",
                     "collisions_per_particle"};
  clusters_.columns = {"time_s", "clusters_of_2_or_more", "largest", "mean_size_of_clusters", "fraction_in_clusters"};
  nematic_.columns = {"time_s", "S", "fraction_with_contacts"};
  start_ = last_checkpoint_ = std::chrono::steady_clock::now();
}

CoolingRun::CoolingRun(const Scene& scene, files::OutputFolder folder, System system, const std::string& start_text)
    : CoolingRun(scene, std::move(folder), std::move(system), Restored{}) {
  if (!scene_.start.empty()) {
    folder_.write(kStartFile, start_text);
    scene_.start = (folder_.path() / kStartFile).string();
  }
  folder_.set_identity(scene_identity(scene_));
  folder_.write("scene.toml", scene_file_text(scene_));
}

namespace {

// A verified checkpoint file: its identity and its contents.
struct CheckpointFile {
  std::uint64_t scene_hash = 0, run_id = 0;
  std::string payload;
};

// The checksum covers the header's other fields and the contents.
std::uint64_t checkpoint_sum(std::uint64_t size, std::uint64_t scene_hash, std::uint64_t run_id, const std::string& payload) {
  const std::uint64_t fields[3] = {size, scene_hash, run_id};
  return files::fnv1a(payload.data(), payload.size(), files::fnv1a(fields, sizeof fields));
}

// Reads and checks one checkpoint file; throws InvalidArgument with what is
// wrong with it.
CheckpointFile read_checkpoint_file(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InvalidArgument("'" + path.string() + "': no checkpoint to resume from");
  std::uint64_t magic = 0;
  binary::get(in, magic);
  if (magic == kRunMagicV1 || magic == kRunMagicV2)
    throw InvalidArgument("'" + path.string() + "' was written by an earlier polydem-run (checkpoint format " +
                          std::string(magic == kRunMagicV1 ? "1" : "2") +
                          "; this one reads format 3): finish it with that version, or start the run again");
  if (magic != kRunMagic) throw InvalidArgument("'" + path.string() + "' is not a polydem-run checkpoint");
  CheckpointFile c;
  std::uint64_t size = 0, sum = 0;
  binary::get(in, size);
  binary::get(in, sum);
  binary::get(in, c.scene_hash);
  binary::get(in, c.run_id);
  const auto at = in.tellg();
  in.seekg(0, std::ios::end);
  const auto end = in.tellg();
  in.seekg(at);
  if (at < 0 || end < at || static_cast<std::uint64_t>(end - at) != size)
    throw InvalidArgument("'" + path.string() + "' is damaged: " + std::to_string(end - at) + " bytes of contents where its "
                          "header says " + std::to_string(size) + " (checkpoint: truncated data?)");
  c.payload.resize(static_cast<std::size_t>(size));
  if (size && !in.read(c.payload.data(), static_cast<std::streamsize>(size)))
    throw InvalidArgument("'" + path.string() + "' is damaged (checkpoint: truncated data)");
  if (checkpoint_sum(size, c.scene_hash, c.run_id, c.payload) != sum)
    throw InvalidArgument("'" + path.string() + "' is damaged: its checksum does not match its contents");
  return c;
}

// Where two scene texts first differ, as "key: A in the checkpoint, B in
// scene.toml" (section headers kept for context).
std::string first_difference(const std::string& run, const std::string& file) {
  std::istringstream a(run), b(file);
  std::string la, lb, section;
  while (true) {
    const bool ga = static_cast<bool>(std::getline(a, la)), gb = static_cast<bool>(std::getline(b, lb));
    if (!ga && !gb) return "";
    if (ga && gb && la == lb) {
      if (!la.empty() && la[0] == '[') section = la + " ";
      continue;
    }
    return section + "'" + files::printable(ga ? la : "(nothing)") + "' in the run's checkpoint, '" +
           files::printable(gb ? lb : "(nothing)") + "' in scene.toml";
  }
}

}  // namespace

namespace {

// The scene as the run's folder records it: a start file by its name in
// the folder (start_state.csv), wherever the folder is.
Scene in_folder(const Scene& scene) {
  Scene s = scene;
  if (!s.start.empty()) s.start = fs::path(s.start).filename().string();
  return s;
}

}  // namespace

std::uint64_t scene_identity(const Scene& scene) {
  Scene s = in_folder(scene);
  s.threads = 1;  // threads change no result; --resume may change them
  std::uint64_t h = files::fnv1a(to_toml(s));
  if (!scene.start.empty()) {
    // The start file's contents too: an edited copy is another scene (and
    // a missing one matches none).
    std::string t;
    try {
      t = read_state_text(scene.start);
    } catch (const InvalidArgument& e) {
      t = e.what();
    }
    h = files::fnv1a(t.data(), t.size(), h);
  }
  return h;
}

std::string scene_file_text(const Scene& scene) {
  return "# the scene of this run, as polydem-run read it (polydem-run --resume checks that it still says this)\n" +
         to_toml(in_folder(scene));
}

CoolingRun CoolingRun::resume(files::OutputFolder folder, int threads) {
  const fs::path dir = folder.path();
  // The newest checkpoint that proves itself, else the one before it.
  std::string errors;
  std::optional<CheckpointFile> file;
  for (const char* name : {kCheckpoint, kCheckpointPrev}) {
    try {
      file = read_checkpoint_file(dir / name);
      if (name == kCheckpointPrev)
        std::fprintf(stderr, "polydem-run: %s; %s from the previous checkpoint, %s\n", errors.c_str(),
                     folder.read_only() ? "reading" : "resuming", name);
      break;
    } catch (const InvalidArgument& e) {
      if (name == kCheckpoint || !fs::exists(dir / name)) errors += (errors.empty() ? "" : "; ") + std::string(e.what());
      else errors += std::string("; and the previous one: ") + e.what();
    }
  }
  if (!file) throw InvalidArgument(errors);
  const files::Manifest& m = folder.manifest();
  if (file->run_id != m.run_id)
    throw InvalidArgument("'" + (dir / kCheckpoint).string() + "' belongs to another run (run id " + files::hex(file->run_id) +
                          "; this folder's run is " + files::hex(m.run_id) + "): it was copied in from elsewhere; "
                          "resume that run in its own folder");
  std::istringstream in(file->payload, std::ios::binary);
  std::vector<char> text;
  binary::get(in, text, 1u << 24);
  Scene scene = parse_scene(std::string(text.begin(), text.end()), (dir / kCheckpoint).string() + " (stored scene)");
  if (!scene.start.empty()) scene.start = (dir / kStartFile).string();  // the run's copy
  if (scene_identity(scene) != file->scene_hash || (m.scene_hash && m.scene_hash != file->scene_hash))
    throw InvalidArgument("'" + (dir / kCheckpoint).string() + "' does not describe the run of this folder (its scene's hash "
                          "differs from the one the run started with)");
  // The folder's scene.toml must still describe the run.
  const fs::path toml_path = dir / "scene.toml";
  if (fs::exists(toml_path)) {
    Scene on_disk;
    try {
      on_disk = load_scene(toml_path.string());
    } catch (const InvalidArgument& e) {
      throw InvalidArgument(std::string(e.what()) + "; scene.toml was edited after the run started: a resumed run "
                            "continues the scene it started with, so undo the edit (or start a new run from the edited "
                            "file into another folder)");
    }
    if (scene_identity(on_disk) != file->scene_hash) {
      Scene a = scene, b = on_disk;
      a.threads = b.threads = 1;
      throw InvalidArgument("'" + toml_path.string() + "' was changed after the run started (" +
                            first_difference(to_toml(a), to_toml(b)) + "): a resumed run continues the scene it "
                            "started with. Undo the change to resume, or start a new run from the edited file: "
                            "polydem-run " + toml_path.string() + " --out ANOTHER_FOLDER");
    }
  }
  if (threads > 0) scene.threads = threads;
  CoolingRun r(scene, std::move(folder), build_system(scene), Restored{});
  binary::get(in, r.t_offset_);
  binary::get(in, r.e0_);
  binary::get(in, r.r0_);
  binary::get(in, r.warmed_);
  binary::get(in, r.next_sample_);
  std::uint64_t snap = 0;
  binary::get(in, snap);
  r.next_snapshot_ = static_cast<std::size_t>(snap);
  binary::get(in, r.wall_before_);
  binary::get(in, r.resumed_);
  ++r.resumed_;
  binary::get(in, r.decade_t_, 3);
  binary::get(in, r.decade_wall_, 3);
  if (r.decade_t_.size() != r.decade_wall_.size()) throw InvalidArgument("checkpoint: corrupted decade times");
  get_table(in, r.energy_);
  get_table(in, r.clusters_);
  get_table(in, r.nematic_);
  r.system_.load_state(in);
  std::uint64_t magic = 0;
  binary::get(in, magic);
  if (magic != kRunMagic) throw InvalidArgument("'" + (dir / kCheckpoint).string() + "' is corrupted (bad end marker)");
  if (r.next_sample_ < 0 || r.next_sample_ > r.scene_.samples + 1 || r.next_snapshot_ > r.scene_.snapshot_times.size())
    throw InvalidArgument("'" + (dir / kCheckpoint).string() + "' is corrupted (sample counters out of range)");
  if (!r.folder_.read_only()) {
    r.folder_.set_identity(file->scene_hash);
    if (!fs::exists(toml_path) || threads > 0) r.folder_.write("scene.toml", scene_file_text(r.scene_));
  }
  return r;
}

void CoolingRun::write_checkpoint() {
  std::ostringstream o(std::ios::binary);
  const std::string text = to_toml(in_folder(scene_));
  binary::put(o, std::vector<char>(text.begin(), text.end()));
  binary::put(o, t_offset_);
  binary::put(o, e0_);
  binary::put(o, r0_);
  binary::put(o, warmed_);
  binary::put(o, next_sample_);
  binary::put(o, static_cast<std::uint64_t>(next_snapshot_));
  binary::put(o, wall_seconds());
  binary::put(o, resumed_);
  binary::put(o, decade_t_);
  binary::put(o, decade_wall_);
  put_table(o, energy_);
  put_table(o, clusters_);
  put_table(o, nematic_);
  system_.save_state(o);
  binary::put(o, kRunMagic);
  const std::string payload = o.str();
  std::ostringstream head(std::ios::binary);
  binary::put(head, kRunMagic);
  // The identity set when the run started or resumed (scene_identity reads
  // a start file whole: not at every checkpoint).
  const std::uint64_t size = payload.size(), scene_hash = folder_.manifest().scene_hash, run_id = folder_.manifest().run_id;
  binary::put(head, size);
  binary::put(head, checkpoint_sum(size, scene_hash, run_id, payload));
  binary::put(head, scene_hash);
  binary::put(head, run_id);
  // Two generations: the new one is whole before the old one steps back.
  for (const char* name : {kCheckpointNext, kCheckpoint, kCheckpointPrev}) folder_.record(name);
  const fs::path dir = folder_.path();
  write_atomically(dir / kCheckpointNext, head.str() + payload);
  std::error_code ec;
  if (fs::exists(dir / kCheckpoint)) fs::rename(dir / kCheckpoint, dir / kCheckpointPrev, ec);
  if (!ec) fs::rename(dir / kCheckpointNext, dir / kCheckpoint, ec);
  if (ec) throw std::runtime_error("cannot rename the new checkpoint into place in '" + dir.string() + "': " + ec.message());
  last_checkpoint_ = std::chrono::steady_clock::now();
}

double CoolingRun::sample_time(int k) const {
  if (k == 0) return 0.0;
  if (scene_.sampling == Sampling::linear) return scene_.end_time * k / scene_.samples;
  const double dt = system_.params().dt;
  const double t_first = std::max(10.0 * dt, scene_.end_time * 1e-3);
  if (t_first >= scene_.end_time) return scene_.end_time * k / scene_.samples;
  return t_first * std::pow(scene_.end_time / t_first, static_cast<double>(k - 1) / (scene_.samples - 1));
}

void CoolingRun::sample() {
  const double t = time();
  const double n = static_cast<double>(system_.particles().size());
  const double e = system_.translational_energy(), r = system_.rotational_energy();
  if (next_sample_ == 0) {
    e0_ = e;
    r0_ = r;
  }
  energy_.rows.push_back({t, e0_ > 0 ? e / e0_ : 0.0, r0_ > 0 ? r / r0_ : 0.0, e / n, r / n, e > 0 ? r / e : 0.0,
                          static_cast<double>(system_.contact_stats().contacts), 2.0 * system_.collisions() / n});
  for (double below = std::pow(10.0, -static_cast<double>(decade_t_.size() + 1));
       decade_t_.size() < 3 && e0_ > 0 && e / e0_ <= below; below /= 10.0) {
    decade_t_.push_back(t);
    decade_wall_.push_back(wall_seconds());
  }
  const bool want_clusters = scene_.observes(Observable::clusters), want_s = scene_.observes(Observable::nematic);
  if (want_clusters || want_s) {
    const auto contacts = find_contacts(system_);
    if (want_clusters) {
      const Clusters c = find_clusters(system_.particles().size(), contacts);
      std::size_t in = 0;
      for (std::uint32_t s : c.size) in += s >= 2 ? s : 0;
      const std::size_t multi = c.multi();
      clusters_.rows.push_back({t, static_cast<double>(multi), static_cast<double>(c.largest),
                                multi ? static_cast<double>(in) / multi : 0.0, static_cast<double>(in) / n});
    }
    if (want_s) {
      std::vector<bool> touched(system_.particles().size(), false);
      for (const Contact& c : contacts) touched[c.i] = touched[c.j] = true;
      const double with = static_cast<double>(std::count(touched.begin(), touched.end(), true));
      nematic_.rows.push_back({t, nematic_order_at_contact(system_, contacts), with / n});
    }
  }
}

void CoolingRun::snapshot(double t) {
  const std::string tag = time_tag(t);
  {
    // The state, to start another run from (Scene::start).
    GasState g = gas_state(system_, scene_);
    g.time = t;
    folder_.write("state_" + tag + ".csv", state_csv(g));
  }
  if (scene_.observes(Observable::speeds)) {
    const SpeedDistribution d = speed_distribution(system_.particles(), 40, 4.0);
    Table tb;
    tb.columns = {"c", "P", "maxwell_2d"};
    for (std::size_t k = 0; k < d.density.size(); ++k) tb.rows.push_back({d.centre(k), d.density[k], maxwell_2d(d.centre(k))});
    folder_.write("speeds_" + tag + ".csv", tb.to_csv());
  }
  const bool want_structure = scene_.observes(Observable::structure), want_pictures = scene_.observes(Observable::snapshots);
  std::vector<Contact> contacts;
  Clusters clusters;
  if (want_structure || want_pictures) {
    contacts = find_contacts(system_);
    clusters = find_clusters(system_.particles().size(), contacts);
  }
  if (want_structure) {
    RadialBins bins;
    bins.r_max = scene_.r_max;
    bins.bins = scene_.r_bins;
    const RadialProfile prof = radial_structure(system_, clusters, bins);
    Table tb;
    tb.columns = {"r_m", "G", "Q", "ordered_pairs"};
    for (int k = 0; k < bins.bins; ++k) {
      const auto i = static_cast<std::size_t>(k);
      tb.rows.push_back({bins.centre(k), prof.g[i], prof.pairs[i] ? prof.q[i] : 0.0, static_cast<double>(prof.pairs[i])});
    }
    folder_.write("structure_" + tag + ".csv", tb.to_csv());
  }
  const bool want_fields = scene_.observes(Observable::fields);
  if (want_fields || want_pictures) {
    const double aspect = system_.params().box.size.y() / system_.params().box.size.x();
    const int nx = scene_.field_cells, ny = std::max(1, static_cast<int>(std::lround(nx * aspect)));
    const CoarseField f = coarse_grain(system_, nx, ny);
    if (want_fields) {
      Table tb;
      tb.columns = {"ix", "iy", "x_m", "y_m", "area_fraction", "vx_m_s", "vy_m_s", "particles"};
      for (int iy = 0; iy < ny; ++iy)
        for (int ix = 0; ix < nx; ++ix) {
          const std::size_t c = f.index(ix, iy);
          const Vec2 x = f.centre(ix, iy);
          tb.rows.push_back({double(ix), double(iy), x.x(), x.y(), f.area_fraction[c], f.velocity[c].x(), f.velocity[c].y(),
                             double(f.count[c])});
        }
      folder_.write("fields_" + tag + ".csv", tb.to_csv());
    }
    if (want_pictures) {
      PictureStyle style;
      style.title = files::printable(scene_.name) + "   t = " + fmt(t) + " s   E/E0 = " +
                    fmt(e0_ > 0 ? system_.translational_energy() / e0_ : 1.0, 3) + "   (lighter: faster; arrows: velocity field)";
      for (const char* ext : {".png", ".svg"}) folder_.record("snapshot_" + tag + ext);
      folder_.record("particles_" + tag + ".vtk");
      draw_snapshot(system_, f, folder_.path() / ("snapshot_" + tag), style);
      write_vtk(system_, &clusters, t, folder_.path() / ("particles_" + tag + ".vtk"));
    }
  }
}

void CoolingRun::run(const std::function<void(const std::string&)>& progress) {
  start_ = last_checkpoint_ = std::chrono::steady_clock::now();
  const double dt = system_.params().dt;
  auto last_print = start_;
  std::uint64_t k = 0;
  const std::uint64_t steps_at_start = system_.steps();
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
      const double rate = static_cast<double>(system_.particles().size()) * static_cast<double>(system_.steps() - steps_at_start) / wall;
      const double frac = warmed_ ? time() / scene_.end_time : 0.0;
      const double e = e0_ > 0 ? system_.translational_energy() / e0_ : 1.0;
      char line[256];
      std::snprintf(line, sizeof line, "%s t = %9.3f s (%5.1f%%)  %.3g particle-steps/s  ETA %7.0f s  E/E0 = %.3e",
                    warmed_ ? "" : "[warm-up]", time(), 100.0 * frac, rate,
                    frac > 0 ? wall * (1.0 / frac - 1.0) : 0.0, e);
      progress(line);
    }
  };
  if (!warmed_) {
    const double target = scene_.warmup_collisions * 0.5 * static_cast<double>(system_.particles().size());
    while (static_cast<double>(system_.collisions()) < target) {
      if (system_.time() > 100.0 * scene_.end_time)
        throw SimulationError("warm-up: only " + fmt(2.0 * system_.collisions() / system_.particles().size()) +
                              " collisions per particle in " + fmt(system_.time()) + " s (asked for " +
                              fmt(scene_.warmup_collisions) + "); lower run.warmup_collisions");
      system_.run(64);  // activity-aware stepping passes over idle steps within a call
      tick(64);
    }
    t_offset_ = system_.time();
    warmed_ = true;
  }
  while (!done_) {
    const double t_sample = next_sample_ <= scene_.samples ? sample_time(next_sample_) : kInf;
    const double t_snap = next_snapshot_ < scene_.snapshot_times.size() ? scene_.snapshot_times[next_snapshot_] : kInf;
    const double target = std::min(t_sample, t_snap);
    if (target == kInf) break;
    while (time() < target - 0.5 * dt) {
      // Steps up to the target in calls of at most 256, the last ones one
      // by one, so that it is reached as step by step.
      const double left = std::ceil((target - 0.5 * dt - time()) / dt) - 1.0;
      const std::uint64_t n = left > 1.0 ? static_cast<std::uint64_t>(std::min(left, 256.0)) : 1;
      system_.run(n);
      tick(n);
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

std::string CoolingRun::summary() const {
  std::ostringstream o;
  const Particles& p = system_.particles();
  const double wall = wall_seconds();
  const double end = energy_.rows.empty() ? 0.0 : energy_.rows.back()[0];
  const PowerLaw fe = fit_power_law(energy_, 1, 0.1 * end, end), fr = fit_power_law(energy_, 2, 0.1 * end, end);
  o << "polydem-run: " << files::printable(scene_.name) << "\n"
    << "  " << p.size() << " particles, box " << fmt(system_.params().box.size.x()) << " x "
    << fmt(system_.params().box.size.y()) << " m ("
    << (system_.params().box.kind == BoundaryKind::walls ? "walls" : "periodic") << "), "
    << (scene_.start.empty() ? "area fraction " + fmt(scene_.area_fraction, 6) + ", seed " + std::to_string(scene_.seed)
                             : "started from the state in " + std::string(kStartFile))
    << "\n"
    << "  dt = " << fmt(system_.params().dt) << " s, " << system_.steps() << " steps, t = " << fmt(end)
    << " s after a warm-up of " << fmt(t_offset_) << " s\n"
    << "  wall time " << fmt(wall) << " s (" << fmt(p.size() * static_cast<double>(system_.steps()) / std::max(wall, 1e-9), 3)
    << " particle-steps/s, " << fmt(end / std::max(wall, 1e-9), 3) << " simulated s per wall s, "
    << (scene_.stepping == Stepping::activity ? "activity-aware stepping, " : "brute force, ")
    << scene_.threads << " thread(s)"
    << (resumed_ ? ", resumed " + std::to_string(resumed_) + " time(s)" : "") << ")\n";
  if (scene_.stepping == Stepping::activity) {
    const ActivityStats& a = system_.activity_stats();
    o << "  activity-aware: " << fmt(100.0 * a.awake_steps / std::max(1.0, p.size() * static_cast<double>(system_.steps())), 3)
      << "% of the particle-steps integrated, " << a.skipped_steps << " idle steps passed over, " << a.wakes
      << " wake-ups, " << a.late_wakes << " late\n";
  }
  if (!energy_.rows.empty()) {
    const auto& last = energy_.rows.back();
    o << "  at the end: E/E0 = " << fmt(last[1]) << ", R/R0 = " << fmt(last[2]) << ", R/E = " << fmt(last[5]) << ", "
      << fmt(last[7]) << " collisions per particle\n";
    o << "  fitted over the last decade [" << fmt(0.1 * end) << ", " << fmt(end) << "] s: E ~ t^(" << fmt(fe.exponent)
      << " +- " << fmt(fe.error, 2) << "), R ~ t^(" << fmt(fr.exponent) << " +- " << fmt(fr.error, 2) << ")  ("
      << fe.points << " samples; paper: E -5/3 weak, about -1.2 strong damping; R -2)\n";
    // How the exponent drifts: a crossover (to t^-1, say) shows as local
    // exponents that change from one half-decade to the next.
    std::ostringstream local;
    int windows = 0;
    for (int k = 0; k < 4; ++k) {
      const double hi = end * std::pow(10.0, -0.5 * k), lo = hi / std::sqrt(10.0);
      const PowerLaw w = fit_power_law(energy_, 1, lo, hi);
      if (w.points < 3) break;
      local << (windows++ ? ", " : "") << "[" << fmt(lo, 3) << ", " << fmt(hi, 3) << "] s " << fmt(w.exponent, 3) << " +- "
            << fmt(w.error, 1);
    }
    if (windows > 0) o << "  E's exponent by half-decade, latest first: " << local.str() << "\n";
  }
  if (!decade_t_.empty()) {
    o << "  first sample with E/E0 <= ";
    for (std::size_t k = 0; k < decade_t_.size(); ++k)
      o << (k ? ", " : "") << "1e-" << k + 1 << " at t = " << fmt(decade_t_[k]) << " s (" << fmt(decade_wall_[k], 3)
        << " s of wall time)";
    o << "\n";
  }
  if (!clusters_.rows.empty()) {
    const auto& c = clusters_.rows.back();
    o << "  clusters at the end: " << c[1] << " of 2 or more, largest " << c[2] << ", " << fmt(100.0 * c[4], 3)
      << "% of the particles in clusters\n";
  }
  if (!nematic_.rows.empty()) o << "  S (nematic order at contact) at the end: " << fmt(nematic_.rows.back()[1]) << "\n";
  if (done_ && next_snapshot_ < scene_.snapshot_times.size())
    o << "  stopped at E/E0 < " << scene_.end_energy_ratio << " before " << scene_.snapshot_times.size() - next_snapshot_
      << " snapshot time(s)\n";
  if (!missing_.empty()) {
    o << "  INCOMPLETE: " << missing_.size() << " output(s) could not be written:\n";
    for (const std::string& m : missing_) o << "    " << m << "\n";
  }
  return o.str();
}

void CoolingRun::mark_stopped(const std::string& why) {
  folder_.write("stopped.txt", why + "\n");
  folder_.set_state("stopped");
}

std::string CoolingRun::status(const fs::path& out) {
  const auto m = files::Manifest::read(out);
  if (!m) {
    if (fs::exists(out / kCheckpoint))
      throw InvalidArgument("--out '" + out.string() + "' has a checkpoint.bin but no " + files::kManifestName +
                            ": it was not written by this polydem-run");
    throw InvalidArgument("--out '" + out.string() + "': no run there (no " + files::kManifestName + ")");
  }
  if (m->kind != files::FolderKind::run) throw InvalidArgument("--out '" + out.string() + "' holds a sweep, not a run");
  if (m->state == "finished" || m->state == "incomplete") {
    std::ifstream f(out / "summary.txt");
    std::ostringstream o;
    o << "the run in " << out.string() << "/ is finished" << (m->state == "incomplete" ? " (some outputs are missing)" : "")
      << "; its summary.txt:\n"
      << f.rdbuf();
    return o.str();
  }
  const bool running = files::folder_locked(out);
  if (!fs::exists(out / kCheckpoint) && !fs::exists(out / kCheckpointPrev)) {
    if (running)
      return "the run in " + out.string() + "/ is running now and has written no checkpoint yet (the first comes after "
             "run.checkpoint_every seconds of wall time)\n";
    throw InvalidArgument("--out '" + out.string() + "': the run there stopped before its first checkpoint: nothing to "
                          "resume; --force starts it again");
  }
  // Read-only: no lock taken, nothing written. A checkpoint is renamed into
  // place whole, so a running run's latest one is read whole.
  CoolingRun r = resume(files::OutputFolder::read_only(out), 0);
  --r.resumed_;  // reading a checkpoint for its status is not a resume
  return std::string("status of the run in ") + out.string() + "/ (" +
         (running ? "running now" : m->state == "stopped" ? "stopped by its guard" : "not running: stopped or killed") +
         "), at its last checkpoint:\n" + r.summary();
}

void CoolingRun::finish() {
  folder_.write("energy.csv", energy_.to_csv());
  if (scene_.observes(Observable::clusters)) folder_.write("clusters.csv", clusters_.to_csv());
  if (scene_.observes(Observable::nematic)) folder_.write("nematic.csv", nematic_.to_csv());
  missing_.clear();
  auto plot = [&](const std::string& file, const std::string& script) {
    const std::string why = folder_.plot(file, script);
    if (!why.empty()) missing_.push_back(file + ".png: " + why);
  };
  const double end = energy_.rows.empty() ? 1.0 : energy_.rows.back()[0];
  const PowerLaw fe = fit_power_law(energy_, 1, 0.1 * end, end), fr = fit_power_law(energy_, 2, 0.1 * end, end);
  const std::string name = files::gnuplot_string(scene_.name);
  const std::string title = "set title " + name + " noenhanced\n";
  const std::string csv = "set datafile separator ','\n";
  {
    std::ostringstream g;
    g << csv << title << "set logscale xy\nset format y '10^{%L}'\nset xlabel 't [s]'\nset ylabel 'energy / initial'\n"
      << "set key bottom left\nset samples 200\nt0 = " << 0.1 * end << "\nT = " << end << "\n";
    auto line = [&](const char* name, const PowerLaw& f) {
      if (std::isfinite(f.exponent)) g << name << "(x) = x >= t0 ? " << f.prefactor << " * x**(" << f.exponent << ") : 1/0\n";
      else g << name << "(x) = 1/0\n";
    };
    line("fe", fe);
    line("fr", fr);
    g
      << "plot 'energy.csv' every ::2 using 1:2 with linespoints pt 7 ps 0.5 title 'E/E_0 (translation)', "
      << "'' every ::2 using 1:3 with linespoints pt 5 ps 0.5 title 'R/R_0 (rotation)', "
      << "fe(x) lw 2 lc rgb 'black' title 'fit t^{" << fmt(fe.exponent, 3) << "}', "
      << "fr(x) lw 2 dt 2 lc rgb 'black' title 'fit t^{" << fmt(fr.exponent, 3) << "}'\n";
    plot("energy", g.str());
  }
  std::vector<std::string> tags;
  for (std::size_t k = 0; k < next_snapshot_; ++k) tags.push_back(time_tag(scene_.snapshot_times[k]));
  if (scene_.observes(Observable::speeds) && !tags.empty()) {
    std::ostringstream g;
    g << csv << title << "set xlabel 'c = v / <v>'\nset ylabel 'P(c)'\nset key top right\nset multiplot\n"
      << "plot ";
    for (const std::string& t : tags) g << "'speeds_" << t << ".csv' every ::1 using 1:2 with linespoints pt 7 ps 0.5 title '" << t << "', ";
    g << "(pi/2)*x*exp(-pi*x*x/4) lw 2 lc rgb 'black' title '2D Maxwellian'\n"
      << "set origin 0.45,0.35\nset size 0.5,0.45\nset logscale y\nset xrange [1.5:4]\nunset title\nunset key\nset xlabel ''\nset ylabel ''\nplot ";
    for (const std::string& t : tags) g << "'speeds_" << t << ".csv' every ::1 using 1:($2 > 0 ? $2 : 1/0) with points pt 7 ps 0.5, ";
    g << "(pi/2)*x*exp(-pi*x*x/4) lw 2 lc rgb 'black'\nunset multiplot\n";
    plot("speeds", g.str());
  }
  if (scene_.observes(Observable::structure) && !tags.empty()) {
    std::ostringstream g;
    g << csv << "set multiplot layout 2,1 title " << name << " noenhanced\nset xlabel 'r [m]'\nset ylabel 'G(r)'\nplot ";
    for (const std::string& t : tags) g << "'structure_" << t << ".csv' every ::1 using 1:2 with lines title '" << t << "', ";
    g << "\nset ylabel 'Q(r)'\nset yrange [-1.05:1.05]\nplot ";
    for (const std::string& t : tags) g << "'structure_" << t << ".csv' every ::1 using 1:($4 > 0 ? $3 : 1/0) with linespoints pt 7 ps 0.3 title '" << t << "', ";
    g << "\nunset multiplot\n";
    plot("structure", g.str());
  }
  if (scene_.observes(Observable::nematic)) {
    std::ostringstream g;
    g << csv << title << "set logscale x\nset xlabel 't [s]'\nset ylabel 'S(t)'\nset yrange [-0.1:1.05]\n"
      << "plot 'nematic.csv' every ::2 using 1:2 with linespoints pt 7 ps 0.5 title 'S (nematic order at contact)', "
      << "'' every ::2 using 1:3 with lines title 'fraction of particles in contact'\n";
    plot("nematic", g.str());
  }
  if (scene_.observes(Observable::clusters)) {
    std::ostringstream g;
    g << csv << title << "set logscale x\nset xlabel 't [s]'\nset ylabel 'particles'\nset y2label 'fraction in clusters'\nset y2tics\nset ytics nomirror\n"
      << "plot 'clusters.csv' every ::2 using 1:3 with linespoints pt 7 ps 0.5 title 'largest cluster', "
      << "'' every ::2 using 1:2 with linespoints pt 5 ps 0.5 title 'clusters of 2 or more', "
      << "'' every ::2 using 1:5 axes x1y2 with lines title 'fraction in clusters'\n";
    plot("clusters", g.str());
  }
  // The summary marks a finished run; it names what could not be written.
  folder_.write("summary.txt", summary());
  folder_.set_state(missing_.empty() ? "finished" : "incomplete");
  for (const char* name : {kCheckpoint, kCheckpointPrev, kCheckpointNext, "stopped.txt"}) folder_.remove(name);
  folder_.drop_replaced();
}

}  // namespace polydem::run
