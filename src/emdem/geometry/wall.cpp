#include "emdem/geometry/wall.hpp"

#include <algorithm>
#include <cmath>

namespace emdem {

Vec3 Wall::rotated(const Vec3& v, double a) const {
  if (a == 0) return v;
  if (std::fabs(a) != rot_angle_ || rot_angle_ == 0) return rotate(v, motion.axis, a);
  return rotate(v, motion.axis, rot_cos_, a > 0 ? rot_sin_ : -rot_sin_);
}
Vec3 Wall::to_ref(const Vec3& p, double a) const { return rotated(p - disp - motion.axis_point, -a) + motion.axis_point; }
Vec3 Wall::to_world(const Vec3& p, double a) const { return rotated(p - motion.axis_point, a) + motion.axis_point + disp; }
Vec3 Wall::to_ref(const Vec3& p) const { return to_ref(p, angle); }
Vec3 Wall::to_world(const Vec3& p) const { return to_world(p, angle); }
Vec3 Wall::dir_to_world(const Vec3& d) const { return rotated(d, angle); }

bool Wall::turns_onto_itself() const {
  if (type == WallType::Mesh || norm2(cross(motion.axis, normal)) > 1e-24) return false;
  const Vec3 off = point - motion.axis_point;
  return type == WallType::Plane || norm2(cross(off, normal)) <= 1e-24 * norm2(off);
}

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
  if (std::fabs(angle) != rot_angle_) {
    rot_angle_ = std::fabs(angle);
    rot_cos_ = std::cos(rot_angle_);
    rot_sin_ = std::sin(rot_angle_);
  }
}

namespace {
bool finish(const Wall& w, double a, const Vec3& cp_ref, const Vec3& n_ref, double gap, double reach, Feature f,
            WallHit& hit) {
  if (gap > reach) return false;
  hit.point = w.to_world(cp_ref, a);
  hit.normal = w.rotated(n_ref, a);
  hit.gap = gap;
  hit.feature = f;
  return true;
}
}  // namespace

bool Wall::query(const Vec3& p, double reach, WallHit& hit) const {
  // a wall turning about its own axis of symmetry is met where its unturned shape is met
  const double a = angle != 0 && turns_onto_itself() ? 0.0 : angle;
  const Vec3 q = to_ref(p, a);
  switch (type) {
    case WallType::Plane: {
      const double s = dot(q - point, normal);
      return finish(*this, a, q - normal * s, normal, s, reach, Feature::Face, hit);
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
      if (inside) return finish(*this, a, cp, -u, radius - rho, reach, Feature::Face, hit);
      return finish(*this, a, cp, u, rho - radius, reach, Feature::Face, hit);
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
      return finish(*this, a, cp, n, dist, reach, rc == rho ? Feature::Face : Feature::Edge, hit);
    }
    case WallType::Mesh:
      return false;  // use query_triangle
  }
  return false;
}

bool Wall::query_triangle(const Vec3& p, int tri, double reach, WallHit& hit) const {
  const Vec3 q = to_ref(p, angle);
  const double a = angle;
  Feature f;
  const Vec3 cp = closest_point_on_triangle(q, mesh.tris[tri], f);
  const Vec3 dv = q - cp;
  const double dist = norm(dv);
  if (dist == 0) return false;
  return finish(*this, a, cp, dv / dist, dist, reach, f, hit);
}

}  // namespace emdem
