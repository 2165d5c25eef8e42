#include "emdem/engine/packing.hpp"

#include <cmath>
#include <numbers>

#include "emdem/model/hertz_mindlin.hpp"

namespace emdem {

namespace {
double box_volume(const World& w) {
  const Vec3 L = w.domain.length();
  return L.x * L.y * L.z;
}

// The Love-Weber stress (1/V) sum f_i l_j over the touching pairs k for which keep(k, l) holds
// (l the branch from j to i).
template <class Keep>
Tensor love_weber(const World& w, const ContactView& c, double volume, Keep keep) {
  Tensor s{};
  const Particles& p = w.p;
  for (std::size_t k = 0; k < c.pairs.size(); ++k) {
    if (c.pair_fn[k] <= 0) continue;
    const Vec3 l = w.domain.min_image(p.x[c.pairs.i[k]] - p.x[c.pairs.j[k]]);
    if (!keep(k, l)) continue;
    const Vec3& f = c.pair_force[k];  // on i from j: along +l when compressive
    for (int a = 0; a < 3; ++a)
      for (int b = 0; b < 3; ++b) s[a][b] += f[a] * l[b];
  }
  for (auto& row : s)
    for (double& x : row) x /= volume;
  return s;
}
}  // namespace

Tensor contact_stress(const World& w, const ContactView& c) {
  return love_weber(w, c, box_volume(w), [](std::size_t, const Vec3&) { return true; });
}

RegionState region_state(const World& w, const ContactView& c, const Region& region) {
  RegionState s;
  const Particles& p = w.p;
  double solids = 0;
  std::size_t ends = 0;
  for (std::size_t i = 0; i < p.size(); ++i)
    if (region.contains(p.x[i])) {
      ++s.particles;
      solids += 4.0 / 3.0 * std::numbers::pi * p.r[i] * p.r[i] * p.r[i];
    }
  for (std::size_t k = 0; k < c.pairs.size(); ++k)
    if (c.pair_fn[k] > 0) ends += region.contains(p.x[c.pairs.i[k]]) + region.contains(p.x[c.pairs.j[k]]);
  const double v = region.volume();
  s.stress = love_weber(w, c, v, [&](std::size_t k, const Vec3& l) {
    const std::uint32_t i = c.pairs.i[k], j = c.pairs.j[k];
    const double d = norm(l), delta = p.r[i] + p.r[j] - d;
    return region.contains(p.x[j] + l * ((p.r[j] - 0.5 * delta) / d));  // the contact point, as the contact law places it
  });
  s.solid_fraction = solids / v;
  s.coordination_number = s.particles ? static_cast<double>(ends) / static_cast<double>(s.particles) : 0;
  return s;
}

PackingState packing_state(const World& w, const ContactView& c) {
  PackingState s;
  const Particles& p = w.p;
  s.volume = box_volume(w);
  s.stress = contact_stress(w, c);
  for (std::size_t i = 0; i < p.size(); ++i) s.solids += 4.0 / 3.0 * std::numbers::pi * p.r[i] * p.r[i] * p.r[i];
  double area = 0;
  for (std::size_t k = 0; k < c.pairs.size(); ++k) {
    const double fn = c.pair_fn[k];
    if (fn <= 0) continue;
    const std::uint32_t i = c.pairs.i[k], j = c.pairs.j[k];
    const Vec3 l = w.domain.min_image(p.x[i] - p.x[j]);
    const Vec3 n = l / norm(l);
    for (int a = 0; a < 3; ++a)
      for (int b = 0; b < 3; ++b) s.fabric[a][b] += n[a] * n[b];
    const double rc = hertz_contact_radius(fn, p.r[i] * p.r[j] / (p.r[i] + p.r[j]), w.materials.pair(p.mat[i], p.mat[j]).e_star);
    area += std::numbers::pi * rc * rc;
    ++s.contacts;
  }
  if (s.contacts) {
    for (auto& row : s.fabric)
      for (double& v : row) v /= static_cast<double>(s.contacts);
    s.mean_contact_area = area / static_cast<double>(s.contacts);
  }
  return s;
}

}  // namespace emdem
