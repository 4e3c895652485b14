// ExactSum: a sum of doubles kept without rounding, so that its value does
// not depend on the order of the terms. The conserved quantities
// (System::translational_energy() and the others) add their particles
// through it: one process and any number of processes, each adding the
// particles it owns in its own order and merging the partial sums, give the
// same bits (docs/PARALLEL.md, "What is exact").
//
// How: every finite double is an integer m < 2^53 times 2^e with
// -1074 <= e <= 971 (IEEE 754 binary64). The sum is kept as one long
// fixed-point integer in 32-bit digits, each held in a signed 64-bit word
// so that additions need no carry until a word could overflow (every 2^30
// terms, normalize()). The rounding happens once, in value(): the exact sum
// rounded to the nearest double, ties to even. Non-finite terms are kept
// apart and make the value infinite or NaN as ordinary addition would.
//
// Cost: a few integer operations per term; 570 bytes of state.
#pragma once

#include <array>
#include <cstdint>

namespace polydem {

/// A sum of doubles kept exactly and rounded once (above).
class ExactSum {
 public:
  /// 32-bit digits from 2^-1074 (the smallest subnormal) to 2^1102: the
  /// largest double's top bit 2^1023, carries of 2^30 terms and a sign.
  static constexpr int kDigits = 68;
  /// The weight of the lowest digit's lowest bit: 2^kLowestExponent.
  static constexpr int kLowestExponent = -1074;

  /// Adds x exactly.
  void add(double x);
  /// Adds another sum's terms (exactly: the result is as if its terms had
  /// been added here).
  void add(const ExactSum& other);
  /// The sum rounded once to the nearest double (ties to even); +-inf or
  /// NaN if a term was, or if the exact sum is beyond the largest double.
  double value() const;

  /// The digits in canonical form (every word in [0, 2^32) but the top
  /// one, which carries the sign), so that the same exact sum has one
  /// representation: what a merge over processes adds word by word
  /// (words(), from_words()).
  void normalize();
  /// The state as 64-bit words (kDigits digits, then the count of
  /// non-finite terms by kind), normalized, for a reduction over processes
  /// by integer addition: the word-wise sum of several processes' words is
  /// the words of the merged sum, normalized or not.
  std::array<std::int64_t, kDigits + 3> words() const;
  /// The sum whose words() are `w` (any word-wise sum of words() of fewer
  /// than 2^30 sums).
  static ExactSum from_words(const std::array<std::int64_t, kDigits + 3>& w);

 private:
  std::array<std::int64_t, kDigits> digit_{};
  std::int64_t plus_inf_ = 0, minus_inf_ = 0, nan_ = 0;
  std::uint32_t pending_ = 0;  // terms added since the last normalize()
};

}  // namespace polydem
