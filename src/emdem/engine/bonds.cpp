#include "emdem/engine/bonds.hpp"

#include <omp.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <type_traits>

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

void BondIndex::build(Bonds& bonds, const Particles& p) {
  std::int64_t max_id = 0;
  for (auto id : p.id) max_id = std::max(max_id, id);
  std::vector<std::uint32_t> slot_of(static_cast<std::size_t>(max_id + 1), UINT32_MAX);
  for (std::size_t i = 0; i < p.size(); ++i) slot_of[p.id[i]] = static_cast<std::uint32_t>(i);
  const std::size_t nb = bonds.size();
  auto slot = [&](std::int64_t id) { return id <= max_id ? slot_of[id] : UINT32_MAX; };
  // an end that left the domain takes its bonds with it: lost, not broken
  for (std::size_t k = 0; k < nb; ++k)
    if (!bonds.broken[k] && (slot(bonds.a[k]) == UINT32_MAX || slot(bonds.b[k]) == UINT32_MAX))
      bonds.broken[k] = Bonds::kLost;
  // the bonds in the order of their a ends' slots, intact ones first
  std::vector<std::uint32_t> key(nb), order(nb);
  for (std::size_t k = 0; k < nb; ++k) {
    key[k] = bonds.broken[k] ? UINT32_MAX : slot(bonds.a[k]);
    order[k] = static_cast<std::uint32_t>(k);
  }
  std::stable_sort(order.begin(), order.end(), [&](std::uint32_t u, std::uint32_t v) { return key[u] < key[v]; });
  auto permute = [&](auto& v) {
    std::remove_reference_t<decltype(v)> sorted(v.size());
    for (std::size_t k = 0; k < nb; ++k) sorted[k] = v[order[k]];
    v.swap(sorted);
  };
  permute(bonds.a);
  permute(bonds.b);
  permute(bonds.param);
  permute(bonds.rb);
  permute(bonds.fn);
  permute(bonds.mn);
  permute(bonds.ft);
  permute(bonds.mt);
  permute(bonds.broken);
  slot_a.resize(nb);
  slot_b.resize(nb);
  param.assign(bonds.param.begin(), bonds.param.end());
  intact.resize(nb);
  a_row.assign(p.size() + 1, 0);
  b_row.assign(p.size() + 1, 0);
  live = 0;
  for (std::size_t k = 0; k < nb; ++k) {
    const auto a = slot(bonds.a[k]), b = slot(bonds.b[k]);
    slot_a[k] = a;
    slot_b[k] = b;
    intact[k] = !bonds.broken[k];
    if (bonds.broken[k]) continue;
    live = k + 1;
    ++a_row[a + 1];
    ++b_row[b + 1];
  }
  for (std::size_t i = 0; i < p.size(); ++i) {
    a_row[i + 1] += a_row[i];
    b_row[i + 1] += b_row[i];
  }
  b_entry.assign(b_row.back(), 0);
  std::vector<std::uint32_t> fill(b_row.begin(), b_row.end() - 1);
  for (std::size_t k = 0; k < live; ++k) b_entry[fill[slot_b[k]]++] = static_cast<std::uint32_t>(k);
  // each slot's share start, from the last slot back: its own a_row where that is a multiple of
  // 8, else the next slot's (a run of slots without bonds then costs nothing per step)
  share_at.assign(p.size() + 1, static_cast<std::uint32_t>(live));
  for (std::size_t s = p.size(); s-- > 0;) share_at[s] = a_row[s] % 8 == 0 ? a_row[s] : share_at[s + 1];
}

std::size_t BondIndex::share_begin(std::size_t slot) const {
  return slot < share_at.size() ? share_at[slot] : live;
}

namespace {
// v rotated into the plane normal to n, its length kept (zero when v lies along n); written
// with selects only, so that the bond loop vectorises
[[gnu::always_inline]] inline Vec3 in_plane(const Vec3& v, const Vec3& n) {
  const double m2 = norm2(v);
  const Vec3 q = v - n * dot(v, n);
  const double q2 = norm2(q);
  const double keep = q2 > 0 ? std::sqrt(m2 / (q2 > 0 ? q2 : 1.0)) : 0.0;
  return select(m2 == 0, v, q * keep);
}

// Bonds [k0, k1) in blocks of 256: a flat loop without branches (vectorised by the compiler)
// computes every bond, and what a broken one keeps is chosen by selects; the flags it reads and
// writes are words (idx.intact), so that a vector holds eight bonds. A scalar pass then adds the
// block's forces and torques on the a ends into their slots' sums (the bonds are in the order of
// their a ends, so these sums run along the slots); only the b ends' loads stay per bond. Bonds
// that break are marked in Bonds::broken afterwards (those whose end has left the domain, when
// the index is built).
template <bool Periodic, bool OneSet>
std::size_t bond_loop(Bonds& bonds, BondIndex& idx, const Particles& p, const Domain& dom_ref, double dt,
                      BondLoads& out, std::size_t k0, std::size_t k1) {
  constexpr std::size_t kBlock = 256;
  const Domain dom = dom_ref;  // a local copy: the loop reads the cell without aliasing the outputs
  const Vec3* __restrict x = p.x.data();
  const Vec3* __restrict v = p.v.data();
  const Vec3* __restrict w = p.w.data();
  const double* __restrict r = p.r.data();
  const std::uint32_t* __restrict sa = idx.slot_a.data();
  const std::uint32_t* __restrict sb = idx.slot_b.data();
  const std::uint32_t* __restrict a_row = idx.a_row.data();
  const std::int32_t* __restrict param = idx.param.data();
  std::int32_t* __restrict intact = idx.intact.data();
  const BondParams* __restrict params = bonds.params.data();
  const double* __restrict rb = bonds.rb.data();
  double* __restrict fn = bonds.fn.data();
  double* __restrict mn = bonds.mn.data();
  Vec3* __restrict ft = bonds.ft.data();
  Vec3* __restrict mt = bonds.mt.data();
  Vec3* __restrict force_a = out.force.data();
  Vec3* __restrict torque_b = out.torque_b.data();
  Vec3* __restrict sum_f = out.sum_f.data();
  Vec3* __restrict sum_t = out.sum_t.data();
  Vec3 torque_a[kBlock];
  std::int32_t newly_broken = 0;
  for (std::size_t kb = k0; kb < k1; kb += kBlock) {
    const std::size_t ke = std::min(kb + kBlock, k1);
#pragma GCC ivdep
    for (std::size_t k = kb; k < ke; ++k) {
      const bool live = intact[k] != 0;
      const std::uint32_t i = live ? sa[k] : 0, j = live ? sb[k] : 0;  // slot 0 exists: p is not empty
      const BondParams& bp = params[OneSet ? 0 : param[k]];  // one parameter set: loop constants
      Vec3 d = x[j] - x[i];
      if constexpr (Periodic) d = dom.min_image(d);
      const double L = std::sqrt(norm2(d)) + 1e-300;
      const Vec3 n = d / L;
      const double overlap = r[i] + r[j] - L;
      const double arm_i = r[i] - 0.5 * overlap, arm_j = r[j] - 0.5 * overlap;
      Vec3 v_rel = (v[j] + cross(w[j], n * (-arm_j))) - (v[i] + cross(w[i], n * arm_i));
      if constexpr (Periodic) v_rel += dom.affine_velocity(d);  // a deforming periodic cell
      const double vn = dot(v_rel, n);
      const Vec3 vt = v_rel - n * vn;
      const Vec3 w_rel = w[j] - w[i];
      const double wn = dot(w_rel, n);
      const Vec3 wt = w_rel - n * wn;
      const double R = rb[k];
      const double A = std::numbers::pi * R * R, J = 0.5 * A * R * R;
      // increments (2.27-2.30), signs as forces and moments on the a end
      const double fn1 = fn[k] + bp.kn * A * vn * dt;
      const Vec3 ft1 = in_plane(ft[k], n) + vt * (bp.kt * A * dt);
      const double mn1 = mn[k] + bp.kt * J * wn * dt;
      const Vec3 mt1 = in_plane(mt[k], n) + wt * (bp.kn * 0.5 * J * dt);
      // breakage (2.31, 2.32): tension positive
      const double sigma = fn1 / A + std::sqrt(norm2(mt1)) * R / (0.5 * J);
      const double tau = std::sqrt(norm2(ft1)) / A + std::fabs(mn1) * R / J;
      const bool breaks = live & ((sigma > bp.sigma_max) | (tau > bp.tau_max));  // | and &: no branch
      const bool carries = live & !breaks;
      newly_broken += breaks;
      intact[k] = carries;
      // a bond that does not carry load keeps zero forces (a broken one: zero from now on)
      const Vec3 zero{};
      fn[k] = carries ? fn1 : 0.0;
      mn[k] = carries ? mn1 : 0.0;
      const Vec3 ft2 = select(carries, ft1, zero), mt2 = select(carries, mt1, zero);
      ft[k].x = ft2.x; ft[k].y = ft2.y; ft[k].z = ft2.z;
      mt[k].x = mt2.x; mt[k].y = mt2.y; mt[k].z = mt2.z;
      const Vec3 nxf = cross(n, ft1);
      const Vec3 fa = select(carries, n * fn1 + ft1, zero);
      const Vec3 ta = select(carries, n * mn1 + mt1 + nxf * arm_i, zero);
      const Vec3 tb = select(carries, -(n * mn1) - mt1 + nxf * arm_j, zero);
      force_a[k].x = fa.x; force_a[k].y = fa.y; force_a[k].z = fa.z;
      torque_a[k - kb].x = ta.x; torque_a[k - kb].y = ta.y; torque_a[k - kb].z = ta.z;
      torque_b[k].x = tb.x; torque_b[k].y = tb.y; torque_b[k].z = tb.z;
    }
    // the a ends' sums, each in the order of its bonds (a broken bond adds zeros)
    for (std::size_t k = kb; k < ke; ++k) {
      const std::uint32_t a = sa[k];
      const bool first = k == a_row[a];
      sum_f[a] = (first ? Vec3{} : sum_f[a]) + force_a[k];
      sum_t[a] = (first ? Vec3{} : sum_t[a]) + torque_a[k - kb];
    }
  }
  if (newly_broken > 0)
    for (std::size_t k = k0; k < k1; ++k)
      if (!intact[k] && !bonds.broken[k]) bonds.broken[k] = Bonds::kBroken;
  return static_cast<std::size_t>(newly_broken);
}
}  // namespace

std::size_t update_bond_range(Bonds& bonds, BondIndex& idx, const Particles& p, const Domain& dom, double dt,
                              BondLoads& out, std::size_t k0, std::size_t k1) {
  if (p.size() == 0) return 0;  // no slot to read (every bond is lost, live = 0)
  const bool one = bonds.params.size() == 1;
  if (dom.any_periodic())
    return one ? bond_loop<true, true>(bonds, idx, p, dom, dt, out, k0, k1)
               : bond_loop<true, false>(bonds, idx, p, dom, dt, out, k0, k1);
  return one ? bond_loop<false, true>(bonds, idx, p, dom, dt, out, k0, k1)
             : bond_loop<false, false>(bonds, idx, p, dom, dt, out, k0, k1);
}

std::size_t update_bonds(Bonds& bonds, BondIndex& idx, const Particles& p, const Domain& dom, double dt, BondLoads& out) {
  out.resize(bonds.size(), p.size());
  const std::size_t n = p.size();
  std::size_t newly_broken = 0;
#pragma omp parallel reduction(+ : newly_broken)
  {
    const std::size_t th = omp_get_thread_num(), nt = omp_get_num_threads();
    newly_broken += update_bond_range(bonds, idx, p, dom, dt, out, idx.share_begin(n * th / nt),
                                      idx.share_begin(n * (th + 1) / nt));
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
