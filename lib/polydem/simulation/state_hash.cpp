#include "polydem/simulation/state_hash.hpp"

#include <cstring>

namespace polydem {

std::uint64_t state_hash(const System& s) {
  std::uint64_t h = 1469598103934665603ull;  // FNV-1a 64-bit offset basis
  const Particles& p = s.particles();
  for (const auto* v : {&p.x, &p.y, &p.angle, &p.vx, &p.vy, &p.omega})
    for (std::uint32_t id = 0; id < p.size(); ++id) {
      const double x = (*v)[s.index_of(id)];
      unsigned char b[sizeof x];
      std::memcpy(b, &x, sizeof x);
      for (unsigned char c : b) h = (h ^ c) * 1099511628211ull;  // FNV prime
    }
  return h;
}

}  // namespace polydem
