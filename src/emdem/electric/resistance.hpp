// Electrical resistance of contacts from their mechanics (thesis ch. 4.2-4.3, SPEC §3).
// A particle-particle branch is R_ij = R_i + R_c,ij + R_j (4.1); a particle-wall branch is
// R_iw = R_i + R_c,iw (4.12). f_n is the elastic (Hertz) normal force.
#pragma once
#include <algorithm>
#include <cmath>
#include <numbers>

#include "emdem/model/hertz_mindlin.hpp"  // hertz_contact_radius (eq. 4.3)

namespace emdem {

// Holm constriction resistance of a circular contact R_c = (rho_i + rho_j) / (4 r_c) (4.2);
// with (4.3) this is the second form of (4.4) (its first form has a sign typo in the exponent).
inline double holm_resistance(double rho_i, double rho_j, double rc) { return (rho_i + rho_j) / (4.0 * rc); }

// Resistance of sphere i (radius ri) from its centre to the contact plane with sphere j at
// centre distance L (4.9): rho/(2 pi r) ln((r + D)/(r - D)), D = (ri^2 - rj^2 + L^2) / (2 L).
// The contact plane cuts both spheres between centre and surface while the smaller sphere's
// centre stays on its own side (L >= sqrt(|ri^2 - rj^2|)); there the two spheres' intersection
// circle is the smaller one's great circle, the largest it can be. A deeper overlap (fragments
// of a cluster that interpenetrate) is held at that geometry: past it (4.9) would give the
// smaller sphere a negative term and, near internal tangency, the larger an infinite one.
inline double sphere_resistance(double rho, double ri, double rj, double L) {
  const double Lg = std::max(L, std::sqrt(std::fabs(ri * ri - rj * rj)));
  if (!(Lg > 0)) return 0.0;  // equal spheres with coincident centres: no material in series
  const double D = (ri * ri - rj * rj + Lg * Lg) / (2.0 * Lg);
  return rho / (2.0 * std::numbers::pi * ri) * std::log((ri + D) / (ri - D));
}

// Same towards a flat wall at overlap delta (4.13): rho/(2 pi r) ln((2 r - delta) / delta),
// held at delta = r (the wall through the centre: the great circle, zero resistance) beyond it.
inline double sphere_resistance_wall(double rho, double r, double delta) {
  const double d = std::min(delta, r);
  return rho / (2.0 * std::numbers::pi * r) * std::log((2.0 * r - d) / d);
}

// Particle-particle branch (4.11).
inline double branch_resistance_pp(double rho_i, double rho_j, double ri, double rj, double L, double fn,
                                   double e_star) {
  const double r_star = ri * rj / (ri + rj);
  return sphere_resistance(rho_i, ri, rj, L) + holm_resistance(rho_i, rho_j, hertz_contact_radius(fn, r_star, e_star)) +
         sphere_resistance(rho_j, rj, ri, L);
}

// Particle-wall branch (4.15): R* = r_i.
inline double branch_resistance_pw(double rho_i, double rho_w, double r, double delta, double fn, double e_star) {
  return sphere_resistance_wall(rho_i, r, delta) + holm_resistance(rho_i, rho_w, hertz_contact_radius(fn, r, e_star));
}

}  // namespace emdem
