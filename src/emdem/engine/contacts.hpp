// The contacts of the last force evaluation as a read-only view: what probes outside the
// engine (the electrical network, analyses, rigs) read, so that none of them depends on how
// the stepper computes forces.
#pragma once
#include <cstdint>
#include <vector>

#include "emdem/core/vec3.hpp"
#include "emdem/engine/neighbor_list.hpp"

namespace emdem {

// Particle-wall contact candidates, grouped by particle slot (CSR).
struct WallContacts {
  std::vector<std::uint32_t> row{0};
  std::vector<std::uint16_t> wall;
  std::vector<std::int32_t> tri;   // triangle for meshes, -1 otherwise
  std::vector<Vec3> spring;
  std::vector<double> hist;        // Stepper's history width per entry for models beyond "hm", else empty
  // results of the last force evaluation, per entry
  std::vector<Vec3> force;         // on the particle
  std::vector<Vec3> torque;        // on the particle, about its centre
  std::vector<Vec3> point;         // contact point (world)
  std::vector<double> fn;          // elastic normal force, 0 when not touching
  std::size_t size() const { return wall.size(); }
};

struct ContactView {
  const PairList& pairs;             // listed particle pairs (i, j), slots of World::p
  const std::vector<double>& pair_fn;  // elastic normal force of each listed pair, 0 when not touching
  const std::vector<Vec3>& pair_force;  // whole contact force on i from j, where pair_fn > 0
  const WallContacts& walls;         // particle-wall candidates with their results
};

}  // namespace emdem
