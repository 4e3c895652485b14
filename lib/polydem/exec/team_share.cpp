#include "polydem/exec/team_share.hpp"


#include <algorithm>
#include <cmath>

namespace polydem {

void TeamShare::reset(std::size_t team) {
  team = std::max<std::size_t>(team, 1);
  cut_.resize(team + 1);
  for (std::size_t t = 0; t <= team; ++t) cut_[t] = static_cast<double>(t) / static_cast<double>(team);
  cut_[team] = 1.0;
}

std::pair<std::size_t, std::size_t> TeamShare::range(std::size_t t, std::size_t team, std::size_t count) const {
  auto at = [&](std::size_t u) -> std::size_t {
    if (u >= team) return count;
    const double f = team == this->team() ? cut_[u] : static_cast<double>(u) / static_cast<double>(team);
    return std::min(count, static_cast<std::size_t>(f * static_cast<double>(count)));
  };
  return {at(t), at(t + 1)};
}

void TeamShare::rebalance(std::span<const double> busy) {
  const std::size_t team = this->team();
  if (busy.size() != team || team < 2) return;
  std::vector<double> speed(team);
  double total = 0.0;
  for (std::size_t t = 0; t < team; ++t) {
    if (!(busy[t] > 0.0) || !std::isfinite(busy[t])) return;
    speed[t] = (cut_[t + 1] - cut_[t]) / busy[t];
    total += speed[t];
  }
  if (!(total > 0.0) || !std::isfinite(total)) return;
  std::vector<double> share(team);
  for (std::size_t t = 0; t < team; ++t) share[t] = 0.5 * (cut_[t + 1] - cut_[t]) + 0.5 * speed[t] / total;
  // The floor (the floors take at most a quarter of the work, so the others
  // stay above theirs when scaled down to make room).
  const double floor = 0.25 / static_cast<double>(team);
  double floored = 0.0, rest = 0.0;  // the work of the shares raised to the floor, of the others
  for (const double x : share) {
    if (x < floor) floored += floor;
    else rest += x;
  }
  const double scale = (1.0 - floored) / rest;
  double sum = 0.0;
  for (double& x : share) {
    x = x < floor ? floor : x * scale;
    sum += x;
  }
  double acc = 0.0;
  for (std::size_t t = 0; t < team; ++t) {
    cut_[t] = acc / sum;
    acc += share[t];
  }
  cut_[0] = 0.0;
  cut_[team] = 1.0;
}

std::vector<double> TeamShare::shares() const {
  std::vector<double> s(team());
  for (std::size_t t = 0; t < s.size(); ++t) s[t] = cut_[t + 1] - cut_[t];
  return s;
}

}  // namespace polydem
