#include "files.hpp"

#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <iterator>
#include <stdexcept>

extern char** environ;

namespace polydem::files {

void write_atomically(const fs::path& path, const std::string& text) {
  const fs::path tmp = path.string() + ".partial";
  if (fault_injected(path.filename().string()))
    throw std::runtime_error("writing '" + path.string() + "' failed (disk full? [POLYDEM_FAIL_OUTPUT]); the previous version is kept");
  // Only regular files are replaced (renaming over /dev/full would replace
  // the device), and a stale NAME.partial, a link included, is removed
  // rather than written through.
  std::error_code st;
  const auto status = fs::symlink_status(path, st);
  if (!st && fs::exists(status) && !fs::is_regular_file(status) && !fs::is_symlink(status))
    throw std::runtime_error("cannot write '" + path.string() + "': it is not a regular file (a folder or device)");
  if (!st && fs::is_symlink(status) && !fs::is_regular_file(fs::status(path, st)))
    throw std::runtime_error("cannot write '" + path.string() + "': it is a link to something other than a regular file");
  fs::remove(tmp, st);
  {
    std::ofstream f(tmp, std::ios::binary | std::ios::trunc);
    if (!f) throw std::runtime_error("cannot write '" + path.string() + "' (folder missing or not writable?)");
    f << text;
    f.flush();
    if (!f) {
      f.close();
      std::error_code ec;
      fs::remove(tmp, ec);
      throw std::runtime_error("writing '" + path.string() + "' failed (disk full?); the previous version is kept");
    }
  }
  std::error_code ec;
  fs::rename(tmp, path, ec);
  if (ec) {
    std::error_code ignored;
    fs::remove(tmp, ignored);
    throw std::runtime_error("cannot rename '" + tmp.string() + "' to '" + path.string() + "': " + ec.message());
  }
}

int run_program(const std::vector<std::string>& argv, const fs::path& cwd, const fs::path& stderr_file) {
  if (argv.empty()) return 127;
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, STDIN_FILENO, "/dev/null", O_RDONLY, 0);
  posix_spawn_file_actions_addopen(&actions, STDOUT_FILENO, "/dev/null", O_WRONLY, 0);
  const std::string err = stderr_file.empty() ? std::string("/dev/null") : stderr_file.string();
  posix_spawn_file_actions_addopen(&actions, STDERR_FILENO, err.c_str(), O_WRONLY | O_CREAT | O_APPEND, 0644);
  const std::string dir = cwd.string();
  if (!dir.empty()) posix_spawn_file_actions_addchdir_np(&actions, dir.c_str());
  std::vector<char*> args;
  for (const std::string& a : argv) args.push_back(const_cast<char*>(a.c_str()));
  args.push_back(nullptr);
  pid_t pid = 0;
  const int started = posix_spawnp(&pid, args[0], &actions, nullptr, args.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  if (started != 0) return 127;
  int status = 0;
  while (waitpid(pid, &status, 0) < 0)
    if (errno != EINTR) return 127;
  if (WIFEXITED(status)) return WEXITSTATUS(status);
  if (WIFSIGNALED(status)) return 128 + WTERMSIG(status);
  return 127;
}

std::string gnuplot_string(std::string_view text) {
  std::string q = "'";
  for (const char c : printable(text)) {
    if (c == '\'') q += '\'';
    q += c;
  }
  return q + "'";
}

bool fault_injected(const std::string& file_name) {
  const char* spec = std::getenv("POLYDEM_FAIL_OUTPUT");
  if (!spec || !*spec) return false;
  const std::string list(spec);
  std::size_t start = 0;
  while (start <= list.size()) {
    const std::size_t end = std::min(list.find(',', start), list.size());
    const std::string prefix = list.substr(start, end - start);
    if (!prefix.empty() && file_name.rfind(prefix, 0) == 0) return true;
    start = end + 1;
  }
  return false;
}

namespace {

// A helper program's output NAME.partial becomes NAME when it is whole (and
// its log goes); else it is removed. "" or why not.
std::string keep_output(const fs::path& dir, const std::string& name, const std::string& log, bool whole, const char* what) {
  const std::string partial = name + ".partial";
  std::error_code ec;
  if (!whole || fault_injected(name)) {
    fs::remove(dir / partial, ec);
    return std::string("the ") + what + " " + name + " came out incomplete (disk full?)";
  }
  fs::remove(dir / log, ec);
  fs::rename(dir / partial, dir / name, ec);
  if (ec) return "cannot rename " + partial + " to " + name + ": " + ec.message();
  return "";
}

}  // namespace

std::string plot(const fs::path& dir, const std::string& name, const std::string& script) {
  const std::string png = name + ".png", partial = png + ".partial", log = name + ".gp.log";
  write_atomically(dir / (name + ".gp"),
                   "set terminal pngcairo size 900,650 font ',11'\nset output " + gnuplot_string(partial) + "\n" + script);
  std::error_code ec;
  const int code = run_program({"gnuplot", name + ".gp"}, dir, dir / log);
  if (code != 0) {
    fs::remove(dir / partial, ec);
    return code == 127 ? "gnuplot could not be started (is it installed? Debian package gnuplot-nox)"
                       : "gnuplot failed (exit " + std::to_string(code) + "; see " + log + ")";
  }
  // gnuplot may exit 0 after a short write (a full disk): a PNG is complete
  // only if it ends with its IEND chunk.
  bool whole = false;
  {
    std::ifstream f(dir / partial, std::ios::binary | std::ios::ate);
    if (f && f.tellg() >= 8) {
      char tail[8] = {};
      f.seekg(-8, std::ios::end);
      f.read(tail, 8);
      whole = f && std::string(tail, 4) == "IEND";
    }
  }
  return keep_output(dir, png, log, whole, "picture");
}

std::string movie(const fs::path& dir, const std::string& name, const std::vector<std::string>& pngs, double seconds) {
  const std::string mp4 = name + ".mp4", partial = mp4 + ".partial", log = name + ".ffmpeg.log";
  // The concat demuxer's list: polydem's own file names, relative to the
  // list (accepted by its safe mode); the last picture is named twice so
  // that it is shown for its duration too.
  std::string list = "ffconcat version 1.0\n";
  for (const std::string& png : pngs) list += "file '" + png + "'\nduration " + std::to_string(seconds) + "\n";
  if (!pngs.empty()) list += "file '" + pngs.back() + "'\n";
  write_atomically(dir / (name + ".ffconcat"), list);
  std::error_code ec;
  // 25 frames per second, each picture held for its duration; the sides
  // rounded down to even numbers (yuv420p needs them).
  const int code = run_program({"ffmpeg", "-nostdin", "-y", "-loglevel", "error", "-f", "concat", "-i", name + ".ffconcat", "-vf",
                                "fps=25,scale=trunc(iw/2)*2:trunc(ih/2)*2", "-pix_fmt", "yuv420p", "-f", "mp4", partial},
                               dir, dir / log);
  if (code != 0) {
    fs::remove(dir / partial, ec);
    return code == 127 ? "ffmpeg is not installed (Debian package ffmpeg), so no movie of the snapshots"
                       : "ffmpeg failed (exit " + std::to_string(code) + "; see " + log + ")";
  }
  // A movie cut short (a full disk) lacks its index, the moov box.
  bool whole = false;
  {
    std::ifstream f(dir / partial, std::ios::binary);
    const std::string bytes((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
    whole = bytes.size() > 8 && bytes.find("moov") != std::string::npos;
  }
  return keep_output(dir, mp4, log, whole, "movie");
}

}  // namespace polydem::files
