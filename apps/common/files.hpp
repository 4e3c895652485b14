// What the programs need to write files they can stand behind: atomic
// writes, helper programs started without a shell, strings made safe for the
// formats they are written into, and a switch that makes a chosen output
// fail (for the fault tests).
#pragma once

#include "polydem/core/text.hpp"

#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

namespace polydem::files {

namespace fs = std::filesystem;

/// Writes text to path through path.partial and a rename, so that a crash or
/// a full disk never leaves a torn file under the final name; the previous
/// version, if any, is kept on failure. Throws std::runtime_error naming the
/// file.
void write_atomically(const fs::path& path, const std::string& text);

/// Starts `argv[0]` (looked up on PATH) with exactly these arguments, in the
/// folder `cwd`, standard input from /dev/null and standard error appended to
/// `stderr_file` (empty: /dev/null), and waits for it. No shell is involved,
/// so no argument is ever interpreted. Returns the exit status (0 success),
/// 127 when the program cannot be started, 128 + N when signal N ended it.
int run_program(const std::vector<std::string>& argv, const fs::path& cwd, const fs::path& stderr_file);

/// `text` as a gnuplot single-quoted string: gnuplot substitutes nothing
/// inside single quotes (no backquote commands, no macros, no escapes), and a
/// quote is written twice. Control characters (which would end the command)
/// become '?'.
std::string gnuplot_string(std::string_view text);

/// `text` with every control character replaced by '?': for one-line
/// messages, titles and terminals (polydem/core/text.hpp).
using polydem::printable;

/// True when the fault tests ask this output to fail: the environment
/// variable POLYDEM_FAIL_OUTPUT holds a comma-separated list of file-name
/// prefixes (for example "energy.png,checkpoint"); an output whose name starts
/// with one of them is treated as if the disk were full. Unset (always, in
/// normal use): false.
bool fault_injected(const std::string& file_name);

/// Runs gnuplot on `script` in folder `dir`: writes NAME.gp (terminal and
/// output lines first; every file name in the script must be relative to
/// dir) and, when gnuplot succeeds and the picture is whole, NAME.png.
/// Returns an empty string on success, else why it failed (the old NAME.png,
/// if any, is left as it was).
std::string plot(const fs::path& dir, const std::string& name, const std::string& script);

/// Runs ffmpeg in folder `dir` on the pictures `pngs` (relative to dir, in
/// order, `seconds` each): writes NAME.ffconcat (the list) and, when ffmpeg
/// succeeds and the movie is whole, NAME.mp4 (H.264, yuv420p: what browsers
/// and players open). Returns an empty string on success, else why not; the
/// reason starts with "ffmpeg is not installed" when it cannot be started.
std::string movie(const fs::path& dir, const std::string& name, const std::vector<std::string>& pngs, double seconds);

}  // namespace polydem::files
