// polydem-run: the main job. Runs the free cooling of a scene (paper
// section 3) and writes its observables, plots and pictures into one folder.
//
//   polydem-run [SCENE.toml] [--out DIR] [--force | --resume | --status] [--threads N]
//
// Without a scene file it runs the built-in default scene (a small version
// of the paper's gas; `--print-scene` shows it as TOML). Exit codes: 0 done,
// 1 the simulation stopped (its guard says why) or an output failed mid-run,
// 2 bad input (nothing written), 3 the run finished but some outputs could
// not be written (summary.txt names them). The output folder's rules are in
// ../common/output_folder.hpp and docs/OUTPUT_FOLDERS.md.
//
// Under mpirun (built with polydem::parallel) the ranks share one system
// (docs/PARALLEL.md): every rank reads and checks the scene, rank 0 alone
// places the gas (the others build parts with no particles and get their
// shares from it), touches the output folder and prints.
#include "cooling_run.hpp"
#include "polydem/core/build_info.hpp"
#include "polydem/core/error.hpp"
#include "polydem/scene/scene_file.hpp"
#include "polydem/scene/state_file.hpp"

#include <CLI/CLI.hpp>

#include <cstdio>
#include <cstdlib>
#include <optional>
#include <unistd.h>

#ifdef POLYDEM_HAVE_PARALLEL
#include <mpi.h>
#endif

using namespace polydem;
using namespace polydem::run;

namespace {

// The program with this process's rank among `ranks` (1: no mpirun).
int run_main(int argc, char** argv, int rank, int ranks);
int finish_run(CoolingRun& run, const fs::path& dir, bool quiet);
int resume_over_ranks(const fs::path& dir, int threads, bool quiet, int rank);

}  // namespace

namespace {
// Whether mpirun (Open MPI's, or a PMI launcher's) started this process.
bool under_mpirun() {
  for (const char* var : {"OMPI_COMM_WORLD_SIZE", "PMI_SIZE", "PMIX_RANK"})
    if (std::getenv(var)) return true;
  return false;
}
}  // namespace

int main(int argc, char** argv) {
  int rank = 0, ranks = 1;
  // MPI only under mpirun: its start-up alone (half a second here) would
  // slow every plain run.
  [[maybe_unused]] const bool mpi = under_mpirun() && ranks_available();
#ifdef POLYDEM_HAVE_PARALLEL
  if (mpi) {
    int provided = 0;
    MPI_Init_thread(&argc, &argv, MPI_THREAD_FUNNELED, &provided);
    MPI_Comm_rank(MPI_COMM_WORLD, &rank);
    MPI_Comm_size(MPI_COMM_WORLD, &ranks);
  }
#endif
  const int code = run_main(argc, argv, rank, ranks);
#ifdef POLYDEM_HAVE_PARALLEL
  if (mpi) MPI_Finalize();
#endif
  return code;
}

namespace {

int run_main(int argc, char** argv, int rank, int ranks) {
  CLI::App app{"polydem-run: free cooling of a granular gas of polygons (paper section 3); SI units"};
  app.set_version_flag("--version", polydem::build_line());
  std::string scene_path, out = "results";
  bool force = false, resume = false, quiet = false, print_scene = false, status = false;
  int threads = 0;
  std::string stepping;
  app.add_option("scene", scene_path, "scene file (TOML; see data/scenes/README.md); default: the built-in scene")
      ->check(CLI::ExistingFile);
  app.add_option("--out", out, "output folder")->capture_default_str();
  app.add_flag("--force", force,
               "replace the results of an earlier run in the output folder (only the files its manifest names; they are "
               "moved aside until the new run has finished)");
  app.add_flag("--resume", resume, "continue the stopped run whose checkpoint is in the output folder");
  app.add_option("--threads", threads, "threads (brute force, and activity-aware steps with many particles awake; overrides the scene; results do not depend on it)")
      ->check(CLI::Range(1, 1024));
  app.add_option("--stepping", stepping, "activity or brute_force (overrides the scene)")
      ->check(CLI::IsMember({"activity", "brute_force"}));
  app.add_flag("--quiet", quiet, "no progress line (it is shown only on a terminal anyway)");
  app.add_flag("--print-scene", print_scene, "print the scene as TOML and exit");
  app.add_flag("--status", status,
               "print how far the stopped or running run in the output folder has got (from its last checkpoint) and "
               "exit; writes nothing");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    // --help and --version exit 0; a bad command line is bad input: 2.
    if (rank != 0) return e.get_exit_code() == 0 ? 0 : 2;
    return app.exit(e) == 0 ? 0 : 2;
  }
  // Under mpirun only rank 0 speaks; the others stop with the same code.
  FILE* err = rank == 0 ? stderr : nullptr;
  auto say = [&](const char* fmt, const char* what) {
    if (err) std::fprintf(err, fmt, what);
  };
  std::unique_ptr<Gas> spread;  // rank 0 of a run over ranks
  try {
    if (!ranks_available())
      for (const char* var : {"OMPI_COMM_WORLD_SIZE", "PMI_SIZE"})
        if (const char* n = std::getenv(var); n && std::atoi(n) > 1)
          throw InvalidArgument(std::string("started by mpirun with ") + n +
                                " processes, but this polydem-run was built without polydem::parallel; run it "
                                "without mpirun, or rebuild with Open MPI and Zoltan installed (libopenmpi-dev, "
                                "libtrilinos-zoltan-dev)");
    if (ranks > 1 && (status || print_scene)) {
      if (rank != 0) return 0;  // one answer, from rank 0
      ranks = 1;
    }
    if (force && resume) throw InvalidArgument("--force and --resume exclude each other");
    if (status && (force || resume || print_scene || !scene_path.empty()))
      throw InvalidArgument("--status reads the checkpoint in --out; give no scene file, --force, --resume or --print-scene");
    if (status) {
      std::fputs(CoolingRun::status(fs::path(out)).c_str(), stdout);
      return 0;
    }
    if (resume && !scene_path.empty())
      throw InvalidArgument("--resume takes the scene stored in the checkpoint; give no scene file");
    if (resume && !stepping.empty())
      throw InvalidArgument("--stepping cannot change on --resume (the checkpoint holds the state of the run's "
                            "own stepping); --threads can");
    if (ranks > 1 && resume) return resume_over_ranks(fs::path(out), threads, quiet, rank);
    Scene scene = scene_path.empty() ? default_scene() : load_scene(scene_path);
    if (threads > 0) scene.threads = threads;
    if (!stepping.empty()) scene.stepping = stepping == "activity" ? Stepping::activity : Stepping::brute_force;
    if (print_scene) {
      std::fputs(to_toml(scene).c_str(), stdout);
      return 0;
    }
    const fs::path dir(out);
    // A new run's System is built before the folder is touched: a scene that
    // cannot run leaves nothing behind.
    std::optional<System> system;
    std::string start_text;  // the start file, read before --force may move it aside
    // Under mpirun, what rank 0 alone finds wrong (the gas cannot be
    // placed, the folder cannot be claimed), told to the others below.
    std::string refused;
    if (!resume) {
      // Before the gas is placed, a refusal takes no time; a start file's
      // count is known once it is read.
      if (scene.start.empty()) check_trajectory_room(scene, scene.n, dir);
      if (ranks > 1 && rank != 0) {
        system.emplace(build_system_part(scene));  // its share comes from rank 0
      } else if (ranks > 1) {
        try {
          system.emplace(build_system(scene));
        } catch (const InvalidArgument& e) {
          refused = e.what();
        }
      } else {
        system.emplace(build_system(scene));
      }
      if (!scene.start.empty() && system) check_trajectory_room(scene, system->total_particles(), dir);
      if (!scene.start.empty() && rank == 0) start_text = read_state_text(scene.start);
    }
    using Claim = files::OutputFolder::Claim;
    if (ranks > 1) {
      // Rank 0 claims the folder; the others learn whether it could.
      std::optional<files::OutputFolder> claimed;
      if (rank == 0 && refused.empty()) {
        try {
          claimed.emplace(files::OutputFolder::claim(dir, files::FolderKind::run, force ? Claim::replace : Claim::fresh,
                                                     "polydem-run"));
        } catch (const InvalidArgument& e) {
          refused = e.what();
        }
      }
      int ok = refused.empty() ? 1 : 0;
#ifdef POLYDEM_HAVE_PARALLEL
      MPI_Bcast(&ok, 1, MPI_INT, 0, MPI_COMM_WORLD);
#endif
      if (!ok) {
        if (rank == 0) throw InvalidArgument(refused);
        return 2;
      }
      if (rank != 0) return serve(scene, std::move(*system));
      spread = spread_gas(scene, std::move(*system));
      CoolingRun run(scene, std::move(*claimed), std::move(spread), start_text);
      const int code = finish_run(run, dir, quiet);
      end_ranks(run.gas(), code);
      return code;
    }
    files::OutputFolder folder = files::OutputFolder::claim(dir, files::FolderKind::run,
                                                            resume ? Claim::resume : force ? Claim::replace : Claim::fresh,
                                                            "polydem-run");
    std::optional<CoolingRun> run;
    if (resume) run.emplace(CoolingRun::resume(std::move(folder), threads));
    else run.emplace(scene, std::move(folder), std::move(*system), start_text);
    return finish_run(*run, dir, quiet);
  } catch (const InvalidArgument& e) {
    say("polydem-run: %s\n", e.what());
    return 2;
  } catch (const SimulationError& e) {
    say("polydem-run: the simulation stopped: %s\n", e.what());
    return 1;
  } catch (const std::exception& e) {
    say("polydem-run: %s\n", e.what());
    return 1;
  }
}

// A run over ranks resumed from its checkpoint (written on any number of
// ranks, or on one process): rank 0 claims the folder and reads it, the
// others receive the scene and the state from it.
int resume_over_ranks(const fs::path& dir, int threads, bool quiet, int rank) {
  if (rank != 0) return serve_resumed();
  bool sent = false;  // spread_resumed() has told the other ranks
  try {
    files::OutputFolder folder =
        files::OutputFolder::claim(dir, files::FolderKind::run, files::OutputFolder::Claim::resume, "polydem-run");
    CoolingRun run = CoolingRun::resume(std::move(folder), threads, [&](const Scene& scene, System system) {
      sent = true;
      return spread_resumed(scene, std::move(system));
    });
    const int code = finish_run(run, dir, quiet);
    end_ranks(run.gas(), code);
    return code;
  } catch (...) {
    if (!sent) cancel_resume();
    throw;
  }
}

// Runs to the end and reports; the exit code (see the top of the file).
int finish_run(CoolingRun& run, const fs::path& dir, bool quiet) {
  try {
    const bool tty = !quiet && isatty(fileno(stderr));
    std::function<void(const std::string&)> progress;
    if (tty) progress = [](const std::string& line) { std::fprintf(stderr, "\r%s   ", line.c_str()); };
    try {
      run.run(progress);
    } catch (const SimulationError& e) {
      if (tty) std::fputc('\n', stderr);
      run.mark_stopped(e.what());
      throw;
    }
    if (tty) std::fputc('\n', stderr);
    std::fputs(run.summary().c_str(), stdout);
    std::printf("  results in %s/\n", files::printable(dir.string()).c_str());
    if (!run.missing().empty()) {
      for (const std::string& m : run.missing()) std::fprintf(stderr, "polydem-run: not written: %s\n", m.c_str());
      return 3;
    }
  } catch (const InvalidArgument& e) {
    std::fprintf(stderr, "polydem-run: %s\n", e.what());
    return 2;
  } catch (const SimulationError& e) {
    std::fprintf(stderr, "polydem-run: the simulation stopped: %s\n", e.what());
    return 1;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "polydem-run: %s\n", e.what());
    return 1;
  }
  return 0;
}

}  // namespace
