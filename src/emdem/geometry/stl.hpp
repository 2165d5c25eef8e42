// Triangle meshes from ASCII or binary STL, and triangle closest-point queries.
#pragma once
#include <string>
#include <vector>

#include "emdem/core/vec3.hpp"

namespace emdem {

struct Triangle {
  Vec3 a, b, c;
};

struct Mesh {
  std::vector<Triangle> tris;
  // Every edge shared by exactly two triangles (with opposite orientation not required).
  bool closed() const;
  // Throws Error(name, ...) with the repair to make when the mesh is not closed.
  void require_closed(const std::string& name) const;
  // Axis-aligned bounding box of the vertices.
  void bounds(Vec3& lo, Vec3& hi) const;
  // Every vertex v becomes v * scale + shift (0.001 for an STL in mm; recentring).
  void transform(double scale, const Vec3& shift);
};

// Reads an STL file (ASCII "solid ..." or binary); throws Error naming the file on failure.
Mesh read_stl(const std::string& path);

enum class Feature { Face, Edge, Vertex };

// Closest point on triangle t to p, with the feature it lies on.
Vec3 closest_point_on_triangle(const Vec3& p, const Triangle& t, Feature& feature);

}  // namespace emdem
