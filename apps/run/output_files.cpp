#include "output_files.hpp"

#include <cstdio>
#include <iomanip>
#include <sstream>

namespace polydem::run {

std::string Table::to_csv() const {
  std::ostringstream o;
  for (std::size_t k = 0; k < columns.size(); ++k) o << (k ? "," : "") << columns[k];
  o << '\n' << std::setprecision(17);
  for (const auto& r : rows) {
    for (std::size_t k = 0; k < r.size(); ++k) o << (k ? "," : "") << r[k];
    o << '\n';
  }
  return o.str();
}

std::string time_tag(double t) {
  char b[32];
  std::snprintf(b, sizeof b, "t%08.3f", t);
  return b;
}

}  // namespace polydem::run
