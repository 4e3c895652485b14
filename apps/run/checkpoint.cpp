// CoolingRun's checkpoints: the format (a header that proves the file's
// contents and run, then the scene, the counters, the series and the
// System's state), writing two generations, resuming, and --status.
#include "cooling_run.hpp"
#include "run_detail.hpp"

#include "polydem/core/binary_io.hpp"
#include "polydem/scene/scene_file.hpp"
#include "polydem/scene/state_file.hpp"

#include <cstdio>
#include <fstream>
#include <optional>
#include <sstream>

namespace polydem::run {

using namespace detail;

namespace {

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

}  // namespace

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
  return resume(std::move(folder), threads, [](const Scene&, System system) { return std::make_unique<Gas>(std::move(system)); });
}

CoolingRun CoolingRun::resume(files::OutputFolder folder, int threads, const GasMaker& make) {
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
  CoolingRun r(scene, std::move(folder), nullptr, Restored{});
  System system = build_system(scene);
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
  std::optional<GsdMark> mark;
  if (r.scene_.trajectory_frames > 0) {
    GsdMark m;
    binary::get(in, r.next_frame_);
    binary::get(in, r.frame_step_);
    for (std::uint64_t* v : {&m.file_size, &m.frames, &m.entries, &m.index_location, &m.index_capacity}) binary::get(in, *v);
    if (r.next_frame_ < 0 || r.next_frame_ > r.scene_.trajectory_frames + 1 || m.frames > m.entries)
      throw InvalidArgument("'" + (dir / kCheckpoint).string() + "' is corrupted (trajectory counters out of range)");
    mark = m;
  }
  system.load_state(in);
  std::uint64_t magic = 0;
  binary::get(in, magic);
  if (magic != kRunMagic) throw InvalidArgument("'" + (dir / kCheckpoint).string() + "' is corrupted (bad end marker)");
  if (r.next_sample_ < 0 || r.next_sample_ > r.scene_.samples + 1 || r.next_snapshot_ > r.scene_.snapshot_times.size())
    throw InvalidArgument("'" + (dir / kCheckpoint).string() + "' is corrupted (sample counters out of range)");
  r.gas_ = make(r.scene_, std::move(system));
  if (!r.folder_.read_only()) {
    if (mark) {
      // trajectory.gsd cut back to where it stood at the checkpoint: the
      // frames written since are written again, none twice.
      try {
        r.trajectory_.emplace(GsdWriter::reopen(dir / kTrajectoryFile, Trajectory::names(r.scene_.trajectory_double), *mark),
                              r.scene_.trajectory_double);
      } catch (const std::runtime_error& e) {
        throw InvalidArgument(std::string(e.what()) + "; the run cannot continue its trajectory: start it again (--force)");
      }
    }
    r.folder_.set_identity(file->scene_hash);
    if (!fs::exists(toml_path) || threads > 0) r.folder_.write("scene.toml", scene_file_text(r.scene_));
    r.record_provenance("resumed");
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
  if (scene_.trajectory_frames > 0) {  // where trajectory.gsd stood (a scene without one has nothing here)
    const GsdMark m = trajectory_->mark();
    binary::put(o, next_frame_);
    binary::put(o, frame_step_);
    for (const std::uint64_t v : {m.file_size, m.frames, m.entries, m.index_location, m.index_capacity}) binary::put(o, v);
  }
  gas_->save_state(o);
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

}  // namespace polydem::run
