// Fits of cooling curves with GSL's nonlinear least squares
// (gsl_multifit_nlinear, trust region, finite-difference Jacobian):
// E(t) = E0 / (1 + t / tau)^beta on log E, parameters log E0, log tau and
// beta, with standard errors from the covariance scaled by the residual
// variance. Part of polydem::analysis (links GSL; the core library does not).
#pragma once

#include <cmath>
#include <vector>

namespace polydem {

/// A sampled decay: times [s] and values (any unit, > 0).
struct Series {
  std::vector<double> t, y;
};

struct DecayFit {
  double e0 = NAN, tau = NAN, beta = NAN, tau_err = NAN, beta_err = NAN;
  bool ok = false;  ///< the fit converged and its errors are finite
  double at(double t) const { return e0 / std::pow(1.0 + t / tau, beta); }
};

/// Fits E0 / (1 + t/tau)^beta to the points with t >= t_from (needs at least
/// 6 points; ok is false otherwise). tau_guess [s] and beta_guess start the
/// search; points with y <= 0 are left out.
DecayFit fit_decay(const Series& s, double tau_guess, double beta_guess, double t_from = 0.0);

/// Least-squares slope of log y against log t over t in [t_from, t_to]
/// (t > 0, y > 0), and its standard error: the local power law. NaN with
/// fewer than 3 points.
struct PowerLaw {
  double exponent = NAN, error = NAN;
  std::size_t points = 0;
};
PowerLaw fit_power_law(const Series& s, double t_from, double t_to);

}  // namespace polydem
