#include "emdem/geometry/wall.hpp"

#include <algorithm>
#include <cmath>

namespace emdem {

double WallMotion::target_at(double t) const {
  const double a = ramp_start, b = ramp_start + ramp_time;
  if (ramp_time <= 0) return t < a ? target_force : target_force_end;
  if (t <= a) return target_force;
  if (t >= b) return target_force_end;
  return target_force + (target_force_end - target_force) * ((t - a) / ramp_time);
}

double WallMotion::servo_speed(double load, double t) const {
  if (load <= 0 && approach_speed > 0) return approach_speed;  // closing in
  return std::clamp(gain * (target_at(t) - load), -max_speed, max_speed);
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

bool Wall::query_triangle(const Vec3& p, int tri, double reach, WallHit& hit) const {
  const Vec3 q = to_ref(p, angle);
  const double a = angle;
  Feature f;
  const Vec3 cp = closest_point_on_triangle(q, mesh.tris[tri], f);
  const Vec3 dv = q - cp;
  const double dist = norm(dv);
  if (dist == 0) return false;
  return wall_detail::finish(*this, a, cp, dv / dist, dist, reach, f, hit);
}

}  // namespace emdem
