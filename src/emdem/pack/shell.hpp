// The outer surface a Voro-Pack cluster fills (step 5, thesis ch. 3.6.2, Fig. 3.16d): a
// sphere, an ellipsoid (compact, elongated and flat grains of ch. 3.7) or a closed STL mesh.
#pragma once
#include <string>

#include "emdem/core/vec3.hpp"
#include "emdem/geometry/stl.hpp"

namespace emdem {

class Shell {
 public:
  // "sphere:D", "ellipsoid:A,B,C" (full axis lengths along x, y, z) with lengths as numbers in
  // metres or with a unit ("1mm", "0.5 mm"), or "stl:FILE" (vertex coordinates times
  // stl_scale, e.g. 0.001 for a mesh in mm; recentred on its bounding-box centre). Throws
  // Error naming the option and the fix on a malformed spec or a mesh that is not closed.
  static Shell parse(const std::string& spec, double stl_scale = 1.0);
  static Shell sphere(double diameter);
  static Shell ellipsoid(const Vec3& axes);
  static Shell mesh(Mesh m, const std::string& name);

  bool inside(const Vec3& p) const;
  // Distance from p to the surface, positive inside, negative outside.
  double clearance(const Vec3& p) const;
  double volume() const;
  Vec3 lo() const { return -half_; }  // bounding box, centred on the origin
  Vec3 hi() const { return half_; }
  const std::string& description() const { return what_; }

 private:
  enum class Kind { Ellipsoid, Mesh } kind_ = Kind::Ellipsoid;
  Vec3 half_;     // semi-axes (ellipsoid) or bounding-box half size (mesh)
  Mesh mesh_;
  std::string what_;
};

// Distance from p to the ellipsoid of semi-axes e (all > 0) centred on the origin, unsigned;
// the closest surface point by bisection on the Lagrange multiplier, exact cases on the axes.
double ellipsoid_distance(const Vec3& e, const Vec3& p);

}  // namespace emdem
