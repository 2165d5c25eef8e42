#include "emdem/geometry/insertion.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <unordered_map>

#include <fmt/format.h>
#include "emdem/core/error.hpp"

namespace emdem {

bool Region::contains_sphere(const Vec3& c, double r) const {
  if (kind == Kind::Box) {
    for (int a = 0; a < 3; ++a)
      if (c[a] - r < lo[a] || c[a] + r > hi[a]) return false;
    return true;
  }
  const double dx = c.x - base.x, dy = c.y - base.y, rho = std::sqrt(dx * dx + dy * dy);
  return rho + r <= radius && rho - r >= inner_radius && c.z - r >= base.z && c.z + r <= base.z + height;
}

Vec3 Region::sample(Rng& rng) const {
  if (kind == Kind::Box) return {rng.uniform(lo.x, hi.x), rng.uniform(lo.y, hi.y), rng.uniform(lo.z, hi.z)};
  const double rr = std::sqrt(inner_radius * inner_radius + (radius * radius - inner_radius * inner_radius) * rng.uniform());
  const double th = 2 * std::numbers::pi * rng.uniform();
  return {base.x + rr * std::cos(th), base.y + rr * std::sin(th), base.z + height * rng.uniform()};
}

void Region::bounds(Vec3& l, Vec3& h) const {
  if (kind == Kind::Box) { l = lo; h = hi; return; }
  l = {base.x - radius, base.y - radius, base.z};
  h = {base.x + radius, base.y + radius, base.z + height};
}

double Region::volume() const {
  if (kind == Kind::Box) return (hi.x - lo.x) * (hi.y - lo.y) * (hi.z - lo.z);
  return std::numbers::pi * (radius * radius - inner_radius * inner_radius) * height;
}

double SizeDistribution::sample(Rng& rng) const {
  switch (kind) {
    case Kind::Fixed: return d0;
    case Kind::Uniform: return rng.uniform(d0, d1);
    case Kind::Bins: {
      const double u = rng.uniform();
      double acc = 0;
      for (std::size_t k = 0; k < fractions.size(); ++k) {
        acc += fractions[k];
        if (u < acc) return diameters[k];
      }
      return diameters.back();
    }
  }
  return d0;
}

double SizeDistribution::max_diameter() const {
  if (kind == Kind::Bins) return *std::max_element(diameters.begin(), diameters.end());
  return kind == Kind::Uniform ? std::max(d0, d1) : d0;
}

void insert_random(const Region& region, const SizeDistribution& sizes, std::size_t count, Rng& rng,
                   const Particles& existing, std::size_t max_attempts, const std::string& where,
                   std::vector<Vec3>& pos, std::vector<double>& radius) {
  std::vector<double> d(count);
  for (auto& x : d) x = sizes.sample(rng);
  std::stable_sort(d.begin(), d.end(), std::greater<>());
  // spheres that would fill more of the region than random close packing (64 %) cannot be
  // placed one by one without overlap: refused now, not after max_attempts tries of each
  double solid = 0;
  for (double x : d) solid += std::numbers::pi / 6 * x * x * x;
  if (solid > 0.64 * region.volume())
    throw Error(where, fmt::format("the {} spheres would fill {:.0f} % of the region's volume, more than random placement "
                                   "can reach (random close packing is 64 %)", count, 100 * solid / region.volume()),
                "enlarge the region or lower count");
  Vec3 lo, hi;
  region.bounds(lo, hi);
  double dmax = sizes.max_diameter();
  for (std::size_t i = 0; i < existing.size(); ++i) dmax = std::max(dmax, 2 * existing.r[i]);
  const double cell = dmax;
  auto key = [&](const Vec3& x) {
    const long long ix = static_cast<long long>(std::floor((x.x - lo.x) / cell)) + (1 << 20);
    const long long iy = static_cast<long long>(std::floor((x.y - lo.y) / cell)) + (1 << 20);
    const long long iz = static_cast<long long>(std::floor((x.z - lo.z) / cell)) + (1 << 20);
    return (ix << 42) | (iy << 21) | iz;
  };
  std::unordered_map<long long, std::vector<std::pair<Vec3, double>>> grid;
  for (std::size_t i = 0; i < existing.size(); ++i) {
    const Vec3& x = existing.x[i];
    bool near = true;
    for (int a = 0; a < 3; ++a) near = near && x[a] > lo[a] - dmax && x[a] < hi[a] + dmax;
    if (near) grid[key(x)].push_back({x, existing.r[i]});
  }
  pos.clear();
  radius.clear();
  for (std::size_t k = 0; k < count; ++k) {
    const double r = 0.5 * d[k];
    bool placed = false;
    for (std::size_t attempt = 0; attempt < max_attempts && !placed; ++attempt) {
      const Vec3 c = region.sample(rng);
      if (!region.contains_sphere(c, r)) continue;
      bool ok = true;
      for (int dz = -1; dz <= 1 && ok; ++dz)
        for (int dy = -1; dy <= 1 && ok; ++dy)
          for (int dx = -1; dx <= 1 && ok; ++dx) {
            auto it = grid.find(key(c + Vec3{dx * cell, dy * cell, dz * cell}));
            if (it == grid.end()) continue;
            for (const auto& [x, rx] : it->second)
              if (norm2(x - c) < (r + rx) * (r + rx)) { ok = false; break; }
          }
      if (!ok) continue;
      grid[key(c)].push_back({c, r});
      pos.push_back(c);
      radius.push_back(r);
      placed = true;
    }
    if (!placed)
      throw Error(where, "could place only " + std::to_string(k) + " of " + std::to_string(count) +
                             " particles without overlap",
                  "enlarge the region, lower count, or raise max_attempts");
  }
}

}  // namespace emdem
