#include "emdem/pack/voropack.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include <fmt/format.h>
#include <omp.h>

#include "emdem/core/error.hpp"
#include "emdem/core/rng.hpp"
#include "emdem/pack/chebyshev.hpp"
#include "emdem/pack/laguerre.hpp"
#include "emdem/util/memory.hpp"

namespace emdem {

namespace {
double wrap(double v, double lo, double len) {
  v = lo + std::fmod(v - lo, len);
  return v < lo ? v + len : v;
}
}  // namespace

VoroPackResult voro_pack(const Shell& shell, const Psd& psd, std::uint64_t seed, const VoroPackOptions& opt) {
  if (!(opt.density > 0 && opt.density < 1))
    throw Error("--density", "must lie in (0, 1)", "give the solid fraction of the sampled fragments, e.g. 0.6");
  if (opt.grow_iterations < 1 || opt.max_iterations < opt.grow_iterations)
    throw Error("--iterations", "needs at least one growth step and at most max iterations >= growth steps",
                "e.g. --grow 30 --max-iterations 300");
  const Vec3 lo = shell.lo(), hi = shell.hi(), L = hi - lo;
  Rng rng(seed);
  // 1. sizes
  const double expected = expected_count(psd, opt.density * L.x * L.y * L.z);
  if (expected > static_cast<double>(opt.max_generators))
    throw Error("--psd", fmt::format("the bounding box would hold about {:.3g} fragments, more than --max-generators = {}",
                                     expected, opt.max_generators),
                "check the size unit of the PSD (size_um or size_mm) or raise --max-generators");
  check_memory("--psd", fmt::format("a Voro-Pack of about {:.3g} fragments", expected), expected * kBytesPerFragment,
               "use larger fragments, or a smaller grain");
  const std::vector<double> d = sample_diameters(psd, opt.density * L.x * L.y * L.z, rng);
  const std::size_t n = d.size();
  if (n < 2) throw Error("--psd", "the grain holds fewer than two fragments of this distribution",
                         "use a larger grain or smaller fragment sizes");
  std::vector<double> r(n);
  double mean_r = 0;
  for (std::size_t i = 0; i < n; ++i) mean_r += (r[i] = 0.5 * d[i]);
  mean_r /= static_cast<double>(n);
  // 2. scatter
  std::vector<Vec3> x(n);
  for (auto& p : x) p = {rng.uniform(lo.x, hi.x), rng.uniform(lo.y, hi.y), rng.uniform(lo.z, hi.z)};
  // 3. relaxation. Thesis scheme (match_volumes off): weights w_i = (s r_i)^2 with s grown
  // from 0 to 1, a Lloyd step each time. emdem's default also grows the weights from zero, but
  // steers them to cells of volume V_i*(s) proportional to (1 - s) mean(r^3) + s r_i^3 (the
  // sizes morph from equal to the target; a capacity-constrained power diagram at s = 1):
  // raising w_i by dw moves each face of cell i out by dw / (2 d_ij), so dV_i = sum A_ij /
  // (2 d_ij) dw; a damped Jacobi step on that. Pure Lloyd leaves the inscribed spheres
  // narrower in size than the target (measured, docs/pack.md).
  VoroPackResult res;
  res.sampled = n;
  double sum_r3 = 0;
  for (double v : r) sum_r3 += v * v * v;
  const double box_volume = L.x * L.y * L.z, mean_r3 = sum_r3 / static_cast<double>(n);
  std::vector<double> target_v(n), w(n, 0.0), rad(n);
  auto set_radii = [&](double s) {
    if (!opt.match_volumes) {
      for (std::size_t i = 0; i < n; ++i) rad[i] = s * r[i];
      return;
    }
    const double wmin = *std::min_element(w.begin(), w.end());
    for (std::size_t i = 0; i < n; ++i) rad[i] = std::sqrt(w[i] - wmin);  // only differences matter
  };
  for (int it = 1; it <= opt.max_iterations; ++it) {
    const double s = std::min(1.0, static_cast<double>(it) / opt.grow_iterations);
    for (std::size_t i = 0; i < n; ++i)
      target_v[i] = box_volume * ((1 - s) * mean_r3 + s * r[i] * r[i] * r[i]) / sum_r3;
    set_radii(s);
    const bool polish = opt.match_volumes && opt.match_spheres && s == 1.0;
    const auto cells = laguerre_cells(lo, hi, x, rad, polish, opt.threads);
    if (polish) {
      // steer the inscribed spheres rather than the volumes: V_i* = k V_i (r_i / rho_i)^3,
      // k such that the targets fill the box
      std::vector<double> rho(n, 0.0);
#pragma omp parallel for schedule(dynamic, 64) num_threads(opt.threads > 0 ? opt.threads : omp_get_max_threads())
      for (std::size_t i = 0; i < n; ++i)
        if (cells[i].exists) rho[i] = chebyshev_centre(cells[i].faces, cells[i].centroid).r;
      double sum = 0;
      for (std::size_t i = 0; i < n; ++i) {
        if (rho[i] > 0) {
          const double q = r[i] / rho[i];
          target_v[i] = cells[i].volume * q * q * q;
        }
        sum += target_v[i];
      }
      for (auto& v : target_v) v *= box_volume / sum;
    }
    double shift = 0, verr = 0;
    int empty = 0;
    for (std::size_t i = 0; i < n; ++i) {
      const double vi = cells[i].exists ? cells[i].volume : 0.0;
      verr += (vi - target_v[i]) * (vi - target_v[i]) / (target_v[i] * target_v[i]);
      if (opt.match_volumes) {
        // never below that of a round cell of the target size: a squeezed cell's tiny slope
        // would otherwise send its weight far enough to swallow its neighbours
        const double ai = std::cbrt(3 * target_v[i] / (4 * std::numbers::pi));
        const double slope = std::max(cells[i].exists ? cells[i].dv_dw : 0.0, std::numbers::pi * ai);
        w[i] += opt.weight_relaxation * (target_v[i] - vi) / slope;
      }
      if (!cells[i].exists) {
        ++empty;
        continue;
      }
      shift += norm(cells[i].centroid - x[i]);
      const Vec3 c = x[i] + (cells[i].centroid - x[i]) * opt.over_relaxation;
      x[i] = {wrap(c.x, lo.x, L.x), wrap(c.y, lo.y, L.y), wrap(c.z, lo.z, L.z)};
    }
    const double gamma = shift / static_cast<double>(n);
    verr = std::sqrt(verr / static_cast<double>(n));
    res.convergence.push_back({it, s, gamma, empty, verr});
    if (s == 1.0 && gamma < opt.tolerance * mean_r) {
      res.converged = true;
      break;
    }
  }
  set_radii(1.0);
  // 4. inscribed spheres of the final cells, 5. trimming
  const auto cells = laguerre_cells(lo, hi, x, rad, true, opt.threads);
  std::vector<Fragment> kept(n);
  std::vector<char> keep(n, 0);
#pragma omp parallel for schedule(dynamic, 64) num_threads(opt.threads > 0 ? opt.threads : omp_get_max_threads())
  for (std::size_t i = 0; i < n; ++i) {
    if (!cells[i].exists) continue;
    const Sphere sp = chebyshev_centre(cells[i].faces, cells[i].centroid);
    if (!(sp.r > 0)) continue;
    const bool in = opt.trim == VoroPackOptions::Trim::Whole ? shell.clearance(sp.c) >= sp.r : shell.inside(sp.c);
    if (!in) continue;
    kept[i] = {sp.c, sp.r};
    keep[i] = 1;
  }
  std::vector<std::uint32_t> index(n, UINT32_MAX);
  for (std::size_t i = 0; i < n; ++i) {
    if (!cells[i].exists) ++res.empty_cells;
    if (!keep[i]) continue;
    index[i] = static_cast<std::uint32_t>(res.fragments.size());
    res.fragments.push_back(kept[i]);
  }
  for (std::size_t i = 0; i < n; ++i) {
    if (index[i] == UINT32_MAX) continue;
    for (int j : cells[i].neighbours) {
      const auto ju = static_cast<std::size_t>(j);
      if (j < 0 || ju <= i || index[ju] == UINT32_MAX) continue;
      bool wraps = false;  // the shared face is that of a periodic image
      for (int k = 0; k < 3; ++k) wraps = wraps || std::fabs(x[ju][k] - x[i][k]) > 0.5 * L[k];
      if (!wraps) res.neighbours.emplace_back(index[i], index[ju]);
    }
  }
  std::sort(res.neighbours.begin(), res.neighbours.end());
  res.neighbours.erase(std::unique(res.neighbours.begin(), res.neighbours.end()), res.neighbours.end());
  std::vector<double> dd;
  for (const auto& f : res.fragments) dd.push_back(2 * f.r);
  res.target = psd.passing;
  res.produced = passing_of(dd, psd.size);
  res.r2 = r_squared(res.produced, res.target);
  res.rmse = rmse(res.produced, res.target);
  return res;
}

}  // namespace emdem
