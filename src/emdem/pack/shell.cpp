#include "emdem/pack/shell.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <sstream>

#include "emdem/pack/cluster.hpp"
#include "emdem/core/error.hpp"
#include "emdem/core/units.hpp"

namespace emdem {

double ellipsoid_distance(const Vec3& e, const Vec3& p) {
  const Vec3 y{std::fabs(p.x), std::fabs(p.y), std::fabs(p.z)};
  int j = 0;  // the smallest axis
  for (int i = 1; i < 3; ++i)
    if (e[i] < e[j]) j = i;
  const double ej2 = e[j] * e[j];
  if (y[j] == 0) {
    // The multiplier may sit at its bound t = -e_j^2 (p on the disc inside the ellipsoid
    // through the smallest axis): then x_j is free and fixed by the surface equation.
    bool ok = true;
    double s = 0;
    Vec3 x;
    for (int i = 0; i < 3 && ok; ++i) {
      if (i == j) continue;
      if (y[i] == 0) continue;
      const double d = e[i] * e[i] - ej2;
      if (!(d > 0)) { ok = false; break; }  // an equal axis with y_i > 0: the regular branch below
      x[i] = e[i] * e[i] * y[i] / d;
      s += (x[i] / e[i]) * (x[i] / e[i]);
    }
    if (ok && s < 1) {
      x[j] = e[j] * std::sqrt(1 - s);
      return norm(x - y);
    }
  }
  // Regular branch: x_i = e_i^2 y_i / (e_i^2 + t), F(t) = sum (e_i y_i / (e_i^2 + t))^2 - 1 = 0,
  // F decreasing; the bracket [lo, hi] has F(lo) >= 0 >= F(hi).
  int q = -1;  // the smallest axis with y_i > 0
  double ey = 0;
  for (int i = 0; i < 3; ++i) {
    ey += e[i] * e[i] * y[i] * y[i];
    if (y[i] > 0 && (q < 0 || e[i] < e[q])) q = i;
  }
  double lo = -e[q] * e[q] + e[q] * y[q], hi = std::sqrt(ey) - e[j] * e[j];
  hi = std::max(hi, lo);
  auto F = [&](double t) {
    double f = -1;
    for (int i = 0; i < 3; ++i)
      if (y[i] > 0) {
        const double v = e[i] * y[i] / (e[i] * e[i] + t);
        f += v * v;
      }
    return f;
  };
  for (int it = 0; it < 200; ++it) {
    const double mid = 0.5 * (lo + hi);
    if (mid == lo || mid == hi) break;
    (F(mid) > 0 ? lo : hi) = mid;
  }
  const double t = 0.5 * (lo + hi);
  Vec3 x;
  for (int i = 0; i < 3; ++i) x[i] = y[i] > 0 ? e[i] * e[i] * y[i] / (e[i] * e[i] + t) : 0.0;
  return norm(x - y);
}

Shell Shell::sphere(double d) {
  Shell s = ellipsoid({d, d, d});
  std::ostringstream o;
  o << "sphere " << d * 1e3 << " mm";
  s.what_ = o.str();
  return s;
}

Shell Shell::ellipsoid(const Vec3& axes) {
  Shell s;
  s.kind_ = Kind::Ellipsoid;
  s.half_ = axes * 0.5;
  std::ostringstream o;
  o << "ellipsoid " << axes.x * 1e3 << " x " << axes.y * 1e3 << " x " << axes.z * 1e3 << " mm";
  s.what_ = o.str();
  return s;
}

Shell Shell::mesh(Mesh m, const std::string& name) {
  m.require_closed(name);
  Vec3 lo, hi;
  m.bounds(lo, hi);
  m.transform(1.0, (lo + hi) * -0.5);
  Shell s;
  s.kind_ = Kind::Mesh;
  s.half_ = (hi - lo) * 0.5;
  s.mesh_ = std::move(m);
  s.what_ = name + " (" + std::to_string(s.mesh_.tris.size()) + " triangles)";
  return s;
}

Shell Shell::parse(const std::string& spec, double stl_scale) {
  const std::string where = "--shape " + spec;
  const auto colon = spec.find(':');
  const std::string kind = spec.substr(0, colon), arg = colon == std::string::npos ? "" : spec.substr(colon + 1);
  auto lengths = [&](std::size_t count) {
    std::vector<double> v;
    std::stringstream ss(arg);
    std::string item;
    while (std::getline(ss, item, ',')) v.push_back(parse_in(item, dims::length, where));
    if (v.size() != count || std::any_of(v.begin(), v.end(), [](double x) { return !(x > 0); }))
      throw Error(where, "needs " + std::to_string(count) + " positive length(s)",
                  count == 1 ? "write e.g. sphere:1mm" : "write e.g. ellipsoid:1.2mm,1mm,0.8mm (full axis lengths)");
    return v;
  };
  if (kind == "sphere") return sphere(lengths(1)[0]);
  if (kind == "ellipsoid") {
    const auto v = lengths(3);
    return ellipsoid({v[0], v[1], v[2]});
  }
  if (kind == "stl") {
    if (arg.empty()) throw Error(where, "no file given", "write stl:grain.stl");
    Mesh m = read_stl(arg);
    m.transform(stl_scale, Vec3{});
    return mesh(std::move(m), arg);
  }
  throw Error(where, "unknown shape '" + kind + "'", "use sphere:D, ellipsoid:A,B,C or stl:FILE");
}

bool Shell::inside(const Vec3& p) const {
  if (kind_ == Kind::Mesh) return winding_number(mesh_, p) > 0.5;
  const double s = (p.x / half_.x) * (p.x / half_.x) + (p.y / half_.y) * (p.y / half_.y) +
                   (p.z / half_.z) * (p.z / half_.z);
  return s <= 1;
}

double Shell::clearance(const Vec3& p) const {
  double d;
  if (kind_ == Kind::Mesh) {
    double d2 = 1e300;
    Feature f;
    for (const Triangle& t : mesh_.tris) d2 = std::min(d2, norm2(closest_point_on_triangle(p, t, f) - p));
    d = std::sqrt(d2);
  } else {
    d = ellipsoid_distance(half_, p);
  }
  return inside(p) ? d : -d;
}

double Shell::volume() const {
  if (kind_ == Kind::Ellipsoid) return 4.0 / 3.0 * std::numbers::pi * half_.x * half_.y * half_.z;
  double v = 0;
  for (const Triangle& t : mesh_.tris) v += dot(t.a, cross(t.b, t.c));
  return std::fabs(v) / 6.0;
}

}  // namespace emdem
