// VTK XML PolyData (ParaView): points with per-point and per-cell arrays, vertex, line and
// polygon cells, written as text or as appended raw binary; and .pvd collections of snapshots
// in time.
#pragma once
#include <array>
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "emdem/core/vec3.hpp"

namespace emdem::vtk {

// Binary: one <AppendedData encoding="raw"> block, each array zlib-compressed in VTK's block
// layout (vtkZLibDataCompressor, UInt64 headers), floating-point data as Float32 (snapshots are
// for viewing; checkpoints hold the exact state).
// Ascii: every value as text, floating point to 9 significant digits.
enum class Format { Ascii, Binary };

class PolyData {
 public:
  explicit PolyData(Format f) : format_(f) {}
  void points(const std::vector<Vec3>& x);
  // One cell per point, per consecutive pair of points, or per triangle.
  void verts(std::size_t n);
  void lines(std::size_t n);
  void polys(const std::vector<std::array<int, 3>>& tris);
  void point_data(const char* name, const std::vector<double>& v);
  void point_data(const char* name, const std::vector<Vec3>& v);
  void point_data(const char* name, const std::vector<std::int64_t>& v);
  void point_data(const char* name, const std::vector<int>& v);
  void point_data(const char* name, const std::vector<std::uint8_t>& v);
  void cell_data(const char* name, const std::vector<double>& v);
  void cell_data(const char* name, const std::vector<int>& v);
  std::string str() const;

 private:
  enum class Type { F64, I64, I32, U8 };
  struct Array {
    std::string name;
    Type type;
    int comps;
    std::vector<double> f;        // F64 values (written as Float32 in binary)
    std::vector<std::int64_t> i;  // integer values
  };
  enum Section { kPoints, kPointData, kCellData, kVerts, kLines, kPolys, kSections };
  void add(Section s, Array a);
  void sequential(int section, std::size_t n, std::size_t per);  // cells of `per` consecutive points
  Format format_;
  std::size_t n_points_ = 0, n_cells_ = 0;
  std::vector<Array> arrays_[kSections];
};

// A .pvd collection: (time, file) per snapshot.
std::string pvd(const std::vector<std::pair<double, std::string>>& items);

}  // namespace emdem::vtk

namespace emdem {

// Spheres as points with a radius array (Glyph them in ParaView).
std::string spheres_vtp(const std::vector<Vec3>& x, const std::vector<double>& radius,
                        vtk::Format f = vtk::Format::Ascii);
// Line segments (consecutive point pairs) with one value per segment and per named array.
std::string lines_vtp(const std::vector<Vec3>& ends, const std::vector<std::pair<const char*, std::vector<double>>>& cells,
                      vtk::Format f = vtk::Format::Ascii);
// Triangles with an integer array per triangle (e.g. the wall each belongs to).
std::string triangles_vtp(const std::vector<Vec3>& pts, const std::vector<std::array<int, 3>>& tris,
                          const char* name, const std::vector<int>& values, vtk::Format f = vtk::Format::Ascii);

}  // namespace emdem
