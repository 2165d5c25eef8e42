// HMT: Hertz-Mindlin with a twisting couple without partial slip (thesis 2.2.2.3): the moment
// about the normal grows with the relative twist at k_r = 16/3 G* a^3 (eq. 2.26) and slides
// at M_r^max = 3/16 pi mu f_n a (eq. 2.25). The tangential force is Hertz-Mindlin's.
#pragma once
#include <numbers>

#include "emdem/core/materials.hpp"
#include "emdem/model/contact_history.hpp"

namespace emdem {

// Largest twisting moment of a contact (eq. 2.25).
inline double twist_limit(const PairParams& p, const ContactKinematics& k) {
  return 3.0 / 16.0 * std::numbers::pi * p.friction * k.fn * k.a;
}
// Twisting stiffness without partial slip (eqs. 2.21 with theta_r = 1, 2.26).
inline double twist_stiffness(const PairParams& p, const ContactKinematics& k) {
  return 16.0 / 3.0 * p.g_star * k.a * k.a * k.a;
}

struct Hmt {
  static constexpr const char* name = "hmt";
  static constexpr int history = 1, vectors = 0;
  static constexpr const char* doc = "Hertz-Mindlin with a twisting couple, no partial slip (eqs. 2.25, 2.26)";
  static void apply(const PairParams& p, const ContactKinematics& k, double* h, Vec3& ft, double& twist) {
    (void)ft;
    const double cap = twist_limit(p, k);
    const double m = std::clamp(h[0] - twist_stiffness(p, k) * k.spin * k.dt, -cap, cap);
    h[0] = m;
    twist = m;
  }
};

}  // namespace emdem
