#include "gas.hpp"

#include "polydem/core/error.hpp"

#ifdef POLYDEM_HAVE_PARALLEL
#include "polydem/parallel/domain.hpp"

#include <mpi.h>
#endif

#include <cstdio>

namespace polydem::run {

#ifndef POLYDEM_HAVE_PARALLEL

bool ranks_available() { return false; }
std::unique_ptr<Gas> spread_gas(const Scene&, System) {
  throw InvalidArgument("this polydem-run was built without polydem::parallel (Open MPI and Zoltan)");
}
int serve(const Scene&, System) { return 1; }
void end_ranks(Gas&, int) {}

#else

namespace {

// What rank 0 asks of the others.
enum Order : int { kRun = 1, kGather = 2, kEnd = 3 };
struct Command {
  int order = kEnd;
  int code = 0;                // kEnd: the exit code
  unsigned long long steps = 0;  // kRun
};

void broadcast(Command& c) {
  MPI_Bcast(&c, static_cast<int>(sizeof c), MPI_BYTE, 0, MPI_COMM_WORLD);
}

// The partitioner's defaults: new cuts once the largest rank owns 1.25
// times the mean (DomainParams).
parallel::DomainParams domain_params(const Scene&) { return {}; }

// One step of the protocol on every rank: the order's collective part.
void obey(const Command& c, parallel::DomainSystem& d, System& view, std::uint64_t& collisions) {
  if (c.order == kRun) {
    d.run(c.steps);
    collisions = d.collisions();
  } else if (c.order == kGather) {
    d.gather(view);
  }
}

class SpreadGas final : public Gas {
 public:
  SpreadGas(const Scene& scene, System system, System view)
      : Gas(std::move(view)), domain_(std::move(system), MPI_COMM_WORLD, domain_params(scene)) {
    MPI_Comm_size(MPI_COMM_WORLD, &ranks_);
  }
  ~SpreadGas() override {
    Command c;
    c.order = kEnd;
    c.code = 1;  // unless main() said otherwise first (end())
    if (!ended_) broadcast(c);
  }
  void run(std::uint64_t steps) override {
    Command c;
    c.order = kRun;
    c.steps = steps;
    broadcast(c);
    obey(c, domain_, view_, collisions_);
  }
  const System& whole() override {
    Command c;
    c.order = kGather;
    broadcast(c);
    obey(c, domain_, view_, collisions_);
    return view_;
  }
  double time() const override { return domain_.local().time(); }
  std::uint64_t steps() const override { return domain_.local().steps(); }
  std::uint64_t collisions() const override { return collisions_; }
  int ranks() const override { return ranks_; }
  System* checkpointable() override { return nullptr; }
  bool keeps_checkpoints() const override { return false; }
  void end(int code) {
    Command c;
    c.order = kEnd;
    c.code = code;
    broadcast(c);
    ended_ = true;
  }

 private:
  parallel::DomainSystem domain_;
  std::uint64_t collisions_ = 0;
  int ranks_ = 1;
  bool ended_ = false;
};

}  // namespace

bool ranks_available() { return true; }

std::unique_ptr<Gas> spread_gas(const Scene& scene, System system) {
  System view = build_system(scene);  // the copy rank 0 gathers into
  return std::make_unique<SpreadGas>(scene, std::move(system), std::move(view));
}

int serve(const Scene& scene, System system) {
  parallel::DomainSystem domain(std::move(system), MPI_COMM_WORLD, domain_params(scene));
  System& unused = domain.local();  // gather() reads no view but rank 0's
  std::uint64_t collisions = 0;
  while (true) {
    Command c;
    broadcast(c);
    if (c.order == kEnd) return c.code;
    try {
      obey(c, domain, unused, collisions);
    } catch (const SimulationError&) {
      // Every rank stopped with the same message; rank 0 reports it.
    }
  }
}

void end_ranks(Gas& gas, int code) {
  if (auto* s = dynamic_cast<SpreadGas*>(&gas)) s->end(code);
}

#endif

}  // namespace polydem::run
