// Rig: the compression test of thesis ch. 4.6.2. A flat steel piston presses a layer of sand on a
// steel base while a current flows from piston to base through the layer. The model is a
// representative slice of the piston face: a box periodic in the two directions across the
// piston's normal, so that the slice stands for the face as one of many identical pieces in
// parallel. The rig reports the mean pressure on the slice; the load that pressure means on the
// whole piston face (times pressure_scale, the factor from the model's scaled pressure to the
// real one, ch. 4.5.1); the layer height; and the resistance of the whole face, the slice's
// resistance times the slice's area over the face's.
#include <cmath>
#include <numbers>

#include "emdem/rigs/rig.hpp"
#include "emdem/rigs/stages.hpp"

namespace emdem {

namespace {

const KeyTable kKeys{"rig.compression_test", "rig", {
    {"piston", KeyKind::String, dims::none, "", "", "the piston face (a plane wall, an electrode)"},
    {"base", KeyKind::String, dims::none, "", "", "the base specimen's face (a plane wall, the other electrode)"},
    {"piston_diameter", KeyKind::Quantity, dims::length, "\"35 mm\"", "> 0", "the real piston's diameter, for the whole-face columns"},
    {"pressure_scale", KeyKind::Number, dims::none, "1", "> 0", "real pressure over the model's (100 for 6 MPa standing for 600 MPa)"},
}};
const KeyTableRegistrar kRegistered{kKeys};

class CompressionTest final : public Rig {
 public:
  CompressionTest(const Section& rig, const World& w) {
    const Section s = rig.as(kKeys.name);
    piston_ = wall_named(s, "piston", w, {WallType::Plane});
    base_ = wall_named(s, "base", w, {WallType::Plane});
    const double d = s.quantity("piston_diameter");
    face_ = std::numbers::pi * d * d / 4;
    scale_ = s.number("pressure_scale");
    // the slice: the domain's cross-section across the piston's normal, periodic both ways
    const Vec3 n = w.walls[piston_].normal;
    int axis = -1;
    for (int a = 0; a < 3; ++a)
      if (std::fabs(n[a]) > 1 - 1e-12) axis = a;
    if (axis < 0) throw s.error("piston", "must face along x, y or z", "give the piston a normal along an axis");
    slice_ = 1;
    for (int a = 0; a < 3; ++a) {
      if (a == axis) continue;
      if (!w.domain.periodic[a])
        throw s.error("piston", "the domain must be periodic across the piston's normal",
                      "set [domain] periodic = true on the two axes across the piston (a slice of the face)");
      slice_ *= w.domain.length()[a];
    }
    if (slice_ > face_) throw s.error("piston_diameter", "the face is smaller than the model's slice", "give the real piston's diameter");
    s.finish();
  }

  std::vector<std::string> columns() const override {
    return {"pressure_Pa", "face_load_N", "layer_height_m", "face_resistance_ohm"};
  }

  std::vector<double> values(const Probe& p) override {
    const Wall& pi = p.world.walls[piston_];
    const Wall& ba = p.world.walls[base_];
    const double pressure = wall_load(pi) / slice_;
    const double h = dot(pi.to_world(pi.point) - ba.to_world(ba.point), ba.dir_to_world(ba.normal));
    const double r = p.network && p.network->solved ? p.network->resistance * slice_ / face_ : NAN;
    return {pressure, pressure * scale_ * face_, h, r};
  }

 private:
  int piston_ = 0, base_ = 0;
  double face_ = 1, slice_ = 1, scale_ = 1;
};

}  // namespace

std::shared_ptr<Rig> make_compression_test(const Section& s, const World& w) {
  return std::make_shared<CompressionTest>(s, w);
}

}  // namespace emdem
