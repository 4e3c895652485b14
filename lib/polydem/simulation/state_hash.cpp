#include "polydem/simulation/state_hash.hpp"

#include <cstring>

namespace polydem {

namespace {
std::uint64_t fnv(std::uint64_t h, double x) {
  unsigned char b[sizeof x];
  std::memcpy(b, &x, sizeof x);
  for (unsigned char c : b) h = (h ^ c) * 1099511628211ull;  // FNV prime
  return h;
}
constexpr std::uint64_t kBasis = 1469598103934665603ull;  // FNV-1a 64-bit offset basis
}  // namespace

std::uint64_t state_hash(const System& s) {
  std::uint64_t h = kBasis;
  const Particles& p = s.particles();
  for (const auto* v : {&p.x, &p.y, &p.angle, &p.vx, &p.vy, &p.omega})
    for (std::uint32_t id = 0; id < p.size(); ++id) h = fnv(h, (*v)[s.index_of(id)]);
  return h;
}

std::uint64_t state_hash(std::span<const double> x, std::span<const double> y, std::span<const double> angle,
                         std::span<const double> vx, std::span<const double> vy, std::span<const double> omega) {
  std::uint64_t h = kBasis;
  for (const auto v : {x, y, angle, vx, vy, omega})
    for (const double d : v) h = fnv(h, d);
  return h;
}

}  // namespace polydem
