#include "emdem/core/materials.hpp"

#include <cmath>
#include <numbers>

#include "emdem/core/error.hpp"

namespace emdem {

int MaterialTable::add(const Material& m) {
  if (index(m.name) >= 0) throw Error("material '" + m.name + "'", "defined twice", "give each material a unique name");
  const int n = size();
  std::vector<PairParams> np((n + 1) * (n + 1));
  for (int a = 0; a < n; ++a)
    for (int b = 0; b < n; ++b) np[a * (n + 1) + b] = pairs_[a * n + b];
  pairs_ = std::move(np);
  mats_.push_back(m);
  return n;
}

int MaterialTable::index(const std::string& name) const {
  for (int i = 0; i < size(); ++i)
    if (mats_[i].name == name) return i;
  return -1;
}

void MaterialTable::set_resistivity(const std::string& name, double rho, const std::string& where) {
  const int m = index(name);
  if (m < 0) {
    std::string names;
    for (const Material& x : mats_) names += (names.empty() ? "" : ", ") + x.name;
    throw Error(where, "no material named '" + name + "'", "the case's materials are " + names);
  }
  if (!(rho > 0) || !std::isfinite(rho)) throw Error(where, "resistivity must be positive and finite", "give e.g. \"1e-6 ohm m\"");
  mats_[m].resistivity = rho;
}

void MaterialTable::set_pair(int a, int b, const PairParams& p) {
  PairParams q = p;
  q.defined = true;
  pairs_[a * size() + b] = q;
  pairs_[b * size() + a] = q;
}

double tsuji_beta(double e) {
  if (e >= 1.0) return 0.0;
  if (e <= 0.0) return -1.0;
  const double l = std::log(e);
  return l / std::sqrt(l * l + std::numbers::pi * std::numbers::pi);
}

void MaterialTable::finalize() {
  const int n = size();
  any_rolling_ = false;
  for (int a = 0; a < n; ++a)
    for (int b = 0; b < n; ++b) {
      PairParams& p = pairs_[a * n + b];
      if (!p.defined) continue;
      const Material& A = mats_[a];
      const Material& B = mats_[b];
      p.e_star = 1.0 / ((1 - A.poisson_ratio * A.poisson_ratio) / A.youngs_modulus +
                        (1 - B.poisson_ratio * B.poisson_ratio) / B.youngs_modulus);
      // G = E / (2 (1 + nu)); G* = 1 / ((2 - nu_a)/G_a + (2 - nu_b)/G_b)
      const double ga = A.youngs_modulus / (2 * (1 + A.poisson_ratio));
      const double gb = B.youngs_modulus / (2 * (1 + B.poisson_ratio));
      p.g_star = 1.0 / ((2 - A.poisson_ratio) / ga + (2 - B.poisson_ratio) / gb);
      p.beta = tsuji_beta(p.restitution);
      p.damp = 1.8257418583505538 * p.beta;  // 2 sqrt(5/6) beta
      p.st_over_sn_sqrt = std::sqrt(4 * p.g_star / p.e_star);
      any_rolling_ = any_rolling_ || p.rolling != RollingModel::None;
    }
}

double rayleigh_time_step(const Material& m, double r) {
  const double g = m.youngs_modulus / (2 * (1 + m.poisson_ratio));
  return std::numbers::pi * r / (0.1631 * m.poisson_ratio + 0.8766) * std::sqrt(m.density / g);
}

}  // namespace emdem
