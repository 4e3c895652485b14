// Which polydem made a result: its version, the git commit it was built
// from, the build type and the compiler. Programs print it for --version,
// the Python module as polydem.__version__ and polydem.build_info(), and
// every run and sweep writes it into its folder (provenance.txt).
#pragma once

#include <string>

namespace polydem {

/// This build of polydem (above).
struct BuildInfo {
  std::string version;     ///< the release, major.minor.patch (CMakeLists.txt)
  std::string commit;      ///< `git describe --always --dirty` at build time, or "unknown (...)"
  std::string build_type;  ///< CMAKE_BUILD_TYPE (Release, Debug, ...)
  std::string compiler;    ///< compiler and its version
};

/// This build's information.
const BuildInfo& build_info();

/// One line: "polydem 0.1.0 (commit 1a2b3c4d5e6f, Release, GNU 12.2.0)".
std::string build_line();

}  // namespace polydem
