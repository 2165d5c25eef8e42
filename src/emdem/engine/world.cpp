#include "emdem/engine/world.hpp"

#include <algorithm>

namespace emdem {

double World::rayleigh_step() const {
  double best = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    const double t = rayleigh_time_step(materials[p.mat[i]], p.r[i]);
    if (best == 0 || t < best) best = t;
  }
  return best;
}

}  // namespace emdem
