// The paper's claims (apps/sweep/claims.cpp) on synthetic ensembles whose
// answers are known: curves with the paper's exponents are reproduced,
// others are not, short runs stay open, and the structure rules find the
// peaks that were put there.
#include "../../apps/sweep/claims.hpp"

#include <boost/test/unit_test.hpp>

#include <unistd.h>

#include <cmath>
#include <fstream>
#include <random>

using namespace polydem;
using namespace polydem::sweep;

namespace {

// A member's energy.csv: E/E0 = (1 + t/tau)^-beta_e, R/R0 = (1 + t/tau)^-beta_r
// with 0.5% log-normal noise, t from 0 to t_end on a log grid.
run::Table member(double beta_e, double beta_r, double tau, double t_end, unsigned seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> n(0.0, 0.005);
  run::Table t;
  t.columns = {"time_s", "E_over_E0", "R_over_R0"};
  t.rows.push_back({0.0, 1.0, 1.0});
  for (int k = 0; k <= 60; ++k) {
    const double time = 0.01 * std::pow(t_end / 0.01, k / 60.0);
    t.rows.push_back({time, std::pow(1.0 + time / tau, -beta_e) * std::exp(n(rng)),
                      std::pow(1.0 + time / tau, -beta_r) * std::exp(n(rng))});
  }
  return t;
}

// This process's own folder for the scenes' files (two checkouts testing at
// once must not share one), removed when the tests end.
struct TempRoot {
  fs::path dir = fs::temp_directory_path() / ("polydem-test-claims-" + std::to_string(::getpid()));
  ~TempRoot() {
    std::error_code ignored;
    fs::remove_all(dir, ignored);
  }
};
const TempRoot& temp_root() {
  static const TempRoot root;
  return root;
}

SceneResult scene(const std::string& stem, SpeciesShape shape, double d, double gamma, double beta_e, double beta_r,
                  double t_end) {
  SceneResult s;
  s.stem = stem;
  s.species.shape = shape;
  s.species.aspect = d;
  s.gamma_n = gamma;
  s.n = 3000;
  for (unsigned seed = 1; seed <= 4; ++seed) s.energy.push_back(member(beta_e, beta_r, 5.0, t_end, seed));
  s.dir = temp_root().dir / stem;
  fs::remove_all(s.dir);
  fs::create_directories(s.dir);
  return s;
}

const Claim* find(const std::vector<Claim>& cs, const std::string& claim_start, const std::string& scene) {
  for (const Claim& c : cs)
    if (c.claim.rfind(claim_start, 0) == 0 && c.scene == scene) return &c;
  return nullptr;
}

}  // namespace

BOOST_AUTO_TEST_CASE(exponents_are_judged_against_the_paper) {
  const std::vector<SceneResult> scenes = {
      scene("weak_ok", SpeciesShape::rectangle, 5, 1.0, 5.0 / 3.0, 2.0, 5000.0),
      scene("weak_haff", SpeciesShape::rectangle, 4, 1.0, 2.0, 2.0, 5000.0),
      scene("weak_short", SpeciesShape::rectangle, 3, 1.0, 5.0 / 3.0, 2.0, 5.0),  // E/E0 only ~0.3
      scene("strong_ok", SpeciesShape::rectangle, 5, 1e3, 1.2, 2.0, 5e4),
      scene("strong_rot_off", SpeciesShape::rectangle, 2, 1e3, 1.2, 1.5, 5e4),
  };
  const auto cs = evaluate_claims(scenes);
  const Claim* c = find(cs, "weak damping: E(t)", "weak_ok");
  BOOST_REQUIRE(c);
  BOOST_TEST(c->verdict == "reproduced");
  BOOST_TEST(c->measured.find("β = 1.66") != std::string::npos);
  BOOST_TEST(find(cs, "weak damping: E(t)", "weak_haff")->verdict == "not reproduced");
  BOOST_TEST(find(cs, "weak damping: E(t)", "weak_short")->verdict == "open");
  BOOST_TEST(find(cs, "strong damping: E(t)", "strong_ok")->verdict == "reproduced");
  BOOST_TEST(!find(cs, "strong damping: E(t)", "weak_ok"));  // a weak scene makes no strong claim
  BOOST_TEST(find(cs, "R(t)", "strong_ok")->verdict == "reproduced");
  BOOST_TEST(find(cs, "R(t)", "strong_rot_off")->verdict == "not reproduced");
  // Every scene has tau = 5 s: the time scale does not depend on shape or damping.
  const Claim* t = find(cs, "neither the dissipation", "all scenes");
  BOOST_REQUIRE(t);
  BOOST_TEST(t->verdict == "reproduced");
}

BOOST_AUTO_TEST_CASE(time_scales_that_differ_are_not_the_same) {
  SceneResult slow = scene("slow", SpeciesShape::rectangle, 5, 1.0, 2.0, 2.0, 5000.0);
  SceneResult fast = scene("fast", SpeciesShape::rectangle, 2, 1.0, 2.0, 2.0, 5000.0);
  for (unsigned seed = 1; seed <= 4; ++seed) fast.energy[seed - 1] = member(2.0, 2.0, 1.0, 5000.0, seed);  // tau 1 s, not 5
  const auto cs = evaluate_claims({slow, fast});
  const Claim* t = find(cs, "the shape does not modify", "all scenes");
  BOOST_REQUIRE(t);
  BOOST_TEST(t->verdict == "not reproduced");
}

BOOST_AUTO_TEST_CASE(voronoi_is_compared_with_the_rectangle_of_its_aspect) {
  const std::vector<SceneResult> scenes = {
      scene("rect2", SpeciesShape::rectangle, 2, 1.0, 1.9, 2.0, 5000.0),
      scene("vor_same", SpeciesShape::voronoi, 2, 1.0, 1.9, 2.0, 5000.0),
      scene("vor_other", SpeciesShape::voronoi, 2, 1.0, 1.5, 2.0, 5000.0),
  };
  const auto cs = evaluate_claims(scenes);
  BOOST_TEST(find(cs, "irregular", "vor_same vs rect2")->verdict == "reproduced");
  BOOST_TEST(find(cs, "irregular", "vor_other vs rect2")->verdict == "not reproduced");
}

BOOST_AUTO_TEST_CASE(speed_distributions_and_structure) {
  SceneResult maxwell = scene("strong_d5", SpeciesShape::rectangle, 5, 1e3, 1.2, 2.0, 5e4);
  SceneResult skewed = scene("strong_d3", SpeciesShape::rectangle, 3, 1e3, 1.2, 2.0, 5e4);
  // P(c): the Maxwellian itself, and one with a third of its weight moved up by 0.5.
  auto speeds = [](const fs::path& dir, double shift) {
    std::ofstream f(dir / "ensemble_speeds_t0100.000.csv");
    f << "c,members,P_mean,P_se,maxwell_2d_mean,maxwell_2d_se\n";
    for (int k = 0; k < 50; ++k) {
      const double c = 0.05 + 0.1 * k;
      auto m = [](double x) { return x <= 0 ? 0.0 : 0.5 * M_PI * x * std::exp(-M_PI * x * x / 4.0); };
      f << c << ",4," << (2.0 / 3.0) * m(c) + (1.0 / 3.0) * m(c - shift) << ",0," << m(c) << ",0\n";
    }
  };
  speeds(maxwell.dir, 0.0);
  speeds(skewed.dir, 1.0);
  // Structure: peaks at r = 1 and 3 (d = 5: (1 + d)/2 = 3) with Q > 0 at 1 and < 0 at 3; the d = 3 scene
  // gets one peak at 2.5 only.
  auto structure = [](const fs::path& dir, std::vector<double> at, std::vector<double> q_at) {
    std::ofstream f(dir / "ensemble_structure_t0100.000.csv");
    f << "r_m,members,G_mean,G_se,Q_mean,Q_se,ordered_pairs_mean,ordered_pairs_se\n";
    for (int k = 0; k < 100; ++k) {
      const double r = 0.05 + 0.1 * k;
      double g = 0.0, q = 0.0;
      for (std::size_t p = 0; p < at.size(); ++p) {
        const double w = std::exp(-std::pow((r - at[p]) / 0.15, 2));
        g += w;
        q += q_at[p] * w;
      }
      f << r << ",4," << g << ",0," << q << ",0," << 100.0 * g << ",0\n";  // well above 100 pairs
    }
  };
  structure(maxwell.dir, {1.0, 3.0}, {0.9, -0.6});
  structure(skewed.dir, {2.5}, {0.5});
  const auto cs = evaluate_claims({maxwell, skewed});
  BOOST_TEST(find(cs, "P(c)", "strong_d5")->verdict == "reproduced");
  BOOST_TEST(find(cs, "P(c)", "strong_d3")->verdict == "not reproduced");
  BOOST_TEST(find(cs, "G(r)", "strong_d5")->verdict == "reproduced");
  BOOST_TEST(find(cs, "G(r)", "strong_d3")->verdict == "not reproduced");
  BOOST_TEST(find(cs, "Q(r)", "strong_d5")->verdict == "reproduced");
  BOOST_TEST(find(cs, "Q(r)", "strong_d3")->verdict == "not reproduced");
  // Q at contact is read from bins that hold pairs: with none below r = 1
  // (face-to-face pairs offset along their length) and aligned ones just
  // above it, Q near 1 is positive, not the empty bin's conventional 0.
  SceneResult offset = scene("strong_d4", SpeciesShape::rectangle, 4, 1e3, 1.2, 2.0, 5e4);
  {
    std::ofstream f(offset.dir / "ensemble_structure_t0100.000.csv");
    f << "r_m,members,G_mean,G_se,Q_mean,Q_se,ordered_pairs_mean,ordered_pairs_se\n";
    for (int k = 0; k < 100; ++k) {
      const double r = 0.05 + 0.1 * k;
      const bool aligned = r > 1.0 && r < 1.4, crossed = std::abs(r - 2.5) < 0.2;
      const double q = aligned ? 0.95 : crossed ? -0.5 : 0.0, pairs = aligned || crossed ? 300.0 : 0.0;
      f << r << ",4," << pairs / 300.0 << ",0," << q << ",0," << pairs << ",0\n";
    }
  }
  const auto co = evaluate_claims({offset});
  BOOST_TEST(find(co, "Q(r)", "strong_d4")->verdict == "reproduced");
  BOOST_TEST(find(co, "Q(r)", "strong_d4")->measured.find("r = 1 (pair-weighted) 0.95") != std::string::npos,
             find(co, "Q(r)", "strong_d4")->measured);
  fs::remove_all(offset.dir);
  // The Markdown and CSV carry every claim.
  const std::string md = claims_markdown("test", cs), csv = claims_csv(cs);
  BOOST_TEST(md.find("**reproduced**") != std::string::npos);
  std::size_t lines = 0;
  for (char ch : csv) lines += ch == '\n';
  BOOST_TEST(lines == cs.size() + 1);
  fs::remove_all(maxwell.dir);
  fs::remove_all(skewed.dir);
}
