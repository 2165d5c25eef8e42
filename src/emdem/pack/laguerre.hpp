// Radical (Laguerre) tessellation of a periodic box with voro++: for every generator, the
// power cell {x : |x - p_i|^2 - r_i^2 <= |x - p_j|^2 - r_j^2 for all j} (images included).
// Voro-Pack step 3 (thesis ch. 3.6.2, Fig. 3.14b).
#pragma once
#include <vector>

#include "emdem/core/vec3.hpp"
#include "emdem/pack/chebyshev.hpp"

namespace emdem {

struct LaguerreCell {
  bool exists = false;  // false: swallowed by its neighbours (empty power cell)
  double volume = 0;
  Vec3 centroid;        // absolute; may lie outside the box (near a periodic face)
  std::vector<HalfSpace> faces;  // absolute planes, only when asked for
  std::vector<int> neighbours;   // generator across each face (with faces), images included
  // dV_i / dw_i for the weights w = r^2: sum over faces of area / (2 |p_j - p_i|), the
  // neighbour p_j taken as the nearest periodic image.
  double dv_dw = 0;
};

// Box [lo, hi] periodic on all three axes; positions are wrapped into it. Thread-parallel
// (one voro++ container per thread); the result does not depend on the thread count.
std::vector<LaguerreCell> laguerre_cells(const Vec3& lo, const Vec3& hi, const std::vector<Vec3>& x,
                                         const std::vector<double>& r, bool with_faces, int threads = 0);

}  // namespace emdem
