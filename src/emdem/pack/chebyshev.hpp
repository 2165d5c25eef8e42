// Largest inscribed sphere (Chebyshev centre) of a convex polyhedron {x : n_i . x <= b_i}:
// maximise r subject to n_i . x + r |n_i| <= b_i, a linear programme in (x, y, z, r), solved
// exactly by the simplex method (Bland's rule, so it terminates on degenerate cells) started
// from a point known to lie inside. Voro-Pack step 4 (thesis ch. 3.6.2).
#pragma once
#include <vector>

#include "emdem/core/vec3.hpp"

namespace emdem {

struct HalfSpace {
  Vec3 n;     // outward normal (any length)
  double b;   // n . x <= b inside
};

struct Sphere {
  Vec3 c;
  double r = -1;  // < 0 when `inside` is not inside or the set is unbounded
};

// `inside` must satisfy every constraint (strictly, for a sphere of positive radius).
Sphere chebyshev_centre(const std::vector<HalfSpace>& faces, const Vec3& inside);

}  // namespace emdem
