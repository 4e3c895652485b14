#include "polydem/core/exact_sum.hpp"

#include <bit>
#include <cmath>
#include <limits>

namespace polydem {

namespace {
constexpr std::int64_t kDigitMask = 0xffffffffLL;
}

void ExactSum::add(double x) {
  const auto bits = std::bit_cast<std::uint64_t>(x);
  const auto biased = static_cast<int>((bits >> 52) & 0x7ff);
  const bool negative = (bits >> 63) != 0;
  if (biased == 0x7ff) {  // inf or NaN: kept apart
    if ((bits & ((std::uint64_t{1} << 52) - 1)) != 0) ++nan_;
    else ++(negative ? minus_inf_ : plus_inf_);
    return;
  }
  std::uint64_t m = bits & ((std::uint64_t{1} << 52) - 1);
  int e = -1074;  // subnormal or zero
  if (biased != 0) {
    m |= std::uint64_t{1} << 52;
    e = biased - 1075;
  }
  if (m == 0) return;
  const int b = e - kLowestExponent;  // 0 .. 2045
  const int at = b / 32, shift = b % 32;
  // m * 2^shift over three digits: the low 32 bits, the next 32, the rest.
  const auto low = static_cast<std::int64_t>((m << shift) & 0xffffffffu);
  const std::uint64_t rest = m >> (32 - shift);
  const auto mid = static_cast<std::int64_t>(rest & 0xffffffffu), high = static_cast<std::int64_t>(rest >> 32);
  const std::size_t k = static_cast<std::size_t>(at);
  if (negative) {
    digit_[k] -= low;
    digit_[k + 1] -= mid;
    digit_[k + 2] -= high;
  } else {
    digit_[k] += low;
    digit_[k + 1] += mid;
    digit_[k + 2] += high;
  }
  if (++pending_ == (1u << 30)) normalize();
}

void ExactSum::normalize() {
  for (std::size_t k = 0; k + 1 < digit_.size(); ++k) {
    const std::int64_t carry = digit_[k] >> 32;  // floor division by 2^32
    digit_[k] &= kDigitMask;
    digit_[k + 1] += carry;
  }
  pending_ = 0;
}

void ExactSum::add(const ExactSum& other) {
  ExactSum o = other;
  o.normalize();
  normalize();
  for (std::size_t k = 0; k < digit_.size(); ++k) digit_[k] += o.digit_[k];
  plus_inf_ += o.plus_inf_;
  minus_inf_ += o.minus_inf_;
  nan_ += o.nan_;
  normalize();
}

std::array<std::int64_t, ExactSum::kDigits + 3> ExactSum::words() const {
  ExactSum n = *this;
  n.normalize();
  std::array<std::int64_t, kDigits + 3> w{};
  for (std::size_t k = 0; k < n.digit_.size(); ++k) w[k] = n.digit_[k];
  w[kDigits] = n.plus_inf_;
  w[kDigits + 1] = n.minus_inf_;
  w[kDigits + 2] = n.nan_;
  return w;
}

ExactSum ExactSum::from_words(const std::array<std::int64_t, kDigits + 3>& w) {
  ExactSum s;
  for (std::size_t k = 0; k < s.digit_.size(); ++k) s.digit_[k] = w[k];
  s.plus_inf_ = w[kDigits];
  s.minus_inf_ = w[kDigits + 1];
  s.nan_ = w[kDigits + 2];
  s.normalize();
  return s;
}

double ExactSum::value() const {
  if (nan_ > 0 || (plus_inf_ > 0 && minus_inf_ > 0)) return std::numeric_limits<double>::quiet_NaN();
  if (plus_inf_ > 0) return std::numeric_limits<double>::infinity();
  if (minus_inf_ > 0) return -std::numeric_limits<double>::infinity();
  ExactSum n = *this;
  n.normalize();
  const bool negative = n.digit_.back() < 0;
  if (negative) {
    for (std::int64_t& d : n.digit_) d = -d;
    n.normalize();
  }
  int top = kDigits - 1;
  while (top >= 0 && n.digit_[static_cast<std::size_t>(top)] == 0) --top;
  if (top < 0) return 0.0;
  auto digit = [&](int k) { return static_cast<std::uint64_t>(n.digit_[static_cast<std::size_t>(k)]); };
  auto bit = [&](int p) { return p < 0 ? 0u : static_cast<unsigned>((digit(p / 32) >> (p % 32)) & 1u); };
  const int highest = 32 * top + std::bit_width(digit(top)) - 1;
  // The 64 bits from the highest down, and whether any bit below them is
  // set (folded into the lowest of the 64, below the rounding position of
  // a double's 53, so that the conversion rounds as the exact value would).
  const int lowest = highest - 63;
  std::uint64_t window = 0;
  for (int p = highest; p >= lowest; --p) window = (window << 1) | bit(p);
  bool sticky = false;
  if (lowest > 0) {
    for (int k = 0; k < lowest / 32 && !sticky; ++k) sticky = digit(k) != 0;
    sticky = sticky || (digit(lowest / 32) & ((std::uint64_t{1} << (lowest % 32)) - 1)) != 0;
  }
  if (sticky) window |= 1;
  const double magnitude = std::ldexp(static_cast<double>(window), lowest + kLowestExponent);
  return negative ? -magnitude : magnitude;
}

}  // namespace polydem
