// Contact laws of the Hertz-Mindlin family as small sub-models (normal, damping,
// tangential, rolling), composed per material pair through PairParams. The force loop calls
// contact_force() once per touching pair; the choice of sub-model is a switch on the pair's
// enums, resolved from the case file before the loop, never a virtual call.
#pragma once
#include <cmath>

#include "emdem/core/materials.hpp"
#include "emdem/core/vec3.hpp"

namespace emdem {

// sqrt(5/6) * 2, the Tsuji/EDEM damping prefactor.
inline constexpr double kTsujiPrefactor = 1.8257418583505538;

// Geometry and kinematics of one contact, as seen from body i.
struct ContactGeom {
  Vec3 n;          // unit normal, from j (or the wall) towards i
  double delta;    // overlap > 0
  double r_star;   // effective radius
  double m_star;   // effective mass
  double arm_i;    // distance from centre of i to the contact point
  double arm_j;    // same for j (0 for a wall)
  Vec3 v_rel;      // velocity of i's contact point minus j's (or the wall's)
  Vec3 w_i, w_j;   // angular velocities (w_j = wall's for a wall; used by relative rolling)
};

struct ContactOut {
  Vec3 force;       // on i (j gets -force)
  Vec3 torque_i;    // about i's centre
  Vec3 torque_j;    // about j's centre (unused for a wall)
  double fn_elastic;  // Hertz normal force, eq. 2.11 (used by the electrical model)
};

// --- sub-models ---------------------------------------------------------------------------

// Hertz normal force (2.11) and normal stiffness S_n = 2 E* sqrt(R* delta).
inline void hertz_normal(double e_star, double r_star, double delta, double& fn, double& sn) {
  const double a = std::sqrt(r_star * delta);  // contact radius
  sn = 2.0 * e_star * a;
  fn = (2.0 / 3.0) * sn * delta;  // = 4/3 E* sqrt(R*) delta^1.5
}

// Tsuji damping force (vector) opposing the relative velocity component v; beta <= 0.
inline Vec3 tsuji_damping(double beta, double stiffness, double m_star, const Vec3& v) {
  return v * (kTsujiPrefactor * beta * std::sqrt(stiffness * m_star));
}

// Mindlin no-slip tangential spring with Coulomb limit mu * fn_limit. `spring` is the stored
// tangential displacement of i relative to j; it is rotated into the current tangent plane,
// advanced by v_t dt and rescaled when the contact slides. fn_limit is the elastic (Hertz)
// normal force: it is never negative, and the friction impulse over an impact is then mu times
// the normal impulse, as the impulse-level solutions (Thornton's oblique impact) assume. The
// total force would include the attractive tail of the Tsuji damping at separation and give a
// 3 % larger friction impulse at e = 0.5 (docs/theory.md).
inline Vec3 mindlin_no_slip(const PairParams& p, double g_star, double r_star, double delta, double m_star,
                            double fn_limit, const Vec3& n, const Vec3& vt, double dt, Vec3& spring) {
  // keep the spring in the tangent plane with its length unchanged
  const double s2 = norm2(spring);
  if (s2 > 0) {
    Vec3 s = spring - n * dot(spring, n);
    const double s2n = norm2(s);
    spring = s2n > 0 ? s * std::sqrt(s2 / s2n) : Vec3{};
  }
  spring += vt * dt;
  const double st = 8.0 * g_star * std::sqrt(r_star * delta);  // k_t, eq. 2.19
  Vec3 ft = spring * (-st) + tsuji_damping(p.beta, st, m_star, vt);
  const double limit = p.friction * fn_limit;
  const double f2 = norm2(ft);
  if (f2 > limit * limit) {
    const double fmag = std::sqrt(f2);
    ft = fmag > 0 ? ft * (limit / fmag) : Vec3{};
    spring = ft * (-1.0 / st);
  }
  return ft;
}

// Constant directional torque rolling friction (Sakaguchi, EDEM "type C"):
// own:      tau_i = -mu_r fn R_i w_i/|w_i|, tau_j likewise with w_j;
// relative: tau_i = -mu_r fn R* w_rel/|w_rel| = -tau_j (LIGGGHTS cdt).
inline void rolling_cdt(const PairParams& p, double fn, const ContactGeom& g, bool j_is_particle,
                        Vec3& ti, Vec3& tj) {
  if (p.rolling == RollingModel::None || p.rolling_friction <= 0 || fn <= 0) return;
  constexpr double eps = 1e-14;
  if (p.rolling == RollingModel::CdtOwn) {
    const double wi = norm(g.w_i);
    if (wi > eps) ti -= g.w_i * (p.rolling_friction * fn * g.arm_i / wi);
    if (j_is_particle) {
      const double wj = norm(g.w_j);
      if (wj > eps) tj -= g.w_j * (p.rolling_friction * fn * g.arm_j / wj);
    }
  } else {
    const Vec3 wr = g.w_i - g.w_j;
    const double wn = norm(wr);
    if (wn > eps) {
      const Vec3 tr = wr * (-p.rolling_friction * fn * g.r_star / wn);
      ti += tr;
      tj -= tr;
    }
  }
}

// --- composed law --------------------------------------------------------------------------

inline ContactOut contact_force(const PairParams& p, const ContactGeom& g, double dt, Vec3& spring,
                                bool j_is_particle) {
  ContactOut out{};
  double fn = 0, sn = 0;
  hertz_normal(p.e_star, g.r_star, g.delta, fn, sn);
  const double vn = dot(g.v_rel, g.n);
  const double fn_total = fn + kTsujiPrefactor * p.beta * std::sqrt(sn * g.m_star) * vn;
  const Vec3 vt = g.v_rel - g.n * vn;
  Vec3 ft;
  switch (p.tangential) {
    case TangentialModel::MindlinNoSlip:
      ft = mindlin_no_slip(p, p.g_star, g.r_star, g.delta, g.m_star, fn, g.n, vt, dt, spring);
      break;
  }
  out.force = g.n * fn_total + ft;
  out.fn_elastic = fn;
  // tangential force acts at the contact point: arm from i's centre is -arm_i n
  out.torque_i = cross(g.n * (-g.arm_i), ft);
  out.torque_j = cross(g.n * g.arm_j, -ft);
  rolling_cdt(p, fn, g, j_is_particle, out.torque_i, out.torque_j);
  return out;
}

}  // namespace emdem
