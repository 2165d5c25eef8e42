// VTK XML PolyData text (ParaView): points with per-point arrays, vertex, line and polygon
// cells, and .pvd collections of snapshots in time.
#pragma once
#include <array>
#include <string>
#include <utility>
#include <vector>

#include "emdem/core/vec3.hpp"

namespace emdem::vtk {

// One <DataArray> element holding `values` (already formatted, space-separated).
void data_array(std::string& s, const char* name, int comps, const std::string& values, const char* type = "Float64");
std::string vec_values(const std::vector<Vec3>& v);
// Start of a PolyData piece: the header, the Piece element with its cell count (`cells` is
// e.g. "NumberOfVerts=\"12\"") and the points.
std::string polydata_begin(const std::vector<Vec3>& points, const std::string& cells);
// The <Verts> section of n points, one vertex cell each.
void verts_section(std::string& s, std::size_t n);
// Closes what polydata_begin opened.
void polydata_end(std::string& s);
// A .pvd collection: (time, file) per snapshot.
std::string pvd(const std::vector<std::pair<double, std::string>>& items);

}  // namespace emdem::vtk

namespace emdem {

// Spheres as points with a radius array (Glyph them in ParaView).
std::string spheres_vtp(const std::vector<Vec3>& x, const std::vector<double>& radius);
// Line segments (consecutive point pairs) with one value per segment and per named array.
std::string lines_vtp(const std::vector<Vec3>& ends, const std::vector<std::pair<const char*, std::vector<double>>>& cells);
// Triangles with an integer array per triangle (e.g. the wall each belongs to).
std::string triangles_vtp(const std::vector<Vec3>& pts, const std::vector<std::array<int, 3>>& tris,
                          const char* name, const std::vector<int>& values);

}  // namespace emdem
