#include "emdem/geometry/wall.hpp"

#include <algorithm>
#include <cmath>

namespace emdem {

Vec3 Wall::to_ref(const Vec3& p) const {
  const Vec3 q = p - disp - motion.axis_point;
  return (angle != 0 ? rotate(q, motion.axis, -angle) : q) + motion.axis_point;
}
Vec3 Wall::to_world(const Vec3& p) const {
  const Vec3 q = p - motion.axis_point;
  return (angle != 0 ? rotate(q, motion.axis, angle) : q) + motion.axis_point + disp;
}
Vec3 Wall::dir_to_world(const Vec3& d) const { return angle != 0 ? rotate(d, motion.axis, angle) : d; }

Vec3 Wall::velocity_at(const Vec3& wp) const {
  return vel + cross(motion.axis * motion.angular_velocity, wp - torque_point());
}

double Wall::target_at(double t) const {
  const double a = motion.ramp_start, b = motion.ramp_start + motion.ramp_time;
  if (motion.ramp_time <= 0) return t < a ? motion.target_force : motion.target_force_end;
  if (t <= a) return motion.target_force;
  if (t >= b) return motion.target_force_end;
  return motion.target_force + (motion.target_force_end - motion.target_force) * ((t - a) / motion.ramp_time);
}

void Wall::advance(double dt) {
  disp += vel * dt;
  angle += motion.angular_velocity * dt;
}

namespace {
bool finish(const Wall& w, const Vec3& p_ref, const Vec3& cp_ref, const Vec3& n_ref, double gap, double reach,
            Feature f, WallHit& hit) {
  if (gap > reach) return false;
  hit.point = w.to_world(cp_ref);
  hit.normal = w.dir_to_world(n_ref);
  hit.gap = gap;
  hit.feature = f;
  (void)p_ref;
  return true;
}
}  // namespace

bool Wall::query(const Vec3& p, double reach, WallHit& hit) const {
  const Vec3 q = to_ref(p);
  switch (type) {
    case WallType::Plane: {
      const double s = dot(q - point, normal);
      return finish(*this, q, q - normal * s, normal, s, reach, Feature::Face, hit);
    }
    case WallType::Cylinder: {
      const Vec3 d = q - point;
      const double h = dot(d, normal);
      if (h < lo || h > hi) return false;
      const Vec3 radial = d - normal * h;
      const double rho = norm(radial);
      if (rho == 0) return false;  // on the axis: no defined normal (only reachable far from the wall)
      const Vec3 u = radial / rho;
      const Vec3 cp = point + normal * h + u * radius;
      if (inside) return finish(*this, q, cp, -u, radius - rho, reach, Feature::Face, hit);
      return finish(*this, q, cp, u, rho - radius, reach, Feature::Face, hit);
    }
    case WallType::Annulus: {
      const Vec3 d = q - point;
      const double s = dot(d, normal);
      const Vec3 radial = d - normal * s;
      const double rho = norm(radial);
      const double rc = std::clamp(rho, r_in, r_out);
      // on the axis every point of the inner rim is closest: take any in-plane direction
      const Vec3 u = rho > 0 ? radial / rho
                             : normalized(std::fabs(normal.x) < 0.9 ? cross(normal, {1, 0, 0}) : cross(normal, {0, 1, 0}));
      const Vec3 cp = point + u * rc;
      const Vec3 dv = q - cp;
      const double dist = norm(dv);
      const Vec3 n = dist > 0 ? dv / dist : normal;
      return finish(*this, q, cp, n, dist, reach, rc == rho ? Feature::Face : Feature::Edge, hit);
    }
    case WallType::Mesh:
      return false;  // use query_triangle
  }
  return false;
}

bool Wall::query_triangle(const Vec3& p, int tri, double reach, WallHit& hit) const {
  const Vec3 q = to_ref(p);
  Feature f;
  const Vec3 cp = closest_point_on_triangle(q, mesh.tris[tri], f);
  const Vec3 dv = q - cp;
  const double dist = norm(dv);
  if (dist == 0) return false;
  return finish(*this, q, cp, dv / dist, dist, reach, f, hit);
}

}  // namespace emdem
