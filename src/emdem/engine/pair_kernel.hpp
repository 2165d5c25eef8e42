// The pair force kernel, in stages over blocks of listed pairs: the gather copies each pair's
// particle data into one array per quantity, the compute stage evaluates Hertz-Mindlin over
// those arrays and the pairs' springs (kept by the stepper in arrays of their own, in the
// kernel's order; branch-free, plain vector loads and stores, vectorised by the compiler), and
// the stepper adds the results to the particles.
// The gather has a portable scalar form and, where the compiler targets AVX-512, a
// transposing one (eight 3-element loads and a few permutes for eight pairs' Vec3, where the
// compiler's own code for the fused loop spent more than half its instructions on element
// inserts). Both write the same arrays, bit for bit, so the results do not depend on which runs.
#pragma once
#include <cstddef>
#include <cstdint>

#include "emdem/core/materials.hpp"
#include "emdem/core/vec3.hpp"
#include "emdem/engine/domain.hpp"
#include "emdem/model/hertz_mindlin.hpp"

namespace emdem {

constexpr std::size_t kPairBlock = 128;          // pairs per block: inputs and outputs stay in L1/L2
constexpr std::size_t kPairLane = kPairBlock + 8;  // array stride: a cache line more than a block, so
                                                   // the arrays do not fall into the same L1 sets

// Stage inputs of one block, at o = q - q0.
struct PairInputs {
  enum : int { DX, DY, DZ, VIX, VIY, VIZ, VJX, VJY, VJZ, WIX, WIY, WIZ, WJX, WJY, WJZ, RI, RJ, MI, MJ, kCount };
  alignas(64) double a[kCount][kPairLane];  // dx = x_i - x_j (before any periodic image), v, w, r, m
  alignas(64) std::uint32_t pp[kPairLane];  // pair-parameter index mat_i * materials + mat_j
};

// Stage outputs of one block.
struct PairOutputs {
  enum : int { FX, FY, FZ, TIX, TIY, TIZ, TJX, TJY, TJZ, FN, kCount };
  alignas(64) double a[kCount][kPairLane];  // force on i, torques on i and j, elastic normal force
};

// What the gather reads: particle arrays and the pairs' particles pi[q], pj[q]. (The pairs'
// tangential springs are not gathered: the caller keeps them in arrays of their own, in the
// kernel's order.)
struct PairSource {
  const Vec3 *x, *v, *w;
  const double *r, *m;
  const int* mat;
  int materials;
  const std::uint32_t *pi, *pj;
};

// Pairs [q0, q0 + n), n <= kPairBlock, into `in`: the fastest form this build has, and the
// portable one (the tests compare them).
void gather_pairs(const PairSource& s, std::size_t q0, std::size_t n, PairInputs& in);
void gather_pairs_portable(const PairSource& s, std::size_t q0, std::size_t n, PairInputs& in);
bool gather_pairs_vectorised();  // whether gather_pairs uses the transposing form

// The contact geometry and kinematics of pair o of a block (delta = 0 when not touching).
template <bool Periodic>
[[gnu::always_inline]] inline ContactGeom pair_geometry(const PairInputs& in, std::size_t o, const Domain& cell) {
  using In = PairInputs;
  Vec3 dx{in.a[In::DX][o], in.a[In::DY][o], in.a[In::DZ][o]};
  if constexpr (Periodic) dx = cell.min_image(dx);
  const double d2 = norm2(dx);
  const double ri = in.a[In::RI][o], rj = in.a[In::RJ][o], rs = ri + rj;
  const double mi = in.a[In::MI][o], mj = in.a[In::MJ][o];
  const double d = std::sqrt(d2) + 1e-300;
  const double inv = 1.0 / (d * rs * (mi + mj));  // one division for 1/d, R* and m*
  const Vec3 vi{in.a[In::VIX][o], in.a[In::VIY][o], in.a[In::VIZ][o]};
  const Vec3 vj{in.a[In::VJX][o], in.a[In::VJY][o], in.a[In::VJZ][o]};
  ContactGeom g;
  g.w_i = Vec3{in.a[In::WIX][o], in.a[In::WIY][o], in.a[In::WIZ][o]};
  g.w_j = Vec3{in.a[In::WJX][o], in.a[In::WJY][o], in.a[In::WJZ][o]};
  g.n = dx * (rs * (mi + mj) * inv);
  g.delta = d2 < rs * rs ? rs - d : 0.0;
  g.arm_i = ri - 0.5 * g.delta;
  g.arm_j = rj - 0.5 * g.delta;
  g.r_star = ri * rj * (mi + mj) * d * inv;
  g.m_star = mi * mj * rs * d * inv;
  g.v_rel = (vi + cross(g.w_i, g.n * (-g.arm_i))) - (vj + cross(g.w_j, g.n * g.arm_j));
  if constexpr (Periodic) g.v_rel += cell.affine_velocity(dx);  // a deforming cell (zero otherwise)
  return g;
}

// Hertz-Mindlin (Tsuji damping, Mindlin no-slip, Coulomb) of the n pairs of a block, with
// rolling friction where `Rolling` (contact_force). The springs spring[0..2][o] (x, y, z) are
// updated in place; the other results go to `out`.
template <bool Periodic, bool Rolling>
void compute_pairs(const PairInputs& in, double* const spring[3], const PairParams* table, const Domain& dom,
                   double dt, std::size_t n, PairOutputs& out);

}  // namespace emdem
