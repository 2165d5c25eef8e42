#include "emdem/pack/laguerre.hpp"

#include <omp.h>

#include <algorithm>
#include <cmath>

#include <voro++/voro++.hh>

namespace emdem {

std::vector<LaguerreCell> laguerre_cells(const Vec3& lo, const Vec3& hi, const std::vector<Vec3>& x,
                                         const std::vector<double>& r, bool with_faces, int threads) {
  const std::size_t n = x.size();
  std::vector<LaguerreCell> out(n);
  if (n == 0) return out;
  const Vec3 L = hi - lo;
  // about 12 generators per voro++ block (the block size that computes radical cells fastest)
  const double h = std::cbrt(L.x * L.y * L.z * 12.0 / static_cast<double>(n));
  const int nx = std::max(1, static_cast<int>(L.x / h)), ny = std::max(1, static_cast<int>(L.y / h)),
            nz = std::max(1, static_cast<int>(L.z / h));
  const int nthreads = threads > 0 ? threads : omp_get_max_threads();
#pragma omp parallel num_threads(nthreads)
  {
    voro::container_periodic_poly con(L.x, 0, L.y, 0, 0, L.z, nx, ny, nz, 8);
    for (std::size_t i = 0; i < n; ++i) {
      const Vec3 p = x[i] - lo;
      con.put(static_cast<int>(i), p.x, p.y, p.z, r[i]);
    }
    const int tid = omp_get_thread_num(), nt = omp_get_num_threads();
    voro::voronoicell_neighbor c;
    voro::c_loop_all_periodic loop(con);
    std::vector<double> normals, verts, areas;
    std::vector<int> fv, nb;
    std::size_t k = 0;
    if (loop.start()) do {
        if (k++ % static_cast<std::size_t>(nt) != static_cast<std::size_t>(tid)) continue;
        const int id = loop.pid();
        double px, py, pz;
        loop.pos(px, py, pz);
        LaguerreCell& cell = out[static_cast<std::size_t>(id)];
        if (!con.compute_cell(c, loop)) continue;
        cell.exists = true;
        cell.volume = c.volume();
        double cx, cy, cz;
        c.centroid(cx, cy, cz);
        const Vec3 origin = lo + Vec3{px, py, pz};
        cell.centroid = origin + Vec3{cx, cy, cz};
        c.neighbors(nb);
        c.face_areas(areas);
        const Vec3 xi = x[static_cast<std::size_t>(id)];
        for (std::size_t f = 0; f < nb.size(); ++f) {
          if (nb[f] < 0) continue;
          Vec3 dx = x[static_cast<std::size_t>(nb[f])] - xi;
          for (int k2 = 0; k2 < 3; ++k2) dx[k2] -= L[k2] * std::round(dx[k2] / L[k2]);
          const double d = norm(dx);
          if (d > 0) cell.dv_dw += areas[f] / (2 * d);
        }
        if (!with_faces) continue;
        c.normals(normals);
        c.vertices(verts);  // relative to the generator
        c.face_vertices(fv);
        std::size_t at = 0;
        for (std::size_t f = 0; f * 3 < normals.size(); ++f) {
          const Vec3 nrm{normals[3 * f], normals[3 * f + 1], normals[3 * f + 2]};
          const int v0 = fv[at + 1];
          at += static_cast<std::size_t>(fv[at]) + 1;
          if (dot(nrm, nrm) == 0) continue;  // degenerate face voro++ reports as zero
          const Vec3 v{verts[3 * v0], verts[3 * v0 + 1], verts[3 * v0 + 2]};
          cell.faces.push_back({nrm, dot(nrm, origin + v)});
          cell.neighbours.push_back(nb[f]);
        }
      } while (loop.inc());
  }
  return out;
}

}  // namespace emdem
