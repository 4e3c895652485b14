// bench_ranks: one gas spread over the ranks of mpirun (polydem::parallel),
// brute force or activity-aware. Prints, from rank 0, the speed of the
// timed steps and what the decomposition sent: bytes and messages per step
// and rank (counted, not timed), the ghosts' share, the imbalance and the
// state hash (the same on any number of ranks).
//   mpirun -np K bench_ranks N STEPS [threads] [gamma_n] [warm-up steps] [stepping] [state file] [settle] [balancer] [start]
//     the paper's dilute gas (bench::make_paper_gas) of N particles;
//   mpirun -np K bench_ranks SCENE.toml STEPS [threads] [-] [warm-up steps] [-] [state file] [settle] [balancer]
//     a scene file's gas (its stepping and laws; the fourth and sixth
//     arguments are not used).
// (stepping: brute_force, the default, or activity; activity-aware runs
// also print the share of particle-steps integrated). With a state file
// ("-": none):
// when it exists, the gas starts from it (no warm-up: a clustered gas,
// cooled once); when it does not, the warm-up runs over the ranks and its
// end is written there. Settle: steps run untimed before the timed ones
// (after the state file's load too), so that the balancer has measured
// the work and cut by it. Balancer: on (the default, DomainParams{}), off
// (the first split by count is kept to the end) or work=X (the default but
// DomainParams::work_imbalance_limit = X). Start: parts (the default: rank 0
// places the gas and hands out the shares, the other ranks build parts
// with no particles) or whole (every rank places the whole gas); a state
// file is loaded likewise (by rank 0 alone, or by every rank). Each rank's
// peak resident memory is printed (rank 0's, and the most of the others').
// apps/bench/ranks.sh runs it beside the host's ceiling (two one-rank runs
// side by side) and reports medians.
#include "paper_gas.hpp"
#include "polydem/parallel/agree.hpp"
#include "polydem/parallel/domain.hpp"
#include "polydem/scene/scene_file.hpp"

#include <mpi.h>

#include <chrono>
#include <cinttypes>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <string>

#include <sys/resource.h>

using namespace polydem;

int main(int argc, char** argv) {
  int provided = 0;
  MPI_Init_thread(&argc, &argv, MPI_THREAD_FUNNELED, &provided);
  int rank = 0, ranks = 1;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  MPI_Comm_size(MPI_COMM_WORLD, &ranks);
  if (argc < 3) {
    if (rank == 0)
      std::fprintf(stderr,
                   "usage: bench_ranks N|SCENE.toml STEPS [threads] [gamma_n] [warm-up steps] [brute_force|activity] "
                   "[state file] [settle steps] [on|off|work=X] [parts|whole]\n");
    MPI_Finalize();
    return 2;
  }
  const std::string what = argv[1];
  const bool from_scene = what.size() > 5 && what.substr(what.size() - 5) == ".toml";
  bench::PaperGas g;
  g.n = from_scene ? 0 : std::atoi(argv[1]);
  const std::uint64_t steps = std::strtoull(argv[2], nullptr, 10);
  g.threads = argc > 3 ? std::atoi(argv[3]) : 1;
  g.gamma_n = argc > 4 && !from_scene ? std::atof(argv[4]) : 1.0;
  const std::uint64_t warm = argc > 5 ? std::strtoull(argv[5], nullptr, 10) : 100;
  if (argc > 6) g.stepping = std::string(argv[6]) == "activity" ? Stepping::activity : Stepping::brute_force;
  const std::uint64_t settle = argc > 8 ? std::strtoull(argv[8], nullptr, 10) : 0;
  parallel::DomainParams balance;
  if (argc > 9 && std::string(argv[9]) == "off") {
    balance.rebalance_every = 0;
    balance.imbalance_limit = 0.0;
    balance.work_imbalance_limit = 0.0;
  } else if (argc > 9 && std::string(argv[9]).rfind("work=", 0) == 0) {
    balance.work_imbalance_limit = std::atof(argv[9] + 5);  // a cut by work at this measured ratio
  }
  int code = 0;
  try {
    const std::string state = argc > 7 && std::string(argv[7]) != "-" ? argv[7] : "";
    std::ifstream saved;
    if (!state.empty()) saved.open(state, std::ios::binary);
    const bool from_file = saved.is_open();
    const bool parts = !(argc > 10 && std::string(argv[10]) == "whole");
    // part: the scene's System with none of the particles.
    auto make = [&](bool part) {
      bench::PaperGas q = g;
      q.part = part;
      if (!from_scene) return bench::make_paper_gas(q);
      Scene scene = load_scene(what);
      scene.threads = g.threads;
      return part ? build_system_part(scene) : build_system(scene);
    };
    System whole = make(parts && rank != 0);
    g.n = static_cast<int>(whole.total_particles());
    g.stepping = whole.params().stepping;
    // Parts: rank 0 alone loads (and hands out the shares); a refusal there
    // must stop every rank.
    bool bad = false;
    std::string refused;
    try {
      if (from_file && (!parts || rank == 0)) whole.load_state(saved);
    } catch (const InvalidArgument& e) {
      bad = true;
      refused = e.what();
    }
    refused = parallel::first_refusal(MPI_COMM_WORLD, bad, refused);
    if (!refused.empty()) throw InvalidArgument(refused);
    parallel::DomainSystem gas(std::move(whole), MPI_COMM_WORLD, balance);
    if (!from_file) {
      gas.run(warm);  // the first split and the first list builds are not timed
      if (!state.empty()) {
        System view = make(true);  // filled on rank 0
        std::ofstream out;
        if (rank == 0) out.open(state, std::ios::binary);
        gas.save_state(view, out);
      }
    }
    gas.run(settle);
    const parallel::DomainStats before = gas.stats();
    const double awake_before = gas.activity_stats().awake_steps;
    MPI_Barrier(MPI_COMM_WORLD);
    const auto t0 = std::chrono::steady_clock::now();
    gas.run(steps);
    MPI_Barrier(MPI_COMM_WORLD);
    const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    const parallel::DomainStats after = gas.stats();
    unsigned long long mine[4] = {after.bytes_sent - before.bytes_sent, after.messages_sent - before.messages_sent,
                                  after.ghosts, after.rebuilds - before.rebuilds};
    unsigned long long sum[4] = {}, most[4] = {};
    MPI_Reduce(mine, sum, 4, MPI_UNSIGNED_LONG_LONG, MPI_SUM, 0, MPI_COMM_WORLD);
    MPI_Reduce(mine, most, 4, MPI_UNSIGNED_LONG_LONG, MPI_MAX, 0, MPI_COMM_WORLD);
    const double imbalance = gas.imbalance();
    const double awake = gas.activity_stats().awake_steps - awake_before;
    const parallel::DomainStats mine_stats = gas.stats();
    const std::uint64_t hash = gas.state_hash();
    // Peak resident memory [MiB]: rank 0's, and the most of the others'.
    rusage use{};
    getrusage(RUSAGE_SELF, &use);
    double rss = static_cast<double>(use.ru_maxrss) / 1024.0, others = rank == 0 ? 0.0 : rss, others_most = 0.0;
    MPI_Reduce(&others, &others_most, 1, MPI_DOUBLE, MPI_MAX, 0, MPI_COMM_WORLD);
    if (rank == 0) {
      std::printf("start %s%s  peak memory rank 0 %.1f MiB, other ranks at most %.1f MiB\n", parts ? "parts" : "whole",
                  from_file ? " (from the state file)" : "", rss, others_most);
      const double s = static_cast<double>(steps), k = ranks;
      std::printf("ranks %d threads %d N %d steps %" PRIu64 " wall %.3f s  %.4g particle-steps/s  "
                  "bytes/step/rank mean %.4g max %.4g  messages/step/rank %.3g  ghosts/N %.4f  rebuilds %llu  "
                  "owned imbalance %.3f  work imbalance %.3f  cuts %llu (by work %llu)  integrated %.3g%%  hash 0x%016" PRIx64
                  "\n",
                  ranks, g.threads, g.n, steps, wall, g.n * s / wall, sum[0] / s / k, most[0] / s, sum[1] / s / k,
                  static_cast<double>(sum[2]) / g.n, most[3], imbalance, mine_stats.work_imbalance,
                  static_cast<unsigned long long>(mine_stats.cuts), static_cast<unsigned long long>(mine_stats.work_cuts),
                  g.stepping == Stepping::activity ? 100.0 * awake / (g.n * s) : 100.0, hash);
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "bench_ranks (rank %d): %s\n", rank, e.what());
    code = 1;
  }
  MPI_Finalize();
  return code;
}
