#include "emdem/pack/chebyshev.hpp"

#include <array>
#include <cmath>

namespace emdem {

namespace {
// Solves the 4x4 system M y = rhs by Gaussian elimination with partial pivoting.
bool solve4(std::array<std::array<double, 5>, 4> m, std::array<double, 4>& y) {
  for (int c = 0; c < 4; ++c) {
    int p = c;
    for (int r = c + 1; r < 4; ++r)
      if (std::fabs(m[r][c]) > std::fabs(m[p][c])) p = r;
    if (std::fabs(m[p][c]) < 1e-12) return false;
    std::swap(m[p], m[c]);
    for (int r = 0; r < 4; ++r) {
      if (r == c) continue;
      const double f = m[r][c] / m[c][c];
      for (int k = c; k < 5; ++k) m[r][k] -= f * m[c][k];
    }
  }
  for (int r = 0; r < 4; ++r) y[r] = m[r][4] / m[r][r];
  return true;
}
}  // namespace

Sphere chebyshev_centre(const std::vector<HalfSpace>& faces) {
  const std::size_t m = faces.size();
  std::vector<Vec3> u(m);
  std::vector<double> b(m);
  for (std::size_t i = 0; i < m; ++i) {  // unit normals: r then is a distance
    const double len = norm(faces[i].n);
    u[i] = faces[i].n / len;
    b[i] = faces[i].b / len;
  }
  double scale = 0;
  for (double v : b) scale = std::max(scale, std::fabs(v));
  const double tol = 1e-10 * (scale > 0 ? scale : 1.0);
  Sphere best;
  for (std::size_t i = 0; i < m; ++i)
    for (std::size_t j = i + 1; j < m; ++j)
      for (std::size_t k = j + 1; k < m; ++k)
        for (std::size_t l = k + 1; l < m; ++l) {
          std::array<std::array<double, 5>, 4> a;
          const std::size_t idx[4] = {i, j, k, l};
          for (int q = 0; q < 4; ++q) a[q] = {u[idx[q]].x, u[idx[q]].y, u[idx[q]].z, 1.0, b[idx[q]]};
          std::array<double, 4> y;
          if (!solve4(a, y) || y[3] <= best.r) continue;
          const Vec3 c{y[0], y[1], y[2]};
          bool feasible = true;
          for (std::size_t f = 0; f < m && feasible; ++f) feasible = dot(u[f], c) + y[3] <= b[f] + tol;
          if (feasible) best = {c, y[3]};
        }
  return best;
}

}  // namespace emdem
