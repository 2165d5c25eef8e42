#include "emdem/engine/world.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <unordered_map>

namespace emdem {

double World::rayleigh_step() const {
  double best = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    const double t = rayleigh_time_step(materials[p.mat[i]], p.r[i]);
    if (best == 0 || t < best) best = t;
  }
  return best;
}

double World::bond_step_limit() const {
  double limit = std::numeric_limits<double>::infinity();
  if (bonds.size() == 0) return limit;
  std::unordered_map<std::int64_t, double> mass;
  for (std::size_t i = 0; i < p.size(); ++i) mass[p.id[i]] = p.m[i];
  for (std::size_t k = 0; k < bonds.size(); ++k) {
    const BondParams& bp = bonds.params[bonds.param[k]];
    const double A = std::numbers::pi * bonds.rb[k] * bonds.rb[k];
    const double m = std::min(mass[bonds.a[k]], mass[bonds.b[k]]);
    limit = std::min(limit, std::sqrt(m / (std::max(bp.kn, bp.kt) * A)));
  }
  return limit;
}

}  // namespace emdem
