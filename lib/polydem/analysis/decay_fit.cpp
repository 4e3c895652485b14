#include "polydem/analysis/decay_fit.hpp"

#include "polydem/core/error.hpp"

#include <gsl/gsl_blas.h>
#include <gsl/gsl_multifit_nlinear.h>
#include <gsl/gsl_vector.h>

#include <algorithm>
#include <string>

namespace polydem {

namespace {
// Data a fit cannot use is the caller's fault: refused, never fitted.
void check_series(const Series& s, const char* where) {
  if (s.t.size() != s.y.size())
    throw InvalidArgument(std::string(where) + ": t has " + std::to_string(s.t.size()) + " values and y " +
                          std::to_string(s.y.size()) + "; they must pair up");
  for (std::size_t k = 0; k < s.t.size(); ++k)
    if (!std::isfinite(s.t[k]) || !std::isfinite(s.y[k]))
      throw InvalidArgument(std::string(where) + ": point " + std::to_string(k) + " (t = " + format_number(s.t[k]) +
                            " s, y = " + format_number(s.y[k]) + ") is not finite; allowed: finite t and y");
}

struct FitData {
  const Series* s;
  double t_from;
};
int decay_residual(const gsl_vector* x, void* p, gsl_vector* f) {
  const auto* d = static_cast<const FitData*>(p);
  const double le0 = gsl_vector_get(x, 0), tau = std::exp(gsl_vector_get(x, 1)), beta = gsl_vector_get(x, 2);
  std::size_t m = 0;
  for (std::size_t k = 0; k < d->s->t.size(); ++k)
    if (d->s->t[k] >= d->t_from && d->s->y[k] > 0.0) gsl_vector_set(f, m++, std::log(d->s->y[k]) - (le0 - beta * std::log1p(d->s->t[k] / tau)));
  return GSL_SUCCESS;
}
}  // namespace

DecayFit fit_decay(const Series& s, double tau_guess, double beta_guess, double t_from) {
  check_series(s, "fit_decay");
  require(std::isfinite(tau_guess) && tau_guess > 0.0, "fit_decay", "tau_guess = " + format_number(tau_guess) + " s must be finite and > 0");
  require(std::isfinite(beta_guess), "fit_decay", "beta_guess = " + format_number(beta_guess) + " must be finite");
  require(!std::isnan(t_from), "fit_decay", "t_from must be a number [s]");
  FitData data{&s, t_from};
  std::size_t n = 0;
  double y0 = 0.0;
  for (std::size_t k = 0; k < s.t.size(); ++k)
    if (s.t[k] >= t_from && s.y[k] > 0.0) {
      if (n == 0) y0 = s.y[k] * std::pow(1.0 + s.t[k] / tau_guess, beta_guess);
      ++n;
    }
  DecayFit r;
  const std::size_t p = 3;
  if (n <= p + 2) return r;
  gsl_multifit_nlinear_fdf fdf;
  fdf.f = decay_residual;
  fdf.df = nullptr;
  fdf.fvv = nullptr;
  fdf.n = n;
  fdf.p = p;
  fdf.params = &data;
  gsl_multifit_nlinear_parameters params = gsl_multifit_nlinear_default_parameters();
  gsl_multifit_nlinear_workspace* w = gsl_multifit_nlinear_alloc(gsl_multifit_nlinear_trust, &params, n, p);
  double x0[3] = {std::log(y0), std::log(tau_guess), beta_guess};
  gsl_vector_view xv = gsl_vector_view_array(x0, p);
  gsl_multifit_nlinear_init(&xv.vector, &fdf, w);
  int info = 0;
  const int status = gsl_multifit_nlinear_driver(500, 1e-12, 1e-12, 1e-12, nullptr, nullptr, &info, w);
  gsl_matrix* J = gsl_multifit_nlinear_jac(w);
  gsl_matrix* cov = gsl_matrix_alloc(p, p);
  gsl_multifit_nlinear_covar(J, 0.0, cov);
  const gsl_vector* f = gsl_multifit_nlinear_residual(w);
  double chisq = 0.0;
  gsl_blas_ddot(f, f, &chisq);
  const double s2 = chisq / static_cast<double>(n - p);
  const gsl_vector* x = gsl_multifit_nlinear_position(w);
  r.e0 = std::exp(gsl_vector_get(x, 0));
  r.tau = std::exp(gsl_vector_get(x, 1));
  r.beta = gsl_vector_get(x, 2);
  r.tau_err = r.tau * std::sqrt(s2 * gsl_matrix_get(cov, 1, 1));
  r.beta_err = std::sqrt(s2 * gsl_matrix_get(cov, 2, 2));
  r.ok = status == GSL_SUCCESS && std::isfinite(r.beta) && std::isfinite(r.beta_err);
  if (!r.ok) r.tau_err = r.beta_err = NAN;  // no error bars that could pass for an exact fit
  gsl_matrix_free(cov);
  gsl_multifit_nlinear_free(w);
  return r;
}

PowerLaw fit_power_law(const Series& s, double t_from, double t_to) {
  check_series(s, "fit_power_law");
  require(!std::isnan(t_from) && !std::isnan(t_to), "fit_power_law", "t_from and t_to must be numbers [s]");
  double sx = 0, sy = 0, sxx = 0, sxy = 0, syy = 0;
  std::size_t n = 0;
  for (std::size_t k = 0; k < s.t.size(); ++k)
    if (s.t[k] >= t_from && s.t[k] <= t_to && s.t[k] > 0.0 && s.y[k] > 0.0) {
      const double x = std::log(s.t[k]), y = std::log(s.y[k]);
      sx += x; sy += y; sxx += x * x; sxy += x * y; syy += y * y;
      ++n;
    }
  PowerLaw r;
  r.points = n;
  if (n < 3) return r;
  const double k = static_cast<double>(n), den = k * sxx - sx * sx;
  if (!(den > 0.0)) return r;
  const double b = (k * sxy - sx * sy) / den, a = (sy - b * sx) / k;
  const double sse = std::max(0.0, syy - a * sy - b * sxy);
  r.exponent = b;
  r.error = std::sqrt(sse / (k - 2.0) * k / den);
  return r;
}

}  // namespace polydem
