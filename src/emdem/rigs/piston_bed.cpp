// Rig: a particle bed in a cylinder loaded by a flat piston (thesis 4.4.2.2, Table 4.3; the
// compression test of 4.6.2 has the same layout). The rig reports the piston's load, the
// mean pressure over the cylinder's cross-section and the bed height, the piston face's
// height above the base plane.
#include <cmath>
#include <numbers>

#include "emdem/rigs/rig.hpp"
#include "emdem/rigs/stages.hpp"

namespace emdem {

namespace {

const KeyTable kKeys{"rig.piston_bed", "rig", {
    {"piston", KeyKind::String, dims::none, "", "", "the piston (a plane wall)"},
    {"base", KeyKind::String, dims::none, "", "", "the base (a plane wall)"},
    {"radius", KeyKind::Quantity, dims::length, "", "> 0", "the bore: pressure = load / (pi radius^2)"},
}};
const KeyTableRegistrar kRegistered{kKeys};

class PistonBed final : public Rig {
 public:
  PistonBed(const Section& rig, const World& w) {
    const Section s = rig.as(kKeys.name);
    piston_ = wall_named(s, "piston", w, {WallType::Plane});
    base_ = wall_named(s, "base", w, {WallType::Plane});
    const double radius = s.quantity("radius");
    area_ = std::numbers::pi * radius * radius;
    s.finish();
  }

  std::vector<std::string> columns() const override { return {"piston_load_N", "piston_pressure_Pa", "bed_height_m"}; }

  std::vector<double> values(const Probe& p) override {
    const Wall& pi = p.world.walls[piston_];
    const Wall& ba = p.world.walls[base_];
    const double F = wall_load(pi);
    const Vec3 n = ba.dir_to_world(ba.normal);
    const double h = dot(pi.to_world(pi.point) - ba.to_world(ba.point), n);
    return {F, F / area_, h};
  }

 private:
  int piston_ = 0, base_ = 0;
  double area_ = 1;
};

}  // namespace

std::shared_ptr<Rig> make_piston_bed(const Section& s, const World& w) { return std::make_shared<PistonBed>(s, w); }

}  // namespace emdem
