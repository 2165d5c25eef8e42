#include "emdem/pack/cluster.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <fstream>
#include <numbers>

#include "emdem/core/error.hpp"
#include "emdem/util/files.hpp"
#include "emdem/util/csv.hpp"
#include "emdem/util/particle_files.hpp"

namespace emdem {

std::vector<Fragment> fill_ellipsoid(const Vec3& axes, double frag) {
  const double r = 0.5 * frag;
  const Vec3 semi{0.5 * axes.x - r, 0.5 * axes.y - r, 0.5 * axes.z - r};
  std::vector<Fragment> out;
  if (semi.x <= 0 || semi.y <= 0 || semi.z <= 0) {
    out.push_back({{}, r});
    return out;
  }
  const int n[3] = {static_cast<int>(semi.x / frag) + 1, static_cast<int>(semi.y / frag) + 1,
                    static_cast<int>(semi.z / frag) + 1};
  for (int k = -n[2]; k <= n[2]; ++k)
    for (int j = -n[1]; j <= n[1]; ++j)
      for (int i = -n[0]; i <= n[0]; ++i) {
        const Vec3 x{i * frag, j * frag, k * frag};
        const double q = (x.x * x.x) / (semi.x * semi.x) + (x.y * x.y) / (semi.y * semi.y) + (x.z * x.z) / (semi.z * semi.z);
        if (q <= 1.0 + 1e-12) out.push_back({x, r});
      }
  return out;
}

double winding_number(const Mesh& mesh, const Vec3& p) {
  // sum of the signed solid angles of the triangles seen from p (Van Oosterom & Strackee)
  double omega = 0;
  for (const Triangle& t : mesh.tris) {
    const Vec3 a = t.a - p, b = t.b - p, c = t.c - p;
    const double la = norm(a), lb = norm(b), lc = norm(c);
    const double num = dot(a, cross(b, c));
    const double den = la * lb * lc + dot(a, b) * lc + dot(a, c) * lb + dot(b, c) * la;
    omega += 2 * std::atan2(num, den);
  }
  return omega / (4 * std::numbers::pi);
}

std::vector<Fragment> fill_mesh(const Mesh& mesh, double frag, const std::string& name) {
  mesh.require_closed(name);
  Vec3 lo, hi;
  mesh.bounds(lo, hi);
  const Vec3 centre = (lo + hi) * 0.5;
  const double r = 0.5 * frag;
  int n[3];
  for (int k = 0; k < 3; ++k) n[k] = static_cast<int>((hi[k] - lo[k]) / (2 * frag)) + 1;
  std::vector<Fragment> out;
  for (int k = -n[2]; k <= n[2]; ++k)
    for (int j = -n[1]; j <= n[1]; ++j)
      for (int i = -n[0]; i <= n[0]; ++i) {
        const Vec3 x = centre + Vec3{i * frag, j * frag, k * frag};
        if (winding_number(mesh, x) < 0.5) continue;
        bool clear = true;
        for (const Triangle& t : mesh.tris) {
          Feature f;
          if (norm2(closest_point_on_triangle(x, t, f) - x) < r * r * (1 - 1e-9)) {  // touching counts as inside
            clear = false;
            break;
          }
        }
        if (clear) out.push_back({x - centre, r});
      }
  if (out.empty()) throw Error(name, "no fragment fits inside the mesh", "use smaller fragments or check the STL scale");
  return out;
}

std::vector<Fragment> read_cluster_csv(const std::string& path, double scale) {
  std::vector<Fragment> out;
  for (const auto& rec : read_particle_csv(path, scale)) out.push_back({rec.x, rec.radius});
  return out;
}

FragmentPairs read_fragment_pairs_csv(const std::string& path, std::size_t count) {
  std::ifstream f = open_input(path, "cannot open the bond pairs file", "check the path (relative to the case file)");
  std::string line;
  std::getline(f, line);
  if (line.rfind("i,j", 0) != 0) throw Error(path + ":1", "header must be i,j", "write the pairs as emdem pack does (OUT_bonds.csv)");
  FragmentPairs out;
  int ln = 1;
  while (std::getline(f, line)) {
    ++ln;
    if (line.find_first_not_of(" \t\r") == std::string::npos || line[0] == '#') continue;
    const std::string where = path + ":" + std::to_string(ln);
    const auto c = split_fields(line);
    const double x = c.size() == 2 ? parse_number(c[0], where) : -1, y = c.size() == 2 ? parse_number(c[1], where) : -1;
    const long long a = static_cast<long long>(x), b = static_cast<long long>(y);
    if (a != x || b != y || a < 0 || b < 0 || a == b || static_cast<std::size_t>(std::max(a, b)) >= count)
      throw Error(where, "expected two different fragment rows below " + std::to_string(count),
                  "give 0-based rows of the cluster file, e.g. 3,17");
    out.emplace_back(static_cast<std::uint32_t>(std::min(a, b)), static_cast<std::uint32_t>(std::max(a, b)));
  }
  return out;
}

double bounding_radius(const std::vector<Fragment>& t) {
  double b = 0;
  for (const auto& f : t) b = std::max(b, norm(f.x) + f.r);
  return b;
}

Vec3 Rotation::operator()(const Vec3& v) const {
  return {m[0][0] * v.x + m[0][1] * v.y + m[0][2] * v.z, m[1][0] * v.x + m[1][1] * v.y + m[1][2] * v.z,
          m[2][0] * v.x + m[2][1] * v.y + m[2][2] * v.z};
}

Rotation Rotation::random(Rng& rng) {
  const double u1 = rng.uniform(), u2 = rng.uniform(), u3 = rng.uniform();
  const double a = std::sqrt(1 - u1), b = std::sqrt(u1);
  const double w = a * std::sin(2 * std::numbers::pi * u2), x = a * std::cos(2 * std::numbers::pi * u2);
  const double y = b * std::sin(2 * std::numbers::pi * u3), z = b * std::cos(2 * std::numbers::pi * u3);
  Rotation r;
  r.m[0][0] = 1 - 2 * (y * y + z * z); r.m[0][1] = 2 * (x * y - z * w);     r.m[0][2] = 2 * (x * z + y * w);
  r.m[1][0] = 2 * (x * y + z * w);     r.m[1][1] = 1 - 2 * (x * x + z * z); r.m[1][2] = 2 * (y * z - x * w);
  r.m[2][0] = 2 * (x * z - y * w);     r.m[2][1] = 2 * (y * z + x * w);     r.m[2][2] = 1 - 2 * (x * x + y * y);
  return r;
}

void form_cluster_bonds(const Particles& p, std::size_t first, std::size_t count, std::uint16_t param_index,
                        const BondParams& bp, Bonds& bonds, const FragmentPairs* pairs) {
  if (pairs) {
    for (const auto& [a, b] : *pairs) {
      const std::size_t i = first + a, j = first + b;
      bonds.add(p.id[i], p.id[j], bp.lambda * std::min(p.r[i], p.r[j]), param_index);
    }
    return;
  }
  if (count < 2) return;
  // The fragments in cubic cells of the largest reach (a bonded pair lies in the same or in
  // adjacent cells), sorted by cell; the pairs found are bonded in the order of the plain
  // double loop over (i, j > i), so the bond list is the same as that loop would make.
  double rmax = 0;
  Vec3 lo = p.x[first];
  for (std::size_t i = first; i < first + count; ++i) {
    rmax = std::max(rmax, p.r[i]);
    for (int a = 0; a < 3; ++a) lo[a] = std::min(lo[a], p.x[i][a]);
  }
  const double cell = 2 * bp.contact_factor * rmax;
  using Cell = std::array<std::int64_t, 3>;
  auto cell_of = [&](std::size_t i) {
    Cell c;
    for (int a = 0; a < 3; ++a) c[a] = static_cast<std::int64_t>(std::floor((p.x[i][a] - lo[a]) / cell));
    return c;
  };
  std::vector<std::pair<Cell, std::uint32_t>> binned(count);
  for (std::size_t k = 0; k < count; ++k) binned[k] = {cell_of(first + k), static_cast<std::uint32_t>(first + k)};
  std::sort(binned.begin(), binned.end());
  std::vector<std::pair<std::uint32_t, std::uint32_t>> found;
  for (std::size_t i = first; i < first + count; ++i) {
    const Cell c = cell_of(i);
    for (std::int64_t dx = -1; dx <= 1; ++dx)
      for (std::int64_t dy = -1; dy <= 1; ++dy)
        for (std::int64_t dz = -1; dz <= 1; ++dz) {
          const Cell n{c[0] + dx, c[1] + dy, c[2] + dz};
          auto it = std::lower_bound(binned.begin(), binned.end(), std::make_pair(n, std::uint32_t{0}));
          for (; it != binned.end() && it->first == n; ++it) {
            const std::size_t j = it->second;
            if (j <= i) continue;
            const double reach = bp.contact_factor * (p.r[i] + p.r[j]);
            if (norm2(p.x[i] - p.x[j]) <= reach * reach) found.emplace_back(i, j);
          }
        }
  }
  std::sort(found.begin(), found.end());
  for (const auto& [i, j] : found) bonds.add(p.id[i], p.id[j], bp.lambda * std::min(p.r[i], p.r[j]), param_index);
}

}  // namespace emdem
