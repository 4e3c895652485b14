// Scene files: the shipped scenes parse, a scene survives a round trip
// through TOML, and every malformed scene of bad_scenes.md is refused with
// its documented message.
#include "polydem/core/error.hpp"
#include "polydem/scene/scene_file.hpp"

#include <boost/test/unit_test.hpp>

#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <initializer_list>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

using namespace polydem;
namespace fs = std::filesystem;

namespace {

struct BadScene {
  int row = 0;
  std::string text, expected;
};

// Rows "| n | `text` | `expected` ... |" of the table; "\n" in the text is a
// line break.
std::vector<BadScene> read_table(const fs::path& path) {
  std::ifstream f(path);
  BOOST_TEST_REQUIRE(static_cast<bool>(f), "cannot read " << path);
  std::vector<BadScene> rows;
  std::string line;
  while (std::getline(f, line)) {
    if (line.size() < 4 || line[0] != '|' || !std::isdigit(static_cast<unsigned char>(line[2]))) continue;
    BadScene b;
    b.row = std::stoi(line.substr(2));
    const auto a1 = line.find('`'), a2 = line.find('`', a1 + 1);
    const auto b1 = line.find('`', a2 + 1), b2 = line.find('`', b1 + 1);
    BOOST_TEST_REQUIRE((a1 != std::string::npos && b2 != std::string::npos), "malformed row " << b.row);
    const std::string t = line.substr(a1 + 1, a2 - a1 - 1);
    for (std::size_t k = 0; k < t.size(); ++k) {
      if (t[k] == '\\' && k + 1 < t.size() && t[k + 1] == 'n') {
        b.text += '\n';
        ++k;
      } else {
        b.text += t[k];
      }
    }
    b.expected = line.substr(b1 + 1, b2 - b1 - 1);
    rows.push_back(b);
  }
  return rows;
}

}  // namespace

BOOST_AUTO_TEST_SUITE(scene_scene_file)

BOOST_AUTO_TEST_CASE(every_bad_scene_is_refused) {
  const auto rows = read_table(fs::path(POLYDEM_TESTS_DIR) / "scene" / "bad_scenes.md");
  BOOST_TEST(rows.size() >= 60u);
  for (const BadScene& b : rows) {
    std::string message;
    try {
      const Scene s = parse_scene(b.text, "scene.toml");
      build_system(s);  // some problems only show when the gas is built
    } catch (const InvalidArgument& e) {
      message = e.what();
    }
    BOOST_TEST_CONTEXT("row " << b.row << ": " << b.text) {
      BOOST_TEST(!message.empty(), "accepted");
      BOOST_TEST(message.find(b.expected) != std::string::npos, "message: " << message);
    }
  }
}

BOOST_AUTO_TEST_CASE(shipped_scenes_parse_and_build) {
  int count = 0;
  for (const auto& e : fs::directory_iterator(fs::path(POLYDEM_SOURCE_DIR) / "data" / "scenes")) {
    if (e.path().extension() != ".toml") continue;
    ++count;
    BOOST_TEST_CONTEXT(e.path()) {
      const Scene s = load_scene(e.path().string());
      BOOST_TEST(s.n >= 2u);
      if (s.n <= 300) BOOST_TEST(build_system(s).particles().size() == s.n);
    }
  }
  BOOST_TEST(count >= 12);
}

BOOST_AUTO_TEST_CASE(shipped_sweeps_parse_and_their_members_validate) {
  int count = 0;
  for (const auto& e : fs::recursive_directory_iterator(fs::path(POLYDEM_SOURCE_DIR) / "data" / "sweeps")) {  // dt_study/ too
    if (e.path().extension() != ".toml") continue;
    ++count;
    BOOST_TEST_CONTEXT(e.path()) {
      const Sweep w = load_sweep(e.path().string());
      BOOST_TEST(!w.scenes.empty());
      BOOST_TEST(!w.seeds.empty());
      for (std::size_t k = 0; k < w.scenes.size(); ++k) {
        const Scene s = sweep_member(w, k, w.seeds.back());
        BOOST_TEST(s.seed == w.seeds.back());
        if (w.n) BOOST_TEST(s.n == *w.n);
        if (w.end_time) BOOST_TEST(s.end_time == *w.end_time);
        if (w.velocity_sigma) BOOST_TEST(s.velocity_sigma == *w.velocity_sigma);
        if (w.dt) {  // a step the sweep sets must be within the scene's stability limit
          BOOST_TEST((s.dt == *w.dt));
          BOOST_CHECK_NO_THROW(check_run(s));
        }
        // A member whose N the sweep changes says so in its name (pictures, summaries).
        if (w.n && load_scene(w.scenes[k]).n != *w.n)
          BOOST_TEST(s.name.find("(N = " + std::to_string(*w.n) + " in this sweep)") != std::string::npos);
      }
    }
  }
  BOOST_TEST(count >= 2);
}

namespace {

// Writes sweeps of quick.toml with one [override] key set to a value, into
// a fresh folder of this process's own (two checkouts testing at once must
// not share it; removed with the object).
struct OverrideSweeps {
  fs::path dir;
  std::string key, scene = (fs::path(POLYDEM_SOURCE_DIR) / "data" / "scenes" / "quick.toml").string();
  OverrideSweeps(const std::string& folder, std::string k) : dir(fs::temp_directory_path() / (folder + "-" + std::to_string(::getpid()))), key(std::move(k)) {
    fs::create_directories(dir);
  }
  ~OverrideSweeps() { fs::remove_all(dir); }
  std::string write(const std::string& name, const std::string& value) const {
    const fs::path p = dir / name;
    std::ofstream(p) << "scenes = [\"" << scene << "\"]\nseeds = [3]\n[override]\n" << key << " = " << value << "\n";
    return p.string();
  }
  // Values the scene refuses are refused with the override named, and so
  // is a string.
  void check_refused(std::initializer_list<const char*> bad) const {
    for (const std::string v : bad) {
      try {
        sweep_member(load_sweep(write("bad.toml", v)), 0, 3);
        BOOST_ERROR("accepted " << key << " = " << v);
      } catch (const InvalidArgument& e) {
        const std::string m = e.what();
        BOOST_TEST(m.find("with the sweep's overrides") != std::string::npos, m);
        BOOST_TEST(m.find(key) != std::string::npos, m);
      }
    }
    try {
      load_sweep(write("text.toml", "\"fast\""));
      BOOST_ERROR("accepted a string");
    } catch (const InvalidArgument& e) {
      BOOST_TEST(std::string(e.what()).find(key) != std::string::npos, e.what());
    }
  }
};

}  // namespace

BOOST_AUTO_TEST_CASE(sweep_override_of_velocity_sigma) {
  // Another reading of the units (REPRODUCTION.md): the same scenes at
  // another speed scale. The member says so in its name; a value the scene
  // would refuse is refused with the scene's message and the override named.
  const OverrideSweeps f("polydem_test_sweep_sigma", "velocity_sigma");
  const Sweep w = load_sweep(f.write("good.toml", "100.0"));
  BOOST_REQUIRE(w.velocity_sigma.has_value());
  const Scene s = sweep_member(w, 0, 3);
  BOOST_TEST(s.velocity_sigma == 100.0);
  BOOST_TEST(s.name.find("(velocity_sigma = 100 m/s in this sweep)") != std::string::npos, s.name);
  BOOST_TEST(load_scene(f.scene).velocity_sigma != 100.0);
  f.check_refused({"0.0", "-1.0", "2000.0"});
}

BOOST_AUTO_TEST_CASE(sweep_override_of_gamma_n) {
  // Stronger damping for every scene of a sweep (REPRODUCTION.md, beyond the
  // paper): the member says so in its name; a value the scene would refuse
  // is refused with the scene's message and the override named.
  const OverrideSweeps f("polydem_test_sweep_gamma", "gamma_n");
  const Sweep w = load_sweep(f.write("good.toml", "3000.0"));
  BOOST_REQUIRE(w.gamma_n.has_value());
  const Scene s = sweep_member(w, 0, 3);
  BOOST_TEST(s.gamma_n == 3000.0);
  // The paper preset derives gamma_T = gamma_N / 3 from it.
  const System sys = build_system(s);
  BOOST_TEST(sys.params().contact.cundall_strack()->gamma_t == 1000.0, boost::test_tools::tolerance(1e-12));
  BOOST_TEST(s.name.find("(gamma_N = 3000 1/s in this sweep)") != std::string::npos, s.name);
  BOOST_TEST(load_scene(f.scene).gamma_n != 3000.0);
  f.check_refused({"-1.0", "2e9"});
}

BOOST_AUTO_TEST_CASE(sweep_override_of_integrator_and_dt) {
  // The time-step study (docs/TIME_STEP.md) runs the same scenes under
  // another scheme and step: members say so in their name; "auto" restores
  // the advice; a step the scene refuses (above its stability limit) is
  // refused by check_run with the scene's message, before anything runs.
  const OverrideSweeps fi("polydem_test_sweep_integrator", "integrator");
  const Scene base = load_scene(fi.scene);
  BOOST_REQUIRE((base.integrator == IntegratorKind::gear_pc5));
  const Scene v = sweep_member(load_sweep(fi.write("good.toml", "\"verlet\"")), 0, 3);
  BOOST_TEST((v.integrator == IntegratorKind::velocity_verlet));
  BOOST_TEST(v.name.find("(verlet in this sweep)") != std::string::npos, v.name);
  for (const char* bad : {"\"rk4\"", "3"}) {
    try {
      load_sweep(fi.write("bad.toml", bad));
      BOOST_ERROR("accepted integrator = " << bad);
    } catch (const InvalidArgument& e) {
      BOOST_TEST(std::string(e.what()).find("override.integrator") != std::string::npos, e.what());
    }
  }
  const OverrideSweeps fd("polydem_test_sweep_dt", "dt");
  const Scene d = sweep_member(load_sweep(fd.write("good.toml", "2e-5")), 0, 3);
  BOOST_REQUIRE(d.dt.has_value());
  BOOST_TEST(*d.dt == 2e-5);
  BOOST_TEST(d.name.find("(dt = 2e-05 s in this sweep)") != std::string::npos, d.name);
  BOOST_TEST(build_system(d).params().dt == 2e-5);
  const Scene a = sweep_member(load_sweep(fd.write("auto.toml", "\"auto\"")), 0, 3);
  BOOST_TEST(!a.dt.has_value());
  BOOST_TEST(build_system(a).params().dt == build_system(base).params().dt);
  fd.check_refused({"0.0", "-1e-5", "2.0"});
  try {
    check_run(sweep_member(load_sweep(fd.write("unstable.toml", "0.5")), 0, 3));
    BOOST_ERROR("accepted dt = 0.5 s");
  } catch (const InvalidArgument& e) {
    BOOST_TEST(std::string(e.what()).find("stability limit") != std::string::npos, e.what());
  }
}

BOOST_AUTO_TEST_CASE(round_trip_through_toml) {
  Scene s = default_scene();
  s.species = {Species{}, Species{}, Species{}};
  s.species[1].shape = SpeciesShape::disc;
  s.species[1].radius = 0.7;
  s.species[1].fraction = 0.25;
  s.species[2].shape = SpeciesShape::polygon;
  s.species[2].vertices = {Vec2(0, 0), Vec2(1.5, 0), Vec2(0.3, 1.1)};
  s.spin_sigma = 0.125;
  s.dt = 3e-5;
  s.periodic = false;
  s.end_energy_ratio = 0.01;
  const std::string text = to_toml(s);
  const Scene back = parse_scene(text, "round trip");
  BOOST_TEST(to_toml(back) == text);
  BOOST_TEST(back.species.size() == 3u);
  BOOST_TEST(back.species[2].vertices.size() == 3u);
  BOOST_TEST(*back.dt == 3e-5);
  BOOST_TEST(*back.spin_sigma == 0.125);
  BOOST_TEST(!back.periodic);
  // The default scene itself.
  BOOST_TEST(to_toml(parse_scene(to_toml(default_scene()), "default")) == to_toml(default_scene()));
}

// Windows line ends (CRLF) read as the same scene; errors keep their line
// numbers. toml11 3.7.1 had refused "[gas]\r\n" as "invalid line format".
BOOST_AUTO_TEST_CASE(crlf_line_ends_read_as_the_same_scene) {
  Scene s = default_scene();
  s.species.resize(2);
  s.species[1].shape = SpeciesShape::polygon;
  s.species[1].vertices = {Vec2(0, 0), Vec2(1.5, 0), Vec2(0.3, 1.1)};
  s.name = "crlf";
  const std::string lf = to_toml(s);
  std::string crlf;
  for (const char c : lf) crlf += c == '\n' ? std::string("\r\n") : std::string(1, c);
  BOOST_TEST(to_toml(parse_scene(crlf, "crlf.toml")) == lf);
  BOOST_TEST(to_toml(parse_scene(crlf.substr(0, crlf.size() - 1), "crlf.toml")) == lf);  // a last CR without its LF
  try {
    parse_scene("# one\r\n[gas]\r\nn = 1\r\n", "crlf.toml");
    BOOST_ERROR("n = 1 accepted");
  } catch (const InvalidArgument& e) {
    BOOST_TEST(std::string(e.what()).find("crlf.toml:3: gas.n") != std::string::npos, e.what());
  }
}

// toml11 scans a value's line once per value: a line of 2e5 values took
// minutes. Lines above 16384 bytes are refused with their number; the same
// values broken over lines are read.
BOOST_AUTO_TEST_CASE(overlong_lines_are_refused_and_broken_ones_read) {
  std::string one = "[observe]\ntimes = [", broken = "[observe]\ntimes = [\n";
  for (int k = 1; k <= 4000; ++k) {
    const std::string v = std::to_string(k * 1e-3) + ", ";
    one += v;
    broken += v + (k % 100 == 0 ? "\n" : "");
  }
  one += "]\n[run]\nend_time = 5.0\n";
  broken += "]\n[run]\nend_time = 5.0\n";
  try {
    parse_scene(one, "long.toml");
    BOOST_ERROR("a line of " << one.size() << " bytes accepted");
  } catch (const InvalidArgument& e) {
    BOOST_TEST(std::string(e.what()).find("long.toml:2: the line is ") != std::string::npos, e.what());
    BOOST_TEST(std::string(e.what()).find("lines are at most 16384 bytes") != std::string::npos, e.what());
  }
  BOOST_TEST(parse_scene(broken, "broken.toml").snapshot_times.size() == 4000u);
}

BOOST_AUTO_TEST_CASE(text_that_is_not_utf8_is_refused) {
  // Found by the scene fuzzer: invalid UTF-8 in a literal string made
  // toml11 3.7.1 read out of bounds (tests/fuzz/corpus/scene/regression-*).
  const std::vector<std::pair<std::string, std::string>> cases{
      {"name = 'a\xfb b'\n", ":1: byte 0xFB at offset 9 is not valid UTF-8"},
      {"# ok\nname = \"\xc3\"\n", ":2: byte 0xC3 at offset 13 starts an invalid UTF-8 sequence"},
      {"name = \"\xc0\xaf\"", "overlong or invalid code point"},
      {"name = \"\xed\xa0\x80\"", "overlong or invalid code point"},  // a UTF-16 surrogate
      {std::string("name = \"a\0b\"", 12), "is a control character"},
      {"name = \"\xe2\x82", "truncated UTF-8 sequence"},
  };
  for (const auto& [text, expected] : cases) {
    try {
      parse_scene(text, "scene.toml");
      BOOST_ERROR("accepted: " << text);
    } catch (const InvalidArgument& e) {
      BOOST_TEST(std::string(e.what()).find(expected) != std::string::npos, e.what());
    }
  }
  // Valid UTF-8 beyond ASCII is fine.
  BOOST_TEST(parse_scene("name = \"Kanzaki \xc3\xa9t al. \xe2\x80\x94 \xf0\x9f\x98\x80\"", "utf8").name.size() == 24u);
}

BOOST_AUTO_TEST_CASE(names_round_trip_or_are_refused) {
  // Quotes, backslashes, TOML's own syntax, shell and gnuplot syntax and
  // non-ASCII text are kept as they are, through scene.toml and back.
  const std::vector<std::string> good{"q'\" `touch x` $(rm -rf y); \\ \\n", "[gas]\\u0041 = 1 # not a comment",
                                      "Gr\xc3\xb6\xc3\x9f" "e \xe2\x98\x83 \xf0\x9f\x98\x80", "''' \"\"\"",
                                      std::string(256, 'n')};
  for (const std::string& name : good) {
    Scene s = default_scene();
    s.name = name;
    const Scene back = parse_scene(to_toml(s), "names");
    BOOST_TEST(back.name == name);
    BOOST_TEST(to_toml(back) == to_toml(s));
  }
  // Control characters are refused by validate() in code and in files, and
  // a scene built in code that holds one still writes TOML that parses (to
  // the same refusal, not a syntax error).
  const std::vector<std::string> bad{"a\nb", "tab\t", "\x1b[2J", "x\x7f", "c1 \xc2\x85", std::string(257, 'n'), ""};
  for (const std::string& name : bad) {
    Scene s = default_scene();
    s.name = name;
    BOOST_CHECK_THROW(validate(s), InvalidArgument);
    try {
      parse_scene(to_toml(s), "bad name");
      BOOST_ERROR("accepted a name of " << name.size() << " bytes");
    } catch (const InvalidArgument& e) {
      BOOST_TEST(std::string(e.what()).find("bad name:1: name: ") != std::string::npos, e.what());
    }
  }
}

BOOST_AUTO_TEST_CASE(deep_nesting_is_refused_before_the_parser_recurses) {
  // toml11 parses nesting by recursion: 100000 levels overflowed its stack.
  for (const std::string open : {"[", "{a = ", "[{a = "}) {
    std::string text = "x = ";
    for (int k = 0; k < 100000; ++k) text += open;
    try {
      parse_scene(text, "deep.toml");
      BOOST_ERROR("accepted " << open);
    } catch (const InvalidArgument& e) {
      BOOST_TEST(std::string(e.what()).find("deep.toml:1: arrays and inline tables are nested more than 8 deep") !=
                     std::string::npos,
                 e.what());
    }
  }
  // Eight levels pass the scanner (the scene then refuses the key).
  try {
    parse_scene("x = [[[[[[[[1]]]]]]]]", "eight.toml");
    BOOST_ERROR("accepted an unknown key");
  } catch (const InvalidArgument& e) {
    BOOST_TEST(std::string(e.what()).find("x: unknown key") != std::string::npos, e.what());
  }
  // Brackets inside strings of every kind and in comments do not count.
  const std::string quoted = "name = \"[[[[[[[[[[\"\n# [[[[[[[[[[\n[gas]\nseed = 3 # {{{{{{{{{{\n"
                             "[[particles]]\naspect = 2.0\n";
  BOOST_TEST(parse_scene(quoted, "quoted").seed == 3u);
  BOOST_TEST(parse_scene("name = '''[[[[[[[[[ [[[[[['''", "literal").name == "[[[[[[[[[ [[[[[[");
  BOOST_TEST(parse_scene("name = \"\"\"a\\\"[[[[[[[[[[\"\"\"", "multi").name == "a\"[[[[[[[[[[");
  // And a file too large to be a scene is refused unread.
  BOOST_CHECK_THROW(parse_scene(std::string(5u << 20, ' '), "huge.toml"), InvalidArgument);
}

BOOST_AUTO_TEST_CASE(species_shares_are_normalised_without_overflow) {
  Scene s = default_scene();
  s.n = 200;
  s.observe = {Observable::energy};
  s.snapshot_times.clear();
  s.species = {Species{}, Species{}};
  s.species[1].shape = SpeciesShape::disc;
  for (const double f : {1e308, 1.0, 1e-300}) {
    s.species[0].fraction = s.species[1].fraction = f;
    const System sys = build_system(s);
    std::size_t discs = 0;
    for (std::size_t k = 0; k < sys.particles().size(); ++k)
      discs += sys.shape(sys.particles().shape[k]).kind() == ShapeKind::disc;
    BOOST_TEST(discs == 100u, "fraction " << f);
    BOOST_TEST(std::isfinite(sys.params().box.size.x()));
  }
}

BOOST_AUTO_TEST_CASE(the_advised_step_is_within_the_damping_limit) {
  // dt = "auto" keeps gamma_N dt <= 0.025 at every accepted damping; at the
  // paper's damping (1e3 1/s) and below it is still t_c / 50.
  Scene s = default_scene();
  for (const double gamma : {1.0, 1e3, 3e3, 1e5, 1e9}) {
    s.gamma_n = gamma;
    const RunEstimate e = estimate_run(s);
    BOOST_TEST(gamma * e.dt <= 0.025 * (1 + 1e-12), "gamma " << gamma << ": dt " << e.dt);
    if (gamma <= 1e3) BOOST_TEST(gamma * e.dt < 0.0237, "gamma " << gamma << ": dt " << e.dt);
  }
}

BOOST_AUTO_TEST_CASE(initial_energy_is_set_exactly) {
  // gas.energy_per_particle: the translational energy per particle to
  // round-off, zero momentum kept, and the spins scaled with the speeds.
  Scene s = parse_scene("[gas]\nn = 120\nenergy_per_particle = 0.0025\n[[particles]]\naspect = 2.0\n", "energy");
  BOOST_TEST(*s.energy_per_particle == 0.0025);
  BOOST_TEST(to_toml(parse_scene(to_toml(s), "again")) == to_toml(s));
  const System sys = build_system(s);
  BOOST_TEST(std::abs(sys.translational_energy() / 120.0 - 0.0025) < 1e-15);
  double px = 0.0, py = 0.0, scale = 0.0;
  const Particles& p = sys.particles();
  for (std::size_t k = 0; k < p.size(); ++k) {
    px += p.mass[k] * p.vx[k];
    py += p.mass[k] * p.vy[k];
    scale += p.mass[k] * std::hypot(p.vx[k], p.vy[k]);
  }
  BOOST_TEST(std::abs(px) < 1e-12 * scale);
  BOOST_TEST(std::abs(py) < 1e-12 * scale);
  // The same draw as velocity_sigma = sqrt(E / mean mass), scaled: the
  // ratio of rotational to translational energy is the draw's.
  Scene plain = s;
  plain.energy_per_particle.reset();
  double mass = 0.0;
  for (std::size_t k = 0; k < p.size(); ++k) mass += p.mass[k];
  plain.velocity_sigma = std::sqrt(0.0025 / (mass / 120.0));
  const System ref = build_system(plain);
  BOOST_TEST(std::abs(sys.rotational_energy() / sys.translational_energy() -
                      ref.rotational_energy() / ref.translational_energy()) < 1e-12);
  // Both keys at once are refused.
  BOOST_CHECK_THROW(parse_scene("[gas]\nvelocity_sigma = 1.0\nenergy_per_particle = 1.0\n", "both"), InvalidArgument);
}

BOOST_AUTO_TEST_CASE(missing_file_is_named) {
  try {
    load_scene("/nonexistent/scene.toml");
    BOOST_FAIL("accepted");
  } catch (const InvalidArgument& e) {
    BOOST_TEST(std::string(e.what()).find("/nonexistent/scene.toml: cannot open") != std::string::npos);
  }
}

BOOST_AUTO_TEST_SUITE_END()
