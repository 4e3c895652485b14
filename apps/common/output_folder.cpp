#include "output_folder.hpp"

#include "files.hpp"
#include "polydem/core/build_info.hpp"
#include "polydem/core/error.hpp"
#include "polydem/exec/thread_pool.hpp"

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstring>
#include <ctime>
#include <cstdlib>
#include <fstream>
#include <random>
#include <sstream>
#include <stdexcept>

namespace polydem::files {

namespace {

const char* kind_name(FolderKind k) { return k == FolderKind::run ? "run" : "sweep"; }

// A listed name must stay inside the folder: relative, no "..", no empty or
// "." parts (a damaged or hand-made manifest must not reach outside).
bool safe_name(const std::string& name) {
  if (name.empty() || name.front() == '/' || name.size() > 4096) return false;
  for (const char c : name)
    if (static_cast<unsigned char>(c) < 0x20) return false;
  std::size_t start = 0;
  while (start <= name.size()) {
    const std::size_t end = std::min(name.find('/', start), name.size());
    const std::string part = name.substr(start, end - start);
    if (part.empty() || part == "." || part == "..") return false;
    start = end + 1;
  }
  return true;
}

std::uint64_t fresh_id() {
  std::random_device rd;
  const auto now = static_cast<std::uint64_t>(std::chrono::steady_clock::now().time_since_epoch().count());
  std::uint64_t id = (static_cast<std::uint64_t>(rd()) << 32) ^ rd() ^ now ^ (static_cast<std::uint64_t>(::getpid()) << 17);
  return id ? id : 1;
}

// Folders that are never an output folder, whatever they hold.
std::string forbidden(const fs::path& canonical) {
  if (canonical == canonical.root_path()) return "the filesystem root";
  for (const char* var : {"HOME"})
    if (const char* home = std::getenv(var); home && *home) {
      std::error_code ec;
      if (fs::equivalent(canonical, fs::path(home), ec)) return "the home folder";
    }
  for (const char* sys : {"/bin", "/boot", "/dev", "/etc", "/home", "/lib", "/lib64", "/proc", "/root", "/run", "/sbin",
                          "/srv", "/sys", "/tmp", "/usr", "/var", "/opt", "/mnt", "/media"})
    if (canonical == fs::path(sys)) return "a system folder";
  std::error_code ec;
  if (fs::exists(canonical / ".git", ec)) return "the top of a source checkout (it holds .git)";
  return "";
}

// Deletes what polydem moved into the aside folder (its own manifest says
// what), then the folder if that left it empty: anything else put there stays.
void empty_aside(const fs::path& aside) {
  std::error_code ec;
  const auto moved = Manifest::read(aside);
  if (!moved) return;
  for (const std::string& name : moved->files) fs::remove(aside / name, ec);
  fs::remove(aside / kManifestName, ec);
  fs::remove(aside, ec);
}

bool holds_only_ours(const fs::path& dir) {
  for (const auto& e : fs::directory_iterator(dir)) {
    const std::string name = e.path().filename().string();
    if (name != kLockName) return false;
  }
  return true;
}

}  // namespace

std::uint64_t fnv1a(const void* data, std::size_t size, std::uint64_t h) {
  const auto* p = static_cast<const unsigned char*>(data);
  for (std::size_t k = 0; k < size; ++k) {
    h ^= p[k];
    h *= 0x100000001b3ull;
  }
  return h;
}

std::string hex(std::uint64_t v) {
  char b[17];
  std::snprintf(b, sizeof b, "%016llx", static_cast<unsigned long long>(v));
  return b;
}

std::string Manifest::text() const {
  std::ostringstream o;
  o << "# Written by polydem: the files polydem wrote into this folder. polydem-run --force replaces\n"
       "# only these; files not named here are never touched. Do not edit.\n"
    << "format = 2\nkind = " << kind_name(kind) << "\nsweep_member = " << (sweep_member ? "yes" : "no")
    << "\nrun_id = " << hex(run_id) << "\nscene_hash = " << hex(scene_hash) << "\nstate = " << state << "\n";
  for (const std::string& f : files) o << "file = " << f << "\n";
  for (const std::string& p : provenance) o << "provenance = " << p << "\n";
  return o.str();
}

std::optional<Manifest> Manifest::read(const fs::path& dir) {
  const fs::path path = dir / kManifestName;
  std::error_code ec;
  if (!fs::exists(path, ec)) return std::nullopt;
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InvalidArgument("'" + path.string() + "' cannot be read");
  Manifest m;
  std::string line;
  int number = 0;
  bool format = false, kind = false;
  auto damaged = [&](const std::string& what) {
    throw InvalidArgument("'" + path.string() + "' is damaged (line " + std::to_string(number) + ": " + what +
                          "); polydem leaves the folder as it is: remove the folder yourself, or use another --out");
  };
  auto parse_hex = [&](const std::string& v) {
    char* end = nullptr;
    const unsigned long long x = std::strtoull(v.c_str(), &end, 16);
    if (v.size() != 16 || *end) damaged("expected 16 hex digits");
    return static_cast<std::uint64_t>(x);
  };
  while (std::getline(in, line)) {
    ++number;
    if (line.empty() || line[0] == '#') continue;
    const std::size_t eq = line.find(" = ");
    if (eq == std::string::npos) damaged("expected 'key = value'");
    const std::string key = line.substr(0, eq), value = line.substr(eq + 3);
    if (key == "format") {
      if (value != "1" && value != "2") damaged("format " + value + " is not known to this polydem");
      format = true;
    } else if (key == "kind") {
      if (value != "run" && value != "sweep") damaged("kind must be run or sweep");
      m.kind = value == "run" ? FolderKind::run : FolderKind::sweep;
      kind = true;
    } else if (key == "sweep_member") {
      if (value != "yes" && value != "no") damaged("sweep_member must be yes or no");
      m.sweep_member = value == "yes";
    } else if (key == "run_id") {
      m.run_id = parse_hex(value);
    } else if (key == "scene_hash") {
      m.scene_hash = parse_hex(value);
    } else if (key == "state") {
      if (value != "running" && value != "stopped" && value != "finished" && value != "incomplete")
        damaged("unknown state '" + value + "'");
      m.state = value;
    } else if (key == "file") {
      if (!safe_name(value)) damaged("file name '" + printable(value) + "' points outside the folder");
      m.files.insert(value);
    } else if (key == "provenance") {
      m.provenance.push_back(printable(value));
    } else {
      damaged("unknown key '" + printable(key) + "'");
    }
  }
  if (!format || !kind) damaged("no format or kind line");
  return m;
}

bool folder_locked(const fs::path& dir) {
  const int fd = ::open((dir / kLockName).c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) return false;
  const bool held = ::flock(fd, LOCK_SH | LOCK_NB) != 0;
  ::close(fd);
  return held;
}

OutputFolder OutputFolder::claim(const fs::path& dir, FolderKind kind, Claim how, const std::string& program,
                                 const std::string& option) {
  const std::string where = option + " '" + printable(dir.string()) + "'";
  std::error_code ec;
  if (dir.empty()) throw InvalidArgument(option + ": empty folder name");
  if (fs::exists(dir, ec) && !fs::is_directory(dir, ec))
    throw InvalidArgument(where + ": cannot create the folder (a file of that name exists)");
  if (const fs::path c = fs::weakly_canonical(fs::absolute(dir, ec), ec); !ec) {
    const std::string why = forbidden(c);
    if (!why.empty())
      throw InvalidArgument(where + " is " + why + ", which polydem never writes into; give a new folder, e.g. " + option +
                            " results");
    // Not inside another run's or sweep's folder (its --force, resume and
    // averages would meet a stranger's files); a sweep's members live in the
    // sweep's own folder. (A folder with a manifest of its own is judged by
    // it below.)
    const bool own_manifest = fs::exists(c / kManifestName, ec);
    for (fs::path a = c.parent_path(); !own_manifest && !a.empty(); a = a.parent_path()) {
      if (fs::exists(a / kManifestName, ec)) {
        std::optional<Manifest> outer;
        try {
          outer = Manifest::read(a);
        } catch (const InvalidArgument&) {
        }
        const bool own_member = how == Claim::member && outer && outer->kind == FolderKind::sweep;
        if (!own_member)
          throw InvalidArgument(where + " is inside '" + printable(a.string()) + "', the folder of " +
                                (outer ? (outer->kind == FolderKind::run ? "a run (polydem-run)" : "a sweep (polydem-sweep)")
                                       : "a polydem program") +
                                ": polydem writes one program's results per folder tree; give a folder outside it");
        break;
      }
      if (a == a.root_path()) break;
    }
  }
  // Nothing is created in a folder that polydem does not own: it is checked
  // before the lock file is made, and again once the lock is held.
  std::optional<Manifest> found = Manifest::read(dir);
  if (how == Claim::resume && !found)
    throw InvalidArgument(where + ": no run to resume there (no " + std::string(kManifestName) +
                          ", so no checkpoint to resume from)");
  auto refuse_foreign = [&] {
    if (!found && fs::is_directory(dir, ec) && !holds_only_ours(dir))
      throw InvalidArgument(where + " is not empty and has no " + std::string(kManifestName) +
                            ", so polydem did not write it; polydem writes only into a new or empty folder or one it "
                            "made (it never replaces files it did not write): give a new folder");
  };
  refuse_foreign();
  fs::create_directories(dir, ec);
  if (ec || !fs::is_directory(dir))
    throw InvalidArgument(where + ": cannot create the folder (" + (ec ? ec.message() : "not a folder") + ")");
  if (::access(dir.c_str(), W_OK) != 0) throw InvalidArgument(where + ": the folder is not writable");

  OutputFolder f;
  f.dir_ = dir;
  f.lock_fd_ = ::open((dir / kLockName).c_str(), O_RDWR | O_CREAT | O_CLOEXEC | O_NOFOLLOW, 0644);
  if (f.lock_fd_ < 0)
    throw InvalidArgument(where + ": cannot create its lock file " + std::string(kLockName) + " (" + std::strerror(errno) +
                          (errno == ELOOP ? ": it is a link, and polydem does not follow links for its lock" : "") + ")");
  if (::flock(f.lock_fd_, LOCK_EX | LOCK_NB) != 0)
    throw InvalidArgument(where + ": another polydem program is writing into this folder now (it holds " +
                          std::string(kLockName) + "); wait for it to end, or give another folder");
  found = Manifest::read(dir);  // under the lock: what a finished writer left
  refuse_foreign();

  const std::string what = kind_name(kind);
  if (found) {
    const Manifest& m = *found;
    if (m.kind != kind)
      throw InvalidArgument(where + " holds a " + std::string(kind_name(m.kind)) + " (" +
                            (m.kind == FolderKind::run ? "polydem-run" : "polydem-sweep") + "), not a " + what + ": " +
                            program + " does not write into it; give another folder");
    if (m.sweep_member && how != Claim::member)
      throw InvalidArgument(where + " is a member of a sweep (the folder above it): polydem-sweep resumes it; " + program +
                            " does not write into it (--status can read it)");
    switch (how) {
      case Claim::fresh:
        throw InvalidArgument(where + " already holds results of a " + what + " (state: " + m.state + "); use --force to "
                              "replace them, --resume to continue a stopped run, or another folder");
      case Claim::resume:
        if (m.state == "finished" || m.state == "incomplete")
          throw InvalidArgument(where + ": the " + what + " there is finished" +
                                (m.state == "incomplete" ? " (some outputs could not be written)" : "") +
                                "; see its summary.txt. Nothing to resume; --force runs it again");
        f.manifest_ = m;
        break;
      case Claim::reuse:
      case Claim::member:
        f.manifest_ = m;
        break;
      case Claim::replace: {
        // The newest complete results go aside (renamed, not deleted) until
        // the new run has written its own. If the folder holds an unfinished
        // run and an aside set already, the aside set is the newest complete
        // one: it stays, and the unfinished run's files go.
        const fs::path aside = dir / kAsideName;
        const bool complete = m.state == "finished" || m.state == "incomplete";
        const bool keep_aside = !complete && m.files.count(kAsideName) && Manifest::read(aside);
        std::set<std::string> listed;
        for (const std::string& name : m.files) {
          if (name == kManifestName || name == kLockName || name == kAsideName) continue;
          for (const std::string& file : {name, name + ".partial"}) {
            if (!fs::exists(dir / file, ec) && !fs::is_symlink(dir / file, ec)) continue;
            if (fs::is_directory(fs::symlink_status(dir / file, ec))) continue;
            listed.insert(file);
          }
        }
        // An aside set of this very run: an earlier --force was stopped while
        // moving it; the rest joins it.
        const auto prior = Manifest::read(aside);
        const bool same_run = complete && prior && prior->run_id == m.run_id;
        if (keep_aside) {
          for (const std::string& file : listed) fs::remove(dir / file, ec);
        } else {
          if (!same_run) empty_aside(aside);
          if (fs::exists(aside, ec) && !same_run)
            throw InvalidArgument(where + ": " + std::string(kAsideName) + " holds files polydem did not put there; move "
                                  "them out of it first");
          if (!same_run) fs::create_directory(aside, ec);
          if (ec) throw InvalidArgument(where + ": cannot make " + std::string(kAsideName) + " (" + ec.message() + ")");
          // What goes aside is listed there before it moves, so that a kill
          // half way leaves a set the next --force can complete.
          Manifest moved = m;
          moved.files = listed;
          if (same_run) moved.files.insert(prior->files.begin(), prior->files.end());
          write_atomically(aside / kManifestName, moved.text());
          for (const std::string& file : listed) {
            fs::create_directories((aside / file).parent_path(), ec);
            fs::rename(dir / file, aside / file, ec);
            if (ec) throw InvalidArgument(where + ": cannot move '" + printable(file) + "' aside (" + ec.message() + ")");
          }
        }
        f.manifest_.run_id = fresh_id();
        f.manifest_.files = {kAsideName};
        break;
      }
    }
  } else {
    f.manifest_.run_id = fresh_id();
    if (how == Claim::resume)
      throw InvalidArgument(where + ": no " + what + " to resume there (no " + std::string(kManifestName) + ")");
  }
  f.manifest_.kind = kind;
  f.manifest_.sweep_member = how == Claim::member;
  f.manifest_.files.insert(kManifestName);
  f.manifest_.files.insert(kLockName);
  // A sweep's folder and its members keep the state they were found in
  // (finished members are not rerun); everything else runs now.
  if (!found || (how != Claim::reuse && how != Claim::member)) f.manifest_.state = "running";
  f.save();
  return f;
}

OutputFolder OutputFolder::read_only(const fs::path& dir) {
  OutputFolder f;
  f.dir_ = dir;
  const auto m = Manifest::read(dir);
  if (!m) throw InvalidArgument("'" + dir.string() + "': no " + std::string(kManifestName) + ", not a polydem folder");
  f.manifest_ = *m;
  f.read_only_ = true;
  return f;
}

OutputFolder::OutputFolder(OutputFolder&& o) noexcept
    : dir_(std::move(o.dir_)), manifest_(std::move(o.manifest_)), lock_fd_(o.lock_fd_), read_only_(o.read_only_) {
  o.lock_fd_ = -1;
}

OutputFolder& OutputFolder::operator=(OutputFolder&& o) noexcept {
  if (this != &o) {
    if (lock_fd_ >= 0) ::close(lock_fd_);
    dir_ = std::move(o.dir_);
    manifest_ = std::move(o.manifest_);
    lock_fd_ = o.lock_fd_;
    read_only_ = o.read_only_;
    o.lock_fd_ = -1;
  }
  return *this;
}

OutputFolder::~OutputFolder() {
  if (lock_fd_ >= 0) ::close(lock_fd_);  // releases the flock
}

void OutputFolder::save() {
  if (read_only_) throw std::logic_error("OutputFolder: a read-only folder cannot be written");
  write_atomically(dir_ / kManifestName, manifest_.text());
}

void OutputFolder::record(const std::string& name) {
  if (manifest_.files.insert(name).second) save();
}

void OutputFolder::write(const std::string& name, const std::string& text) {
  if (read_only_) throw std::logic_error("OutputFolder: a read-only folder cannot be written");
  record(name);
  const fs::path parent = (dir_ / name).parent_path();
  std::error_code ec;
  if (parent != dir_) fs::create_directories(parent, ec);
  write_atomically(dir_ / name, text);
}

std::string OutputFolder::plot(const std::string& name, const std::string& script) {
  if (read_only_) throw std::logic_error("OutputFolder: a read-only folder cannot be written");
  bool added = false;
  for (const std::string& f : {name + ".gp", name + ".png", name + ".gp.log"}) added |= manifest_.files.insert(f).second;
  if (added) save();
  return files::plot(dir_, name, script);
}

std::string OutputFolder::movie(const std::string& name, const std::vector<std::string>& pngs, double seconds) {
  if (read_only_) throw std::logic_error("OutputFolder: a read-only folder cannot be written");
  bool added = false;
  for (const std::string& f : {name + ".ffconcat", name + ".mp4", name + ".ffmpeg.log"}) added |= manifest_.files.insert(f).second;
  if (added) save();
  return files::movie(dir_, name, pngs, seconds);
}

void OutputFolder::set_state(const std::string& state) {
  if (manifest_.state == state) return;
  manifest_.state = state;
  save();
}

void OutputFolder::set_identity(std::uint64_t scene_hash) {
  if (manifest_.scene_hash == scene_hash) return;
  manifest_.scene_hash = scene_hash;
  save();
}

void OutputFolder::add_provenance(const std::string& line) {
  manifest_.provenance.push_back(printable(line));
  save();
}

std::string provenance_line(const std::string& event, const std::string& details) {
  char when[32];
  const std::time_t now = std::time(nullptr);
  std::tm utc{};
  gmtime_r(&now, &utc);
  std::strftime(when, sizeof when, "%Y-%m-%dT%H:%M:%SZ", &utc);
  return event + " " + when + " by " + build_line() + "; " + cores_text() + ", " + details;
}

void OutputFolder::remove(const std::string& name) {
  std::error_code ec;
  fs::remove(dir_ / name, ec);
  if (manifest_.files.erase(name)) save();
}

void OutputFolder::clear_results() {
  std::error_code ec;
  std::set<std::string> keep{kManifestName, kLockName};
  for (const std::string& name : manifest_.files) {
    if (keep.count(name) || name == kAsideName) continue;
    if (fs::is_directory(fs::symlink_status(dir_ / name, ec))) continue;
    fs::remove(dir_ / name, ec);
    fs::remove(dir_ / (name + ".partial"), ec);
  }
  for (const std::string& name : manifest_.files)
    if (name == kAsideName) keep.insert(name);
  manifest_.files = keep;
  manifest_.provenance.clear();  // it spoke of the results just deleted
  save();
}

void OutputFolder::drop_replaced() {
  if (!manifest_.files.count(kAsideName)) return;
  empty_aside(dir_ / kAsideName);
  manifest_.files.erase(kAsideName);
  save();
}

}  // namespace polydem::files
