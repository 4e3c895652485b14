// Output files of a run: every file is written to NAME.partial and renamed
// when complete, so a crash never leaves a torn file that looks finished.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

namespace polydem::run {

namespace fs = std::filesystem;

/// Writes text to path atomically; throws std::runtime_error naming the
/// file on failure (disk full, folder gone), leaving the old file intact.
void write_atomically(const fs::path& path, const std::string& text);

/// A CSV table: a header and rows of numbers, written with full precision.
struct Table {
  std::vector<std::string> columns;
  std::vector<std::vector<double>> rows;
  std::string to_csv() const;
};

/// "t0045.000": the time tag of snapshot file names.
std::string time_tag(double t);

/// Runs gnuplot on a script (written as NAME.gp beside the plot); the PNG
/// appears only when gnuplot succeeded. Returns false (and says why on
/// stderr) when gnuplot is missing or fails.
bool plot(const fs::path& dir, const std::string& name, const std::string& script);

}  // namespace polydem::run
