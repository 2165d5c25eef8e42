// Walls: planes, cylinders (inside or outside contact), annular discs and STL meshes, each
// moving rigidly: prescribed translation, rotation about an axis, or a servo along a
// direction that drives the normal load to a target force (or pressure times area).
#pragma once
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

#include "emdem/core/vec3.hpp"
#include "emdem/geometry/stl.hpp"

namespace emdem {

enum class WallType { Plane, Cylinder, Annulus, Mesh };

struct WallMotion {
  Vec3 velocity;             // prescribed translation velocity, m/s
  Vec3 axis_point;           // rotation axis point (also the torque reference), m
  Vec3 axis{0, 0, 1};        // unit rotation axis (also the torque axis)
  double angular_velocity = 0;  // rad/s about axis
  bool servo = false;
  Vec3 servo_direction;      // unit direction the wall moves to compress the sample
  double target_force = 0;   // N (compressive load the particles exert on the wall)
  double target_force_end = 0;  // N, reached linearly at ramp_time (equal to target when no ramp)
  double ramp_time = 0;      // s
  double ramp_start = 0;     // s: the ramp begins here (target_force held before)
  double gain = 0;           // m/(N s)
  double max_speed = 0;      // m/s
  double approach_speed = 0; // m/s while the wall carries no load (0: proportional law only)

  // Target servo load at time t (linear ramp).
  double target_at(double t) const;
  // The servo's speed along servo_direction under compressive load `load` at time t: the gain
  // times the load error, within max_speed, and approach_speed while the wall carries no load.
  double servo_speed(double load, double t) const;
};

// A contact candidate found by a geometric query, in world coordinates.
struct WallHit {
  Vec3 point;    // closest point on the wall
  Vec3 normal;   // unit, from wall towards the particle centre
  double gap;    // distance from the particle centre to the surface along normal (overlap = r - gap)
  Feature feature = Feature::Face;
};

// The analytic shape of a wall in its reference frame: a small copy of what the queries read,
// which the contact loops keep in registers.
struct WallShape {
  WallType type = WallType::Plane;
  Vec3 point, normal;     // as Wall's
  Vec3 rim_dir;           // annulus: the in-plane direction taken on its axis, where every rim point is closest
  double radius = 0, r_in = 0, r_out = 0, lo = 0, hi = 0;
  bool inside = true;
};

// The gap from shape s to the point q (reference frame), the unit normal from the surface
// towards q, and the closest point; false where no contact is defined (beyond a cylinder's
// extent, on its axis). Written with selects, no branch, so that the wall kernel's loop over a
// block of contacts vectorises; T is s.type.
template <WallType T>
[[gnu::always_inline]] inline bool shape_gap(const WallShape& s, const Vec3& q, double& gap, Vec3& n, Vec3& cp,
                                             bool& face) {
  const Vec3 d = q - s.point;
  const double h = dot(d, s.normal);
  face = true;
  if constexpr (T == WallType::Plane) {
    gap = h;
    n = s.normal;
    cp = q - s.normal * h;
    return true;
  } else {
    const Vec3 radial = d - s.normal * h;
    const double rho = norm(radial);
    const Vec3 u = select(rho > 0, radial / (rho > 0 ? rho : 1.0), s.rim_dir);
    if constexpr (T == WallType::Cylinder) {
      cp = s.point + s.normal * h + u * s.radius;
      n = select(s.inside, -u, u);
      gap = s.inside ? s.radius - rho : rho - s.radius;
      return !(h < s.lo || h > s.hi) & (rho != 0);
    } else {
      // The face of a solid body behind it (a specimen), whose sides are the cylinders r_in and
      // r_out: in front of the face plane the closest point of the annulus (face or rim); behind
      // it the body's nearest surface, so that a centre pressed past the face is pushed back out
      // and one beside the body meets its side.
      const double rc = std::clamp(rho, s.r_in, s.r_out);
      const bool over = rc == rho, front = h >= 0;
      const Vec3 rim = s.point + u * rc;
      const Vec3 dv = q - rim;
      const double dist = norm(dv);
      // behind: the nearer side (the inner one only where there is a hole), d_side the depth
      // inside the body through it (negative beside the body), or the face if that is nearer
      const bool to_axis = (s.r_in > 0) & ((over & (rho - s.r_in < s.r_out - rho)) | (rho < s.r_in));
      const double d_side = to_axis ? rho - s.r_in : s.r_out - rho;
      const bool via_face = over & (-h <= d_side);
      const Vec3 side = s.point + s.normal * h + u * (to_axis ? s.r_in : s.r_out);
      cp = select(front, rim, select(via_face, q - s.normal * h, side));
      // front and behind apart, then one select each: GCC 12 does not if-convert the nested form
      const Vec3 n_front = select(dist > 0, dv / (dist > 0 ? dist : 1.0), s.normal);
      const Vec3 n_behind = select(via_face, s.normal, select(to_axis, -u, u));
      const double gap_behind = via_face ? h : -d_side;
      n = select(front, n_front, n_behind);
      gap = front ? dist : gap_behind;
      face = !front | over;
      return true;
    }
  }
}

struct Wall {
  std::string name;
  WallType type = WallType::Plane;
  int material = 0;
  // reference geometry (t = 0)
  Vec3 point;              // plane point, cylinder axis point, annulus centre
  Vec3 normal{0, 0, 1};    // plane normal (into the domain), cylinder axis, annulus normal
  double radius = 0;       // cylinder
  double r_in = 0, r_out = 0;  // annulus
  double lo = -1e300, hi = 1e300;  // cylinder axial extent relative to point
  bool inside = true;      // cylinder: particles inside
  Mesh mesh;
  WallMotion motion;
  // state
  Vec3 disp;               // translation so far
  double angle = 0;        // rotation so far about motion.axis
  Vec3 vel;                // current translation velocity (servo-controlled or prescribed)
  Vec3 force, torque;      // load from the particles on the wall; torque about the moved axis point
  double servo_load = 0;   // compressive load along servo_direction, last step

  Vec3 to_ref(const Vec3& p) const;          // world -> reference frame
  Vec3 to_world(const Vec3& p) const;        // reference -> world
  Vec3 dir_to_world(const Vec3& d) const;
  // The same at rotation angle a instead of the current one, and a vector turned by a.
  Vec3 to_ref(const Vec3& p, double a) const;
  Vec3 to_world(const Vec3& p, double a) const;
  Vec3 rotated(const Vec3& v, double a) const;
  Vec3 velocity_at(const Vec3& world_point) const;
  Vec3 torque_point() const { return motion.axis_point + disp; }
  // Analytic walls: one hit or none (gap <= reach). Mesh: hit against triangle `tri`.
  bool query(const Vec3& p, double reach, WallHit& hit) const;
  WallShape shape() const;
  // An analytic wall whose queries need no turn this step: unturned, or turning about its own
  // axis of symmetry (it is then met where its unturned shape is met). Its query at p is then
  // shape_gap at to_ref(p, 0), the normal as it comes.
  bool met_unturned() const { return type != WallType::Mesh && (angle == 0 || turns_onto_itself()); }
  bool query_triangle(const Vec3& p, int tri, double reach, WallHit& hit) const;
  // Advances the rigid motion by dt with the current velocities.
  void advance(double dt);

 private:
  bool turns_onto_itself() const;  // turning about motion.axis maps the shape onto itself
  // cos and sin of rot_angle_ = |angle|, kept by advance() so that queries need no
  // trigonometry; a query at any other angle (one set directly, as by a checkpoint) computes its own
  double rot_angle_ = 0, rot_cos_ = 1, rot_sin_ = 0;
};

// The queries and frame maps inline: the contact loops call them for every wall contact.

inline Vec3 Wall::rotated(const Vec3& v, double a) const {
  if (a == 0) return v;
  if (std::fabs(a) != rot_angle_ || rot_angle_ == 0) return rotate(v, motion.axis, a);
  return rotate(v, motion.axis, rot_cos_, a > 0 ? rot_sin_ : -rot_sin_);
}
inline Vec3 Wall::to_ref(const Vec3& p, double a) const { return rotated(p - disp - motion.axis_point, -a) + motion.axis_point; }
inline Vec3 Wall::to_world(const Vec3& p, double a) const { return rotated(p - motion.axis_point, a) + motion.axis_point + disp; }
inline Vec3 Wall::to_ref(const Vec3& p) const { return to_ref(p, angle); }
inline Vec3 Wall::to_world(const Vec3& p) const { return to_world(p, angle); }
inline Vec3 Wall::dir_to_world(const Vec3& d) const { return rotated(d, angle); }

inline bool Wall::turns_onto_itself() const {
  if (type == WallType::Mesh || norm2(cross(motion.axis, normal)) > 1e-24) return false;
  const Vec3 off = point - motion.axis_point;
  return type == WallType::Plane || norm2(cross(off, normal)) <= 1e-24 * norm2(off);
}

inline Vec3 Wall::velocity_at(const Vec3& wp) const {
  return vel + cross(motion.axis * motion.angular_velocity, wp - torque_point());
}

namespace wall_detail {
inline bool finish(const Wall& w, double a, const Vec3& cp_ref, const Vec3& n_ref, double gap, double reach, Feature f,
            WallHit& hit) {
  if (gap > reach) return false;
  hit.point = w.to_world(cp_ref, a);
  hit.normal = w.rotated(n_ref, a);
  hit.gap = gap;
  hit.feature = f;
  return true;
}
}  // namespace wall_detail

inline WallShape Wall::shape() const {
  WallShape s;
  s.type = type;
  s.point = point;
  s.normal = normal;
  if (type == WallType::Annulus)  // (a cylinder's axis has no contact: any direction serves)
    s.rim_dir = normalized(std::fabs(normal.x) < 0.9 ? cross(normal, {1, 0, 0}) : cross(normal, {0, 1, 0}));
  s.radius = radius;
  s.r_in = r_in;
  s.r_out = r_out;
  s.lo = lo;
  s.hi = hi;
  s.inside = inside;
  return s;
}

inline bool Wall::query(const Vec3& p, double reach, WallHit& hit) const {
  const double a = met_unturned() ? 0.0 : angle;
  const Vec3 q = to_ref(p, a);
  double gap;
  Vec3 n, cp;
  bool face, ok = false;
  switch (type) {
    case WallType::Plane: ok = shape_gap<WallType::Plane>(shape(), q, gap, n, cp, face); break;
    case WallType::Cylinder: ok = shape_gap<WallType::Cylinder>(shape(), q, gap, n, cp, face); break;
    case WallType::Annulus: ok = shape_gap<WallType::Annulus>(shape(), q, gap, n, cp, face); break;
    case WallType::Mesh: return false;  // use query_triangle
  }
  return ok && wall_detail::finish(*this, a, cp, n, gap, reach, face ? Feature::Face : Feature::Edge, hit);
}

}  // namespace emdem
