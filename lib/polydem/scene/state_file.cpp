#include "polydem/scene/state_file.hpp"

#include "polydem/core/error.hpp"
#include "polydem/core/text.hpp"
#include "polydem/scene/scene.hpp"
#include "polydem/simulation/system.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <sstream>
#include <tuple>
#include <unistd.h>

namespace polydem {

namespace {

constexpr const char* kFormatLine = "# polydem state file, format 1";
constexpr const char* kColumns = "id,species,variant,x_m,y_m,angle_rad,vx_m_per_s,vy_m_per_s,spin_rad_per_s";
constexpr std::size_t kMaxParticles = 100000000;  // gas.n's range

std::string digits(double v) { return format_significant(v, 17); }

class Lines {
 public:
  Lines(const std::string& origin) : origin_(origin) {}
  [[noreturn]] void fail(std::size_t line, const std::string& what) const {
    throw InvalidArgument(origin_ + ":" + std::to_string(line) + ": " + what);
  }
  double number(std::size_t line, const std::string& field, std::string_view text) const {
    double v = 0.0;
    const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), v);
    if (ec != std::errc() || end != text.data() + text.size() || !std::isfinite(v))
      fail(line, field + ": '" + std::string(text.substr(0, 40)) + "' is not a finite number");
    return v;
  }
  std::uint64_t whole(std::size_t line, const std::string& field, std::string_view text) const {
    std::uint64_t v = 0;
    const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), v);
    if (ec != std::errc() || end != text.data() + text.size())
      fail(line, field + ": '" + std::string(text.substr(0, 40)) + "' is not a whole number >= 0");
    return v;
  }

 private:
  std::string origin_;
};

std::vector<std::string_view> split(std::string_view s, char sep) {
  std::vector<std::string_view> out;
  std::size_t from = 0;
  for (;;) {
    const std::size_t at = s.find(sep, from);
    out.push_back(s.substr(from, at == std::string_view::npos ? std::string_view::npos : at - from));
    if (at == std::string_view::npos) return out;
    from = at + 1;
  }
}

std::string_view trim(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t' || s.back() == '\r')) s.remove_suffix(1);
  return s;
}

}  // namespace

std::string state_csv(const GasState& g) {
  std::ostringstream o;
  o << kFormatLine << "\n# one row per particle, in id order; SI units; see data/scenes/README.md (State files)\n"
    << "# time_s = " << digits(g.time) << "\n# box = " << (g.box.kind == BoundaryKind::walls ? "walls" : "periodic")
    << "\n# box_lower_m = " << digits(g.box.lower.x()) << "," << digits(g.box.lower.y())
    << "\n# box_size_m = " << digits(g.box.size.x()) << "," << digits(g.box.size.y()) << "\n"
    << kColumns << "\n";
  for (std::size_t k = 0; k < g.particles.size(); ++k) {
    const ParticleState& p = g.particles[k];
    o << k << ',' << p.species << ',' << p.variant << ',' << digits(p.x) << ',' << digits(p.y) << ',' << digits(p.angle)
      << ',' << digits(p.vx) << ',' << digits(p.vy) << ',' << digits(p.spin) << '\n';
  }
  return o.str();
}

GasState parse_state_csv(const std::string& text, const std::string& origin) {
  const Lines L(origin);
  GasState g;
  bool have_kind = false, have_lower = false, have_size = false, have_columns = false;
  std::string kind;
  Vec2 lower = Vec2::Zero(), size = Vec2::Zero();
  std::size_t line = 0, from = 0;
  while (from < text.size()) {
    std::size_t end = text.find('\n', from);
    if (end == std::string::npos) end = text.size();
    const std::string_view raw(text.data() + from, end - from);
    from = end + 1;
    ++line;
    const std::string_view s = trim(raw);
    if (line == 1) {
      if (s != kFormatLine)
        L.fail(line, "not a polydem state file (its first line must be '" + std::string(kFormatLine) + "')");
      continue;
    }
    if (s.empty()) continue;
    if (s.front() == '#') {
      if (have_columns) L.fail(line, "a header line after the column names");
      const std::size_t eq = s.find(" = ");
      if (eq == std::string_view::npos) continue;  // a comment
      const std::string key(trim(s.substr(1, eq - 1)));
      const std::string_view value = trim(s.substr(eq + 3));
      auto pair = [&](Vec2& v) {
        const auto f = split(value, ',');
        if (f.size() != 2) L.fail(line, key + ": expected two numbers x,y");
        v = Vec2(L.number(line, key, trim(f[0])), L.number(line, key, trim(f[1])));
      };
      if (key == "time_s") {
        g.time = L.number(line, key, value);
      } else if (key == "box") {
        kind = std::string(value);
        if (kind != "periodic" && kind != "walls") L.fail(line, "box: '" + kind.substr(0, 40) + "' is not one of periodic, walls");
        have_kind = true;
      } else if (key == "box_lower_m") {
        pair(lower);
        have_lower = true;
      } else if (key == "box_size_m") {
        pair(size);
        if (!(size.x() > 0.0 && size.y() > 0.0 && size.x() <= 1e12 && size.y() <= 1e12))
          L.fail(line, "box_size_m: the sides must be > 0 and <= 1e12 m");
        have_size = true;
      } else {
        L.fail(line, "unknown header key '" + key.substr(0, 40) + "'; allowed: time_s, box, box_lower_m, box_size_m");
      }
      continue;
    }
    if (!have_columns) {
      if (s != kColumns) L.fail(line, "expected the column names '" + std::string(kColumns) + "'");
      if (!have_kind || !have_lower || !have_size) L.fail(line, "the header must give box, box_lower_m and box_size_m");
      if (std::abs(lower.x()) > 1e12 || std::abs(lower.y()) > 1e12) L.fail(line, "box_lower_m: allowed: within 1e12 m of 0");
      g.box = kind == "walls" ? Box::walls(size.x(), size.y(), lower) : Box::periodic(size.x(), size.y(), lower);
      have_columns = true;
      continue;
    }
    const auto f = split(s, ',');
    if (f.size() != 9) L.fail(line, "expected 9 fields (" + std::string(kColumns) + "), got " + std::to_string(f.size()));
    if (g.particles.size() >= kMaxParticles) L.fail(line, "more than 1e8 particles; allowed: at most 1e8 (gas.n's range)");
    const std::uint64_t id = L.whole(line, "id", trim(f[0]));
    if (id != g.particles.size())
      L.fail(line, "id " + std::to_string(id) + " where " + std::to_string(g.particles.size()) +
                       " was expected (rows are in id order, from 0)");
    ParticleState p;
    const std::uint64_t species = L.whole(line, "species", trim(f[1])), variant = L.whole(line, "variant", trim(f[2]));
    if (species > 63) L.fail(line, "species " + std::to_string(species) + " is out of range; allowed: 0 to 63");
    if (variant > 1023) L.fail(line, "variant " + std::to_string(variant) + " is out of range; allowed: 0 to 1023");
    p.species = static_cast<std::uint32_t>(species);
    p.variant = static_cast<std::uint32_t>(variant);
    p.x = L.number(line, "x_m", trim(f[3]));
    p.y = L.number(line, "y_m", trim(f[4]));
    p.angle = L.number(line, "angle_rad", trim(f[5]));
    p.vx = L.number(line, "vx_m_per_s", trim(f[6]));
    p.vy = L.number(line, "vy_m_per_s", trim(f[7]));
    p.spin = L.number(line, "spin_rad_per_s", trim(f[8]));
    // A position in the box (a periodic box's upper edge is its lower one);
    // speeds and angles within the ranges a scene allows, with room.
    const Box& b = g.box;
    if (!(p.x >= b.lower.x() && p.x <= b.lower.x() + b.size.x() && p.y >= b.lower.y() && p.y <= b.lower.y() + b.size.y()))
      L.fail(line, "position (" + format_number(p.x) + ", " + format_number(p.y) + ") m is outside the box");
    if (std::abs(p.angle) > 1e9) L.fail(line, "angle_rad = " + format_number(p.angle) + "; allowed: within 1e9 rad of 0");
    if (std::hypot(p.vx, p.vy) > 1e4)
      L.fail(line, "speed " + format_number(std::hypot(p.vx, p.vy)) + " m/s; allowed: at most 1e4 m/s");
    if (std::abs(p.spin) > 1e6) L.fail(line, "spin_rad_per_s = " + format_number(p.spin) + "; allowed: within 1e6 rad/s of 0");
    g.particles.push_back(p);
    g.lines.push_back(line);
  }
  if (!have_columns) L.fail(line, "no column names and no particles");
  if (g.particles.size() < 2) L.fail(line, "fewer than 2 particles; allowed: 2 to 1e8 (gas.n's range)");
  return g;
}

std::string read_state_text(const std::string& path) {
  // At most a quarter of the machine's memory (the particles then take
  // about as much again), and 1e8 particles of about 200 bytes each.
  const double pages = static_cast<double>(::sysconf(_SC_PHYS_PAGES)), page = static_cast<double>(::sysconf(_SC_PAGESIZE));
  const double limit = std::min(2e10, pages > 0 && page > 0 ? pages * page / 4 : 2e10);
  return read_text_file(path, "state", static_cast<std::size_t>(limit));
}

GasState read_state_file(const std::string& path) { return parse_state_csv(read_state_text(path), path); }

GasState gas_state(const System& system, const Scene& scene) {
  // The scene's shapes are registered species by species (build_system):
  // one for each, but a Voronoi species' `variants` cells.
  std::vector<std::pair<std::uint32_t, std::uint32_t>> origin;
  for (std::size_t k = 0; k < scene.species.size(); ++k) {
    const int count = scene.species[k].shape == SpeciesShape::voronoi ? scene.species[k].variants : 1;
    for (int v = 0; v < count; ++v) origin.emplace_back(static_cast<std::uint32_t>(k), static_cast<std::uint32_t>(v));
  }
  require(origin.size() == system.shape_count(), "gas_state",
          "the System has " + std::to_string(system.shape_count()) + " shapes and the scene " +
              std::to_string(origin.size()) + ": it was not built from this scene");
  GasState g;
  g.time = system.time();
  g.box = system.params().box;
  require(g.box.kind != BoundaryKind::open, "gas_state", "an open box has no state file (periodic or walls only)");
  const Particles& p = system.particles();
  g.particles.resize(p.size());
  for (std::size_t id = 0; id < p.size(); ++id) {
    const std::size_t k = system.index_of(static_cast<std::uint32_t>(id));
    ParticleState& s = g.particles[id];
    std::tie(s.species, s.variant) = origin[p.shape[k]];
    s.x = p.x[k];
    s.y = p.y[k];
    s.angle = p.angle[k];
    s.vx = p.vx[k];
    s.vy = p.vy[k];
    s.spin = p.omega[k];
  }
  return g;
}

}  // namespace polydem
