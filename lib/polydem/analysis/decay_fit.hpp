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
  std::vector<double> t;  ///< sample times [s]
  std::vector<double> y;  ///< values at those times
};

/// A fitted decay E(t) = E0 / (1 + t / tau)^beta with standard errors.
struct DecayFit {
  double e0 = NAN;        ///< E0, in the unit of the series' values
  double tau = NAN;       ///< tau [s]
  double beta = NAN;      ///< the decay exponent
  double tau_err = NAN;   ///< standard error of tau [s]
  double beta_err = NAN;  ///< standard error of beta
  bool ok = false;  ///< the fit converged and its errors are finite
  /// The fitted curve at time t [s].
  double at(double t) const { return e0 / std::pow(1.0 + t / tau, beta); }
};

/// Fits E0 / (1 + t/tau)^beta to the points with t >= t_from (needs at least
/// 6 points; ok is false otherwise, and when the search does not converge,
/// with NaN errors). tau_guess [s] and beta_guess start the search; points
/// with y <= 0 are left out. Throws InvalidArgument for data that is not
/// finite, t and y of different lengths, or guesses out of range.
DecayFit fit_decay(const Series& s, double tau_guess, double beta_guess, double t_from = 0.0);

/// A local power law y ~ t^exponent (fit_power_law).
struct PowerLaw {
  double exponent = NAN;   ///< the slope of log y against log t
  double error = NAN;      ///< its standard error
  std::size_t points = 0;  ///< points in the fit
};
/// Least-squares slope of log y against log t over t in [t_from, t_to]
/// (t > 0, y > 0), and its standard error: the local power law. NaN with
/// fewer than 3 points. Throws InvalidArgument for data that is not finite
/// or t and y of different lengths.
PowerLaw fit_power_law(const Series& s, double t_from, double t_to);

}  // namespace polydem
