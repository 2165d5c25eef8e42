#include "emdem/engine/bonds.hpp"

#include <omp.h>

#include <algorithm>
#include <cmath>
#include <numbers>

#include "emdem/core/error.hpp"
#include "emdem/core/union_find.hpp"

namespace emdem {

std::size_t Bonds::broken_count() const {
  return static_cast<std::size_t>(std::count(broken.begin(), broken.end(), kBroken));
}

std::size_t Bonds::lost_count() const {
  return static_cast<std::size_t>(std::count(broken.begin(), broken.end(), kLost));
}

void Bonds::add(std::int64_t ia, std::int64_t ib, double radius, std::uint16_t param_index) {
  a.push_back(ia);
  b.push_back(ib);
  param.push_back(param_index);
  rb.push_back(radius);
  fn.push_back(0);
  mn.push_back(0);
  ft.push_back({});
  mt.push_back({});
  broken.push_back(0);
}

double Bonds::stored_energy() const {
  double e = 0;
  for (std::size_t k = 0; k < size(); ++k) {
    if (broken[k]) continue;
    const BondParams& bp = params[param[k]];
    const double A = std::numbers::pi * rb[k] * rb[k], J = 0.5 * A * rb[k] * rb[k];
    e += fn[k] * fn[k] / (2 * bp.kn * A) + norm2(ft[k]) / (2 * bp.kt * A) + mn[k] * mn[k] / (2 * bp.kt * J) +
         norm2(mt[k]) / (bp.kn * J);
  }
  return e;
}

void BondIndex::build(const Bonds& bonds, const Particles& p) {
  std::int64_t max_id = 0;
  for (auto id : p.id) max_id = std::max(max_id, id);
  std::vector<std::uint32_t> slot_of(static_cast<std::size_t>(max_id + 1), UINT32_MAX);
  for (std::size_t i = 0; i < p.size(); ++i) slot_of[p.id[i]] = static_cast<std::uint32_t>(i);
  const std::size_t nb = bonds.size();
  slot_a.resize(nb);
  slot_b.resize(nb);
  row.assign(p.size() + 1, 0);
  for (std::size_t k = 0; k < nb; ++k) {
    const auto a = bonds.a[k] <= max_id ? slot_of[bonds.a[k]] : UINT32_MAX;
    const auto b = bonds.b[k] <= max_id ? slot_of[bonds.b[k]] : UINT32_MAX;
    slot_a[k] = a;
    slot_b[k] = b;
    if (bonds.broken[k] || a == UINT32_MAX || b == UINT32_MAX) continue;  // broken, or an end was lost
    ++row[a + 1];
    ++row[b + 1];
  }
  for (std::size_t i = 0; i < p.size(); ++i) row[i + 1] += row[i];
  entry.assign(row.back(), 0);
  std::vector<std::uint32_t> fill(row.begin(), row.end() - 1);
  for (std::size_t k = 0; k < nb; ++k) {
    if (bonds.broken[k] || slot_a[k] == UINT32_MAX || slot_b[k] == UINT32_MAX) continue;
    entry[fill[slot_a[k]]++] = static_cast<std::int32_t>(k + 1);
    entry[fill[slot_b[k]]++] = -static_cast<std::int32_t>(k + 1);
  }
}

namespace {
inline Vec3 in_plane(const Vec3& v, const Vec3& n) {
  // rotate v into the plane normal to n keeping its length
  const double m2 = norm2(v);
  if (m2 == 0) return v;
  const Vec3 q = v - n * dot(v, n);
  const double q2 = norm2(q);
  return q2 > 0 ? q * std::sqrt(m2 / q2) : Vec3{};
}
}  // namespace

std::size_t update_bond_range(Bonds& bonds, const BondIndex& idx, const Particles& p, const Domain& dom, double dt,
                              std::vector<Vec3>& force_a, std::vector<Vec3>& torque_a, std::vector<Vec3>& torque_b,
                              std::size_t k0, std::size_t k1) {
  std::size_t newly_broken = 0;
  for (std::size_t k = k0; k < k1; ++k) {
    force_a[k] = torque_a[k] = torque_b[k] = Vec3{};
    if (bonds.broken[k]) continue;
    const std::uint32_t i = idx.slot_a[k], j = idx.slot_b[k];
    if (i == UINT32_MAX || j == UINT32_MAX) {  // an end left the domain: gone with it, not broken
      bonds.broken[k] = Bonds::kLost;
      continue;
    }
    const BondParams& bp = bonds.params[bonds.param[k]];
    const Vec3 d = dom.min_image(p.x[j] - p.x[i]);
    const double L = norm(d);
    const Vec3 n = d / L;
    const double overlap = p.r[i] + p.r[j] - L;
    const double arm_i = p.r[i] - 0.5 * overlap, arm_j = p.r[j] - 0.5 * overlap;
    const Vec3 v_rel = (p.v[j] + cross(p.w[j], n * (-arm_j))) - (p.v[i] + cross(p.w[i], n * arm_i)) +
                       dom.affine_velocity(d);  // a deforming periodic cell (zero otherwise)
    const double vn = dot(v_rel, n);
    const Vec3 vt = v_rel - n * vn;
    const Vec3 w_rel = p.w[j] - p.w[i];
    const double wn = dot(w_rel, n);
    const Vec3 wt = w_rel - n * wn;
    const double R = bonds.rb[k];
    const double A = std::numbers::pi * R * R, J = 0.5 * A * R * R;
    // increments (2.27-2.30), signs as forces and moments on the a end
    bonds.fn[k] += bp.kn * A * vn * dt;
    bonds.ft[k] = in_plane(bonds.ft[k], n) + vt * (bp.kt * A * dt);
    bonds.mn[k] += bp.kt * J * wn * dt;
    bonds.mt[k] = in_plane(bonds.mt[k], n) + wt * (bp.kn * 0.5 * J * dt);
    // breakage (2.31, 2.32): tension positive
    const double sigma = bonds.fn[k] / A + norm(bonds.mt[k]) * R / (0.5 * J);
    const double tau = norm(bonds.ft[k]) / A + std::fabs(bonds.mn[k]) * R / J;
    if (sigma > bp.sigma_max || tau > bp.tau_max) {
      bonds.broken[k] = Bonds::kBroken;
      bonds.fn[k] = bonds.mn[k] = 0;
      bonds.ft[k] = bonds.mt[k] = Vec3{};
      ++newly_broken;
      continue;
    }
    force_a[k] = n * bonds.fn[k] + bonds.ft[k];
    const Vec3 nxf = cross(n, bonds.ft[k]);
    torque_a[k] = n * bonds.mn[k] + bonds.mt[k] + nxf * arm_i;
    torque_b[k] = -(n * bonds.mn[k]) - bonds.mt[k] + nxf * arm_j;
  }
  return newly_broken;
}

std::size_t update_bonds(Bonds& bonds, const BondIndex& idx, const Particles& p, const Domain& dom, double dt,
                         std::vector<Vec3>& force_a, std::vector<Vec3>& torque_a, std::vector<Vec3>& torque_b) {
  const std::size_t nb = bonds.size();
  force_a.resize(nb);
  torque_a.resize(nb);
  torque_b.resize(nb);
  std::size_t newly_broken = 0;
#pragma omp parallel reduction(+ : newly_broken)
  {
    const std::size_t th = omp_get_thread_num(), nt = omp_get_num_threads();
    newly_broken += update_bond_range(bonds, idx, p, dom, dt, force_a, torque_a, torque_b, nb * th / nt,
                                      nb * (th + 1) / nt);
  }
  return newly_broken;
}

std::size_t count_fragments(const Bonds& bonds, const BondIndex& idx, const Particles& p) {
  UnionFind uf(p.size());
  for (std::size_t k = 0; k < bonds.size(); ++k)
    if (!bonds.broken[k] && idx.slot_a[k] != UINT32_MAX && idx.slot_b[k] != UINT32_MAX) uf.unite(idx.slot_a[k], idx.slot_b[k]);
  std::size_t pieces = 0;
  for (std::size_t i = 0; i < p.size(); ++i) pieces += p.cluster[i] >= 0 && uf.find(static_cast<std::uint32_t>(i)) == i;
  return pieces;
}

}  // namespace emdem
