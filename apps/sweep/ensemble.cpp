#include "ensemble.hpp"

#include "polydem/core/error.hpp"

#include <cmath>
#include <fstream>
#include <sstream>

namespace polydem::sweep {

run::Table read_csv(const fs::path& path) {
  std::ifstream f(path);
  if (!f) throw InvalidArgument(path.string() + ": cannot open");
  run::Table t;
  std::string line;
  if (!std::getline(f, line)) throw InvalidArgument(path.string() + ": empty");
  std::stringstream head(line);
  for (std::string c; std::getline(head, c, ',');) t.columns.push_back(c);
  for (std::size_t row = 2; std::getline(f, line); ++row) {
    std::vector<double> r;
    std::stringstream cells(line);
    for (std::string c; std::getline(cells, c, ',');) {
      char* end = nullptr;
      const double x = std::strtod(c.c_str(), &end);
      if (end == c.c_str() || *end != '\0')
        throw InvalidArgument(path.string() + ":" + std::to_string(row) + ": not a number: '" + c + "'");
      r.push_back(x);
    }
    if (r.size() != t.columns.size())
      throw InvalidArgument(path.string() + ":" + std::to_string(row) + ": " + std::to_string(r.size()) +
                            " values for " + std::to_string(t.columns.size()) + " columns");
    t.rows.push_back(std::move(r));
  }
  return t;
}

run::Table ensemble(const std::vector<run::Table>& members, const std::vector<std::size_t>& columns) {
  run::Table out;
  if (members.empty()) return out;
  out.columns = {members.front().columns.front(), "members"};
  for (const std::size_t c : columns) {
    require(c < members.front().columns.size(), "ensemble", "column index out of range");
    out.columns.push_back(members.front().columns[c] + "_mean");
    out.columns.push_back(members.front().columns[c] + "_se");
  }
  std::size_t rows = 0;
  for (const run::Table& m : members) rows = std::max(rows, m.rows.size());
  for (std::size_t k = 0; k < rows; ++k) {
    std::vector<const std::vector<double>*> at;
    for (const run::Table& m : members)
      if (k < m.rows.size()) at.push_back(&m.rows[k]);
    const double n = static_cast<double>(at.size());
    std::vector<double> row{(*at.front())[0], n};
    for (const std::size_t c : columns) {
      double mean = 0.0, var = 0.0;
      for (const auto* r : at) mean += (*r)[c] / n;
      for (const auto* r : at) var += ((*r)[c] - mean) * ((*r)[c] - mean);
      row.push_back(mean);
      row.push_back(at.size() > 1 ? std::sqrt(var / (n - 1.0) / n) : 0.0);
    }
    out.rows.push_back(std::move(row));
  }
  return out;
}

}  // namespace polydem::sweep
