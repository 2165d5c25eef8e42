// The simulation box: bounds, periodic axes, minimum-image convention.
#pragma once
#include <array>
#include <cmath>

#include "emdem/core/vec3.hpp"

namespace emdem {

struct Domain {
  Vec3 lo{-1, -1, -1}, hi{1, 1, 1};
  std::array<bool, 3> periodic{false, false, false};

  Vec3 length() const { return hi - lo; }
  bool any_periodic() const { return periodic[0] || periodic[1] || periodic[2]; }
  Vec3 min_image(Vec3 d) const {
    for (int a = 0; a < 3; ++a)
      if (periodic[a]) {
        const double L = hi[a] - lo[a];
        d[a] -= L * std::nearbyint(d[a] / L);
      }
    return d;
  }
  void wrap(Vec3& x) const {
    for (int a = 0; a < 3; ++a)
      if (periodic[a]) {
        const double L = hi[a] - lo[a];
        x[a] -= L * std::floor((x[a] - lo[a]) / L);
        if (x[a] >= hi[a]) x[a] = lo[a];  // round-off at the upper face
      }
  }
  // True when x lies outside a non-periodic side of the box.
  bool lost(const Vec3& x) const {
    for (int a = 0; a < 3; ++a)
      if (!periodic[a] && (x[a] < lo[a] || x[a] > hi[a])) return true;
    return false;
  }
};

}  // namespace emdem
