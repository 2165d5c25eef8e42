// What the contact models beyond Hertz-Mindlin read and keep per contact.
//
// Each model declares how many doubles of history it keeps per contact (`history`) and how
// many of the first ones are vectors in the contact plane (`vectors`), which change sign when
// the pair's ends are swapped (moments about n, from j to i, and branch numbers do not). A run
// stores the largest `history` of the models it uses for every contact. The layouts:
//   hmd:  [0, 3) tangential elastic force on i, [3, 6) its last reversal point F', [6, 9) the
//         one before F'', [9] its branch (0 first loading, 1 unloading, 2 reloading)
//   hmt:  [0] twisting moment on i about n
//   hmdt: hmd's ten, then [10] twisting moment, [11] M', [12] M'', [13] its branch
//   hml:  [0, 3) tangential displacement of i
#pragma once
#include <algorithm>
#include <cmath>

#include "emdem/core/vec3.hpp"

namespace emdem {


// One contact seen from i, as the Hertz-Mindlin stage left it.
struct ContactKinematics {
  Vec3 n;         // unit normal from j to i
  double a = 0;   // contact radius sqrt(R* delta)
  double fn = 0;  // elastic (Hertz) normal force
  double fn_total = 0;  // the normal force with its damping
  Vec3 vt;        // tangential velocity of i's contact point relative to j's
  double spin = 0;  // (w_i - w_j) . n, the twist rate
  double ct = 0;  // tangential damping coefficient of the Hertz-Mindlin stage (< 0)
  double dt = 0;
};

// Load-reversal memory of Mindlin and Deresiewicz, for a tangential force (Vec3) or a twisting
// moment (double): the value follows its branch with stiffness k0 theta(ratio), where ratio is
// |value| / scale on the virgin branch and |value - origin| / (2 scale) after a reversal
// (origin: the branch's reversal point). A reversal is an increment pointing back towards the
// branch's origin. Reloading that reaches the last unloading point, or unloading that reaches
// the opposite of its reversal point, is back on the virgin curve; so is full slip at `cap`.
// One loop (two reversal points) is remembered, as in the thesis' eqs. 2.17-2.18 and 2.23-2.24.
inline double md_dot(const Vec3& a, const Vec3& b) { return dot(a, b); }
inline double md_dot(double a, double b) { return a * b; }
inline double md_mag(const Vec3& a) { return norm(a); }
inline double md_mag(double a) { return std::fabs(a); }

template <class V, class Theta>
V md_step(V value, V& r1, V& r2, double& branch, const V& trial, double scale, double cap, Theta theta) {
  const V origin = branch == 0 ? V{} : (branch == 1 ? r1 : r2);
  const V rel = value - origin;
  bool reversed = false;
  if (md_mag(rel) > 0 && md_dot(trial, rel) < 0) {
    if (branch == 1) {
      r2 = value;
      branch = 2;
    } else {
      r1 = value;
      branch = 1;
    }
    reversed = true;
  }
  const double ratio = branch == 0 ? md_mag(value) / scale : (reversed ? 0.0 : md_mag(rel) / (2 * scale));
  value = value + trial * theta(std::clamp(ratio, 0.0, 1.0));
  if (branch == 2 && md_mag(value - r2) >= md_mag(r1 - r2)) branch = 0;
  if (branch == 1 && md_mag(value - r1) >= 2 * md_mag(r1)) branch = 0;
  const double m = md_mag(value);
  if (m >= cap) {
    value = m > 0 ? value * (cap / m) : value;
    branch = 0;
  }
  return value;
}

// A stored vector brought into the current tangent plane, its length kept.
inline Vec3 in_plane(const Vec3& v, const Vec3& n) {
  const Vec3 t = v - n * dot(v, n);
  const double tn = norm(t);
  return tn > 0 ? t * (norm(v) / tn) : Vec3{};
}

inline Vec3 load_vec(const double* h) { return {h[0], h[1], h[2]}; }
inline void store_vec(double* h, const Vec3& v) {
  h[0] = v.x;
  h[1] = v.y;
  h[2] = v.z;
}

}  // namespace emdem
