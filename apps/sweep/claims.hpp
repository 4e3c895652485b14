// The paper's claims (Kanzaki et al. 2010, sections 3-4) checked against a
// sweep's ensembles: each claim beside polydem's measurement, its
// uncertainty, a verdict and the reason. polydem-sweep writes them as
// claims.md and claims.csv; the rules are in claims.cpp and in the
// Markdown itself.
//
// Verdicts: "reproduced" (within the stated tolerance), "not reproduced",
// "open" (the runs are too short or lack the observable to decide), and
// "depends on reading" (an unstated parameter of the paper decides).
#pragma once

#include "../run/output_files.hpp"
#include "polydem/scene/scene.hpp"

#include <filesystem>
#include <string>
#include <vector>

namespace polydem::sweep {

namespace fs = std::filesystem;

/// One scene of a sweep, as the claims need it.
struct SceneResult {
  std::string stem;                 ///< the scene's name in the sweep (its file name)
  Species species;                  ///< the first species (the paper's gases have one)
  double gamma_n = 0.0;             ///< [1/s]
  std::size_t n = 0;                ///< particles
  std::vector<run::Table> energy;   ///< each finished member's energy.csv
  run::Table ensemble_energy;       ///< their ensemble (ensemble_energy.csv's table); empty: no local slopes
  fs::path dir;                     ///< the scene's folder, holding the other ensemble_*.csv
};

struct Claim {
  std::string claim;     ///< what the paper says
  std::string scene;     ///< where polydem measured it
  std::string measured;  ///< polydem's number(s) with uncertainty
  std::string verdict;   ///< reproduced / not reproduced / open / depends on reading
  std::string why;       ///< the rule applied and anything that qualifies it
};

/// Every claim the scenes have data for (weak damping: gamma_N <= 10 1/s;
/// strong: >= 100 1/s).
std::vector<Claim> evaluate_claims(const std::vector<SceneResult>& scenes);

std::string claims_markdown(const std::string& title, const std::vector<Claim>& claims);
std::string claims_csv(const std::vector<Claim>& claims);

}  // namespace polydem::sweep
