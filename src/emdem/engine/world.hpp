// Everything that defines the mechanical state of a simulation.
#pragma once
#include <cstdint>
#include <vector>

#include "emdem/engine/bonds.hpp"
#include "emdem/core/materials.hpp"
#include "emdem/core/particles.hpp"
#include "emdem/engine/domain.hpp"
#include "emdem/geometry/wall.hpp"

namespace emdem {

struct World {
  MaterialTable materials;
  Particles p;
  std::vector<Wall> walls;
  Bonds bonds;               // bonded particle model (empty when no clusters)
  Domain domain;
  Vec3 gravity;
  double dt = 0;             // s
  double time = 0;           // s
  std::int64_t step = 0;
  double skin = 0;           // m, Verlet skin
  double local_damping = 0;  // Cundall non-viscous damping coefficient (0 = off)
  double max_overlap = 0.75; // the watchdog stops a run with an overlap above this fraction of the smaller radius
  bool remove_lost = false;  // a particle leaving the domain is removed (else the run stops, naming it)
  bool remove_engulfed = false;  // a particle wholly inside another is removed at the next rebuild (else the watchdog stops the run)
  std::size_t initial_particles = 0;  // the case's particles at the start (set by the case reader)

  // Smallest Rayleigh step over the particles present (eq. 2.3), 0 when there are none.
  double rayleigh_step() const;
  // The stability limit sqrt(m / (k A)) of the stiffest bond on its lighter fragment, infinity
  // without bonds.
  double bond_step_limit() const;
};

}  // namespace emdem
