#include "polydem/contact/law_parameter.hpp"

#include "polydem/core/error.hpp"

namespace polydem {

namespace {
// A bound as a person writes it: 1e9, not 1e+09.
std::string bound(double x) {
  std::string t = format_number(x);
  const std::size_t e = t.find('e');
  if (e == std::string::npos) return t;
  std::string exponent = t.substr(e + 1);
  const bool negative = exponent[0] == '-';
  if (exponent[0] == '+' || negative) exponent.erase(0, 1);
  while (exponent.size() > 1 && exponent[0] == '0') exponent.erase(0, 1);
  return t.substr(0, e + 1) + (negative ? "-" : "") + exponent;
}
}  // namespace

std::string LawParameter::range() const {
  const std::string u = *unit ? std::string(" ") + unit : std::string();
  if (std::isinf(high)) return std::string("finite and ") + (low_open ? "> " : ">= ") + bound(low) + u;
  if (low_open) return "> " + bound(low) + " and <= " + bound(high) + u;
  return bound(low) + " to " + bound(high) + u;
}

void check_parameters(std::span<const LawParameter> parameters, const std::string& where) {
  for (const LawParameter& p : parameters)
    if (!p.allowed())
      throw InvalidArgument(where + p.name + " = " + format_number(p.value) + " is out of range; allowed: " + p.range());
}

}  // namespace polydem
