// Contact laws of the Hertz-Mindlin family as small sub-models (normal, damping,
// tangential, rolling), composed per material pair through PairParams. contact_force() is the
// law of one contact (the scalar paths); the vectorised pair and wall kernels compose the same
// parts (hertz_mindlin, rolling_cdt). The choice of sub-model is a switch or a select on
// the pair's enums, resolved from the case file before the loop, never a virtual call.
#pragma once
#include <cmath>

#include "emdem/core/materials.hpp"
#include "emdem/core/vec3.hpp"

namespace emdem {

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
// Each takes the contact radius a = sqrt(R* delta) computed once per contact.

// Hertz normal force (2.11) f_n = 4/3 E* sqrt(R*) delta^1.5 and stiffness S_n = 2 E* a.
inline void hertz_normal(double e_star, double a, double delta, double& fn, double& sn) {
  sn = 2.0 * e_star * a;
  fn = (2.0 / 3.0) * sn * delta;
}

// The Hertz contact radius from the normal force, r_c = (3 f_n R* / (4 E*))^(1/3) (eq. 4.3; the
// same a as above, written through f_n): what the electrical model and the packing measures use.
inline double hertz_contact_radius(double fn, double r_star, double e_star) {
  return std::cbrt(3.0 * fn * r_star / (4.0 * e_star));
}

// Mindlin no-slip tangential spring with Coulomb limit mu * fn_limit. `spring` is the stored
// tangential displacement of i relative to j; it is rotated into the current tangent plane
// (length kept), advanced by v_t dt and rescaled when the contact slides. S_t = 8 G* a
// (eq. 2.19); the Tsuji damping coefficient c_t = damp sqrt(S_t m*) is passed in.
// fn_limit is the elastic (Hertz) normal force: it is never negative, and the friction
// impulse over an impact is then mu times the normal impulse, as the impulse-level solutions
// (Thornton's oblique impact) assume. The total force would include the attractive tail of
// the Tsuji damping at separation and give a 3 % larger friction impulse at e = 0.5
// (docs/theory.md).
inline Vec3 mindlin_no_slip(double mu, double st, double ct, double fn_limit, const Vec3& n, const Vec3& vt,
                            double dt, Vec3& spring) {
  // written without branches (selects only) so that the pair loop vectorises
  const double s2 = norm2(spring);
  const double sn = dot(spring, n);
  const Vec3 s = spring - n * sn;
  const double s2n = norm2(s);
  const double keep = s2n > 0 ? std::sqrt(s2 / s2n) : 0.0;
  spring = s * keep + vt * dt;
  Vec3 ft = spring * (-st) + vt * ct;
  const double limit = mu * fn_limit;
  const double f2 = norm2(ft);
  const bool slides = f2 > limit * limit;
  const double scale = slides ? limit / std::sqrt(f2) : 1.0;
  ft *= scale;
  const double inv_st = st > 0 ? -1.0 / st : 0.0;
  spring = slides ? ft * inv_st : spring;
  return ft;
}

// Constant directional torque rolling friction (Sakaguchi, EDEM "type C"):
// own:      tau_i = -mu_r fn R_i w_i/|w_i|, tau_j likewise with w_j;
// relative: tau_i = -mu_r fn R* w_rel/|w_rel| = -tau_j (LIGGGHTS cdt).
// Nothing without rolling friction, without a normal force, or with a spin below 1e-14 rad/s.
// Written with selects instead of branches, so that the vectorised pair and wall kernels take it.
[[gnu::always_inline]] inline void rolling_cdt(const PairParams& p, double fn, const ContactGeom& g,
                                               bool j_is_particle, Vec3& ti, Vec3& tj) {
  constexpr double eps = 1e-14;
  const bool on = (p.rolling != RollingModel::None) & (p.rolling_friction > 0) & (fn > 0);
  const bool own = p.rolling == RollingModel::CdtOwn;
  const double wi = norm(g.w_i), wj = norm(g.w_j);
  const Vec3 wr = g.w_i - g.w_j;
  const double wn = norm(wr);
  const double safe_i = wi > eps ? wi : 1.0, safe_j = wj > eps ? wj : 1.0, safe_r = wn > eps ? wn : 1.0;
  // own: each body's spin opposed
  const Vec3 own_i = ti - g.w_i * (p.rolling_friction * fn * g.arm_i / safe_i);
  const Vec3 own_j = tj - g.w_j * (p.rolling_friction * fn * g.arm_j / safe_j);
  // relative: the relative spin opposed, equal and opposite
  const Vec3 tr = wr * (-p.rolling_friction * fn * g.r_star / safe_r);
  const Vec3 rel_i = ti + tr, rel_j = tj - tr;
  const Vec3 ni = select(own, select(wi > eps, own_i, ti), select(wn > eps, rel_i, ti));
  const Vec3 nj = select(own, select(j_is_particle & (wj > eps), own_j, tj), select(wn > eps, rel_j, tj));
  ti = select(on, ni, ti);
  tj = select(on, nj, tj);
}

// --- composed law --------------------------------------------------------------------------

// Normal (Hertz + Tsuji damping) and tangential (Mindlin no-slip + Coulomb) parts, without
// branches so the pair loop vectorises. delta = 0 gives zero force and clears the spring.
inline ContactOut hertz_mindlin(const PairParams& p, const ContactGeom& g, double dt, Vec3& spring) {
  ContactOut out;
  const double a = std::sqrt(g.r_star * g.delta);
  double fn, sn;
  hertz_normal(p.e_star, a, g.delta, fn, sn);
  const double vn = dot(g.v_rel, g.n);
  const double cn = p.damp * std::sqrt(sn * g.m_star);  // Tsuji normal damping coefficient (< 0)
  const double fn_total = g.delta > 0 ? fn + cn * vn : 0.0;
  const Vec3 vt = g.v_rel - g.n * vn;
  const Vec3 ft = mindlin_no_slip(p.friction, 8.0 * p.g_star * a, cn * p.st_over_sn_sqrt, fn, g.n, vt, dt, spring);
  spring = g.delta > 0 ? spring : Vec3{};
  out.force = g.n * fn_total + ft;
  out.fn_elastic = fn;
  // tangential force acts at the contact point: arm from i's centre is -arm_i n
  const Vec3 nxf = cross(g.n, ft);
  out.torque_i = nxf * (-g.arm_i);
  out.torque_j = nxf * (-g.arm_j);
  return out;
}

// The full law of a pair: Hertz-Mindlin plus rolling friction. New tangential or rolling
// sub-models (HMD, HMT) are selected per pair type here and in the pair loop's kernel choice.
inline ContactOut contact_force(const PairParams& p, const ContactGeom& g, double dt, Vec3& spring,
                                bool j_is_particle) {
  ContactOut out = hertz_mindlin(p, g, dt, spring);
  rolling_cdt(p, out.fn_elastic, g, j_is_particle, out.torque_i, out.torque_j);
  return out;
}

}  // namespace emdem
