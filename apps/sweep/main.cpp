// polydem-sweep: an ensemble study. Runs every scene of a sweep file once per
// seed (the members), each into its own folder as polydem-run would, then
// averages each scene's members into ensemble series with error bars and
// plots them (E(t) and R(t) on log-log axes, the paper's figs. 5 and 6).
//
//   polydem-sweep SWEEP.toml [--out DIR] [--quiet]
//   mpirun -np K polydem-sweep SWEEP.toml --out DIR     (K members at once)
//
// Built with MPI (Open MPI), the ranks take the members one at a time (see
// MemberQueue); the same command spreads them over a cluster's nodes.
// Without MPI, or started without mpirun, the members run one after another.
// The same command again resumes a killed sweep: finished members (summary.txt) are not rerun, members with
// a checkpoint continue from it, the others start again. Exit codes: 0 all
// members done, 1 some member's simulation stopped (the others finish and
// are averaged), 2 bad input.
#include "../run/cooling_run.hpp"
#include "claims.hpp"
#include "ensemble.hpp"
#include "polydem/core/build_info.hpp"
#include "polydem/core/error.hpp"
#include "polydem/exec/thread_pool.hpp"
#include "polydem/scene/scene_file.hpp"

#include <CLI/CLI.hpp>

#ifdef POLYDEM_HAVE_MPI
#include <mpi.h>
#endif

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <map>
#include <optional>
#include <cstdio>
#include <fstream>
#include <iomanip>
#include <sstream>
#include <thread>
#include <unistd.h>

using namespace polydem;
using namespace polydem::run;

namespace {

#ifdef POLYDEM_HAVE_MPI
constexpr bool kWithMpi = true;
#else
constexpr bool kWithMpi = false;
#endif

struct Member {
  std::size_t scene = 0;
  std::uint64_t seed = 0;
  fs::path dir;
};

std::string read_text(const fs::path& p) {
  std::ifstream f(p, std::ios::binary);
  std::ostringstream s;
  s << f.rdbuf();
  return s.str();
}

// One member to its end on `threads` threads (no result depends on them);
// returns "done", "done earlier", "done (resumed)", "stopped: ..." (its guard
// stopped it; stopped.txt says why) or "failed: ..." (it could not run: its
// gas could not be placed, its folder could not be written, ...). Nothing a
// member does ends the sweep: the others run, and the summary names it.
std::string run_member(const Sweep& w, const Member& m, int threads, bool quiet) {
  try {
    files::OutputFolder folder = files::OutputFolder::claim(m.dir, files::FolderKind::run,
                                                            files::OutputFolder::Claim::member, "polydem-sweep", "member folder");
    const std::string state = folder.manifest().state;
    if (state == "finished" || state == "incomplete") return "done earlier";
    std::optional<CoolingRun> run;
    bool resumed = false;
    if (fs::exists(m.dir / "checkpoint.bin") || fs::exists(m.dir / "checkpoint.prev.bin")) {
      try {
        run.emplace(CoolingRun::resume(std::move(folder), threads));
        resumed = true;
      } catch (const InvalidArgument& e) {
        // A damaged checkpoint: the member starts again (its results will be
        // the same), in the folder claimed again.
        std::fprintf(stderr, "polydem-sweep: %s: %s; the member starts again\n", m.dir.c_str(), e.what());
        folder = files::OutputFolder::claim(m.dir, files::FolderKind::run, files::OutputFolder::Claim::member,
                                            "polydem-sweep", "member folder");
      }
    }
    if (!run) {
      folder.clear_results();  // killed before its first checkpoint: start again
      folder.set_state("running");
      Scene scene = sweep_member(w, m.scene, m.seed);
      scene.threads = threads;
      if (scene.start.empty()) check_trajectory_room(scene, scene.n, m.dir);
      System system = build_system(scene);
      if (!scene.start.empty()) check_trajectory_room(scene, system.particles().size(), m.dir);
      run.emplace(scene, std::move(folder), std::move(system));
    }
    try {
      run->run({});
    } catch (const SimulationError& e) {
      run->mark_stopped(e.what());
      return std::string("stopped: ") + e.what();
    }
    if (!quiet) std::fputs(run->summary().c_str(), stdout);
    if (!run->missing().empty()) return "done, but incomplete: " + run->missing().front();
    return resumed ? "done (resumed)" : "done";
  } catch (const std::exception& e) {
    return std::string("failed: ") + e.what();
  }
}

// The state a member's folder records (finished members are averaged).
bool member_finished(const fs::path& dir) {
  try {
    const auto m = files::Manifest::read(dir);
    return m && (m->state == "finished" || m->state == "incomplete") && fs::exists(dir / "energy.csv");
  } catch (const InvalidArgument&) {
    return false;
  }
}

// The plot of one column pair (mean, se) of every scene's ensemble file `file`.
std::string plot_script(const std::vector<std::string>& stems, const std::string& file, int column,
                        const std::string& xlabel, const std::string& title, const std::string& axes,
                        const std::string& extra = "", int x_column = 1) {
  std::ostringstream g;
  g << axes << "\nset xlabel " << files::gnuplot_string(xlabel) << "\nset ylabel " << files::gnuplot_string(title)
    << " noenhanced\nset key outside right\nset datafile separator ','\n"
    << "set title " << files::gnuplot_string(title + ", ensemble mean +- 1 standard error") << " noenhanced\nplot ";
  for (std::size_t k = 0; k < stems.size(); ++k)
    g << (k ? ", " : "") << files::gnuplot_string(stems[k] + "/" + file) << " using " << x_column << ":" << column << ":"
      << column + 1 << " with yerrorlines title " << files::gnuplot_string(stems[k]) << " noenhanced";
  g << extra << "\n";
  return g.str();
}

// Every CSV the members of a scene have in common (but energy.csv, done
// apart, and the spatial fields and state files, which seeds do not share), averaged column
// by column into ensemble_NAME.csv; returns the names.
std::vector<std::string> average_the_rest(const std::vector<fs::path>& dirs, files::OutputFolder& out, const std::string& stem) {
  std::vector<std::string> names;
  if (dirs.empty()) return names;
  for (const auto& e : fs::directory_iterator(dirs.front())) {
    const std::string name = e.path().filename().string();
    if (e.path().extension() != ".csv" || name == "energy.csv" || name.rfind("fields_", 0) == 0 || name.rfind("state_", 0) == 0) continue;
    bool everywhere = true;
    for (const fs::path& d : dirs) everywhere = everywhere && fs::exists(d / name);
    if (everywhere) names.push_back(name);
  }
  std::sort(names.begin(), names.end());
  for (const std::string& name : names) {
    std::vector<Table> tables;
    for (const fs::path& d : dirs) tables.push_back(sweep::read_csv(d / name));
    std::vector<std::size_t> columns;
    for (std::size_t c = 1; c < tables.front().columns.size(); ++c) columns.push_back(c);
    out.write(stem + "/ensemble_" + name, sweep::ensemble(tables, columns).to_csv());
  }
  return names;
}

// The median over the scenes of the first sample time [s] at which the
// ensemble mean in column `col` of their ensemble_energy tables falls to
// `level`; `fallback` when no scene gets there.
double median_time_at(const std::vector<sweep::SceneResult>& results, std::size_t col, double level, double fallback) {
  std::vector<double> t;
  for (const auto& r : results)
    for (const auto& row : r.ensemble_energy.rows)
      if (row.size() > col && row[col] <= level) {
        t.push_back(row[0]);
        break;
      }
  if (t.empty()) return fallback;
  std::sort(t.begin(), t.end());
  return t[t.size() / 2];
}

#ifdef POLYDEM_HAVE_MPI
// The members, handed out one at a time: every rank takes the next index
// from a counter in rank 0's memory (MPI_Fetch_and_op), so a rank that
// finishes a short member starts another at once instead of idling through
// a share dealt in advance (a sweep's members differ in cost by 10x: the
// squares against the long rods). Which rank runs a member changes nothing
// in its results. On one node the counter is shared memory; where the MPI
// library needs rank 0 to take part, a rank may wait for rank 0 to finish
// its member (slower, never wrong).
class MemberQueue {
 public:
  explicit MemberQueue(int rank) {
    MPI_Win_allocate(rank == 0 ? sizeof(long) : 0, sizeof(long), MPI_INFO_NULL, MPI_COMM_WORLD, &count_, &win_);
    if (rank == 0) {
      MPI_Win_lock(MPI_LOCK_EXCLUSIVE, 0, 0, win_);
      *count_ = 0;
      MPI_Win_unlock(0, win_);
    }
    MPI_Barrier(MPI_COMM_WORLD);
    MPI_Win_lock_all(0, win_);
  }
  MemberQueue(const MemberQueue&) = delete;
  MemberQueue& operator=(const MemberQueue&) = delete;
  /// The next member's index (past the last one when all are taken).
  std::size_t next() {
    const long one = 1;
    long k = 0;
    MPI_Fetch_and_op(&one, &k, MPI_LONG, 0, 0, MPI_SUM, win_);
    MPI_Win_flush(0, win_);
    return static_cast<std::size_t>(k);
  }
  /// Collective: every rank, once it has run out of members. (Not in a
  /// destructor: a rank leaving by an error aborts the job instead of
  /// waiting here for the others' members.)
  void close() {
    MPI_Win_unlock_all(win_);
    MPI_Win_free(&win_);
  }

 private:
  long* count_ = nullptr;
  MPI_Win win_ = MPI_WIN_NULL;
};

// Waits for every rank without holding a core: Open MPI's blocking calls
// poll, so a rank that has run out of members would spin through the
// others' last members, taking a core from whatever else runs.
void wait_for_every_rank() {
  MPI_Request request;
  MPI_Ibarrier(MPI_COMM_WORLD, &request);
  for (int done = 0;;) {
    MPI_Test(&request, &done, MPI_STATUS_IGNORE);
    if (done) return;
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
}

// Every rank's text, concatenated on rank 0 (the others get their own back).
std::string gather_text(const std::string& mine, int rank, int ranks) {
  int length = static_cast<int>(mine.size());
  std::vector<int> lengths(static_cast<std::size_t>(ranks)), offsets(static_cast<std::size_t>(ranks));
  MPI_Gather(&length, 1, MPI_INT, lengths.data(), 1, MPI_INT, 0, MPI_COMM_WORLD);
  int total = 0;
  for (int r = 0; r < ranks; ++r) {
    offsets[static_cast<std::size_t>(r)] = total;
    total += lengths[static_cast<std::size_t>(r)];
  }
  std::string all(rank == 0 ? static_cast<std::size_t>(total) : 0, '\0');
  MPI_Gatherv(mine.data(), length, MPI_CHAR, all.data(), lengths.data(), offsets.data(), MPI_CHAR, 0, MPI_COMM_WORLD);
  return rank == 0 ? all : mine;
}
#endif

}  // namespace

int main(int argc, char** argv) {
  int rank = 0, ranks = 1;
#ifdef POLYDEM_HAVE_MPI
  MPI_Init(&argc, &argv);
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  MPI_Comm_size(MPI_COMM_WORLD, &ranks);
#endif
  auto finish = [&](int code) {
#ifdef POLYDEM_HAVE_MPI
    MPI_Finalize();
#endif
    return code;
  };
  CLI::App app{"polydem-sweep: an ensemble of free-cooling runs (scenes x seeds), averaged; SI units"};
  app.set_version_flag("--version", polydem::build_line());
  std::string sweep_path, out = "sweep";
  bool quiet = false;
  int threads = 1;
  app.add_option("sweep", sweep_path, "sweep file (TOML; see data/sweeps/README.md)")->required()->check(CLI::ExistingFile);
  app.add_option("--out", out, "output folder")->capture_default_str();
  app.add_flag("--quiet", quiet, "no per-member summaries");
  app.add_option("--threads", threads,
                 "threads of each member, replacing its scene's (the MPI ranks already run members side by side; "
                 "no result depends on it)")
      ->capture_default_str()
      ->check(CLI::Range(1, 1024));
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    return finish(code == 0 ? 0 : 2);
  }
  bool inputs_checked = false;  // every rank has read the same inputs and found them good
  int failed = 0;           // members that stopped or failed
  bool incomplete = false;  // figures that could not be drawn
  // An error ends the whole job at once: under mpirun the other ranks may be
  // waiting for this one, so it aborts them rather than leaving them waiting.
  auto fatal = [&](int code, const char* what) {
    std::fprintf(stderr, "polydem-sweep: %s\n", what);
    std::fflush(stderr);
#ifdef POLYDEM_HAVE_MPI
    if (ranks > 1) MPI_Abort(MPI_COMM_WORLD, code);
#endif
    return finish(code);
  };
  try {
#ifndef POLYDEM_HAVE_MPI
    // Started by mpirun without MPI inside, the copies would all run every
    // member into the same folders.
    for (const char* var : {"OMPI_COMM_WORLD_SIZE", "PMI_SIZE"})
      if (const char* n = std::getenv(var); n && std::atoi(n) > 1)
        throw InvalidArgument(std::string("started by mpirun with ") + n +
                              " processes, but this polydem-sweep was built without MPI; run it without mpirun, or "
                              "rebuild with Open MPI installed (libopenmpi-dev) and -DPOLYDEM_MPI=ON");
#endif
    const Sweep w = load_sweep(sweep_path);
    // Every member's scene is checked before any runs (all but the random
    // placement, which only placing the gas can tell).
    std::vector<Member> members;
    for (std::size_t k = 0; k < w.scenes.size(); ++k)
      for (const std::uint64_t seed : w.seeds) {
        check_run(sweep_member(w, k, seed));
        members.push_back({k, seed, fs::path(out) / fs::path(w.scenes[k]).stem() / ("seed_" + std::to_string(seed))});
      }
    // A member folder run from another scene than its entry gives now (the
    // scene file edited since) would be averaged with the new members:
    // refused before any member runs.
    for (const Member& m : members) {
      std::optional<files::Manifest> ran;
      try {
        ran = files::Manifest::read(m.dir);
      } catch (const InvalidArgument&) {
        continue;  // not a folder of ours: claiming it will say so
      }
      if (ran && ran->scene_hash != 0 && ran->scene_hash != scene_identity(sweep_member(w, m.scene, m.seed)))
        throw InvalidArgument("--out '" + out + "': its member " + (fs::path(w.scenes[m.scene]).stem() / ("seed_" + std::to_string(m.seed))).string() +
                              " was run from another scene than scenes[" + std::to_string(m.scene) + "] = '" +
                              files::printable(w.scenes[m.scene]) +
                              "' gives now (the scene file or the sweep's settings changed since); its results would be "
                              "averaged with the new members': use another --out, or move that member's folder away");
    }
    inputs_checked = true;
    const fs::path dir(out);
    // Rank 0 owns the sweep's folder (its lock is held to the end); each
    // member's folder is claimed by the rank that runs it.
    std::optional<files::OutputFolder> folder;
    if (rank == 0) {
      folder.emplace(files::OutputFolder::claim(dir, files::FolderKind::sweep, files::OutputFolder::Claim::reuse,
                                                "polydem-sweep"));
      const std::string text = read_text(sweep_path);
      const std::uint64_t id = files::fnv1a(text);
      if (folder->manifest().scene_hash != 0 && folder->manifest().scene_hash != id)
        throw InvalidArgument("--out '" + dir.string() + "' holds another sweep (its sweep.toml differs); use another --out");
      const bool again = folder->manifest().files.count("sweep.toml") > 0;
      folder->set_identity(id);
      folder->write("sweep.toml", text);
      folder->add_provenance(files::provenance_line(again ? "continued" : "started",
                                                    std::to_string(threads) + " thread(s) per member, " +
                                                        std::to_string(ranks) + " rank(s)"));
    }
#ifdef POLYDEM_HAVE_MPI
    MemberQueue queue(rank);  // collective; its barrier also waits for rank 0's folder
    auto next_member = [&] { return queue.next(); };
#else
    std::size_t taken = 0;
    auto next_member = [&] { return taken++; };
#endif
    std::string statuses;  // "k<TAB>status" lines of this rank's members
    for (std::size_t k = next_member(); k < members.size(); k = next_member()) {
      const Member& m = members[k];
      const auto t0 = std::chrono::steady_clock::now();
      const std::string status = files::printable(run_member(w, m, threads, quiet));
      statuses += std::to_string(k) + "\t" + status + "\n";
      std::printf("polydem-sweep [%d/%d]: %s seed %llu: %s (%.1f s)\n", rank, ranks,
                  files::printable(fs::path(w.scenes[m.scene]).stem().string()).c_str(),
                  static_cast<unsigned long long>(m.seed), status.c_str(),
                  std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
      std::fflush(stdout);
    }
#ifdef POLYDEM_HAVE_MPI
    wait_for_every_rank();
    queue.close();
    statuses = gather_text(statuses, rank, ranks);
#endif
    std::vector<std::string> status_of(members.size(), "failed: not run");
    {
      std::istringstream in(statuses);
      for (std::string line; std::getline(in, line);) {
        const std::size_t tab = line.find('\t');
        const std::size_t k = std::stoul(line.substr(0, tab));
        if (k < members.size()) status_of[k] = line.substr(tab + 1);
      }
    }
    if (rank == 0)
      for (const std::string& st : status_of) failed += st.rfind("stopped", 0) == 0 || st.rfind("failed", 0) == 0;
    if (rank == 0) {
      // Per member: its end and wall time; per scene: the ensemble.
      std::ostringstream members_csv, summary;
      members_csv.precision(10);
      members_csv << "scene,seed,status,end_time_s,E_over_E0_end,wall_s\n";
      std::vector<std::string> sets;  // the scenes with finished members
      std::map<std::string, std::size_t> common;  // ensemble file -> scenes that have it
      std::vector<sweep::SceneResult> results;    // for the paper's claims
      summary << "polydem-sweep: " << files::printable(w.name) << ", " << w.scenes.size() << " scenes x " << w.seeds.size()
              << " seeds, " << ranks << " rank(s), built " << (kWithMpi ? "with" : "without") << " MPI\n"
              << "  made by " << polydem::build_line() << " on " << polydem::cores_text()
              << " (each member's provenance.txt: which build ran it, when, threads; the sweep's in "
              << files::kManifestName << ")\n";
      for (std::size_t s = 0; s < w.scenes.size(); ++s) {
        const std::string stem = fs::path(w.scenes[s]).stem().string();
        std::vector<Table> series;
        std::vector<fs::path> done_dirs;
        double wall = 0.0;
        for (const Member& m : members) {
          if (m.scene != s) continue;
          const bool done = member_finished(m.dir);
          double end_t = NAN, end_e = NAN, mwall = NAN;
          if (done) {
            series.push_back(sweep::read_csv(m.dir / "energy.csv"));
            done_dirs.push_back(m.dir);
            end_t = series.back().rows.back()[0];
            end_e = series.back().rows.back()[1];
            // "wall time X s" in the summary
            const std::string text = read_text(m.dir / "summary.txt");
            const auto at = text.find("wall time ");
            if (at != std::string::npos) mwall = std::strtod(text.c_str() + at + 10, nullptr);
            wall += mwall;
          }
          const std::string& st = status_of[static_cast<std::size_t>(&m - members.data())];
          members_csv << stem << "," << m.seed << "," << (done ? "done" : st.rfind("stopped", 0) == 0 ? "stopped" : "failed")
                      << "," << end_t << "," << end_e
                      << "," << mwall << "\n";
        }
        if (series.empty()) continue;
        const Table e = sweep::ensemble(series, {1, 2, 5, 7});  // E/E0, R/R0, R/E, collisions per particle
        folder->write(stem + "/ensemble_energy.csv", e.to_csv());
        sets.push_back(stem);
        // Figs. 3-4: the first finished member's snapshots (particles and velocity field) per scene.
        for (const auto& e : fs::directory_iterator(done_dirs.front())) {
          const std::string f = e.path().filename().string();
          if (f.rfind("snapshot_", 0) != 0 || e.path().extension() != ".png") continue;
          const std::string copy = "snapshots/" + stem + "_" + f.substr(9);
          folder->record(copy);
          fs::create_directories(dir / "snapshots");
          fs::copy_file(e.path(), dir / copy, fs::copy_options::overwrite_existing);
        }
        {
          const Scene sc = sweep_member(w, s, w.seeds.front());
          results.push_back({stem, sc.species.front(), sc.damping_rate(), sc.n, series, e, dir / stem});
        }
        for (const std::string& name : average_the_rest(done_dirs, *folder, stem)) common[name] += 1;
        summary << "  " << stem << ": " << series.size() << " members, E/E0 at t = " << e.rows.back()[0] << " s: "
                << e.rows.back()[2] << " +- " << e.rows.back()[3] << " (" << e.rows.back()[1] << " members), wall "
                << wall << " s in all\n";
      }
      folder->write("members.csv", members_csv.str());
      std::vector<std::string> missing;  // figures that could not be drawn
      auto plot = [&](const std::string& name, const std::string& script) {
        const std::string why = folder->plot(name, script);
        if (!why.empty()) missing.push_back(name + ".png: " + why);
      };
      // The paper's figures: 5 (E), 6 (R), 7 (P(c)), 8 (G), 9 (Q), 10 (S), and the largest cluster.
      const std::string loglog = "set logscale xy", logx = "set logscale x";
      // With the paper's power laws as slope guides, through E/E0 (R/R0) = 0.1
      // where the scenes' ensembles reach it (the median time: the time axis
      // depends on the reading of the units, REPRODUCTION.md), from a
      // twentieth of that time on.
      const double te = median_time_at(results, 2, 0.1, 200.0), tr = median_time_at(results, 4, 0.1, 150.0);
      auto guide = [](double t, double exponent, const std::string& style, const std::string& title) {
        std::ostringstream g;
        g << std::setprecision(6) << ", (x > " << t / 20.0 << " ? 0.1 * (x / " << t << ")**(" << exponent << ") : 1/0) with lines "
          << style << " lc 'black' title '" << title << "'";
        return g.str();
      };
      const std::string guides5 = guide(te, -5.0 / 3.0, "dashtype 2", "t^{-5/3} (viscoelastic)") +
                                  guide(te, -1.2, "dashtype 3", "t^{-1.2} (paper, strong)");
      const std::string guides6 = guide(tr, -2.0, "dashtype 2", "t^{-2} (Haff)");
      // A log-log figure needs a point with both coordinates > 0 (gnuplot
      // refuses an empty range): a sweep too short for any collision, or
      // without rotation, has none; the summary says so instead of failing.
      std::vector<std::string> empty_figures;
      auto plot_loglog = [&](const std::string& name, std::size_t x, std::size_t y, const std::string& why_empty,
                             const std::string& script) {
        bool any = false;
        for (const auto& r : results)
          for (const auto& row : r.ensemble_energy.rows)
            any = any || (row.size() > std::max(x, y) && row[x] > 0.0 && row[y] > 0.0 && std::isfinite(row[x]) &&
                          std::isfinite(row[y]));
        if (any) {
          plot(name, script);
        } else {
          empty_figures.push_back(name + ".png: " + why_empty);
        }
      };
      plot_loglog("fig5_energy", 0, 2, "no sample after t = 0",
                  plot_script(sets, "ensemble_energy.csv", 3, "t [s]", "E(t)/E0", loglog + "\nset yrange [*:2]", guides5));
      // The time axis depends on the unstated units (REPRODUCTION.md); collisions per particle do not.
      plot_loglog("fig5_energy_vs_collisions", 8, 2, "no collision in any member yet",
                  plot_script(sets, "ensemble_energy.csv", 3, "collisions per particle", "E/E0", loglog, "", 9));
      plot_loglog("fig6_rotation", 0, 4, "no rotational energy in any member",
                  plot_script(sets, "ensemble_energy.csv", 5, "t [s]", "R(t)/R0", loglog + "\nset yrange [*:2]", guides6));
      for (const auto& [name, scenes] : common) {
        if (scenes != sets.size()) continue;  // only what every scene has
        const std::string file = "ensemble_" + name, stem = fs::path(name).stem().string();
        if (name == "nematic.csv") {
          plot("fig10_nematic", plot_script(sets, file, 3, "t [s]", "S(t), nematic order at contact", logx));
        } else if (name == "clusters.csv") {
          plot("fig_largest_cluster", plot_script(sets, file, 5, "t [s]", "largest cluster [particles]", logx));
        } else if (name.rfind("speeds_", 0) == 0) {
          // The paper's fig. 7: P(c) on linear axes, its tails (c > 1.5) on a log scale in an inset.
          const std::string maxwell = ", " + files::gnuplot_string(sets.front() + "/" + file) +
                                      " using 1:5 with lines dashtype 2 title 'Maxwell (2D)'";
          std::ostringstream inset;
          inset << "unset key\nunset title\nunset xlabel\nunset ylabel\nset logscale y\nset format y '10^{%L}'\n"
                << "set xrange [1.5:4]\nset yrange [1e-4:*]\nplot ";
          for (std::size_t k = 0; k < sets.size(); ++k)
            inset << (k ? ", " : "") << files::gnuplot_string(sets[k] + "/" + file) << " using 1:3 with lines";
          inset << maxwell << "\n";
          plot("fig7_" + stem,
               "set multiplot\n" + plot_script(sets, file, 3, "c = v / <v>", "P(c) at " + stem.substr(7), "", maxwell) +
                   "set origin 0.36, 0.42\nset size 0.34, 0.45\n" + inset.str() + "unset multiplot\n");
        } else if (name.rfind("structure_", 0) == 0) {
          plot("fig8_G_" + stem.substr(10), plot_script(sets, file, 3, "r [m]", "G(r) at " + stem.substr(10), ""));
          plot("fig9_Q_" + stem.substr(10), plot_script(sets, file, 5, "r [m]", "Q(r) at " + stem.substr(10), ""));
        }
      }
      // The paper's claims, claim by claim.
      const std::vector<sweep::Claim> claims = sweep::evaluate_claims(results);
      folder->write("claims.csv", sweep::claims_csv(claims));
      folder->write("claims.md", sweep::claims_markdown(w.name, claims));
      std::map<std::string, int> verdicts;
      for (const auto& c : claims) ++verdicts[c.verdict];
      summary << "  the paper's claims (claims.md):";
      for (const auto& [v, k] : verdicts) summary << " " << k << " " << v << ";";
      summary << "\n";
      if (failed) {
        summary << "  " << failed << " member(s) did not finish (their results are not in the ensembles):\n";
        for (std::size_t k = 0; k < members.size(); ++k)
          if (status_of[k].rfind("stopped", 0) == 0 || status_of[k].rfind("failed", 0) == 0)
            summary << "    " << files::printable(fs::path(w.scenes[members[k].scene]).stem().string()) << " seed "
                    << members[k].seed << ": " << status_of[k] << "\n";
      }
      if (!empty_figures.empty()) {
        summary << "  not drawn, nothing to show on log axes:\n";
        for (const std::string& m : empty_figures) summary << "    " << m << "\n";
      }
      if (!missing.empty()) {
        summary << "  INCOMPLETE: " << missing.size() << " figure(s) could not be drawn:\n";
        for (const std::string& m : missing) summary << "    " << m << "\n";
      }
      folder->write("summary.txt", summary.str());
      folder->set_state(failed || !missing.empty() ? "incomplete" : "finished");
      incomplete = !missing.empty();
      std::fputs(summary.str().c_str(), stdout);
    }
  } catch (const InvalidArgument& e) {
    // Bad inputs (the sweep file, its scenes, the members' folders) are
    // read alike by every rank: rank 0 says so, once, and ends the job.
    if (!inputs_checked && rank != 0) return finish(2);
    return fatal(2, e.what());
  } catch (const std::exception& e) {
    return fatal(1, e.what());
  }
#ifdef POLYDEM_HAVE_MPI
  // Every rank ends with rank 0's verdict.
  int verdict[2] = {failed, incomplete ? 1 : 0};
  MPI_Bcast(verdict, 2, MPI_INT, 0, MPI_COMM_WORLD);
  failed = verdict[0];
  incomplete = verdict[1] != 0;
#endif
  return finish(failed ? 1 : incomplete ? 3 : 0);
}
