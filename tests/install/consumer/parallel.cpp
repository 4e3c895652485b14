// Links against an installed polydem::parallel (find_package(polydem
// COMPONENTS parallel)) and checks its promise: a gas of discs spread over
// the ranks of MPI_COMM_WORLD ends in the state of the same gas stepped on
// one process, bit for bit, with the same clusters and S.
#include <polydem/observe/structure.hpp>
#include <polydem/parallel/domain.hpp>
#include <polydem/simulation/presets.hpp>
#include <polydem/simulation/state_hash.hpp>

#include <mpi.h>

#include <cmath>
#include <cstdio>

namespace {

polydem::System gas() {
  using namespace polydem;
  SystemParams sp;
  sp.box = Box::periodic(20.0, 20.0);
  sp.contact = paper::contact_model(1e3);
  sp.dt = 2e-5;  // [s]
  System s(sp);
  const std::uint32_t disc = s.add_shape(Disc(0.5), 1.0);
  for (int k = 0; k < 100; ++k)
    s.add_particle(disc, Pose(2.0 * (k % 10) + 0.5, 2.0 * (k / 10) + 0.5, 0.0),
                   3.0 * Vec2(std::sin(1.3 * k), std::cos(0.7 * k)), 0.1 * std::sin(k));
  return s;
}

}  // namespace

int main(int argc, char** argv) {
  MPI_Init(&argc, &argv);
  int rank = 0, ranks = 1;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  MPI_Comm_size(MPI_COMM_WORLD, &ranks);
  int code = 1;
  {
    polydem::System one = gas();
    one.run(40000);
    polydem::parallel::DomainSystem spread(gas(), MPI_COMM_WORLD);
    spread.run(40000);
    const std::uint64_t got = spread.state_hash(), want = polydem::state_hash(one);
    const polydem::ContactSummary c = spread.contact_summary(), c_one = polydem::summarize_contacts(one);
    const bool ok = got == want && one.collisions() > 0 && c.multi == c_one.multi && c.largest == c_one.largest;
    if (rank == 0)
      std::printf("installed polydem::parallel: %d ranks, state hash %016llx, one process %016llx, %llu collisions: %s\n",
                  ranks, static_cast<unsigned long long>(got), static_cast<unsigned long long>(want),
                  static_cast<unsigned long long>(one.collisions()), ok ? "ok" : "WRONG");
    code = ok ? 0 : 1;
  }
  MPI_Finalize();
  return code;
}
