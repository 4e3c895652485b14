#include "polydem/contact/contact_model.hpp"

#include "polydem/core/error.hpp"

namespace polydem {

namespace {
template <class P>
void check_law(const P& p, const std::string& where) {
  if constexpr (requires { p.law; })
    if (!p.law) throw InvalidArgument(where + std::string(p.law_name()) + ": no law given (a null pointer)");
  const auto params = p.parameters();
  check_parameters(params, where.empty() ? std::string(p.law_name()) + ": " : where);
}
}  // namespace

void ContactModel::validate(const std::string& where) const {
  std::visit([&](const auto& p) { check_law(p, where); }, normal);
  std::visit([&](const auto& p) { check_law(p, where); }, tangential);
}

StepAdvice ContactModel::advice(const LawContext& c) const {
  return visit_laws(*this, [&](auto n, const auto& np, auto t, const auto& tp) {
    StepAdvice a = decltype(n)::advice(np, c);
    const StepAdvice b = decltype(t)::advice(tp, c);
    return b.rate > a.rate ? b : a;
  });
}

double ContactModel::damping_rate() const {
  return std::visit([](const auto& p) { return std::decay_t<decltype(p)>::Law::damping_rate(p); }, normal);
}

bool ContactModel::has_potential() const {
  return std::visit([](const auto& p) { return std::decay_t<decltype(p)>::Law::has_potential; }, normal);
}

}  // namespace polydem
