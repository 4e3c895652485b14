// One system over MPI ranks gives the state of one process, bit for bit.
// Run under mpirun with any number of ranks (ctest: 1 to 4, with 1 and 2
// threads per rank): each determinism scene (tests/support) is stepped by a
// plain System on every rank and by a DomainSystem spread over the ranks,
// with new cuts every two list builds (so particles change hands during the
// run, the split changes under them, and the ranks that own a particle
// change many times); the two state hashes must agree. Then each scene is
// checkpointed halfway on all the ranks and resumed on two of them and on
// one process, and a guard must stop every rank alike. Each case also
// checks that the ranks own every particle exactly once (the hash's
// gather), that the collisions counted over the ranks equal one process's
// and that the particles did change hands.
//   mpirun -np 3 build/tests/test_parallel_domain [--threads T] [--steps N] [--piece BYTES]
#include "polydem/core/error.hpp"
#include "polydem/observe/structure.hpp"
#include "polydem/parallel/domain.hpp"
#include "polydem/parallel/domain_halo.hpp"
#include "polydem/simulation/presets.hpp"
#include "polydem/simulation/state_hash.hpp"
#include "support/determinism_scenes.hpp"

#include <mpi.h>
#if defined(__linux__)
#include <sys/syscall.h>
#include <unistd.h>
#endif

#include <cinttypes>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <exception>
#include <sstream>
#include <string>
#include <vector>

using namespace polydem;
using namespace polydem::testing;

namespace {

struct Case {
  Scene scene;
  IntegratorKind integrator;
  Stepping stepping = Stepping::brute_force;
  std::size_t reorder_min = 0;  // neighbours.reorder_min_particles (0: the scene's)
};

constexpr Stepping kAware = Stepping::activity;
const Case kCases[] = {
    {Scene::mixed_periodic, IntegratorKind::gear_pc5},
    {Scene::mixed_periodic, IntegratorKind::velocity_verlet},
    {Scene::discs_walls, IntegratorKind::gear_pc5},
    {Scene::discs_walls, IntegratorKind::velocity_verlet},
    {Scene::hertz_discs, IntegratorKind::gear_pc5},
    {Scene::hertz_discs, IntegratorKind::velocity_verlet},
    {Scene::mixed_periodic, IntegratorKind::semi_implicit_euler},
    {Scene::mixed_periodic, IntegratorKind::gear_pc5, kAware},
    {Scene::mixed_periodic, IntegratorKind::velocity_verlet, kAware},
    {Scene::discs_walls, IntegratorKind::gear_pc5, kAware},
    {Scene::discs_walls, IntegratorKind::velocity_verlet, kAware},
    {Scene::hertz_discs, IntegratorKind::gear_pc5, kAware},
    {Scene::hertz_discs, IntegratorKind::velocity_verlet, kAware},
    // Reordered by one process (36 particles >= 30), while a rank's part
    // (owned and ghosts) may hold fewer: every rank must still reorder
    // with it (reorder() is collective, and the keys order the sums).
    {Scene::discs_walls, IntegratorKind::gear_pc5, Stepping::brute_force, 30},
};

// The mixed gas at 25 times its stability limit (allowed on purpose): a
// copy of the determinism scene with that step.
System make_unstable(int threads) {
  const System s = make(Scene::mixed_periodic, IntegratorKind::velocity_verlet, Stepping::brute_force, threads);
  SystemParams sp = s.params();
  sp.dt = 25.0 * s.step_advice().limit_dt;
  sp.allow_unstable_dt = true;
  System u(sp);
  for (std::uint32_t k = 0; k < s.shape_count(); ++k) {
    const std::size_t i = s.particles().size();
    double mass = 0.0;
    for (std::size_t j = 0; j < i; ++j)
      if (s.particles().shape[j] == k) mass = s.particles().mass[j];
    u.add_shape(s.shape(k), mass / s.shape(k).area());
  }
  const Particles& p = s.particles();
  for (std::size_t j = 0; j < p.size(); ++j)
    u.add_particle(p.shape[j], Pose(p.x[j], p.y[j], p.angle[j]), Vec2(p.vx[j], p.vy[j]), p.omega[j]);
  return u;
}

// Activity-aware cases with a narrow list skin, so that the list is built
// (and particles change hands) many times in the run.
// With `part`, a part with none of the particles (System::make_part): rank
// 0 then starts with every particle and hands the others their shares.
System make_case(const Case& c, int threads, bool part = false) {
  Variant v;
  v.part = part;
  v.reorder_min = c.reorder_min;
  return make(c.scene, c.integrator, c.stepping, threads, c.stepping == kAware ? 0.2 : 0.0, v);
}

// The cuts of a case: every few list builds and whenever the balancer
// asks (by count or measured work), except in the brute-force disc scenes:
// they have no list skin and build their list at every step, so there
// only every 100 builds (12 cuts in 1200 steps; each is a Zoltan run of
// many collectives, which on a loaded machine cost a scheduler slice each).
parallel::DomainParams cuts(const Case& c, int few) {
  parallel::DomainParams dp;
  dp.rebalance_every = few;
  if (c.scene != Scene::mixed_periodic && c.stepping == Stepping::brute_force) {
    dp.rebalance_every = 100;
    dp.imbalance_limit = 0.0;
    dp.work_imbalance_limit = 0.0;
  }
  return dp;
}

// The calling thread's scheduler slice [ns] as Linux reports it
// (sched_getattr's sched_runtime; 0 where it is not reported).
std::uint64_t thread_slice_ns() {
#if defined(__linux__) && defined(SYS_sched_getattr)
  struct {
    std::uint32_t size, policy;
    std::uint64_t flags;
    std::int32_t nice;
    std::uint32_t priority;
    std::uint64_t runtime, deadline, period;
    std::uint32_t util_min, util_max;
  } a{};
  if (syscall(SYS_sched_getattr, 0, &a, sizeof a, 0) == 0) return a.runtime;
#endif
  return 0;
}

// "scene / integrator / stepping", the start of a case's label.
std::string case_name(const Case& c) {
  return std::string(name(c.scene)) + " / " + to_string(c.integrator) + " / " + to_string(c.stepping);
}

}  // namespace

int main(int argc, char** argv) {
  int provided = 0;
  MPI_Init_thread(&argc, &argv, MPI_THREAD_FUNNELED, &provided);
  int rank = 0, ranks = 1;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  MPI_Comm_size(MPI_COMM_WORLD, &ranks);
  int threads = 1;
  // 1200 steps: the cases must still cluster, wake sleepers and cut (600 do
  // not cluster the mixed gas; each case checks that it did all three).
  std::uint64_t steps = 1200;
  for (int a = 1; a + 1 < argc; a += 2) {
    if (std::strcmp(argv[a], "--threads") == 0) threads = std::atoi(argv[a + 1]);
    else if (std::strcmp(argv[a], "--steps") == 0) steps = std::strtoull(argv[a + 1], nullptr, 10);
    else if (std::strcmp(argv[a], "--piece") == 0)  // gathers and hand-outs in pieces of this many bytes
      parallel::detail::message_piece_bytes() = std::strtoull(argv[a + 1], nullptr, 10);
  }
  if (provided < MPI_THREAD_FUNNELED && threads > 1) {
    if (rank == 0) std::printf("MPI gives no MPI_THREAD_FUNNELED: threads > 1 cannot be tested\n");
    MPI_Finalize();
    return 1;
  }
  int passed = 0, failed = 0;
  int spanning = 0;  // cases whose largest cluster outnumbers every rank's particles (so spans ranks)
  // One process's run of each case (on one thread: a System's bits do not
  // depend on its threads, tests/simulation): the state every split must
  // end in. The cases are spread over the ranks (case k on rank k mod K),
  // each reference computed once and sent to every rank, so that K ranks
  // on fewer cores do not all repeat every reference.
  constexpr std::size_t kCount = sizeof kCases / sizeof kCases[0];
  struct Reference {
    std::uint64_t hash = 0, collisions = 0, sleeps = 0, wakes = 0;
    double sums[5] = {};
    ContactSummary summary;
  };
  std::vector<Reference> refs(kCount);
  for (std::size_t k = 0; k < kCount; ++k) {
    if (static_cast<int>(k % static_cast<std::size_t>(ranks)) != rank) continue;
    System one = make_case(kCases[k], 1);
    one.run(steps);
    Reference& r = refs[k];
    r.hash = state_hash(one);
    r.collisions = one.collisions();
    r.sleeps = one.activity_stats().sleeps;
    r.wakes = one.activity_stats().wakes;
    const double sums[5] = {one.translational_energy(), one.rotational_energy(), one.momentum().x(), one.momentum().y(),
                            one.angular_momentum()};
    std::memcpy(r.sums, sums, sizeof sums);
    r.summary = summarize_contacts(one);
  }
  for (std::size_t k = 0; k < kCount; ++k)
    MPI_Bcast(&refs[k], sizeof(Reference), MPI_BYTE, static_cast<int>(k % static_cast<std::size_t>(ranks)), MPI_COMM_WORLD);
  // Every rank's verdict counts; rank 0 prints it, with the seconds since
  // the last.
  double last = MPI_Wtime();
  auto verdict = [&](bool ok, const std::string& label, const std::string& why, const char* passed_as = "same state") {
    int mine = ok ? 1 : 0, all = 0;
    MPI_Allreduce(&mine, &all, 1, MPI_INT, MPI_MIN, MPI_COMM_WORLD);
    if (!ok) std::printf("rank %d: %s: %s\n", rank, label.c_str(), why.c_str());
    const double now = MPI_Wtime();
    if (rank == 0) std::printf("%s: %s (%.2f s)\n", label.c_str(), all ? passed_as : "FAILED", now - last);
    last = now;
    (all ? passed : failed) += 1;
  };
  for (std::size_t k = 0; k < kCount; ++k) {
    const Case& c = kCases[k];
    const Reference& one = refs[k];
    // Every other case starts from rank 0 alone: the others build parts
    // with no particles and get their shares from it.
    const bool parts = k % 2 == 1;
    const std::string label = case_name(c) + (c.reorder_min ? " / reordered from " + std::to_string(c.reorder_min) : "") +
                              " / " + std::to_string(ranks) + " ranks x " + std::to_string(threads) + " threads" +
                              (parts ? " / from rank 0's particles" : "");
    bool ok = true;
    std::string why;
    try {
      const std::uint64_t want = one.hash;
      const parallel::DomainParams dp = cuts(c, 2);
      parallel::DomainSystem spread(make_case(c, threads, parts && rank != 0), MPI_COMM_WORLD, dp);
      const std::size_t first_share = spread.stats().owned;  // this rank's run of the first split
      spread.run(steps);
      const std::uint64_t got = spread.state_hash();
      const std::uint64_t collisions = spread.collisions();
      const parallel::DomainStats st = spread.stats();
      unsigned long long moved = st.bytes_sent, all_moved = 0;
      MPI_Allreduce(&moved, &all_moved, 1, MPI_UNSIGNED_LONG_LONG, MPI_SUM, MPI_COMM_WORLD);
      // Activity-aware: particles fell asleep and were woken over the ranks.
      unsigned long long counts[2] = {spread.local().activity_stats().sleeps, spread.local().activity_stats().wakes},
                         all_counts[2] = {0, 0};
      MPI_Allreduce(counts, all_counts, 2, MPI_UNSIGNED_LONG_LONG, MPI_SUM, MPI_COMM_WORLD);
      // The conserved quantities by reduction (ExactSum): one process's bits.
      const double sums[5] = {spread.local().translational_energy(), spread.local().rotational_energy(),
                              spread.local().momentum().x(), spread.local().momentum().y(),
                              spread.local().angular_momentum()};
      const double(&sums_one)[5] = one.sums;
      // The samples' clusters and S without a gather: one process's numbers.
      const ContactSummary cs = spread.contact_summary(), &cs_one = one.summary;
      unsigned long long owned = spread.stats().owned, most_owned = 0;
      MPI_Allreduce(&owned, &most_owned, 1, MPI_UNSIGNED_LONG_LONG, MPI_MAX, MPI_COMM_WORLD);
      if (cs.largest > most_owned) ++spanning;
      if (rank == 0 && std::getenv("POLYDEM_TEST_VERBOSE"))
        std::printf("  clusters: %llu of 2+, largest %llu, %llu in them, S %.17g; one process: %llu, %llu, %llu, %.17g; most owned %llu\n",
                    static_cast<unsigned long long>(cs.multi), static_cast<unsigned long long>(cs.largest),
                    static_cast<unsigned long long>(cs.in_clusters), cs.nematic_order,
                    static_cast<unsigned long long>(cs_one.multi), static_cast<unsigned long long>(cs_one.largest),
                    static_cast<unsigned long long>(cs_one.in_clusters), cs_one.nematic_order, most_owned);
      if (rank == 0 && std::getenv("POLYDEM_TEST_VERBOSE"))
        std::printf("  rank 0: %llu list builds, %llu cuts, %llu refreshes, %llu messages, %llu bytes sent\n",
                    static_cast<unsigned long long>(st.rebuilds), static_cast<unsigned long long>(st.cuts),
                    static_cast<unsigned long long>(st.refreshes), static_cast<unsigned long long>(st.messages_sent),
                    static_cast<unsigned long long>(st.bytes_sent));
      if (first_share == 0) {
        ok = false;
        why = "no particles after the first split";
      } else if (got != want) {
        ok = false;
        char m[160];
        std::snprintf(m, sizeof m, "state hash 0x%016" PRIx64 " on %d ranks, 0x%016" PRIx64 " on one process", got,
                      ranks, want);
        why = m;
      } else if (collisions != one.collisions) {
        ok = false;
        why = "collisions " + std::to_string(collisions) + " over the ranks, " + std::to_string(one.collisions) +
              " on one process";
      } else if (std::memcmp(sums, sums_one, sizeof sums) != 0) {
        ok = false;
        why = "energies or momenta over the ranks differ from one process's in the last bits (translational " +
              format_number(sums[0]) + " against " + format_number(sums_one[0]) + ")";
      } else if (cs.multi != cs_one.multi || cs.largest != cs_one.largest || cs.in_clusters != cs_one.in_clusters ||
                 cs.with_contacts != cs_one.with_contacts || cs.particles != cs_one.particles ||
                 std::memcmp(&cs.nematic_order, &cs_one.nematic_order, sizeof(double)) != 0) {
        ok = false;
        why = "clusters or S over the ranks differ from one process's (" + std::to_string(cs.multi) + " clusters of 2+, largest " +
              std::to_string(cs.largest) + ", " + std::to_string(cs.in_clusters) + " in them, S " + format_number(cs.nematic_order) +
              "; one process " + std::to_string(cs_one.multi) + ", " + std::to_string(cs_one.largest) + ", " +
              std::to_string(cs_one.in_clusters) + ", " + format_number(cs_one.nematic_order) + ")";
      } else if (cs_one.multi == 0) {
        ok = false;
        why = "no clusters to compare";
      } else if (one.collisions == 0) {
        ok = false;
        why = "the scene did not collide";
      } else if (ranks > 1 && (all_moved == 0 || st.cuts < 2)) {
        ok = false;
        why = "no particle changed hands, or no rebalance ran (" + std::to_string(st.cuts) + " cuts)";
      } else if (c.stepping == kAware && (all_counts[0] != one.sleeps ||
                                          all_counts[1] != one.wakes || all_counts[1] == 0)) {
        ok = false;
        why = "sleeps " + std::to_string(all_counts[0]) + " and wakes " + std::to_string(all_counts[1]) +
              " over the ranks, " + std::to_string(one.sleeps) + " and " +
              std::to_string(one.wakes) + " on one process (none woken: not a test)";
      }
    } catch (const std::exception& e) {
      ok = false;
      why = e.what();
    }
    verdict(ok, label, why);
  }
  // Starts that do not fit together are refused on every rank alike, with
  // what each rank holds: a part of another count, parts on every rank
  // (nobody holds the particles), a part of another scene (no shapes).
  if (ranks > 1) {
    const Case& c = kCases[0];
    const char* kinds[] = {"a part of 47 beside 48 particles", "parts on every rank", "a part without the shapes"};
    for (int variant = 0; variant < 3; ++variant) {
      const std::string label = std::string("a start that does not fit: ") + kinds[variant];
      std::string message;
      try {
        System s = make_case(c, 1, variant == 1 || rank != 0);
        if (variant == 0 && rank == ranks - 1) s.make_part(47);
        if (variant == 2 && rank == ranks - 1) {
          s = System(s.params());  // the same settings, no shapes
          s.make_part(48);
        }
        parallel::DomainSystem spread(std::move(s), MPI_COMM_WORLD, {});
      } catch (const InvalidArgument& e) {
        message = e.what();
      }
      // The same message on every rank.
      unsigned long long length = message.size(), most = 0, least = 0;
      MPI_Allreduce(&length, &most, 1, MPI_UNSIGNED_LONG_LONG, MPI_MAX, MPI_COMM_WORLD);
      MPI_Allreduce(&length, &least, 1, MPI_UNSIGNED_LONG_LONG, MPI_MIN, MPI_COMM_WORLD);
      const bool names = variant == 2 ? message.find("other shapes") != std::string::npos &&
                                            message.find("the same scene and settings") != std::string::npos
                                      : message.find("the ranks hold") != std::string::npos &&
                                            message.find(variant == 0 ? "0 of 47" : "0 of 48") != std::string::npos &&
                                            message.find("make_part") != std::string::npos;
      verdict(names && most == least, label, message.empty() ? "not refused" : "refused with: " + message,
              "refused alike on every rank");
    }
  }
  // Clusters that must span the ranks: a slab of 60 touching discs across
  // the periodic box (3 rows of 20, closed through the boundary), a ring of
  // 20, and 9 lone discs: 89 particles, so on 2 or more ranks the slab
  // outnumbers every rank's share and its labels must be joined through
  // the ghosts (and through the periodic boundary).
  {
    const std::string label = "clusters across the ranks' borders / " + std::to_string(ranks) + " ranks x " +
                              std::to_string(threads) + " threads";
    bool ok = true;
    std::string why;
    try {
      auto slab = [threads] {
        SystemParams sp;
        sp.box = Box::periodic(18.0, 18.0);
        sp.contact = paper::contact_model(1e3);
        sp.dt = 1e-5;
        sp.threads.count = threads;
        System s(sp);
        const std::uint32_t disc = s.add_shape(Disc(0.5), 1.0);
        // (numbered from x = 4.5 m, so that the lowest id is out of reach of
        // some rank on every split: one pass over the local parts is not enough)
        for (int row = 0; row < 3; ++row)
          for (int c = 0; c < 20; ++c) {
            const int col = (c + 5) % 20;
            s.add_particle(disc, Pose(0.9 * col + 0.45 * row, 2.0 + 0.8 * row, 0.0));
          }
        for (int col = 0; col < 20; ++col) s.add_particle(disc, Pose(0.9 * col, 10.0, 0.0));
        for (int k = 0; k < 9; ++k) s.add_particle(disc, Pose(1.0 + 2.0 * k, 14.0, 0.0), Vec2(0.01 * k, 0.0));
        return s;
      };
      System one = slab();
      one.run(40);
      const ContactSummary want = summarize_contacts(one);
      // Only the first split, by counts: later cuts weigh each rank by its
      // measured speed, which on oversubscribed cores once gave one rank 61
      // of the 89 particles (CI, 4 ranks x 2 threads) and the slab to one rank.
      parallel::DomainParams dp;
      dp.rebalance_every = 0;
      dp.imbalance_limit = 0.0;
      dp.work_imbalance_limit = 0.0;
      parallel::DomainSystem spread(slab(), MPI_COMM_WORLD, dp);
      spread.run(40);
      const ContactSummary got = spread.contact_summary();
      unsigned long long owned = spread.stats().owned, most_owned = 0;
      MPI_Allreduce(&owned, &most_owned, 1, MPI_UNSIGNED_LONG_LONG, MPI_MAX, MPI_COMM_WORLD);
      if (want.multi != 2 || want.largest != 60 || want.in_clusters != 80 || want.with_contacts != 80)
        ok = false, why = "one process: " + std::to_string(want.multi) + " clusters of 2+, largest " +
                          std::to_string(want.largest) + ", " + std::to_string(want.in_clusters) + " in them (expected 2, 60, 80)";
      else if (got.multi != want.multi || got.largest != want.largest || got.in_clusters != want.in_clusters ||
               got.with_contacts != want.with_contacts ||
               std::memcmp(&got.nematic_order, &want.nematic_order, sizeof(double)) != 0)
        ok = false, why = "over the ranks: " + std::to_string(got.multi) + " clusters of 2+, largest " +
                          std::to_string(got.largest) + ", " + std::to_string(got.in_clusters) + " in them, S " +
                          format_number(got.nematic_order) + " (one process: S " + format_number(want.nematic_order) + ")";
      else if (ranks > 1 && most_owned >= 60)
        ok = false, why = "a rank owns " + std::to_string(most_owned) + " particles: the slab need not span ranks";
      if (ranks > 1 && most_owned < 60) ++spanning;
    } catch (const std::exception& e) {
      ok = false;
      why = e.what();
    }
    verdict(ok, label, why);
  }
  // Over ranks, some case's clusters must have been joined across borders.
  verdict(ranks == 1 || spanning > 0, "clusters joined across the ranks' borders",
          std::to_string(spanning) + " cases with a cluster larger than any rank's share");
  // Checkpoints: each scene checkpointed on all the ranks halfway resumes
  // on the first two of them (a communicator of its own; every other case
  // loaded on the first alone) and on one process; both must end in the
  // uninterrupted run's state.
  for (std::size_t k = 0; k < kCount; ++k) {
    const Case& c = kCases[k];
    if (c.integrator == IntegratorKind::semi_implicit_euler) continue;
    const std::string label = case_name(c) + (c.reorder_min ? " / reordered from " + std::to_string(c.reorder_min) : "") +
                              ": checkpoint on " + std::to_string(ranks) + " ranks, resumed on " +
                              std::to_string(std::min(ranks, 2)) + (k % 2 == 1 ? " (loaded on rank 0 alone)" : "") +
                              " and on 1";
    bool ok = true;
    std::string why;
    try {
      const std::uint64_t want = refs[k].hash;
      std::string bytes;
      {
        const parallel::DomainParams dp = cuts(c, 3);
        parallel::DomainSystem spread(make_case(c, threads), MPI_COMM_WORLD, dp);
        spread.run(steps / 2);
        System view = make_case(c, threads, k % 2 == 1);  // a part: save_state() fills it
        std::ostringstream out(std::ios::binary);
        spread.save_state(view, out);
        bytes = out.str();
      }
      unsigned long long size = bytes.size();
      MPI_Bcast(&size, 1, MPI_UNSIGNED_LONG_LONG, 0, MPI_COMM_WORLD);
      bytes.resize(static_cast<std::size_t>(size));
      MPI_Bcast(bytes.data(), static_cast<int>(size), MPI_CHAR, 0, MPI_COMM_WORLD);
      // On the first two ranks.
      MPI_Comm two = MPI_COMM_NULL;
      MPI_Comm_split(MPI_COMM_WORLD, rank < 2 ? 0 : MPI_UNDEFINED, rank, &two);
      if (two != MPI_COMM_NULL) {
        // Every other case loads the checkpoint on rank 0 alone: the
        // other rank is a part and gets its share from rank 0.
        const bool part = k % 2 == 1 && rank != 0;
        System loaded = make_case(c, threads, part);
        std::istringstream in(bytes, std::ios::binary);
        if (!part) loaded.load_state(in);
        {
          parallel::DomainSystem resumed(std::move(loaded), two);
          resumed.run(steps - steps / 2);
          const std::uint64_t got = resumed.state_hash();
          if (got != want) {
            ok = false;
            why = "resumed on 2 ranks: another state";
          }
        }
        MPI_Comm_free(&two);
      }
      // On one process: the last rank (on 3 or more, beside the two).
      if (rank == ranks - 1) {
        System alone = make_case(c, threads);
        std::istringstream in(bytes, std::ios::binary);
        alone.load_state(in);
        alone.run(steps - steps / 2);
        if (state_hash(alone) != want) {
          ok = false;
          why += (why.empty() ? "" : "; ") + std::string("resumed on one process: another state");
        }
      }
    } catch (const std::exception& e) {
      ok = false;
      why = e.what();
    }
    verdict(ok, label, why);
  }
  // A checkpoint whose dt was changed by set_dt(), loaded on rank 0 alone:
  // the parts take rank 0's dt with its clocks, and the run goes on as on
  // one process.
  {
    const std::string label = "a checkpoint after set_dt(), loaded on rank 0 alone, on " + std::to_string(ranks) + " ranks";
    bool ok = true;
    std::string why;
    try {
      const Case& c = kCases[1];  // mixed, Verlet, brute force
      System one = make_case(c, 1);
      one.run(100);
      one.set_dt(0.5 * one.params().dt);
      one.run(100);
      std::ostringstream out(std::ios::binary);
      one.save_state(out);
      one.run(300);
      System mine = make_case(c, threads, rank != 0);
      if (rank == 0) {
        std::istringstream in(out.str(), std::ios::binary);
        mine.load_state(in);
      }
      parallel::DomainSystem spread(std::move(mine), MPI_COMM_WORLD);
      spread.run(300);
      if (spread.state_hash() != state_hash(one)) ok = false, why = "another state than one process's";
      else if (spread.local().params().dt != one.params().dt) ok = false, why = "another dt on this rank";
    } catch (const std::exception& e) {
      ok = false;
      why = e.what();
    }
    verdict(ok, label, why);
  }
  // A guard that trips on one rank stops all with one message: the mixed
  // gas at 25 times its stability limit (allowed on purpose) blows up; every
  // rank must throw SimulationError, with the same text as every other.
  {
    std::string message;
    try {
      parallel::DomainSystem spread(make_unstable(threads), MPI_COMM_WORLD);
      spread.run(steps);
      message = "(no guard tripped)";
    } catch (const SimulationError& e) {
      message = e.what();
    } catch (const std::exception& e) {
      message = std::string("(not a SimulationError) ") + e.what();
    }
    // The same message on every rank: compare lengths and rank 0's text.
    int length = static_cast<int>(message.size()), longest = 0, shortest = 0;
    MPI_Allreduce(&length, &longest, 1, MPI_INT, MPI_MAX, MPI_COMM_WORLD);
    MPI_Allreduce(&length, &shortest, 1, MPI_INT, MPI_MIN, MPI_COMM_WORLD);
    std::string first = message;
    first.resize(static_cast<std::size_t>(longest));
    MPI_Bcast(first.data(), longest, MPI_CHAR, 0, MPI_COMM_WORLD);
    int same = longest == shortest && first == message && message[0] != '(' ? 1 : 0, all = 0;
    MPI_Allreduce(&same, &all, 1, MPI_INT, MPI_MIN, MPI_COMM_WORLD);
    if (rank == 0)
      std::printf("guard on %d ranks: %s (%s)\n", ranks, all ? "every rank stopped alike" : "FAILED",
                  message.substr(0, 80).c_str());
    (all ? passed : failed) += 1;
  }
  // The short scheduler slice (DomainParams::wait_slice_us) is this
  // thread's while a DomainSystem lives, and the old one comes back after.
  // Where the kernel does not report a thread's slice (before 6.12), the
  // check says so and counts as passed.
  {
    const std::uint64_t before = thread_slice_ns();
    std::uint64_t during = 0, during_off = 0;
    {
      parallel::DomainSystem spread(make_case(kCases[0], threads), MPI_COMM_WORLD);
      during = thread_slice_ns();
    }
    const std::uint64_t after = thread_slice_ns();
    {
      parallel::DomainParams off;
      off.wait_slice_us = 0.0;
      parallel::DomainSystem spread(make_case(kCases[0], threads), MPI_COMM_WORLD, off);
      during_off = thread_slice_ns();
    }
    bool refused = false;
    try {
      parallel::DomainParams bad;
      bad.wait_slice_us = 50.0;
      parallel::DomainSystem spread(make_case(kCases[0], threads), MPI_COMM_WORLD, bad);
    } catch (const InvalidArgument& e) {
      refused = std::strstr(e.what(), "wait_slice_us") != nullptr;
    }
    const bool reported = before != 0;
    const bool ok = refused && (!reported || (during == 100000 && after == before && during_off == before));
    char m[200];
    std::snprintf(m, sizeof m, "slice %llu ns before, %llu while a DomainSystem lives, %llu after, %llu with wait_slice_us = 0%s",
                  static_cast<unsigned long long>(before), static_cast<unsigned long long>(during),
                  static_cast<unsigned long long>(after), static_cast<unsigned long long>(during_off),
                  refused ? "" : "; wait_slice_us = 50 was not refused");
    verdict(ok, std::string("the ranks' scheduler slice") + (reported ? "" : " (not reported by this kernel)"), m);
    if (rank == 0) std::printf("  %s\n", m);
  }
  if (rank == 0) std::printf("%d passed, %d failed\n", passed, failed);
  MPI_Finalize();
  return failed == 0 ? 0 : 1;
}
