// HMDT: partial slip in both the tangential force (HMD, eqs. 2.14-2.18) and the twisting
// couple (thesis 2.2.2.3): k_r = 16/3 G* a^3 theta_r (2.21) with
// theta_r = [2 (1 - 3/2 M_r / (mu f_n a))^(-1/2) - 1]^(-1) on first loading (2.22), and M_r
// replaced by (M_r' - M_r) / 2 on unloading (2.23) and by (M_r - M_r'') / 2 on reloading
// (2.24); the moment slides at M_r^max (2.25), where the two-term series of 2.22 still gives
// theta_r of about 0.2 (the 6 % error the thesis notes), so the cap ends the branch.
#pragma once
#include "emdem/model/hmd.hpp"
#include "emdem/model/hmt.hpp"

namespace emdem {

struct Hmdt {
  static constexpr const char* name = "hmdt";
  static constexpr int history = kPartialSlipHistory + 4, vectors = 9;
  static constexpr const char* doc = "HMD with a twisting couple with partial slip (eqs. 2.21-2.25)";
  static void apply(const PairParams& p, const ContactKinematics& k, double* h, Vec3& ft, double& twist) {
    ft = partial_slip_force(p, k, h);
    const double m0 = p.friction * k.fn * k.a;  // the scale mu f_n a of eqs. 2.22-2.24
    if (!(m0 > 0)) {
      std::fill(h + kPartialSlipHistory, h + history, 0.0);
      twist = 0;
      return;
    }
    const double trial = -twist_stiffness(p, k) * k.spin * k.dt;
    // the ratio stays at or below the cap's, 3 pi / 16: beyond it the moment slides (and the
    // series of 2.22 has no real value past 2/3), which a fall of f_n after a reversal can ask for
    double* t = h + kPartialSlipHistory;  // moment, its two reversal points, the branch
    twist = md_step(t[0], t[1], t[2], t[3], trial, m0, twist_limit(p, k), [](double x) {
      const double y = std::min(x, 3.0 / 16.0 * std::numbers::pi);
      return 1.0 / (2.0 / std::sqrt(1.0 - 1.5 * y) - 1.0);
    });
    t[0] = twist;
  }
};

}  // namespace emdem
