#include "emdem/util/vtk_xml.hpp"

#include <cstring>

#include <zlib.h>

#include <fmt/format.h>

namespace emdem::vtk {

void PolyData::add(Section s, Array a) { arrays_[s].push_back(std::move(a)); }

namespace {
// `raw` as VTK's zlib-compressed appended array: the header (block count, block size, size of
// the last block, each block's compressed size; UInt64) and then the compressed blocks.
void append_compressed(std::string& out, const std::string& raw) {
  constexpr std::size_t kBlock = 1 << 16;
  const std::size_t blocks = (raw.size() + kBlock - 1) / kBlock;
  std::vector<std::uint64_t> head{blocks, kBlock, blocks ? raw.size() - (blocks - 1) * kBlock : 0};
  std::string data;
  std::vector<unsigned char> buf(compressBound(kBlock));
  for (std::size_t b = 0; b < blocks; ++b) {
    const std::size_t n = std::min(kBlock, raw.size() - b * kBlock);
    uLongf len = static_cast<uLongf>(buf.size());
    compress2(buf.data(), &len, reinterpret_cast<const Bytef*>(raw.data() + b * kBlock), static_cast<uLong>(n), 1);
    head.push_back(len);
    data.append(reinterpret_cast<const char*>(buf.data()), len);
  }
  out.append(reinterpret_cast<const char*>(head.data()), head.size() * sizeof(std::uint64_t));
  out += data;
}
}  // namespace

void PolyData::points(const std::vector<Vec3>& x) {
  n_points_ = x.size();
  Array a{"Points", Type::F64, 3, {}, {}};
  a.f.reserve(3 * x.size());
  for (const Vec3& p : x) a.f.insert(a.f.end(), {p.x, p.y, p.z});
  add(kPoints, std::move(a));
}

namespace {
// connectivity 0, 1, ..., n * per - 1 and offsets per, 2 per, ..., in cells of `per` points
void sequential_cells(std::size_t n, std::size_t per, std::vector<std::int64_t>& conn, std::vector<std::int64_t>& off) {
  conn.resize(n * per);
  off.resize(n);
  for (std::size_t k = 0; k < n * per; ++k) conn[k] = static_cast<std::int64_t>(k);
  for (std::size_t k = 0; k < n; ++k) off[k] = static_cast<std::int64_t>((k + 1) * per);
}
}  // namespace

void PolyData::sequential(int section, std::size_t n, std::size_t per) {
  n_cells_ = n;
  Array c{"connectivity", Type::I64, 1, {}, {}}, o{"offsets", Type::I64, 1, {}, {}};
  sequential_cells(n, per, c.i, o.i);
  add(static_cast<Section>(section), std::move(c));
  add(static_cast<Section>(section), std::move(o));
}

void PolyData::verts(std::size_t n) { sequential(kVerts, n, 1); }
void PolyData::lines(std::size_t n) { sequential(kLines, n, 2); }

void PolyData::polys(const std::vector<std::array<int, 3>>& tris) {
  n_cells_ = tris.size();
  Array c{"connectivity", Type::I64, 1, {}, {}}, o{"offsets", Type::I64, 1, {}, {}};
  for (std::size_t k = 0; k < tris.size(); ++k) {
    c.i.insert(c.i.end(), {tris[k][0], tris[k][1], tris[k][2]});
    o.i.push_back(static_cast<std::int64_t>(3 * (k + 1)));
  }
  add(kPolys, std::move(c));
  add(kPolys, std::move(o));
}

void PolyData::point_data(const char* name, const std::vector<double>& v) { add(kPointData, {name, Type::F64, 1, v, {}}); }
void PolyData::point_data(const char* name, const std::vector<Vec3>& v) {
  Array a{name, Type::F64, 3, {}, {}};
  a.f.reserve(3 * v.size());
  for (const Vec3& p : v) a.f.insert(a.f.end(), {p.x, p.y, p.z});
  add(kPointData, std::move(a));
}
void PolyData::point_data(const char* name, const std::vector<std::int64_t>& v) { add(kPointData, {name, Type::I64, 1, {}, v}); }
void PolyData::point_data(const char* name, const std::vector<int>& v) {
  add(kPointData, {name, Type::I32, 1, {}, std::vector<std::int64_t>(v.begin(), v.end())});
}
void PolyData::point_data(const char* name, const std::vector<std::uint8_t>& v) {
  add(kPointData, {name, Type::U8, 1, {}, std::vector<std::int64_t>(v.begin(), v.end())});
}
void PolyData::cell_data(const char* name, const std::vector<double>& v) { add(kCellData, {name, Type::F64, 1, v, {}}); }
void PolyData::cell_data(const char* name, const std::vector<int>& v) {
  add(kCellData, {name, Type::I32, 1, {}, std::vector<std::int64_t>(v.begin(), v.end())});
}

std::string PolyData::str() const {
  const bool bin = format_ == Format::Binary;
  std::string xml = fmt::format("<?xml version=\"1.0\"?>\n<VTKFile type=\"PolyData\" version=\"1.0\" "
                                "byte_order=\"LittleEndian\" header_type=\"UInt64\"{}>\n  <PolyData>\n",
                                bin ? " compressor=\"vtkZLibDataCompressor\"" : "");
  const char* cell_tag = !arrays_[kLines].empty() ? "NumberOfLines" : !arrays_[kPolys].empty() ? "NumberOfPolys" : "NumberOfVerts";
  xml += fmt::format("    <Piece NumberOfPoints=\"{}\" {}=\"{}\">\n", n_points_, cell_tag, n_cells_);
  std::string blob;  // the appended data
  auto type_name = [&](Type t) {
    switch (t) {
      case Type::F64: return bin ? "Float32" : "Float64";
      case Type::I64: return "Int64";
      case Type::I32: return "Int32";
      case Type::U8: return "UInt8";
    }
    return "Float64";
  };
  auto write_array = [&](const Array& a) {
    if (bin) {
      xml += fmt::format("        <DataArray type=\"{}\" Name=\"{}\" NumberOfComponents=\"{}\" format=\"appended\" "
                         "offset=\"{}\"/>\n",
                         type_name(a.type), a.name, a.comps, blob.size());
      std::string raw;
      auto put = [&](const void* p, std::size_t n) { raw.append(static_cast<const char*>(p), n); };
      if (a.type == Type::F64) {
        for (double x : a.f) {
          const float v = static_cast<float>(x);
          put(&v, sizeof v);
        }
      } else {
        for (std::int64_t x : a.i) {
          if (a.type == Type::I64) put(&x, 8);
          else if (a.type == Type::I32) {
            const std::int32_t v = static_cast<std::int32_t>(x);
            put(&v, 4);
          } else {
            const std::uint8_t v = static_cast<std::uint8_t>(x);
            put(&v, 1);
          }
        }
      }
      append_compressed(blob, raw);
      return;
    }
    xml += fmt::format("        <DataArray type=\"{}\" Name=\"{}\" NumberOfComponents=\"{}\" format=\"ascii\">\n",
                       type_name(a.type), a.name, a.comps);
    if (a.type == Type::F64)
      for (double x : a.f) xml += fmt::format("{:.9g} ", x);
    else
      for (std::int64_t x : a.i) xml += fmt::format("{} ", x);
    xml += "\n        </DataArray>\n";
  };
  auto section = [&](Section s, const char* tag, const char* attrs = "") {
    xml += fmt::format("      <{}{}>\n", tag, attrs);
    for (const Array& a : arrays_[s]) write_array(a);
    xml += fmt::format("      </{}>\n", tag);
  };
  section(kPoints, "Points");
  if (!arrays_[kPointData].empty()) section(kPointData, "PointData");
  if (!arrays_[kCellData].empty()) section(kCellData, "CellData");
  if (!arrays_[kVerts].empty()) section(kVerts, "Verts");
  if (!arrays_[kLines].empty()) section(kLines, "Lines");
  if (!arrays_[kPolys].empty()) section(kPolys, "Polys");
  xml += "    </Piece>\n  </PolyData>\n";
  if (bin) {
    xml += "  <AppendedData encoding=\"raw\">\n   _";
    xml += blob;
    xml += "\n  </AppendedData>\n";
  }
  xml += "</VTKFile>\n";
  return xml;
}

std::string pvd(const std::vector<std::pair<double, std::string>>& items) {
  std::string s = "<?xml version=\"1.0\"?>\n<VTKFile type=\"Collection\" version=\"0.1\">\n  <Collection>\n";
  for (const auto& [t, f] : items) s += fmt::format("    <DataSet timestep=\"{:.9e}\" file=\"{}\"/>\n", t, f);
  s += "  </Collection>\n</VTKFile>\n";
  return s;
}

}  // namespace emdem::vtk

namespace emdem {

using vtk::PolyData;

std::string spheres_vtp(const std::vector<Vec3>& x, const std::vector<double>& radius, vtk::Format f) {
  PolyData pd(f);
  pd.points(x);
  pd.point_data("radius", radius);
  pd.verts(x.size());
  return pd.str();
}

std::string lines_vtp(const std::vector<Vec3>& ends, const std::vector<std::pair<const char*, std::vector<double>>>& cells,
                      vtk::Format f) {
  PolyData pd(f);
  pd.points(ends);
  for (const auto& [name, values] : cells) pd.cell_data(name, values);
  pd.lines(ends.size() / 2);
  return pd.str();
}

std::string triangles_vtp(const std::vector<Vec3>& pts, const std::vector<std::array<int, 3>>& tris, const char* name,
                          const std::vector<int>& values, vtk::Format f) {
  PolyData pd(f);
  pd.points(pts);
  pd.cell_data(name, values);
  pd.polys(tris);
  return pd.str();
}

}  // namespace emdem
