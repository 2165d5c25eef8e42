// HMD: Hertz-Mindlin-Deresiewicz partial slip (thesis 2.2.2.2). The tangential stiffness is
// k_t = 8 G* a theta (eq. 2.14) with theta = (1 - f_t / (mu f_n))^(1/3) on first loading
// (2.16), (1 - (f_t' - f_t) / (2 mu f_n))^(1/3) on unloading from f_t' (2.17) and
// (1 - (f_t - f_t'') / (2 mu f_n))^(1/3) on reloading from f_t'' (2.18); the force slides at
// mu f_n. In three dimensions the force is a vector in the contact plane and |.| of the
// differences takes the place of the scalar ones; the normal force enters at its current
// value (the thesis' laws are for a constant one). Tangential damping is Hertz-Mindlin's.
#pragma once
#include "emdem/core/materials.hpp"
#include "emdem/model/contact_history.hpp"

namespace emdem {

// History of the partial-slip tangential law: the force, its two reversal points, the branch.
constexpr int kPartialSlipHistory = 10;

// The tangential force of a partial-slip contact on i (elastic from the history, plus damping,
// limited at mu f_n), advancing the history h[0, kPartialSlipHistory) by one step.
inline Vec3 partial_slip_force(const PairParams& p, const ContactKinematics& k, double* h) {
  const double limit = p.friction * k.fn;
  if (!(limit > 0)) {
    std::fill(h, h + kPartialSlipHistory, 0.0);
    return Vec3{};
  }
  Vec3 f = in_plane(load_vec(h), k.n), r1 = in_plane(load_vec(h + 3), k.n), r2 = in_plane(load_vec(h + 6), k.n);
  const Vec3 trial = k.vt * (-8.0 * p.g_star * k.a * k.dt);
  f = md_step(f, r1, r2, h[9], trial, limit, limit, [](double x) { return std::cbrt(1.0 - x); });
  store_vec(h, f);
  store_vec(h + 3, r1);
  store_vec(h + 6, r2);
  Vec3 ft = f + k.vt * k.ct;
  const double m = norm(ft);
  if (m > limit) ft *= limit / m;
  return ft;
}

struct Hmd {
  static constexpr const char* name = "hmd";
  static constexpr int history = kPartialSlipHistory, vectors = 9;
  static constexpr const char* doc = "Hertz-Mindlin-Deresiewicz: partial slip with load-reversal memory (eqs. 2.14, 2.16-2.18)";
  static void apply(const PairParams& p, const ContactKinematics& k, double* h, Vec3& ft, double& twist) {
    ft = partial_slip_force(p, k, h);
    (void)twist;
  }
};

}  // namespace emdem
