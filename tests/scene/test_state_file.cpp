// State files (scene/state_file.hpp): written and read back to the bit, a
// run started from one bit-identical to one started from the same state
// built in code, the energy option applied to it, and the refusals of
// malformed files and of scenes that do not fit them.
#include "polydem/core/error.hpp"
#include "polydem/scene/scene.hpp"
#include "polydem/scene/scene_file.hpp"
#include "polydem/scene/state_file.hpp"
#include "polydem/simulation/presets.hpp"
#include "polydem/simulation/state_hash.hpp"

#include <boost/test/unit_test.hpp>

#include <bit>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>
#include <unistd.h>

using namespace polydem;
namespace fs = std::filesystem;

namespace {

// Rectangles, Voronoi cells (several variants) and discs in one gas, so that
// the file's species and variants matter.
Scene mixed_scene() {
  Scene s;
  s.name = "state file test";
  Species rect;
  rect.aspect = 3.0;
  Species cells;
  cells.shape = SpeciesShape::voronoi;
  cells.aspect = 2.0;
  cells.variants = 4;
  Species disc;
  disc.shape = SpeciesShape::disc;
  disc.radius = 0.6;
  s.species = {rect, cells, disc};
  s.n = 90;
  s.area_fraction = 0.1;
  s.seed = 5;
  s.gamma_n = 100.0;
  s.end_time = 1.0;
  return s;
}

// A folder of this process's own, removed at the end.
struct Folder {
  fs::path dir = fs::temp_directory_path() / ("polydem-test-state-" + std::to_string(::getpid()));
  Folder() { fs::create_directories(dir); }
  ~Folder() {
    std::error_code ec;
    fs::remove_all(dir, ec);
  }
  std::string write(const std::string& name, const std::string& text) const {
    std::ofstream(dir / name, std::ios::binary) << text;
    return (dir / name).string();
  }
};

bool same_bits(double a, double b) { return std::bit_cast<std::uint64_t>(a) == std::bit_cast<std::uint64_t>(b); }

}  // namespace

BOOST_AUTO_TEST_SUITE(scene_state_file)

BOOST_AUTO_TEST_CASE(a_state_file_reads_back_every_value_to_the_bit) {
  const Scene scene = mixed_scene();
  System system = build_system(scene);
  system.run(3000);  // contacts, spins, wrapped positions, reordered slots
  const GasState g = gas_state(system, scene);
  const std::string text = state_csv(g);
  const GasState back = parse_state_csv(text, "test");
  BOOST_TEST(state_csv(back) == text);
  BOOST_TEST(same_bits(back.time, system.time()));
  BOOST_TEST(back.box.is_periodic());
  BOOST_TEST(same_bits(back.box.size.x(), system.params().box.size.x()));
  BOOST_TEST(same_bits(back.box.size.y(), system.params().box.size.y()));
  const Particles& p = system.particles();
  BOOST_TEST_REQUIRE(back.particles.size() == p.size());
  int mismatches = 0, species_seen[3] = {0, 0, 0};
  for (std::uint32_t id = 0; id < p.size(); ++id) {
    const std::size_t k = system.index_of(id);
    const ParticleState& q = back.particles[id];
    mismatches += !(same_bits(q.x, p.x[k]) && same_bits(q.y, p.y[k]) && same_bits(q.angle, p.angle[k]) &&
                    same_bits(q.vx, p.vx[k]) && same_bits(q.vy, p.vy[k]) && same_bits(q.spin, p.omega[k]));
    ++species_seen[q.species];
  }
  BOOST_TEST(mismatches == 0);
  for (int c : species_seen) BOOST_TEST(c == 30);  // every species, in its share
}

// A run from the file (through build_system, with another damping: the
// point of chaining) against the same state put into a System by hand.
BOOST_AUTO_TEST_CASE(a_run_from_a_state_file_is_bit_identical_to_the_same_state_built_in_code) {
  const Folder folder;
  const Scene scene = mixed_scene();
  System source = build_system(scene);
  source.run(2000);
  const std::string file = folder.write("state.csv", state_csv(gas_state(source, scene)));

  Scene next = scene;
  next.start = file;
  next.gamma_n = 10.0;
  next.n = 7;                 // not used with a start file
  next.area_fraction = 0.3;   // nor this
  System from_file = build_system(next);

  System in_code(from_file.params());
  for (std::uint32_t k = 0; k < from_file.shape_count(); ++k) in_code.add_shape(from_file.shape(k), paper::areal_density());
  const Particles& p = source.particles();
  for (std::uint32_t id = 0; id < p.size(); ++id) {
    const std::size_t k = source.index_of(id);
    in_code.add_particle(p.shape[k], Pose(p.x[k], p.y[k], p.angle[k]), Vec2(p.vx[k], p.vy[k]), p.omega[k]);
  }
  BOOST_TEST(from_file.particles().size() == p.size());
  BOOST_TEST(state_hash(from_file) == state_hash(in_code));
  from_file.run(3000);
  in_code.run(3000);
  BOOST_TEST(state_hash(from_file) == state_hash(in_code));
  BOOST_TEST(from_file.collisions() > 0u);
  // A new run: its clock starts at 0 (and adds dt step by step).
  BOOST_TEST(from_file.time() == 3000 * from_file.params().dt, boost::test_tools::tolerance(1e-12));
}

BOOST_AUTO_TEST_CASE(energy_per_particle_rescales_a_started_gas_exactly) {
  const Folder folder;
  const Scene scene = mixed_scene();
  const System source = build_system(scene);
  Scene next = scene;
  next.start = folder.write("state.csv", state_csv(gas_state(source, scene)));
  next.energy_per_particle = 2.5;  // J
  const System hot = build_system(next);
  BOOST_TEST(hot.translational_energy() == 2.5 * 90, boost::test_tools::tolerance(1e-13));
  // The same directions and the same ratio of spin to speed.
  const double f = std::sqrt(hot.translational_energy() / source.translational_energy());
  BOOST_TEST(hot.particles().vx[3] == f * source.particles().vx[3], boost::test_tools::tolerance(1e-13));
  BOOST_TEST(hot.rotational_energy() == f * f * source.rotational_energy(), boost::test_tools::tolerance(1e-12));
}

BOOST_AUTO_TEST_CASE(a_scene_file_names_its_start_file_relative_to_its_folder_and_round_trips) {
  const Folder folder;
  const Scene scene = mixed_scene();
  fs::create_directories(folder.dir / "runs");
  folder.write("runs/state.csv", state_csv(gas_state(build_system(scene), scene)));
  std::string text = to_toml(scene);
  // The [gas] table of a started scene: start only.
  const std::size_t from = text.find("[gas]"), to = text.find("\n[", from + 1);
  text.replace(from, to - from, "[gas]\nstart = \"runs/state.csv\"\n");
  const std::string path = folder.write("next.toml", text);
  const Scene loaded = load_scene(path);
  BOOST_TEST(loaded.start == (folder.dir / "runs/state.csv").string());
  BOOST_TEST(build_system(loaded).particles().size() == 90u);
  BOOST_TEST(to_toml(parse_scene(to_toml(loaded), "again")) == to_toml(loaded));
  // Keys the file stands for are refused beside it.
  for (const char* key : {"n = 5", "area_fraction = 0.1", "seed = 2", "velocity_sigma = 1.0", "boundary = \"walls\""}) {
    BOOST_CHECK_EXCEPTION(parse_scene("[gas]\nstart = \"x.csv\"\n" + std::string(key) + "\n", "t"), InvalidArgument,
                          [](const InvalidArgument& e) {
                            return std::string(e.what()).find("cannot be given with gas.start") != std::string::npos;
                          });
  }
}

BOOST_AUTO_TEST_CASE(malformed_state_files_and_mismatched_scenes_are_refused_with_the_line) {
  const std::string head =
      "# polydem state file, format 1\n# box = periodic\n# box_lower_m = 0,0\n# box_size_m = 40,40\n"
      "id,species,variant,x_m,y_m,angle_rad,vx_m_per_s,vy_m_per_s,spin_rad_per_s\n";
  const std::string two = "0,0,0,1,1,0,0.1,0,0\n1,0,0,20,20,0,-0.1,0,0\n";
  BOOST_TEST(parse_state_csv(head + two, "t").particles.size() == 2u);
  const std::pair<std::string, std::string> bad[] = {
      {"id,species\n", "t:1: not a polydem state file"},
      {"# polydem state file, format 1\n# box = periodic\n" + head.substr(head.find("id,")) + two, "the header must give box"},
      {head + "0,0,0,1,1,0,0.1,0,0\n", "fewer than 2 particles"},
      {head + "0,0,0,1,1,0,0.1,0,0\n2,0,0,20,20,0,0,0,0\n", "t:7: id 2 where 1 was expected"},
      {head + two + "2,0,0,nan,1,0,0,0,0\n", "t:8: x_m: 'nan' is not a finite number"},
      {head + two + "2,0,0,41,1,0,0,0,0\n", "t:8: position (41, 1) m is outside the box"},
      {head + two + "2,0,0,1,1,0,0,0\n", "t:8: expected 9 fields"},
      {head + two + "2,-1,0,1,1,0,0,0,0\n", "t:8: species: '-1' is not a whole number"},
      {head + two + "2,0,0,1,1,0,2e4,0,0\n", "speed 20000 m/s; allowed: at most 1e4"},
      {"# polydem state file, format 1\n# box = sphere\n", "t:2: box: 'sphere' is not one of periodic, walls"},
      {"# polydem state file, format 1\n# colour = red\n", "unknown header key 'colour'"},
      {"# polydem state file, format 1\n# box_size_m = 0,4\n", "the sides must be > 0"},
  };
  for (const auto& [text, fragment] : bad) {
    BOOST_TEST_CONTEXT(fragment) {
      BOOST_CHECK_EXCEPTION(parse_state_csv(text, "t"), InvalidArgument, [&](const InvalidArgument& e) {
        const bool found = std::string(e.what()).find(fragment) != std::string::npos;
        if (!found) BOOST_TEST_MESSAGE("got: " << e.what());
        return found;
      });
    }
  }
  // A file whose species the scene does not have, and one that is missing.
  const Folder folder;
  Scene s = mixed_scene();
  s.species.resize(1);
  s.start = folder.write("three.csv", head + two + "2,2,0,5,5,0,0,0,0\n");
  BOOST_CHECK_EXCEPTION(build_system(s), InvalidArgument, [](const InvalidArgument& e) {
    return std::string(e.what()).find("particle 2 is of species 2 variant 0, which this scene does not have") !=
           std::string::npos;
  });
  s.start = (folder.dir / "none.csv").string();
  BOOST_CHECK_EXCEPTION(build_system(s), InvalidArgument, [](const InvalidArgument& e) {
    return std::string(e.what()).find("scene: gas.start: ") == 0 && std::string(e.what()).find("no such file") != std::string::npos;
  });
  // Particles placed on one point (a hand-made start): refused before a
  // step, naming the pair and their lines (a blank line between the rows
  // moves the second), and how many more pairs.
  s.start = folder.write("stacked.csv", head + "0,0,0,5,5,0,0.1,0,0\n\n1,0,0,5,5,0,-0.1,0,0\n2,0,0,5,5.2,0,0,0.1,0\n");
  BOOST_CHECK_EXCEPTION(build_system(s), InvalidArgument, [](const InvalidArgument& e) {
    const std::string m = e.what();
    BOOST_TEST_MESSAGE("got: " << m);
    return m.find("particles 0 (line 6) and 1 (line 8) overlap by 100% of the smaller one's area") != std::string::npos &&
           m.find("(and 2 more pairs)") != std::string::npos && m.find("allowed: overlaps of at most 20%") != std::string::npos;
  });
  // Touching lightly is a start like any other.
  s.start = folder.write("touching.csv", head + "0,0,0,5,5,0,0.1,0,0\n1,0,0,5,5.99,0,-0.1,0,0\n");
  try {
    build_system(s);
  } catch (const InvalidArgument& e) {
    BOOST_FAIL("a start touching lightly was refused: " << e.what());
  }
}

BOOST_AUTO_TEST_SUITE_END()
