// Random sequential insertion of non-overlapping spheres into a region.
#pragma once
#include <string>
#include <vector>

#include "emdem/core/particles.hpp"
#include "emdem/core/rng.hpp"

namespace emdem {

struct Region {
  enum class Kind { Box, Cylinder } kind = Kind::Box;
  Vec3 lo, hi;          // box
  Vec3 base;            // cylinder: centre of the bottom face; axis is +z
  double radius = 0, height = 0;
  double inner_radius = 0;  // cylinder: a cylindrical shell when > 0 (the HPT bin)
  bool contains_sphere(const Vec3& c, double r) const;
  bool contains(const Vec3& c) const { return contains_sphere(c, 0.0); }
  Vec3 sample(Rng& rng) const;  // uniform point inside
  void bounds(Vec3& lo_out, Vec3& hi_out) const;
  double volume() const;
};

struct SizeDistribution {
  enum class Kind { Fixed, Uniform, Bins } kind = Kind::Fixed;
  double d0 = 0, d1 = 0;            // fixed: d0; uniform: [d0, d1]
  std::vector<double> diameters;    // bins: diameter of each bin
  std::vector<double> fractions;    // bins: number fraction of each bin (normalised)
  double sample(Rng& rng) const;    // a diameter
  double max_diameter() const;
};

// Places `count` spheres of sampled diameters (largest first) in the region without
// overlapping each other or the particles already in `p`. Returns the new positions and radii;
// throws Error(where, ...) when a sphere cannot be placed in max_attempts tries.
void insert_random(const Region& region, const SizeDistribution& sizes, std::size_t count, Rng& rng,
                   const Particles& existing, std::size_t max_attempts, const std::string& where,
                   std::vector<Vec3>& pos, std::vector<double>& radius);

}  // namespace emdem
