#include "output_files.hpp"

#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iomanip>
#include <sstream>
#include <stdexcept>

namespace polydem::run {

void write_atomically(const fs::path& path, const std::string& text) {
  const fs::path tmp = path.string() + ".partial";
  {
    std::ofstream f(tmp, std::ios::binary);
    if (!f) throw std::runtime_error("cannot write '" + tmp.string() + "' (folder missing or not writable?)");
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
  if (ec) throw std::runtime_error("cannot rename '" + tmp.string() + "' to '" + path.string() + "': " + ec.message());
}

std::string Table::to_csv() const {
  std::ostringstream o;
  for (std::size_t k = 0; k < columns.size(); ++k) o << (k ? "," : "") << columns[k];
  o << '\n' << std::setprecision(10);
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

bool plot(const fs::path& dir, const std::string& name, const std::string& script) {
  const fs::path png = dir / (name + ".png"), partial = dir / (name + ".png.partial");
  std::string full = "set terminal pngcairo size 900,650 font ',11'\nset output '" + partial.string() + "'\n" + script;
  write_atomically(dir / (name + ".gp"), full);
  const std::string cmd = "gnuplot '" + (dir / (name + ".gp")).string() + "' 2>'" + (dir / (name + ".gp.log")).string() + "'";
  if (std::system(cmd.c_str()) != 0) {
    std::fprintf(stderr, "polydem-run: gnuplot failed or is missing for %s (see %s)\n", png.c_str(),
                 (dir / (name + ".gp.log")).c_str());
    return false;
  }
  // gnuplot may exit 0 after a short write (a full disk): a PNG is complete
  // only if it ends with its IEND chunk.
  {
    std::ifstream f(partial, std::ios::binary | std::ios::ate);
    char tail[8] = {};
    const bool long_enough = f && f.tellg() >= 8;
    if (long_enough) {
      f.seekg(-8, std::ios::end);
      f.read(tail, 8);
    }
    if (!long_enough || !f || std::string(tail, 4) != "IEND") {
      std::error_code ec;
      fs::remove(partial, ec);
      std::fprintf(stderr, "polydem-run: writing %s failed (disk full?); no plot written\n", png.c_str());
      return false;
    }
  }
  std::error_code ec;
  fs::remove(dir / (name + ".gp.log"), ec);
  fs::rename(partial, png, ec);
  return !ec;
}

}  // namespace polydem::run
