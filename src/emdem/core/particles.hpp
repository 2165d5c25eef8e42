// Particle store: structure of arrays, one vector per quantity, indexed by slot.
// Slots are reordered (spatial sort) at neighbour rebuilds; `id` is the stable identity.
#pragma once
#include <cstdint>
#include <vector>

#include "emdem/core/vec3.hpp"

namespace emdem {

struct Particles {
  std::vector<Vec3> x, v, w, f, t;  // position, velocity, angular velocity, force, torque
  std::vector<double> r, m, inv_m, inv_i;
  std::vector<int> mat;
  std::vector<std::int64_t> id;
  std::vector<std::int32_t> cluster;  // bonded cluster (grain) a fragment belongs to, -1 if none

  std::size_t size() const { return x.size(); }
  void add(std::int64_t pid, const Vec3& pos, double radius, double density, int material,
           const Vec3& vel = {}, const Vec3& omega = {}, std::int32_t cluster_id = -1);
  // Reorders every array so that new slot k holds old slot perm[k]; a shorter perm drops slots.
  void permute(const std::vector<std::uint32_t>& perm);
  // Recomputes mass and inertia from radius and the density given per material.
  void set_density(int material, double density);
};

}  // namespace emdem
