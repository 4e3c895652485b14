// scene.cpp: a scene's contact model (the paper preset, or the law and
// parameters given, clamps by the law's default), names, snapshot tags, the
// run estimate against its closed form, and the System a scene builds.
#include "polydem/core/error.hpp"
#include "polydem/scene/scene.hpp"
#include "polydem/simulation/presets.hpp"

#include <boost/test/unit_test.hpp>

#include <cmath>
#include <string>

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

BOOST_AUTO_TEST_CASE(each_law_clamps_by_its_own_default_unless_told) {
  Scene s;
  s.paper_preset = false;
  s.areal_density = 1.0;
  Species disc;
  disc.shape = SpeciesShape::disc;
  s.species = {disc};
  s.law = NormalLawKind::hertz;
  BOOST_TEST(std::get<HertzLaw::Params>(contact_model(s).normal).clamp_repulsive);
  s.law = NormalLawKind::linear;
  BOOST_TEST(!std::get<LinearDepthLaw::Params>(contact_model(s).normal).clamp_repulsive);
  s.clamp_repulsive = true;
  BOOST_TEST(std::get<LinearDepthLaw::Params>(contact_model(s).normal).clamp_repulsive);
  s.law = NormalLawKind::hertz;
  s.clamp_repulsive = false;
  BOOST_TEST(!std::get<HertzLaw::Params>(contact_model(s).normal).clamp_repulsive);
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

BOOST_AUTO_TEST_SUITE_END()
