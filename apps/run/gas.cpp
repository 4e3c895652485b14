#include "gas.hpp"

#include "polydem/core/error.hpp"
#include "polydem/scene/scene_file.hpp"

#ifdef POLYDEM_HAVE_PARALLEL
#include "polydem/parallel/domain.hpp"

#include <mpi.h>
#endif

#include <cstdio>
#include <sstream>
#include <string>
#include <vector>

namespace polydem::run {

#ifndef POLYDEM_HAVE_PARALLEL

bool ranks_available() { return false; }
std::unique_ptr<Gas> spread_gas(const Scene&, System) {
  throw InvalidArgument("this polydem-run was built without polydem::parallel (Open MPI and Zoltan)");
}
int serve(const Scene&, System) { return 1; }
void end_ranks(Gas&, int) {}
std::unique_ptr<Gas> spread_resumed(const Scene&, System) {
  throw InvalidArgument("this polydem-run was built without polydem::parallel (Open MPI and Zoltan)");
}
void cancel_resume() {}
int serve_resumed() { return 1; }

#else

namespace {

// What rank 0 asks of the others.
enum Order : int { kRun = 1, kGather = 2, kEnd = 3, kCheckpoint = 4, kTotals = 5, kContacts = 6 };
struct Command {
  int order = kEnd;
  int code = 0;                // kEnd: the exit code; kContacts: 1 clusters | 2 S
  unsigned long long steps = 0;  // kRun
};

void broadcast(Command& c) {
  MPI_Bcast(&c, static_cast<int>(sizeof c), MPI_BYTE, 0, MPI_COMM_WORLD);
}

// The partitioner's defaults: new cuts once the largest rank owns 1.25
// times the mean (DomainParams).
parallel::DomainParams domain_params(const Scene&) { return {}; }

// One step of the protocol on every rank: the order's collective part.
void obey(const Command& c, parallel::DomainSystem& d, System& view, std::uint64_t& collisions,
          std::ostream* out = nullptr, Gas::Totals* totals = nullptr, ContactSummary* contacts = nullptr) {
  if (c.order == kContacts) {
    const ContactSummary summary = d.contact_summary(c.code & 1, c.code & 2);
    if (contacts) *contacts = summary;
  } else if (c.order == kTotals) {
    Gas::Totals t;
    if (d.local().steps() == 0) {
      d.prepare_forces();  // the start's contacts, before a step: they count as collisions, as on one process
      collisions = d.collisions();
    }
    t.translational = d.local().translational_energy();
    t.rotational = d.local().rotational_energy();
    t.contacts = d.contact_stats().contacts;
    if (totals) *totals = t;
  } else if (c.order == kRun) {
    d.run(c.steps);
    collisions = d.collisions();
  } else if (c.order == kGather) {
    d.gather(view);
  } else if (c.order == kCheckpoint) {
    std::ostringstream none;  // the other ranks write nothing
    d.save_state(view, out ? *out : none);
  }
}

class SpreadGas final : public Gas {
 public:
  SpreadGas(const Scene& scene, System system, System view)
      : Gas(std::move(view)), domain_(std::move(system), MPI_COMM_WORLD, domain_params(scene)) {
    MPI_Comm_size(MPI_COMM_WORLD, &ranks_);
    collisions_ = domain_.collisions();  // a resumed run's (serve() asks alike)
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
  Totals totals() override {
    Command c;
    c.order = kTotals;
    broadcast(c);
    Totals t;
    obey(c, domain_, view_, collisions_, nullptr, &t);
    return t;
  }
  ContactSummary contacts(bool clusters, bool nematic) override {
    Command c;
    c.order = kContacts;
    c.code = (clusters ? 1 : 0) | (nematic ? 2 : 0);  // what to compute
    broadcast(c);
    ContactSummary summary;
    obey(c, domain_, view_, collisions_, nullptr, nullptr, &summary);
    return summary;
  }
  double time() const override { return domain_.local().time(); }
  std::uint64_t steps() const override { return domain_.local().steps(); }
  std::uint64_t collisions() const override { return collisions_; }
  int ranks() const override { return ranks_; }
  void save_state(std::ostream& out) override {
    Command c;
    c.order = kCheckpoint;
    broadcast(c);
    obey(c, domain_, view_, collisions_, &out);
  }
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
  System view = build_system_part(scene);  // the copy rank 0 gathers into (empty until the first gather)
  return std::make_unique<SpreadGas>(scene, std::move(system), std::move(view));
}

int serve(const Scene& scene, System system) {
  parallel::DomainSystem domain(std::move(system), MPI_COMM_WORLD, domain_params(scene));
  System& unused = domain.local();  // gather() reads no view but rank 0's
  std::uint64_t collisions = domain.collisions();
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

namespace {
// A resumed run's scene (as TOML), from rank 0 to the others; `ok` 0: the
// resume failed, nothing follows. (The checkpoint stays on rank 0: the
// others build parts and get their shares from it, DomainSystem.)
void broadcast_resume(int& ok, std::string& scene) {
  MPI_Bcast(&ok, 1, MPI_INT, 0, MPI_COMM_WORLD);
  if (!ok) return;
  unsigned long long size = scene.size();
  MPI_Bcast(&size, 1, MPI_UNSIGNED_LONG_LONG, 0, MPI_COMM_WORLD);
  scene.resize(static_cast<std::size_t>(size));
  MPI_Bcast(scene.data(), static_cast<int>(size), MPI_CHAR, 0, MPI_COMM_WORLD);
}
}  // namespace

std::unique_ptr<Gas> spread_resumed(const Scene& scene, System system) {
  int ok = 1;
  std::string text = to_toml(scene);
  broadcast_resume(ok, text);
  return spread_gas(scene, std::move(system));
}

void cancel_resume() {
  int ok = 0;
  std::string none;
  broadcast_resume(ok, none);
}

int serve_resumed() {
  int ok = 0;
  std::string text;
  broadcast_resume(ok, text);
  if (!ok) return 2;
  const Scene scene = parse_scene(text, "the resumed run's scene (from rank 0)");
  return serve(scene, build_system_part(scene));
}

#endif

}  // namespace polydem::run
