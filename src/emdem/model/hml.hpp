// HML: Hertz-Mindlin with the Coulomb cap LAMMPS' `pair granular` (tangential mindlin) and
// `fix wall/gran` use, so that a run can be set beside theirs (bench/lammps_bed). The spring
// k_t = 8 G* a and the damping are Hertz-Mindlin's; the tangential force slides at
// mu |f_n + f_d|, the total normal force with its damping, where Hertz-Mindlin takes the elastic
// mu f_n; and after a slide the spring keeps the cap less the damping force, so that the next
// step starts from the force the contact slid at.
#pragma once
#include <cmath>

#include "emdem/core/materials.hpp"
#include "emdem/model/contact_history.hpp"

namespace emdem {

struct Hml {
  static constexpr const char* name = "hml";
  static constexpr int history = 3, vectors = 3;  // the tangential displacement of i
  static constexpr const char* doc =
      "Hertz-Mindlin with LAMMPS' friction cap: sliding at mu |f_n + damping|, the spring then holding the cap less the damping";
  static void apply(const PairParams& p, const ContactKinematics& k, double* h, Vec3& ft, double& twist) {
    (void)twist;
    const double st = 8.0 * p.g_star * k.a;
    Vec3 s = in_plane(load_vec(h), k.n) + k.vt * k.dt;
    Vec3 f = s * (-st) + k.vt * k.ct;
    const double cap = p.friction * std::fabs(k.fn_total), m = norm(f);
    if (m > cap) {
      f *= cap / m;
      s = st > 0 ? (f - k.vt * k.ct) * (-1.0 / st) : Vec3{};
    }
    store_vec(h, s);
    ft = f;
  }
};

}  // namespace emdem
