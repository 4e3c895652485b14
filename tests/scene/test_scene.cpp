// scene.cpp: a scene's contact model (the paper preset, or the law and
// parameters given, clamps by the law's default), names, snapshot tags, the
// run estimate against its closed form, and the System a scene builds.
#include "polydem/core/error.hpp"
#include "polydem/scene/scene.hpp"
#include "polydem/scene/scene_file.hpp"
#include "polydem/simulation/presets.hpp"

#include <boost/test/unit_test.hpp>

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

using namespace polydem;

BOOST_AUTO_TEST_SUITE(scene_scene)

BOOST_AUTO_TEST_CASE(the_paper_preset_gives_the_papers_laws) {
  Scene s;
  s.gamma_n = 300.0;
  const ContactModel m = contact_model(s);
  const auto& area = std::get<AreaLaw::Params>(m.normal);
  BOOST_TEST(area.k_n == paper::k_n);
  BOOST_TEST(area.gamma_n == 300.0);
  BOOST_TEST(!area.clamp_repulsive);  // the paper's law has no clamp
  const CundallStrack::Params* f = m.cundall_strack();
  BOOST_TEST_REQUIRE(f != nullptr);
  BOOST_TEST(f->k_t == 40.0);
  BOOST_TEST(f->gamma_t == 100.0, boost::test_tools::tolerance(1e-15));
  BOOST_TEST(f->mu == 0.25);
  s.friction = false;
  BOOST_TEST(!contact_model(s).frictional());
}

// A scene file's laws: each clamps by its own default unless told, and the
// laws come back from the file's text as they went in.
BOOST_AUTO_TEST_CASE(each_law_clamps_by_its_own_default_unless_told) {
  const std::string discs = "[[particles]]\nshape = \"disc\"\n[contact]\npreset = \"none\"\nareal_density = 1.0\n";
  auto model = [&](const std::string& more) { return contact_model(parse_scene(discs + more, "test")); };
  BOOST_TEST(std::get<HertzLaw::Params>(model("law = \"hertz\"\n").normal).clamp_repulsive);
  BOOST_TEST(!std::get<HertzLaw::Params>(model("law = \"hertz\"\nclamp_repulsive = false\n").normal).clamp_repulsive);
  BOOST_TEST(!std::get<LinearDepthLaw::Params>(model("law = \"linear\"\n").normal).clamp_repulsive);
  BOOST_TEST(std::get<LinearDepthLaw::Params>(model("law = \"linear\"\nclamp_repulsive = true\n").normal).clamp_repulsive);
  const ContactModel m = model("law = \"linear\"\nk_n = 2e3\ngamma_n = 30.0\nk_t = 500.0\nmu = 0.4\n");
  const auto& lin = std::get<LinearDepthLaw::Params>(m.normal);
  BOOST_TEST(lin.k_n == 2e3);
  BOOST_TEST(lin.gamma_n == 30.0);
  BOOST_TEST_REQUIRE(m.cundall_strack() != nullptr);
  BOOST_TEST(m.cundall_strack()->k_t == 500.0);
  BOOST_TEST(m.cundall_strack()->gamma_t == 10.0);  // gamma_n / 3 when not given
  BOOST_TEST(m.cundall_strack()->mu == 0.4);
  BOOST_TEST(!model("friction = false\n").frictional());
  // Through to_toml and back, the same laws.
  const Scene s = parse_scene(discs + "law = \"hertz\"\nrho = 2e5\ndissipation = 1e-3\nk_t = 80.0\n", "test");
  const Scene back = parse_scene(to_toml(s), "round trip");
  const auto& h = std::get<HertzLaw::Params>(back.contact.normal);
  BOOST_TEST(h.rho == 2e5);
  BOOST_TEST(h.dissipation == 1e-3);
  BOOST_TEST(h.clamp_repulsive);
  BOOST_TEST(back.contact.cundall_strack()->k_t == 80.0);
  BOOST_TEST(to_toml(back) == to_toml(s));
}

// A Scene holds its laws: a program may give any ContactModel, a user's law
// included (which runs, but cannot be written to a scene file).
BOOST_AUTO_TEST_CASE(a_scene_runs_the_contact_model_it_holds) {
  Scene s = default_scene();
  s.n = 40;
  s.paper_preset = false;
  s.areal_density = 1e-4;
  AreaLaw::Params a;
  a.k_n = 400.0;
  a.gamma_n = 50.0;
  s.contact.normal = a;
  s.contact.tangential = Frictionless::Params{};
  const System sys = build_system(s);
  BOOST_TEST(std::get<AreaLaw::Params>(sys.params().contact.normal).gamma_n == 50.0);
  BOOST_TEST(!sys.params().contact.frictional());
  BOOST_TEST(s.damping_rate() == 50.0);
}

BOOST_AUTO_TEST_CASE(contact_parameters_are_refused_with_the_scene_key) {
  Scene s;
  s.gamma_n = -3.0;
  try {
    validate(s);
    BOOST_FAIL("gamma_n = -3 was accepted");
  } catch (const InvalidArgument& e) {
    BOOST_TEST(std::string(e.what()) == "scene: contact.gamma_n = -3 is out of range; allowed: 0 to 1e9 1/s");
  }
}

BOOST_AUTO_TEST_CASE(names_and_snapshot_tags) {
  BOOST_TEST(name_problem("gas of rods, d = 5").empty());
  BOOST_TEST(!name_problem("").empty());
  BOOST_TEST(!name_problem("two\nlines").empty());
  BOOST_TEST(!name_problem(std::string(257, 'a')).empty());
  BOOST_TEST(snapshot_tag(45.0) == "t0045.000");
  BOOST_TEST(snapshot_tag(0.0015) != snapshot_tag(0.0025));  // 1 ms apart: two files
}

BOOST_AUTO_TEST_CASE(the_run_estimate_follows_from_dt_and_the_end_time) {
  Scene s = default_scene();
  s.dt = 2e-5;
  s.end_time = 10.0;
  s.snapshot_times = {0.0, 5.0};
  const RunEstimate e = estimate_run(s);
  BOOST_TEST(e.dt == 2e-5);
  BOOST_TEST(e.steps == 10.0 / 2e-5, boost::test_tools::tolerance(1e-12));
  BOOST_TEST(e.particle_steps == static_cast<double>(s.n) * e.steps, boost::test_tools::tolerance(1e-12));
  BOOST_TEST(e.memory_bytes > 0.0);
}

BOOST_AUTO_TEST_CASE(a_scene_builds_its_gas_with_its_settings) {
  Scene s = default_scene();
  s.n = 50;
  s.threads = 2;
  s.skin = 0.25;
  const System sys = build_system(s);
  BOOST_TEST(sys.particles().size() == 50u);
  BOOST_TEST(sys.params().threads.count == 2);
  BOOST_TEST(sys.params().neighbours.skin == 0.25);
  BOOST_TEST((sys.params().stepping == s.stepping));
  // The box holds the area fraction asked for.
  double area = 0.0;
  for (std::size_t i = 0; i < sys.particles().size(); ++i) area += sys.shape(sys.particles().shape[i]).area();
  const Vec2 side = sys.params().box.size;
  BOOST_TEST(area / (side.x() * side.y()) == s.area_fraction, boost::test_tools::tolerance(1e-12));
}

// A part of the scene's System (a rank's before its share arrives): the
// settings, shapes and step of the whole, none of the particles, the
// whole's count; a System with particles, or a part of no particles, is
// refused.
BOOST_AUTO_TEST_CASE(a_part_is_the_whole_without_its_particles) {
  Scene s;
  s.n = 300;
  s.seed = 5;
  const System whole = build_system(s);
  System part = build_system_part(s);
  BOOST_TEST(part.particles().size() == 0u);
  BOOST_TEST(part.total_particles() == 300u);
  BOOST_TEST(whole.total_particles() == 300u);
  BOOST_TEST(part.params().dt == whole.params().dt);
  BOOST_TEST(part.params().box.size.x() == whole.params().box.size.x());
  BOOST_TEST(part.shape_count() == whole.shape_count());
  System again = build_system(s);
  BOOST_CHECK_THROW(again.make_part(300), InvalidArgument);  // holds particles
  System empty(whole.params());
  BOOST_CHECK_THROW(empty.make_part(0), InvalidArgument);
  try {
    again.make_part(300);
  } catch (const InvalidArgument& e) {
    BOOST_TEST(std::string(e.what()).find("System::make_part") != std::string::npos);
  }
  Scene bad = s;
  bad.area_fraction = 0.9;  // refused by validate(), on every rank alike
  BOOST_CHECK_THROW(build_system_part(bad), InvalidArgument);
  // The clocks travel as bytes: a part takes a stepped whole's time, steps
  // and dt; bytes of another length are refused.
  System stepped = build_system(s);
  stepped.run(20);
  part.set_clock_bytes(stepped.clock_bytes());
  BOOST_TEST(part.time() == stepped.time());
  BOOST_TEST(part.steps() == stepped.steps());
  BOOST_TEST(part.collisions() == stepped.collisions());
  std::vector<std::byte> short_clocks = stepped.clock_bytes();
  short_clocks.pop_back();
  BOOST_CHECK_THROW(part.set_clock_bytes(short_clocks), InvalidArgument);
  // Only a part with no particles adopts records.
  BOOST_CHECK_THROW(stepped.adopt_records({}, {}, {}, {}, {}, 1), InvalidArgument);
  const std::vector<std::uint8_t> one_flag(1, 0);
  BOOST_CHECK_THROW(part.adopt_records({}, one_flag, {}, {}, {}, 1), InvalidArgument);  // no position for it
}

BOOST_AUTO_TEST_SUITE_END()
