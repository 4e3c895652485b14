#include "output_files.hpp"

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

}  // namespace polydem::run
