#include "polydem/core/build_info.hpp"

namespace polydem {

namespace detail {
const char* build_commit();  // generated at build time (cmake/build_commit.cmake)
}

const BuildInfo& build_info() {
  static const BuildInfo info{POLYDEM_VERSION, detail::build_commit(), POLYDEM_BUILD_TYPE, POLYDEM_COMPILER};
  return info;
}

std::string build_line() {
  const BuildInfo& b = build_info();
  return "polydem " + b.version + " (commit " + b.commit + ", " + b.build_type + ", " + b.compiler + ")";
}

}  // namespace polydem
