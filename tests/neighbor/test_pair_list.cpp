// The cell list must give exactly the pairs of the brute-force search, across
// periodic boundaries; the Verlet list must keep springs across rebuilds.
#include "polydem/neighbor/pair_list.hpp"
#include "support/random_pairs.hpp"

#include <boost/test/unit_test.hpp>

#include <vector>

using namespace polydem;

namespace {
bool same(const std::vector<CandidatePair>& a, const std::vector<CandidatePair>& b) {
  if (a.size() != b.size()) return false;
  for (std::size_t k = 0; k < a.size(); ++k)
    if (a[k].i != b[k].i || a[k].j != b[k].j) return false;
  return true;
}
}  // namespace

BOOST_AUTO_TEST_SUITE(neighbor_pair_list)

BOOST_AUTO_TEST_CASE(cell_list_equals_brute_force) {
  polydem::testing::Rng rng(31);
  int nonempty = 0;
  for (int trial = 0; trial < 60; ++trial) {
    const bool periodic = trial % 2 == 0;
    const double L = rng.uniform(20.0, 60.0);
    const Box box = periodic ? Box::periodic(L, 0.7 * L, Vec2(-3.0, 1.0)) : Box::open();
    const int n = rng.integer(50, 600);
    std::vector<double> x(n), y(n), r(n);
    for (int k = 0; k < n; ++k) {
      x[k] = box.lower.x() + rng.uniform() * (periodic ? L : 40.0);
      y[k] = box.lower.y() + rng.uniform() * (periodic ? 0.7 * L : 25.0);
      r[k] = rng.uniform(0.3, 2.6);
    }
    const double skin = trial % 3 == 0 ? 0.0 : 0.4;
    std::vector<CandidatePair> cells;
    cell_list_pairs(box, x, y, r, skin, cells);
    const auto brute = brute_force_pairs(box, x, y, r, skin);
    BOOST_TEST(same(cells, brute));
    nonempty += !brute.empty();
  }
  BOOST_TEST(nonempty > 50);
}

BOOST_AUTO_TEST_CASE(pairs_across_the_corner) {
  // Two particles at opposite corners of a periodic box touch through it.
  const Box box = Box::periodic(20.0, 20.0);
  const std::vector<double> x{0.2, 19.9}, y{0.1, 19.8}, r{0.5, 0.5};
  std::vector<CandidatePair> cells;
  cell_list_pairs(box, x, y, r, 0.0, cells);
  BOOST_TEST(cells.size() == 1u);
  BOOST_TEST(same(cells, brute_force_pairs(box, x, y, r, 0.0)));
}

BOOST_AUTO_TEST_CASE(rebuild_keeps_springs_of_kept_pairs) {
  const Box box = Box::periodic(30.0, 30.0);
  std::vector<double> x{1.0, 2.0, 10.0, 29.6}, y{1.0, 1.0, 10.0, 1.0}, r{1.0, 1.0, 1.0, 1.0};
  PairList list(0.5);
  list.build(box, x, y, r);
  BOOST_TEST(list.pairs().size() == 3u);  // (0,1), and (0,3), (1,3) across the boundary
  for (auto& p : list.pairs()) {
    p.spring = 0.001 * (p.i + 1) * (p.j + 1);
    p.in_contact = true;
  }
  BOOST_TEST(!list.needs_rebuild(box, x, y));
  x[2] = 2.5;  // particle 2 jumps next to 0 and 1
  BOOST_TEST(list.needs_rebuild(box, x, y));
  list.build(box, x, y, r);
  for (const auto& p : list.pairs()) {
    if (p.j == 2) BOOST_TEST(p.spring == 0.0);
    else BOOST_TEST(p.spring == 0.001 * (p.i + 1) * (p.j + 1));
  }
}

BOOST_AUTO_TEST_CASE(permute_relabels_pairs_and_keeps_springs) {
  // Random particles; a spring tagged by the pair's ids. After permuting the
  // slots the list must hold the pairs a fresh build finds, each with its
  // own spring, and must not need a rebuild.
  polydem::testing::Rng rng(5);
  const Box box = Box::periodic(30.0, 30.0);
  const int n = 300;
  std::vector<double> x(n), y(n), r(n, 0.8);
  for (int k = 0; k < n; ++k) {
    x[k] = rng.uniform(0.0, 30.0);
    y[k] = rng.uniform(0.0, 30.0);
  }
  PairList list(0.4);
  list.build(box, x, y, r);
  BOOST_TEST_REQUIRE(list.pairs().size() > 50u);
  auto tag = [](std::uint32_t a, std::uint32_t b) { return 1000.0 * std::min(a, b) + std::max(a, b); };
  for (CandidatePair& p : list.pairs()) p.spring = tag(p.i, p.j);
  std::vector<std::uint32_t> order(n);
  for (int k = 0; k < n; ++k) order[k] = static_cast<std::uint32_t>(k);
  for (int k = n - 1; k > 0; --k) std::swap(order[k], order[rng.integer(0, k)]);
  std::vector<double> px(n), py(n);
  for (int k = 0; k < n; ++k) {
    px[k] = x[order[k]];
    py[k] = y[order[k]];
  }
  list.permute(order);
  BOOST_TEST(!list.needs_rebuild(box, px, py));
  BOOST_TEST(same(list.pairs(), brute_force_pairs(box, px, py, r, 0.4)));
  for (const CandidatePair& p : list.pairs()) {
    BOOST_TEST(p.i < p.j);
    BOOST_TEST(p.spring == tag(order[p.i], order[p.j]));
  }
}

BOOST_AUTO_TEST_SUITE_END()
