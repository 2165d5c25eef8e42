#include "emdem/util/vtk_xml.hpp"

#include <fmt/format.h>

namespace emdem::vtk {

void data_array(std::string& s, const char* name, int comps, const std::string& values, const char* type) {
  s += fmt::format("        <DataArray type=\"{}\" Name=\"{}\" NumberOfComponents=\"{}\" format=\"ascii\">\n", type,
                   name, comps);
  s += values;
  s += "\n        </DataArray>\n";
}

std::string vec_values(const std::vector<Vec3>& v) {
  std::string s;
  s.reserve(v.size() * 60);
  for (const Vec3& a : v) s += fmt::format("{:.9g} {:.9g} {:.9g} ", a.x, a.y, a.z);
  return s;
}

std::string polydata_begin(const std::vector<Vec3>& points, const std::string& cells) {
  std::string s = "<?xml version=\"1.0\"?>\n<VTKFile type=\"PolyData\" version=\"0.1\" byte_order=\"LittleEndian\">\n"
                  "  <PolyData>\n";
  s += fmt::format("    <Piece NumberOfPoints=\"{}\" {}>\n      <Points>\n", points.size(), cells);
  data_array(s, "Points", 3, vec_values(points));
  s += "      </Points>\n";
  return s;
}

namespace {
// A cell section (Verts, Lines, Polys): its connectivity and offsets arrays.
void cell_section(std::string& s, const char* tag, const std::string& connectivity, const std::string& offsets) {
  s += fmt::format("      <{}>\n", tag);
  data_array(s, "connectivity", 1, connectivity, "Int64");
  data_array(s, "offsets", 1, offsets, "Int64");
  s += fmt::format("      </{}>\n", tag);
}
}  // namespace

void verts_section(std::string& s, std::size_t n) {
  std::string c, o;
  for (std::size_t i = 0; i < n; ++i) {
    c += fmt::format("{} ", i);
    o += fmt::format("{} ", i + 1);
  }
  cell_section(s, "Verts", c, o);
}

void polydata_end(std::string& s) { s += "    </Piece>\n  </PolyData>\n</VTKFile>\n"; }

std::string pvd(const std::vector<std::pair<double, std::string>>& items) {
  std::string s = "<?xml version=\"1.0\"?>\n<VTKFile type=\"Collection\" version=\"0.1\">\n  <Collection>\n";
  for (const auto& [t, f] : items) s += fmt::format("    <DataSet timestep=\"{:.9e}\" file=\"{}\"/>\n", t, f);
  s += "  </Collection>\n</VTKFile>\n";
  return s;
}

}  // namespace emdem::vtk

namespace emdem {

using namespace vtk;

std::string spheres_vtp(const std::vector<Vec3>& x, const std::vector<double>& radius) {
  std::string s = polydata_begin(x, fmt::format("NumberOfVerts=\"{}\"", x.size()));
  s += "      <PointData Scalars=\"radius\">\n";
  std::string v;
  for (double r : radius) v += fmt::format("{:.9g} ", r);
  data_array(s, "radius", 1, v);
  s += "      </PointData>\n";
  verts_section(s, x.size());
  polydata_end(s);
  return s;
}

std::string lines_vtp(const std::vector<Vec3>& ends, const std::vector<std::pair<const char*, std::vector<double>>>& cells) {
  const std::size_t nl = ends.size() / 2;
  std::string s = polydata_begin(ends, fmt::format("NumberOfLines=\"{}\"", nl));
  s += fmt::format("      <CellData Scalars=\"{}\">\n", cells.empty() ? "" : cells[0].first);
  for (const auto& [name, values] : cells) {
    std::string v;
    for (double x : values) v += fmt::format("{:.9g} ", x);
    data_array(s, name, 1, v);
  }
  s += "      </CellData>\n";
  std::string c, o;
  for (std::size_t k = 0; k < nl; ++k) {
    c += fmt::format("{} {} ", 2 * k, 2 * k + 1);
    o += fmt::format("{} ", 2 * (k + 1));
  }
  cell_section(s, "Lines", c, o);
  polydata_end(s);
  return s;
}

std::string triangles_vtp(const std::vector<Vec3>& pts, const std::vector<std::array<int, 3>>& tris,
                          const char* name, const std::vector<int>& values) {
  std::string s = polydata_begin(pts, fmt::format("NumberOfPolys=\"{}\"", tris.size()));
  s += fmt::format("      <CellData Scalars=\"{}\">\n", name);
  {
    std::string v;
    for (int o : values) v += fmt::format("{} ", o);
    data_array(s, name, 1, v, "Int32");
  }
  s += "      </CellData>\n";
  std::string c, o;
  for (std::size_t k = 0; k < tris.size(); ++k) {
    c += fmt::format("{} {} {} ", tris[k][0], tris[k][1], tris[k][2]);
    o += fmt::format("{} ", 3 * (k + 1));
  }
  cell_section(s, "Polys", c, o);
  polydata_end(s);
  return s;
}

}  // namespace emdem
