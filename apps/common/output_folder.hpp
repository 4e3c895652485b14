// An output folder that polydem owns: a manifest (polydem-manifest.txt)
// names every file a program wrote there, and a lock (.polydem.lock, flock)
// is held for as long as the program writes. So:
//  - a folder is written only when it is new, empty, or already polydem's;
//  - --force (replace) touches only files the manifest names, and moves them
//    aside into .polydem-replaced/ until the new results exist;
//  - two programs never write into one folder at once;
//  - a run folder and a sweep folder refuse each other's programs.
// The promises are written out for users in docs/OUTPUT_FOLDERS.md.
#pragma once

#include <cstdint>
#include <filesystem>
#include <optional>
#include <set>
#include <string>
#include <vector>

namespace polydem::files {

namespace fs = std::filesystem;

enum class FolderKind { run, sweep };

/// The manifest's contents. `files` are names relative to the folder.
struct Manifest {
  FolderKind kind = FolderKind::run;
  bool sweep_member = false;   ///< a run folder that belongs to a sweep
  std::uint64_t run_id = 0;    ///< random, drawn when the folder's run started
  std::uint64_t scene_hash = 0;  ///< identity of what it runs (0: not yet known)
  std::string state = "running";  ///< running, stopped, finished, incomplete
  std::set<std::string> files;
  /// Which polydem wrote the folder: one line per start and resume
  /// (provenance_line()), oldest first.
  std::vector<std::string> provenance;

  std::string text() const;
  /// Reads DIR/polydem-manifest.txt; nullopt when absent; throws
  /// InvalidArgument naming the line when it is damaged.
  static std::optional<Manifest> read(const fs::path& dir);
};

inline constexpr const char* kManifestName = "polydem-manifest.txt";
inline constexpr const char* kLockName = ".polydem.lock";
inline constexpr const char* kAsideName = ".polydem-replaced";

/// True while some process holds the folder's lock (reads only).
bool folder_locked(const fs::path& dir);

class OutputFolder {
 public:
  enum class Claim {
    fresh,    ///< a new run: the folder must be new, empty or hold nothing yet
    replace,  ///< --force: a folder of the same kind; its listed files go aside
    resume,   ///< continue the unfinished run or sweep in the folder
    reuse,    ///< a sweep's folder: fresh, or continued as found (any state)
    member,   ///< a sweep's member folder: as reuse, and marked as the sweep's
  };

  /// Claims `dir` for `program` (named in messages, as is `option`, the
  /// command-line option that named the folder). Throws InvalidArgument with
  /// what is wrong and what to do.
  static OutputFolder claim(const fs::path& dir, FolderKind kind, Claim how, const std::string& program,
                            const std::string& option = "--out");

  /// The folder as it is, to read (polydem-run --status): no lock, and
  /// every method that would write throws.
  static OutputFolder read_only(const fs::path& dir);
  bool read_only() const { return read_only_; }

  OutputFolder(OutputFolder&& o) noexcept;
  OutputFolder& operator=(OutputFolder&& o) noexcept;
  OutputFolder(const OutputFolder&) = delete;
  OutputFolder& operator=(const OutputFolder&) = delete;
  ~OutputFolder();

  const fs::path& path() const { return dir_; }
  const Manifest& manifest() const { return manifest_; }

  /// Names `name` (relative) as written by polydem, before it is written.
  void record(const std::string& name);
  /// Records and writes `name` atomically.
  void write(const std::string& name, const std::string& text);
  /// Runs gnuplot (files::plot) and records its files; "" or why it failed.
  std::string plot(const std::string& name, const std::string& script);
  /// Runs ffmpeg (files::movie) and records its files; "" or why not.
  std::string movie(const std::string& name, const std::vector<std::string>& pngs, double seconds);
  void set_state(const std::string& state);
  void set_identity(std::uint64_t scene_hash);
  /// Appends a line to the manifest's provenance (provenance_line()).
  void add_provenance(const std::string& line);
  /// Removes `name` (when listed) from the folder and the manifest.
  void remove(const std::string& name);
  /// Deletes every listed file but the manifest and the lock (a member that
  /// starts again); files the manifest does not name are kept.
  void clear_results();
  /// The new results exist: the old ones moved aside by `replace` go.
  void drop_replaced();

 private:
  OutputFolder() = default;
  void save();

  fs::path dir_;
  Manifest manifest_;
  int lock_fd_ = -1;
  bool read_only_ = false;
};

/// FNV-1a, 64 bits: checksums and identities (not for security).
std::uint64_t fnv1a(const void* data, std::size_t size, std::uint64_t h = 0xcbf29ce484222325ull);
inline std::uint64_t fnv1a(const std::string& s) { return fnv1a(s.data(), s.size()); }

std::string hex(std::uint64_t v);

/// "<event> <UTC date> by <build_line()>; <usable cores> cores, <details>":
/// a line of a folder's provenance (which polydem did what, when, where).
std::string provenance_line(const std::string& event, const std::string& details);

}  // namespace polydem::files
