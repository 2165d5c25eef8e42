#include "emdem/geometry/stl.hpp"

#include <algorithm>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <map>
#include <sstream>
#include <tuple>

#include "emdem/core/error.hpp"
#include "emdem/util/files.hpp"

namespace emdem {

namespace {

Mesh read_ascii(const std::string& path, const std::string& text) {
  Mesh m;
  std::istringstream in(text);
  std::string word;
  std::vector<Vec3> verts;
  int line_no = 1;
  std::string line;
  while (std::getline(in, line)) {
    std::istringstream ls(line);
    if (ls >> word && word == "vertex") {
      Vec3 v;
      if (!(ls >> v.x >> v.y >> v.z))
        throw Error(path + ":" + std::to_string(line_no), "malformed vertex line", "write 'vertex x y z'");
      verts.push_back(v);
      if (verts.size() == 3) {
        m.tris.push_back({verts[0], verts[1], verts[2]});
        verts.clear();
      }
    } else if (word == "endloop" && !verts.empty()) {
      throw Error(path + ":" + std::to_string(line_no), "facet does not have exactly 3 vertices",
                  "triangulate the surface before export");
    }
    ++line_no;
  }
  return m;
}

}  // namespace

Mesh read_stl(const std::string& path) {
  std::ifstream f = open_input(path, "cannot open STL file", "check the path (relative paths are taken from the case file's folder)",
                               std::ios::binary);
  std::string data((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
  Mesh m;
  bool binary_ok = false;
  if (data.size() >= 84) {
    std::uint32_t n = 0;
    std::memcpy(&n, data.data() + 80, 4);
    binary_ok = data.size() == 84 + static_cast<std::size_t>(n) * 50;
    if (binary_ok) {
      for (std::uint32_t k = 0; k < n; ++k) {
        const char* p = data.data() + 84 + k * 50 + 12;
        float v[9];
        std::memcpy(v, p, sizeof v);
        m.tris.push_back({{v[0], v[1], v[2]}, {v[3], v[4], v[5]}, {v[6], v[7], v[8]}});
      }
    }
  }
  if (!binary_ok) {
    if (data.compare(0, 5, "solid") != 0)
      throw Error(path, "not an STL file (neither binary with a matching triangle count nor ASCII 'solid')",
                  "export the surface as STL");
    m = read_ascii(path, data);
  }
  if (m.tris.empty()) throw Error(path, "STL file holds no triangles", "export a non-empty surface");
  for (std::size_t k = 0; k < m.tris.size(); ++k) {
    const Triangle& t = m.tris[k];
    if (norm(cross(t.b - t.a, t.c - t.a)) <= 0)
      throw Error(path, "triangle " + std::to_string(k) + " is degenerate (zero area)", "repair the mesh");
  }
  return m;
}

void Mesh::require_closed(const std::string& name) const {
  if (!closed())
    throw Error(name, "the STL surface is not closed (some edge is not shared by exactly two triangles)",
                "repair the mesh so it encloses a volume, e.g. with MeshLab's 'close holes'");
}

void Mesh::bounds(Vec3& lo, Vec3& hi) const {
  lo = {1e300, 1e300, 1e300};
  hi = {-1e300, -1e300, -1e300};
  for (const Triangle& t : tris)
    for (const Vec3& v : {t.a, t.b, t.c})
      for (int k = 0; k < 3; ++k) {
        lo[k] = std::min(lo[k], v[k]);
        hi[k] = std::max(hi[k], v[k]);
      }
}

void Mesh::transform(double scale, const Vec3& shift) {
  for (Triangle& t : tris) {
    t.a = t.a * scale + shift;
    t.b = t.b * scale + shift;
    t.c = t.c * scale + shift;
  }
}

bool Mesh::closed() const {
  using Key = std::tuple<double, double, double>;
  std::map<Key, int> vid;
  auto id = [&](const Vec3& v) {
    auto it = vid.emplace(Key{v.x, v.y, v.z}, static_cast<int>(vid.size())).first;
    return it->second;
  };
  std::map<std::pair<int, int>, int> edges;
  for (const Triangle& t : tris) {
    const int a = id(t.a), b = id(t.b), c = id(t.c);
    for (auto [u, v] : {std::pair{a, b}, std::pair{b, c}, std::pair{c, a}}) ++edges[{std::min(u, v), std::max(u, v)}];
  }
  for (const auto& [e, count] : edges)
    if (count != 2) return false;
  return true;
}

// Region-based closest point (Voronoi regions of the triangle's vertices and edges).
Vec3 closest_point_on_triangle(const Vec3& p, const Triangle& t, Feature& feature) {
  const Vec3 ab = t.b - t.a, ac = t.c - t.a, ap = p - t.a;
  const double d1 = dot(ab, ap), d2 = dot(ac, ap);
  if (d1 <= 0 && d2 <= 0) { feature = Feature::Vertex; return t.a; }
  const Vec3 bp = p - t.b;
  const double d3 = dot(ab, bp), d4 = dot(ac, bp);
  if (d3 >= 0 && d4 <= d3) { feature = Feature::Vertex; return t.b; }
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0 && d1 >= 0 && d3 <= 0) { feature = Feature::Edge; return t.a + ab * (d1 / (d1 - d3)); }
  const Vec3 cp = p - t.c;
  const double d5 = dot(ab, cp), d6 = dot(ac, cp);
  if (d6 >= 0 && d5 <= d6) { feature = Feature::Vertex; return t.c; }
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0 && d2 >= 0 && d6 <= 0) { feature = Feature::Edge; return t.a + ac * (d2 / (d2 - d6)); }
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0 && (d4 - d3) >= 0 && (d5 - d6) >= 0) {
    feature = Feature::Edge;
    return t.b + (t.c - t.b) * ((d4 - d3) / ((d4 - d3) + (d5 - d6)));
  }
  const double denom = 1.0 / (va + vb + vc);
  feature = Feature::Face;
  return t.a + ab * (vb * denom) + ac * (vc * denom);
}

}  // namespace emdem
