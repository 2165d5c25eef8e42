// Particle sources on disk: CSV (x, y, z, radius[, material]) and LAMMPS data files
// (atom_style sphere: id type diameter density x y z).
#pragma once
#include <string>
#include <vector>

#include "emdem/core/vec3.hpp"

namespace emdem {

struct ParticleRecord {
  Vec3 x;
  double radius;
  std::string material;  // CSV: name or empty; LAMMPS: the atom type as text
  double density = 0;    // LAMMPS only
};

// `length_scale` converts the file's length unit to m.
std::vector<ParticleRecord> read_particle_csv(const std::string& path, double length_scale);
std::vector<ParticleRecord> read_lammps_data(const std::string& path);

}  // namespace emdem
