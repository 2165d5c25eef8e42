#include "emdem/pack/chebyshev.hpp"

#include <array>
#include <cmath>

namespace emdem {

// Dictionary simplex. Variables 0-2: x, y, z relative to `inside` (free); 3: r (>= 0);
// 4 + i: the slack of face i. Every row holds a basic variable as value + sum of a[j] times
// the four nonbasic variables; the objective likewise. The start (all slacks basic) is
// feasible because `inside` satisfies every face.
Sphere chebyshev_centre(const std::vector<HalfSpace>& faces, const Vec3& inside) {
  const std::size_t m = faces.size();
  struct Row {
    std::array<double, 4> a;
    double b;
    int basic;
    bool free_var;  // the basic variable is x, y or z: never leaves, no ratio test
  };
  std::vector<Row> rows(m);
  double scale = 0;
  for (std::size_t i = 0; i < m; ++i) {
    const double len = norm(faces[i].n);
    if (!(len > 0)) return {};
    const Vec3 u = faces[i].n / len;
    double b = faces[i].b / len - dot(u, inside);
    scale = std::max(scale, std::fabs(b));
    rows[i] = {{-u.x, -u.y, -u.z, -1.0}, b, static_cast<int>(4 + i), false};
  }
  for (auto& r : rows) {
    if (r.b < -1e-12 * scale) return {};  // `inside` is outside
    r.b = std::max(r.b, 0.0);
  }
  std::array<double, 4> c{0, 0, 0, 1};
  double z = 0;
  std::array<int, 4> nonbasic{0, 1, 2, 3};
  constexpr double eps = 1e-12;

  auto pivot = [&](std::size_t p, int q) {
    Row& rp = rows[p];
    const double piv = rp.a[q];
    for (int j = 0; j < 4; ++j) rp.a[j] = j == q ? 1.0 / piv : -rp.a[j] / piv;
    rp.b = -rp.b / piv;
    auto update = [&](std::array<double, 4>& a, double& b) {
      const double f = a[q];
      if (f == 0) return;
      b += f * rp.b;
      for (int j = 0; j < 4; ++j) a[j] = j == q ? f * rp.a[q] : a[j] + f * rp.a[j];
    };
    for (std::size_t i = 0; i < m; ++i)
      if (i != p) {
        update(rows[i].a, rows[i].b);
        if (!rows[i].free_var) rows[i].b = std::max(rows[i].b, 0.0);  // rounding only
      }
    update(c, z);
    std::swap(rp.basic, nonbasic[q]);
  };
  // Ratio test: the row that first reaches zero when nonbasic column q moves by t * dir, t >= 0.
  auto leaving = [&](int q, double dir) {
    std::size_t best = m;
    double best_t = 0;
    for (std::size_t i = 0; i < m; ++i) {
      if (rows[i].free_var) continue;
      const double a = rows[i].a[q] * dir;
      if (a >= -eps) continue;
      const double t = rows[i].b / -a;
      if (best == m || t < best_t || (t == best_t && rows[i].basic < rows[best].basic)) {
        best = i;
        best_t = t;
      }
    }
    return best;
  };
  // Phase A: bring x, y, z into the basis (a bounded cell always has a blocking face).
  for (int v = 0; v < 3; ++v) {
    int q = 0;
    while (nonbasic[q] != v) ++q;
    const double dir = c[q] < 0 ? -1.0 : 1.0;
    std::size_t p = leaving(q, dir);
    if (p == m) p = leaving(q, -dir);
    if (p == m) return {};  // unbounded along this axis
    pivot(p, q);
    rows[p].free_var = true;
  }
  // Phase B: maximise r; entering column by Bland's rule (smallest variable index).
  for (int it = 0; it < 100000; ++it) {
    int q = -1;
    for (int j = 0; j < 4; ++j)
      if (c[j] > eps && (q < 0 || nonbasic[j] < nonbasic[q])) q = j;
    if (q < 0) break;
    const std::size_t p = leaving(q, 1.0);
    if (p == m) return {};  // unbounded
    pivot(p, q);
  }
  Sphere s;
  double val[4] = {0, 0, 0, 0};
  for (const auto& r : rows)
    if (r.basic < 4) val[r.basic] = r.b;
  s.c = inside + Vec3{val[0], val[1], val[2]};
  s.r = val[3];
  return s;
}

}  // namespace emdem
