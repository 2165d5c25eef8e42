// Rig: the high-pressure torsion (HPT) test of thesis ch. 3.2. A wheel specimen (a plane or an
// annulus, servo-loaded along the axis) presses the sand onto a rail specimen (likewise) that
// turns about the axis; they meet on the annulus inner_radius <= r <= outer_radius. At every row the
// rig reports the rail's torque about the axis and the wheel's normal load; the fragments in
// the annular bin (between the two faces, inside the annulus); their average effective radius
// of friction ERF_avg, the mean of their distances from the axis (eq. 3.1); the coefficient of
// traction CoT = (T / ERF_avg) / F_N (eq. 3.2); the sweep, the rail's rotation times ERF_avg
// (the stage that turns the rail ends on it); and the inertial number of the sheared layer,
// I = gamma_dot d sqrt(rho / p) with gamma_dot the sliding speed at ERF_avg over the gap, d the
// fragments' mean diameter, rho their density and p = F_N over the annulus, which must stay
// small (quasi-static) for a faster rotation to be admissible.
#include <cmath>
#include <numbers>

#include "emdem/rigs/rig.hpp"
#include "emdem/rigs/stages.hpp"

namespace emdem {

namespace {

const KeyTable kKeys{"rig.hpt", "rig", {
    {"wheel", KeyKind::String, dims::none, "", "", "the wheel specimen's face: a plane or annulus wall facing the rail (servo-loaded)"},
    {"rail", KeyKind::String, dims::none, "", "", "the rail specimen's face: a plane or annulus wall that turns about the axis"},
    {"center", KeyKind::Vec3, dims::length, "=the rail's point", "", "a point on the rotation axis"},
    {"axis", KeyKind::Direction, dims::none, "=the rail's normal", "", "the rotation axis"},
    {"inner_radius", KeyKind::Quantity, dims::length, "\"5.25 mm\"", ">= 0", "inner radius of the contact annulus"},
    {"outer_radius", KeyKind::Quantity, dims::length, "\"9 mm\"", "> 0", "outer radius of the contact annulus"},
}};
const KeyTableRegistrar kRegistered{kKeys};

class Hpt final : public Rig {
 public:
  Hpt(const Section& rig, const World& w) {
    const Section s = rig.as(kKeys.name);
    wheel_ = wall_named(s, "wheel", w, {WallType::Plane, WallType::Annulus});
    rail_ = wall_named(s, "rail", w, {WallType::Plane, WallType::Annulus});
    centre_ = s.vec3("center", w.walls[rail_].point);
    axis_ = s.direction("axis", w.walls[rail_].normal);
    r_in_ = s.quantity("inner_radius");
    r_out_ = s.quantity("outer_radius");
    if (!(r_out_ > r_in_)) throw s.error("outer_radius", "must exceed inner_radius", "give the annulus' radii");
    s.finish();
  }

  std::vector<std::string> columns() const override {
    return {"rail_torque_Nm", "normal_force_N", "fragments_in_bin", "erf_avg_m", "cot", "sweep_m", "inertial_number"};
  }

  std::vector<double> values(const Probe& pr) override {
    const World& w = pr.world;
    const Wall& rail = w.walls[rail_];
    const Wall& wheel = w.walls[wheel_];
    // the rail's torque about the axis (the reported torque is about its moved axis point)
    const double torque = dot(rail.torque + cross(rail.torque_point() - centre_, rail.force), axis_);
    const double fn = wall_load(wheel);
    // the faces' heights along the axis bound the bin
    const double h_rail = dot(rail.to_world(rail.point) - centre_, axis_);
    const double h_wheel = dot(wheel.to_world(wheel.point) - centre_, axis_);
    const double lo = std::min(h_rail, h_wheel), hi = std::max(h_rail, h_wheel);
    double sum_r = 0, sum_d = 0, mass = 0, volume = 0;
    std::size_t n = 0;
    for (std::size_t i = 0; i < w.p.size(); ++i) {
      const Vec3 d = w.p.x[i] - centre_;
      const double h = dot(d, axis_);
      const double r = norm(d - axis_ * h);
      if (h < lo || h > hi || r < r_in_ || r > r_out_) continue;
      ++n;
      sum_r += r;
      sum_d += 2 * w.p.r[i];
      mass += w.p.m[i];
      volume += 4.0 / 3.0 * std::numbers::pi * w.p.r[i] * w.p.r[i] * w.p.r[i];
    }
    const double erf = n ? sum_r / n : NAN;
    const double cot = n && fn > 0 ? std::fabs(torque) / erf / fn : NAN;
    const double sweep = n ? std::fabs(rail.angle) * erf : 0.0;
    const double area = std::numbers::pi * (r_out_ * r_out_ - r_in_ * r_in_);
    const double gap = hi - lo;
    double inertial = NAN;
    if (n && fn > 0 && gap > 0) {
      const double rate = std::fabs(rail.motion.angular_velocity) * erf / gap;
      inertial = rate * (sum_d / n) * std::sqrt((mass / volume) / (fn / area));
    }
    return {torque, fn, static_cast<double>(n), erf, cot, sweep, inertial};
  }

 private:
  int wheel_ = 0, rail_ = 0;
  Vec3 centre_, axis_{0, 0, 1};
  double r_in_ = 0, r_out_ = 0;
};

}  // namespace

std::shared_ptr<Rig> make_hpt(const Section& s, const World& w) { return std::make_shared<Hpt>(s, w); }

}  // namespace emdem
