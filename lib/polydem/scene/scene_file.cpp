#include "polydem/scene/scene_file.hpp"

#include "polydem/core/error.hpp"
#include "polydem/core/text.hpp"

#include "polydem/scene/toml_text.hpp"

#include <toml.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <limits>
#include <map>
#include <set>
#include <sstream>
#include <unordered_set>

namespace polydem {

namespace {

// Where each key of the scene was written, for messages from validate().
using Lines = std::map<std::string, std::size_t>;

class Reader {
 public:
  Reader(const toml::value& table, std::string path, std::string origin, Lines& lines)
      : t_(table), path_(std::move(path)), origin_(std::move(origin)), lines_(lines) {}

  [[noreturn]] void fail(const toml::value& v, const std::string& key, const std::string& what) const {
    throw InvalidArgument(where(v) + ": " + full(key) + ": " + what);
  }
  [[noreturn]] void fail_here(const std::string& what) const { throw InvalidArgument(where(t_) + ": " + what); }

  bool has(const std::string& key) const { return t_.as_table().count(key) != 0; }
  const toml::value& at(const std::string& key) {
    used_.insert(key);
    const toml::value& v = t_.as_table().at(key);
    lines_[full(key)] = v.location().line();
    return v;
  }

  // toml11 saturates an integer literal beyond 64 bits at the limit, which
  // would turn 18446744073709551615 into 9223372036854775807 silently: the
  // two limits themselves are refused.
  std::int64_t whole(const toml::value& v, const std::string& key) {
    const std::int64_t x = v.as_integer();
    if (x == std::numeric_limits<std::int64_t>::max() || x == std::numeric_limits<std::int64_t>::min())
      fail(v, key, "the integer does not fit in 64 bits; allowed: at most 9223372036854775806 in magnitude");
    return x;
  }
  double number(const std::string& key, double fallback) {
    if (!has(key)) return fallback;
    const toml::value& v = at(key);
    double x;
    if (v.is_integer()) x = static_cast<double>(whole(v, key));
    else if (v.is_floating()) x = v.as_floating();
    else fail(v, key, "expected a number, got " + type_name(v));
    if (!std::isfinite(x)) fail(v, key, "must be a finite number, got " + toml::format(v));
    return x;
  }
  std::int64_t integer(const std::string& key, std::int64_t fallback, std::int64_t lo, std::int64_t hi) {
    if (!has(key)) return fallback;
    const toml::value& v = at(key);
    if (!v.is_integer()) fail(v, key, "expected an integer, got " + type_name(v));
    const std::int64_t x = whole(v, key);
    if (x < lo || x > hi) fail(v, key, std::to_string(x) + " is out of range; allowed: " + std::to_string(lo) + " to " + std::to_string(hi));
    return x;
  }
  bool boolean(const std::string& key, bool fallback) {
    if (!has(key)) return fallback;
    const toml::value& v = at(key);
    if (!v.is_boolean()) fail(v, key, "expected true or false, got " + type_name(v));
    return v.as_boolean();
  }
  std::string choice(const std::string& key, const std::string& fallback, const std::vector<std::string>& allowed) {
    if (!has(key)) return fallback;
    const toml::value& v = at(key);
    if (!v.is_string()) fail(v, key, "expected a string, got " + type_name(v) + "; allowed: " + list(allowed));
    const std::string s = v.as_string();
    for (const std::string& a : allowed)
      if (a == s) return s;
    fail(v, key, "\"" + s + "\" is not allowed; allowed: " + list(allowed));
  }
  // integrator = "gear" | "verlet" | "euler" (scene files and sweeps' overrides).
  IntegratorKind integrator(const std::string& key, IntegratorKind fallback) {
    if (!has(key)) return fallback;
    return *integrator_named(choice(key, "gear", {"gear", "verlet", "euler"}));  // choice() checked it
  }
  // dt = "auto" (empty) or a number [s]; the key must be present.
  std::optional<double> step(const std::string& key) {
    if (at(key).is_string()) {
      choice(key, "auto", {"auto"});
      return std::nullopt;
    }
    return number(key, 0.0);
  }
  std::vector<double> numbers(const std::string& key) {
    std::vector<double> out;
    if (!has(key)) return out;
    const toml::value& v = at(key);
    if (!v.is_array()) fail(v, key, "expected an array of numbers, got " + type_name(v));
    for (const toml::value& e : v.as_array()) {
      if (e.is_integer()) out.push_back(static_cast<double>(whole(e, key)));
      else if (e.is_floating() && std::isfinite(e.as_floating())) out.push_back(e.as_floating());
      else fail(e, key, "expected finite numbers, got " + toml::format(e));
    }
    return out;
  }
  std::vector<std::string> strings(const std::string& key) {
    std::vector<std::string> out;
    if (!has(key)) return out;
    const toml::value& v = at(key);
    if (!v.is_array()) fail(v, key, "expected an array of strings, got " + type_name(v));
    for (const toml::value& e : v.as_array()) {
      if (!e.is_string()) fail(e, key, "expected strings, got " + type_name(e));
      out.push_back(e.as_string());
    }
    return out;
  }
  std::vector<std::int64_t> integers(const std::string& key, std::int64_t lo, std::int64_t hi) {
    std::vector<std::int64_t> out;
    if (!has(key)) return out;
    const toml::value& v = at(key);
    if (!v.is_array()) fail(v, key, "expected an array of integers, got " + type_name(v));
    for (const toml::value& e : v.as_array()) {
      if (!e.is_integer()) fail(e, key, "expected integers, got " + type_name(e));
      const std::int64_t x = whole(e, key);
      if (x < lo || x > hi)
        fail(e, key, std::to_string(x) + " is out of range; allowed: " + std::to_string(lo) + " to " + std::to_string(hi));
      out.push_back(x);
    }
    return out;
  }
  /// Subtable `key` (absent: an empty one).
  const toml::value* table(const std::string& key) {
    if (!has(key)) return nullptr;
    const toml::value& v = at(key);
    if (!v.is_table()) fail(v, key, "expected a table [" + key + "], got " + type_name(v));
    return &v;
  }
  /// Every key must have been read.
  void finish(const std::vector<std::string>& allowed) const {
    for (const auto& [k, v] : t_.as_table())
      if (!used_.count(k)) {
        const bool known = std::find(allowed.begin(), allowed.end(), k) != allowed.end();
        fail(v, k, known ? "is not used in this context" : "unknown key; allowed here: " + list(allowed));
      }
  }
  std::string full(const std::string& key) const { return prefix_.empty() ? key : prefix_ + "." + key; }
  void set_prefix(std::string p) { prefix_ = std::move(p); }
  std::string where(const toml::value& v) const {
    const auto loc = v.location();
    return origin_ + ":" + std::to_string(loc.line());
  }

  static std::string type_name(const toml::value& v) {
    std::ostringstream o;
    o << v.type();
    return o.str() + " (" + toml::format(v) + ")";
  }
  static std::string list(const std::vector<std::string>& a) {
    std::string s;
    for (const std::string& x : a) s += (s.empty() ? "" : ", ") + x;
    return s;
  }

 private:
  const toml::value& t_;
  std::string path_, origin_, prefix_;
  Lines& lines_;
  std::set<std::string> used_;
};

Species read_species(const toml::value& v, std::size_t index, const std::string& origin, Lines& lines) {
  Reader r(v, "", origin, lines);
  r.set_prefix("particles[" + std::to_string(index) + "]");
  Species s;
  const std::string shape = r.choice("shape", "rectangle", {"rectangle", "voronoi", "disc", "polygon"});
  s.fraction = r.number("fraction", 1.0);
  if (shape == "rectangle") {
    s.shape = SpeciesShape::rectangle;
    s.aspect = r.number("aspect", s.aspect);
    r.finish({"shape", "fraction", "aspect"});
  } else if (shape == "voronoi") {
    s.shape = SpeciesShape::voronoi;
    s.aspect = r.number("aspect", 1.0);
    s.irregularity = r.number("irregularity", s.irregularity);
    s.variants = static_cast<int>(r.integer("variants", s.variants, 1, 1024));
    s.shape_seed = static_cast<std::uint64_t>(r.integer("seed", 1, 0, std::numeric_limits<std::int64_t>::max()));
    r.finish({"shape", "fraction", "aspect", "irregularity", "variants", "seed"});
  } else if (shape == "disc") {
    s.shape = SpeciesShape::disc;
    s.radius = r.number("radius", s.radius);
    r.finish({"shape", "fraction", "radius"});
  } else {
    s.shape = SpeciesShape::polygon;
    if (!r.has("vertices")) r.fail_here("particles[" + std::to_string(index) + "]: shape = \"polygon\" needs vertices = [[x, y], ...] in m, counter-clockwise");
    const toml::value& vs = r.at("vertices");
    if (!vs.is_array()) r.fail(vs, "vertices", "expected an array of [x, y] pairs");
    for (const toml::value& p : vs.as_array()) {
      if (!p.is_array() || p.as_array().size() != 2) r.fail(p, "vertices", "each vertex must be [x, y], got " + toml::format(p));
      double xy[2];
      for (int c = 0; c < 2; ++c) {
        const toml::value& e = p.as_array()[static_cast<std::size_t>(c)];
        if (e.is_integer()) xy[c] = static_cast<double>(r.whole(e, "vertices"));
        else if (e.is_floating() && std::isfinite(e.as_floating())) xy[c] = e.as_floating();
        else r.fail(e, "vertices", "coordinates must be finite numbers, got " + toml::format(e));
      }
      s.vertices.emplace_back(xy[0], xy[1]);
    }
    try {
      ConvexPolygon{s.vertices};
    } catch (const InvalidArgument& e) {
      r.fail(vs, "vertices", polygon_problem(e));
    }
    r.finish({"shape", "fraction", "vertices"});
  }
  return s;
}

// [observe] quantities (or a sweep's override of it): names of observables.
std::vector<Observable> read_observables(Reader& r) {
  const toml::value& q = r.at("quantities");
  if (!q.is_array()) r.fail(q, "quantities", "expected an array of names");
  const std::vector<std::string> names{"energy", "speeds", "clusters", "structure", "nematic", "fields", "snapshots"};
  std::vector<Observable> out;
  for (const toml::value& e : q.as_array()) {
    const auto it = e.is_string() ? std::find(names.begin(), names.end(), e.as_string()) : names.end();
    if (it == names.end()) r.fail(e, "quantities", toml::format(e) + " is not an observable; allowed: " + Reader::list(names));
    out.push_back(static_cast<Observable>(it - names.begin()));
  }
  return out;
}

Scene read_scene(const toml::value& root, const std::string& origin) {
  Lines lines;
  Scene s;
  Reader top(root, "", origin, lines);
  if (top.has("name")) {
    const toml::value& v = top.at("name");
    if (!v.is_string()) top.fail(v, "name", "expected a string");
    s.name = v.as_string();
    if (const std::string why = name_problem(s.name); !why.empty()) top.fail(v, "name", why);
  }
  if (top.has("particles")) {
    const toml::value& ps = top.at("particles");
    if (!ps.is_array() || ps.as_array().empty())
      top.fail(ps, "particles", "expected one or more [[particles]] tables");
    s.species.clear();
    for (std::size_t k = 0; k < ps.as_array().size(); ++k) {
      const toml::value& p = ps.as_array()[k];
      if (!p.is_table()) top.fail(p, "particles", "expected [[particles]] tables");
      s.species.push_back(read_species(p, k, origin, lines));
    }
  }
  if (const toml::value* g = top.table("gas")) {
    Reader r(*g, "", origin, lines);
    r.set_prefix("gas");
    if (r.has("start")) {
      const toml::value& v = r.at("start");
      if (!v.is_string()) r.fail(v, "start", "expected a string (a state file's path), got " + Reader::type_name(v));
      s.start = v.as_string();
      if (s.start.empty()) r.fail(v, "start", "is empty; give a state file's path (state_tTTTT.TTT.csv of a run)");
      for (const char* key : {"n", "area_fraction", "box_aspect", "boundary", "seed", "velocity_sigma", "spin_sigma"})
        if (r.has(key))
          r.fail(g->as_table().at(key), key,
                 "cannot be given with gas.start: the state file gives the particles, their box and their velocities "
                 "(gas.energy_per_particle may rescale them); remove it");
    }
    s.n = static_cast<std::size_t>(r.integer("n", static_cast<std::int64_t>(s.n), 2, 100000000));
    s.area_fraction = r.number("area_fraction", s.area_fraction);
    s.box_aspect = r.number("box_aspect", s.box_aspect);
    s.periodic = r.choice("boundary", "periodic", {"periodic", "walls"}) == "periodic";
    s.seed = static_cast<std::uint64_t>(r.integer("seed", static_cast<std::int64_t>(s.seed), 0, std::numeric_limits<std::int64_t>::max()));
    s.velocity_sigma = r.number("velocity_sigma", s.velocity_sigma);
    if (r.has("energy_per_particle")) {
      if (r.has("velocity_sigma"))
        r.fail(g->as_table().at("energy_per_particle"), "energy_per_particle",
               "give gas.velocity_sigma or gas.energy_per_particle, not both (the energy sets the speeds)");
      s.energy_per_particle = r.number("energy_per_particle", 0.0);
    }
    if (r.has("spin_sigma") && g->as_table().at("spin_sigma").is_string()) {
      r.choice("spin_sigma", "equipartition", {"equipartition"});
      s.spin_sigma.reset();
    } else if (r.has("spin_sigma")) {
      s.spin_sigma = r.number("spin_sigma", 0.0);
    }
    r.finish({"start", "n", "area_fraction", "box_aspect", "boundary", "seed", "velocity_sigma", "energy_per_particle",
              "spin_sigma"});
  }
  if (const toml::value* c = top.table("contact")) {
    Reader r(*c, "", origin, lines);
    r.set_prefix("contact");
    s.paper_preset = r.choice("preset", "paper", {"paper", "none"}) == "paper";
    if (s.paper_preset) {
      s.gamma_n = r.number("gamma_n", s.gamma_n);
      if (r.has("clamp_repulsive")) s.clamp_repulsive = r.boolean("clamp_repulsive", false);
      s.friction = r.boolean("friction", s.friction);
      for (const char* k : {"law", "k_n", "rho", "dissipation", "k_t", "gamma_t", "mu", "areal_density"})
        if (r.has(k)) r.fail(c->as_table().at(k), k, "is fixed by preset = \"paper\"; set preset = \"none\" to give it");
      r.finish({"preset", "gamma_n", "clamp_repulsive", "friction"});
    } else {
      // The laws in full. Keys of another law than the one chosen are
      // accepted and ignored (scene.toml files of earlier versions list them all).
      const std::string law = r.choice("law", "area", {"area", "linear", "hertz"});
      const double gamma_n = r.number("gamma_n", 1e3);
      const double k_n = r.number("k_n", 400.0);
      const double rho = r.number("rho", 1e4), dissipation = r.number("dissipation", 0.0);
      const bool clamp_given = r.has("clamp_repulsive");
      const bool clamp = r.boolean("clamp_repulsive", false);
      if (law == "hertz") {
        HertzLaw::Params h;
        h.rho = rho;
        h.dissipation = dissipation;
        if (clamp_given) h.clamp_repulsive = clamp;
        s.contact.normal = h;
      } else if (law == "linear") {
        LinearDepthLaw::Params a;
        a.k_n = k_n;
        a.gamma_n = gamma_n;
        a.clamp_repulsive = clamp;
        s.contact.normal = a;
      } else {
        AreaLaw::Params a;
        a.k_n = k_n;
        a.gamma_n = gamma_n;
        a.clamp_repulsive = clamp;
        s.contact.normal = a;
      }
      const double k_t = r.number("k_t", 40.0), gamma_t = r.number("gamma_t", gamma_n / 3.0), mu = r.number("mu", 0.25);
      if (r.boolean("friction", true)) s.contact.tangential = CundallStrack::Params{k_t, gamma_t, mu};
      else s.contact.tangential = Frictionless::Params{};
      if (!r.has("areal_density")) r.fail_here("contact: preset = \"none\" needs areal_density (kg/m^2)");
      s.areal_density = r.number("areal_density", 0.0);
      r.finish({"preset", "law", "gamma_n", "k_n", "rho", "dissipation", "clamp_repulsive", "friction", "k_t", "gamma_t",
                "mu", "areal_density"});
    }
  }
  if (const toml::value* in = top.table("integration")) {
    Reader r(*in, "", origin, lines);
    r.set_prefix("integration");
    s.integrator = r.integrator("integrator", IntegratorKind::gear_pc5);
    if (r.has("dt")) s.dt = r.step("dt");
    s.rotation = r.boolean("rotation", s.rotation);
    s.skin = r.number("skin", s.skin);
    s.threads = static_cast<int>(r.integer("threads", s.threads, 1, 1024));
    s.team_min_particles = static_cast<std::size_t>(
        r.integer("team_min_particles", static_cast<std::int64_t>(s.team_min_particles), 0, 1000000000));
    s.stepping = r.choice("stepping", to_string(s.stepping), {"activity", "brute_force"}) == "activity"
                     ? Stepping::activity
                     : Stepping::brute_force;
    r.finish({"integrator", "dt", "rotation", "skin", "threads", "team_min_particles", "stepping"});
  }
  if (const toml::value* rn = top.table("run")) {
    Reader r(*rn, "", origin, lines);
    r.set_prefix("run");
    s.end_time = r.number("end_time", s.end_time);
    s.end_energy_ratio = r.number("end_energy_ratio", s.end_energy_ratio);
    s.warmup_collisions = r.number("warmup_collisions", s.warmup_collisions);
    s.samples = static_cast<int>(r.integer("samples", s.samples, 2, 1000000));
    s.sampling = r.choice("sampling", "log", {"log", "linear"}) == "log" ? Sampling::log : Sampling::linear;
    s.checkpoint_every = r.number("checkpoint_every", s.checkpoint_every);
    r.finish({"end_time", "end_energy_ratio", "warmup_collisions", "samples", "sampling", "checkpoint_every"});
  }
  if (const toml::value* ob = top.table("observe")) {
    Reader r(*ob, "", origin, lines);
    r.set_prefix("observe");
    if (r.has("quantities")) s.observe = read_observables(r);
    s.snapshot_times = r.numbers("times");
    s.field_cells = static_cast<int>(r.integer("field_cells", s.field_cells, 1, 4096));
    s.r_max = r.number("r_max", s.r_max);
    s.r_bins = static_cast<int>(r.integer("r_bins", s.r_bins, 1, 100000));
    r.finish({"quantities", "times", "field_cells", "r_max", "r_bins"});
  }
  if (const toml::value* tr = top.table("trajectory")) {
    Reader r(*tr, "", origin, lines);
    r.set_prefix("trajectory");
    s.trajectory_frames = static_cast<int>(r.integer("frames", s.trajectory_frames, 0, 100000));
    s.trajectory_sampling = r.choice("sampling", "log", {"log", "linear"}) == "log" ? Sampling::log : Sampling::linear;
    s.trajectory_double = r.boolean("double_precision", s.trajectory_double);
    r.finish({"frames", "sampling", "double_precision"});
  }
  top.finish({"name", "particles", "gas", "contact", "integration", "run", "observe", "trajectory"});
  try {
    validate(s);
  } catch (const InvalidArgument& e) {
    // validate() names the key ("scene: gas.n = ..."): add the file and line.
    std::string msg = e.what();
    const std::string head = "scene: ";
    std::size_t line = 0;
    if (msg.rfind(head, 0) == 0) {
      const std::string key = msg.substr(head.size(), msg.find(' ', head.size()) - head.size());
      if (lines.count(key)) line = lines[key];
      else if (const auto b = key.rfind('['); b != std::string::npos && lines.count(key.substr(0, b)))
        line = lines[key.substr(0, b)];  // an array's element: the array's line
      msg = msg.substr(head.size());
    }
    throw InvalidArgument(origin + (line ? ":" + std::to_string(line) : "") + ": " + msg);
  }
  return s;
}

}  // namespace

Scene parse_scene(const std::string& text, const std::string& origin) {
  return read_scene(detail::parse_toml(text, origin), origin);
}

Scene load_scene(const std::string& path) {
  Scene s = parse_scene(detail::read_file(path, "scene"), path);
  // A start file is named relative to the scene file's folder.
  if (!s.start.empty() && std::filesystem::path(s.start).is_relative())
    s.start = (std::filesystem::path(path).parent_path() / s.start).lexically_normal().string();
  return s;
}

Sweep load_sweep(const std::string& path) {
  const toml::value root = detail::parse_toml(detail::read_file(path, "sweep"), path);
  Lines lines;
  Reader r(root, path, path, lines);
  Sweep w;
  if (r.has("name")) {
    const toml::value& v = r.at("name");
    if (!v.is_string()) r.fail(v, "name", "expected a string, got " + Reader::type_name(v));
    w.name = v.as_string();
    if (const std::string why = name_problem(w.name); !why.empty()) r.fail(v, "name", why);
  }
  if (!r.has("scenes")) r.fail_here("scenes: missing; a sweep needs scenes = [\"a.toml\", ...] (paths relative to the sweep file)");
  const std::filesystem::path folder = std::filesystem::path(path).parent_path();
  for (const std::string& s : r.strings("scenes")) {
    const std::filesystem::path p(s);
    // Each scene's results go into a folder named after its file.
    const std::string stem = p.stem().string();
    if (stem.empty() || stem == "." || stem == ".." || !text_problem(stem, false).empty() || stem.size() > 200)
      r.fail(r.at("scenes"), "scenes", "the file name \"" + printable(s) + "\" cannot name a results folder: it must "
             "have a name of 1 to 200 printable characters before .toml");
    w.scenes.push_back((p.is_absolute() ? p : folder / p).lexically_normal().string());
  }
  if (w.scenes.empty()) r.fail(r.at("scenes"), "scenes", "is empty; give at least one scene file");
  if (!r.has("seeds")) r.fail_here("seeds: missing; a sweep needs seeds = [1, 2, ...] (each scene runs once per seed)");
  for (const std::int64_t s : r.integers("seeds", 0, std::int64_t{1} << 53)) w.seeds.push_back(static_cast<std::uint64_t>(s));
  if (w.seeds.empty()) r.fail(r.at("seeds"), "seeds", "is empty; give at least one seed");
  {
    std::unordered_set<std::uint64_t> seen;  // (pairwise, 2e5 seeds took minutes)
    for (const std::uint64_t seed : w.seeds)
      if (!seen.insert(seed).second) r.fail(r.at("seeds"), "seeds", "seed " + std::to_string(seed) + " is given twice");
  }
  for (std::size_t a = 0; a < w.scenes.size(); ++a)
    for (std::size_t b = a + 1; b < w.scenes.size(); ++b)
      if (std::filesystem::path(w.scenes[a]).stem() == std::filesystem::path(w.scenes[b]).stem())
        r.fail(r.at("scenes"), "scenes", "two scene files are named " + std::filesystem::path(w.scenes[a]).stem().string() +
                                             " (each scene's results go into a folder of that name)");
  if (const toml::value* o = r.table("override")) {
    Reader q(*o, path, path, lines);
    q.set_prefix("override");
    if (q.has("n")) w.n = static_cast<std::size_t>(q.integer("n", 0, 2, 100000000));
    if (q.has("end_time")) w.end_time = q.number("end_time", 0.0);
    if (q.has("end_energy_ratio")) w.end_energy_ratio = q.number("end_energy_ratio", 0.0);
    if (q.has("velocity_sigma")) w.velocity_sigma = q.number("velocity_sigma", 0.0);
    if (q.has("gamma_n")) w.gamma_n = q.number("gamma_n", 0.0);
    if (q.has("samples")) w.samples = static_cast<int>(q.integer("samples", 0, 2, 1000000));
    if (q.has("quantities")) w.observe = read_observables(q);
    if (q.has("times")) w.times = q.numbers("times");
    if (q.has("stepping"))
      w.stepping = q.choice("stepping", "activity", {"activity", "brute_force"}) == "activity" ? Stepping::activity
                                                                                             : Stepping::brute_force;
    if (q.has("integrator")) w.integrator = q.integrator("integrator", IntegratorKind::gear_pc5);
    if (q.has("dt")) w.dt = q.step("dt");
    q.finish({"n", "end_time", "end_energy_ratio", "velocity_sigma", "gamma_n", "samples", "stepping", "integrator", "dt",
              "quantities", "times"});
  }
  r.finish({"name", "scenes", "seeds", "override"});
  return w;
}

Scene sweep_member(const Sweep& w, std::size_t k, std::uint64_t seed) {
  require(k < w.scenes.size(), "sweep_member", "scene index out of range");
  Scene s = load_scene(w.scenes[k]);
  if (!s.start.empty())
    throw InvalidArgument(w.scenes[k] + ": gas.start: a sweep runs each scene once per seed, and a scene that starts "
                          "from a state file has no seed to vary; run it with polydem-run");
  s.seed = seed;
  // The scene's name usually states its N (pictures and summaries show it).
  if (w.n && *w.n != s.n) s.name += " (N = " + std::to_string(*w.n) + " in this sweep)";
  if (w.n) s.n = *w.n;
  if (w.velocity_sigma && s.energy_per_particle)
    throw InvalidArgument(w.scenes[k] + " sets gas.energy_per_particle, which the sweep's override of velocity_sigma "
                          "would contradict: remove one of them");
  if (w.velocity_sigma && *w.velocity_sigma != s.velocity_sigma) {
    s.name += " (velocity_sigma = " + format_number(*w.velocity_sigma) + " m/s in this sweep)";
    s.velocity_sigma = *w.velocity_sigma;
  }
  if (w.gamma_n && *w.gamma_n != s.damping_rate()) {
    s.name += " (gamma_N = " + format_number(*w.gamma_n) + " 1/s in this sweep)";
    if (s.paper_preset) {
      s.gamma_n = *w.gamma_n;
    } else {
      const bool set = std::visit([&](auto& law) {
        if constexpr (requires { law.gamma_n; }) {
          law.gamma_n = *w.gamma_n;
          return true;
        }
        return false;
      }, s.contact.normal);
      if (!set)
        throw InvalidArgument(w.scenes[k] + ": the sweep overrides gamma_n, but this scene's normal law has no gamma_n");
    }
  }
  if (w.end_time) s.end_time = *w.end_time;
  if (w.end_energy_ratio) s.end_energy_ratio = *w.end_energy_ratio;
  if (w.samples) s.samples = *w.samples;
  if (w.stepping) s.stepping = *w.stepping;
  if (w.integrator && *w.integrator != s.integrator) {
    s.name += std::string(" (") + short_name(*w.integrator) + " in this sweep)";
    s.integrator = *w.integrator;
  }
  if (w.dt && *w.dt != s.dt) {
    s.name += " (dt = " + (*w.dt ? format_number(**w.dt) + " s" : std::string("auto")) + " in this sweep)";
    s.dt = *w.dt;
  }
  if (w.observe) s.observe = *w.observe;
  if (w.times) s.snapshot_times = *w.times;
  try {
    validate(s);
  } catch (const InvalidArgument& e) {
    throw InvalidArgument(w.scenes[k] + " with the sweep's overrides: " + e.what());
  }
  return s;
}

}  // namespace polydem
