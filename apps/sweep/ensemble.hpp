// Ensemble means of the members' time series: the members of one parameter
// set share their sample times (same scene, other seeds), so rows are
// matched by index; a member that stopped early (end_energy_ratio) drops out
// of the later rows, and each row says how many members it averages.
#pragma once

#include "../run/output_files.hpp"

#include <string>
#include <vector>

namespace polydem::sweep {

namespace fs = std::filesystem;

/// Reads a CSV of numbers written by polydem-run (header, then rows).
run::Table read_csv(const fs::path& path);

/// Mean and standard error (sample standard deviation / sqrt(n); 0 for one
/// member) of the listed columns, row by row; the first column (time, or
/// the bins of a distribution, the same in every member) is kept.
/// Columns: the first one, members, then mean and se of each of `columns`.
run::Table ensemble(const std::vector<run::Table>& members, const std::vector<std::size_t>& columns);

}  // namespace polydem::sweep
