// ExactSum against exact rational arithmetic and closed forms: the value is
// the exact sum rounded once (ties to even), whatever the order of the
// terms and however they are split over partial sums.
#include "polydem/core/exact_sum.hpp"

#include <boost/multiprecision/cpp_int.hpp>
#include <boost/test/unit_test.hpp>

#include <algorithm>
#include <bit>
#include <cfloat>
#include <cmath>
#include <limits>
#include <random>
#include <vector>

using namespace polydem;
using boost::multiprecision::cpp_rational;

namespace {

double exact(const std::vector<double>& terms) {
  ExactSum s;
  for (double x : terms) s.add(x);
  return s.value();
}

// Terms over 120 binary orders of magnitude, both signs, some repeated
// with the opposite sign so that much of the sum cancels.
std::vector<double> wide_terms(std::mt19937_64& rng, std::size_t n) {
  std::uniform_real_distribution<double> mant(0.5, 1.0);
  std::uniform_int_distribution<int> expo(-60, 60);
  std::vector<double> t;
  while (t.size() < n) {
    const double x = std::ldexp(mant(rng), expo(rng)) * (rng() % 2 ? 1.0 : -1.0);
    t.push_back(x);
    if (rng() % 4 == 0) t.push_back(-x);
  }
  return t;
}

// The exact sum rounded to nearest, ties to even, from the rational value:
// bracket it between neighbouring doubles and choose.
double rounded(const cpp_rational& q) {
  double d = q.convert_to<double>();
  for (int pass = 0; pass < 4; ++pass) {
    const double lo = cpp_rational(d) <= q ? d : std::nextafter(d, -INFINITY);
    const double hi = std::nextafter(lo, INFINITY);
    const cpp_rational gap_lo = q - cpp_rational(lo), gap_hi = cpp_rational(hi) - q;
    if (gap_lo < gap_hi) d = lo;
    else if (gap_hi < gap_lo) d = hi;
    else d = (std::bit_cast<std::uint64_t>(lo) & 1u) == 0 ? lo : hi;
  }
  return d;
}

}  // namespace

BOOST_AUTO_TEST_SUITE(core_exact_sum)

BOOST_AUTO_TEST_CASE(equals_the_exact_sum_rounded_once) {
  std::mt19937_64 rng(7);
  for (int trial = 0; trial < 40; ++trial) {
    const std::vector<double> t = wide_terms(rng, 1 + rng() % 300);
    cpp_rational q = 0;
    for (double x : t) q += cpp_rational(x);
    const double want = rounded(q), got = exact(t);
    BOOST_TEST(std::bit_cast<std::uint64_t>(got) == std::bit_cast<std::uint64_t>(want),
               "trial " << trial << ": " << got << " against " << want);
  }
}

BOOST_AUTO_TEST_CASE(same_bits_in_any_order_and_any_split) {
  std::mt19937_64 rng(11);
  std::vector<double> t = wide_terms(rng, 20000);
  const double want = exact(t);
  double naive_first = 0.0;
  for (double x : t) naive_first += x;
  bool naive_moved = false;
  for (int shuffle = 0; shuffle < 10; ++shuffle) {
    std::shuffle(t.begin(), t.end(), rng);
    BOOST_TEST(std::bit_cast<std::uint64_t>(exact(t)) == std::bit_cast<std::uint64_t>(want));
    double naive = 0.0;
    for (double x : t) naive += x;
    naive_moved = naive_moved || naive != naive_first;
    // Split into parts as processes would own them, merged two ways.
    const std::size_t parts = 1 + rng() % 7;
    std::vector<ExactSum> part(parts);
    for (std::size_t i = 0; i < t.size(); ++i) part[i % parts].add(t[i]);
    ExactSum merged;
    std::array<std::int64_t, ExactSum::kDigits + 3> words{};
    for (const ExactSum& p : part) {
      merged.add(p);
      const auto w = p.words();
      for (std::size_t k = 0; k < w.size(); ++k) words[k] += w[k];
    }
    BOOST_TEST(std::bit_cast<std::uint64_t>(merged.value()) == std::bit_cast<std::uint64_t>(want));
    BOOST_TEST(std::bit_cast<std::uint64_t>(ExactSum::from_words(words).value()) == std::bit_cast<std::uint64_t>(want));
  }
  BOOST_TEST(naive_moved, "plain addition gave the same bits in every order: the terms test nothing");
}

BOOST_AUTO_TEST_CASE(closed_forms) {
  BOOST_TEST(exact({}) == 0.0);
  BOOST_TEST(exact({1e100, 1.0, -1e100}) == 1.0);
  BOOST_TEST(exact({DBL_MAX, DBL_MAX, -DBL_MAX, -DBL_MAX, 1e-300}) == 1e-300);
  BOOST_TEST(exact({-0.5, -0.25}) == -0.75);
  const double two53 = std::ldexp(1.0, 53);
  BOOST_TEST(exact({two53, 1.0}) == two53);                              // a tie: to even
  BOOST_TEST(exact({two53, 1.0, std::ldexp(1.0, -60)}) == two53 + 2.0);  // just above the tie
  BOOST_TEST(exact({two53 + 2.0, 1.0}) == two53 + 4.0);                  // a tie, even above
  const double tiny = std::numeric_limits<double>::denorm_min();
  BOOST_TEST(exact({tiny, tiny}) == 2.0 * tiny);
  BOOST_TEST(exact({tiny, -tiny}) == 0.0);
  std::vector<double> tenth(10, 0.1);
  BOOST_TEST(exact(tenth) == 1.0);  // 10 x 0.1 (the double) is 1 + 5.6e-17: rounds to 1
}

BOOST_AUTO_TEST_CASE(non_finite_terms_and_overflow_as_addition_has_them) {
  const double inf = std::numeric_limits<double>::infinity();
  BOOST_TEST(exact({1.0, inf}) == inf);
  BOOST_TEST(exact({1.0, -inf}) == -inf);
  BOOST_TEST(std::isnan(exact({inf, -inf})));
  BOOST_TEST(std::isnan(exact({1.0, std::numeric_limits<double>::quiet_NaN()})));
  BOOST_TEST(exact({DBL_MAX, DBL_MAX}) == inf);
  BOOST_TEST(exact({DBL_MAX, DBL_MAX, -DBL_MAX}) == DBL_MAX);
}

BOOST_AUTO_TEST_SUITE_END()
