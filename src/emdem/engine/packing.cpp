#include "emdem/engine/packing.hpp"

#include <cmath>
#include <numbers>

namespace emdem {

PackingState packing_state(const World& w, const ContactView& c) {
  PackingState s;
  const Particles& p = w.p;
  const Vec3 L = w.domain.length();
  s.volume = L.x * L.y * L.z;
  for (std::size_t i = 0; i < p.size(); ++i) s.solids += 4.0 / 3.0 * std::numbers::pi * p.r[i] * p.r[i] * p.r[i];
  double area = 0;
  for (std::size_t k = 0; k < c.pairs.size(); ++k) {
    const double fn = c.pair_fn[k];
    if (fn <= 0) continue;
    const std::uint32_t i = c.pairs.i[k], j = c.pairs.j[k];
    const Vec3 l = w.domain.min_image(p.x[i] - p.x[j]);  // branch from j to i
    const Vec3 n = l / norm(l);
    const Vec3& f = c.pair_force[k];                      // on i from j: along +l when compressive
    for (int a = 0; a < 3; ++a)
      for (int b = 0; b < 3; ++b) {
        s.stress[a][b] += f[a] * l[b];
        s.fabric[a][b] += n[a] * n[b];
      }
    const double r_star = p.r[i] * p.r[j] / (p.r[i] + p.r[j]);
    const double rc = std::cbrt(3.0 * fn * r_star / (4.0 * w.materials.pair(p.mat[i], p.mat[j]).e_star));
    area += std::numbers::pi * rc * rc;
    ++s.contacts;
  }
  for (auto& row : s.stress)
    for (double& v : row) v /= s.volume;
  if (s.contacts) {
    for (auto& row : s.fabric)
      for (double& v : row) v /= static_cast<double>(s.contacts);
    s.mean_contact_area = area / static_cast<double>(s.contacts);
  }
  return s;
}

}  // namespace emdem
