// The simulation box: bounds, periodic axes, minimum-image convention, and the homogeneous
// deformation of a periodic cell. A deforming cell stretches about its centre by
// 1 + strain_rate[a] dt per step along each axis; the particles are carried with it (their
// positions mapped affinely each step), so their velocities are the fluctuations about the
// affine field strain_rate (x - centre), and the relative velocity of two particles at
// branch d = x_i - x_j (images included) gains strain_rate d.
#pragma once
#include <array>
#include <cmath>

#include "emdem/core/vec3.hpp"

namespace emdem {

struct Domain {
  Vec3 lo{-1, -1, -1}, hi{1, 1, 1};
  std::array<bool, 3> periodic{false, false, false};
  Vec3 strain_rate{0, 0, 0};  // 1/s along x, y, z (periodic axes only); positive stretches

  Vec3 centre() const { return (lo + hi) * 0.5; }
  bool deforming() const { return strain_rate.x != 0 || strain_rate.y != 0 || strain_rate.z != 0; }
  // The factor of one step's stretch along each axis.
  Vec3 stretch(double dt) const { return {1 + strain_rate.x * dt, 1 + strain_rate.y * dt, 1 + strain_rate.z * dt}; }
  // The cell after one step of its deformation.
  void deform(double dt) {
    const Vec3 c = centre(), f = stretch(dt);
    for (int a = 0; a < 3; ++a) {
      lo[a] = c[a] + (lo[a] - c[a]) * f[a];
      hi[a] = c[a] + (hi[a] - c[a]) * f[a];
    }
  }
  // The velocity the deformation gives a point at offset d from another.
  Vec3 affine_velocity(const Vec3& d) const { return {strain_rate.x * d.x, strain_rate.y * d.y, strain_rate.z * d.z}; }

  Vec3 length() const { return hi - lo; }
  bool any_periodic() const { return periodic[0] || periodic[1] || periodic[2]; }
  Vec3 min_image(Vec3 d) const {
    for (int a = 0; a < 3; ++a)
      if (periodic[a]) {
        const double L = hi[a] - lo[a];
        d[a] -= L * std::nearbyint(d[a] / L);
      }
    return d;
  }
  void wrap(Vec3& x) const {
    for (int a = 0; a < 3; ++a)
      if (periodic[a]) {
        const double L = hi[a] - lo[a];
        x[a] -= L * std::floor((x[a] - lo[a]) / L);
        if (x[a] >= hi[a]) x[a] = lo[a];  // round-off at the upper face
      }
  }
  // True when x lies outside a non-periodic side of the box.
  bool lost(const Vec3& x) const {
    for (int a = 0; a < 3; ++a)
      if (!periodic[a] && (x[a] < lo[a] || x[a] > hi[a])) return true;
    return false;
  }
};

}  // namespace emdem
