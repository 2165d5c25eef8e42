#include "emdem/io/output.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <sstream>
#include <unordered_map>

#include <fcntl.h>
#include <unistd.h>

#include <fmt/format.h>

#include "emdem/core/error.hpp"

namespace emdem {

namespace fs = std::filesystem;

void atomic_write(const std::string& path, const std::function<void(std::ostream&)>& fill) {
  const std::string tmp = path + ".tmp";
  {
    std::ofstream f(tmp, std::ios::binary | std::ios::trunc);
    if (!f) throw Error(path, "cannot write output file", "check that the output directory is writable");
    fill(f);
    f.flush();
    if (!f) throw Error(path, "write failed", "check free disk space");
  }
  if (std::rename(tmp.c_str(), path.c_str()) != 0)
    throw Error(path, std::string("cannot rename temporary file: ") + std::strerror(errno), "check permissions");
}

void atomic_write(const std::string& path, const std::string& content) {
  atomic_write(path, [&](std::ostream& f) { f.write(content.data(), static_cast<std::streamsize>(content.size())); });
}

// ---------------------------------------------------------------------------------- series

SeriesWriter::SeriesWriter(std::string path, const World& w, bool electric)
    : path_(std::move(path)), electric_(electric) {
  header_ = "time_s,step,kinetic_energy_J,translational_energy_J,contacts,pair_contacts,wall_contacts,particles";
  for (const Wall& wl : w.walls) {
    for (const char* c : {"fx_N", "fy_N", "fz_N", "tx_Nm", "ty_Nm", "tz_Nm", "dx_m", "dy_m", "dz_m"})
      header_ += "," + wl.name + "_" + c;
  }
  bonded_ = w.bonds.size() > 0;
  if (bonded_) header_ += ",bonds,broken_bonds,fragments";
  if (electric_) header_ += ",resistance_ohm,current_A,voltage_V,conducting_particles,branches,kirchhoff_error";
  header_ += "\n";
}

void SeriesWriter::open(bool resume, std::int64_t up_to_step) {
  std::string content = header_;
  if (resume) {
    std::ifstream f(path_);
    std::string line;
    bool first = true;
    while (std::getline(f, line)) {
      if (first) { first = false; continue; }
      const auto c1 = line.find(',');
      if (c1 == std::string::npos) continue;
      const auto c2 = line.find(',', c1 + 1);
      const long long st = std::atoll(line.substr(c1 + 1, c2 - c1 - 1).c_str());
      if (st <= up_to_step && line.size() > 0) content += line + "\n";
    }
  }
  atomic_write(path_, content);
}

void SeriesWriter::write(const World& w, const Stepper& s, const NetworkResult* net) {
  const std::size_t pc = s.pair_contacts(), wcn = s.wall_contacts();
  std::string row = fmt::format("{:.9e},{},{:.9e},{:.9e},{},{},{},{}", w.time, w.step, s.kinetic_energy(),
                                s.translational_energy(), pc + wcn, pc,
                                wcn, w.p.size());
  for (const Wall& wl : w.walls)
    row += fmt::format(",{:.9e},{:.9e},{:.9e},{:.9e},{:.9e},{:.9e},{:.9e},{:.9e},{:.9e}", wl.force.x, wl.force.y,
                       wl.force.z, wl.torque.x, wl.torque.y, wl.torque.z, wl.disp.x, wl.disp.y, wl.disp.z);
  if (bonded_) {
    const std::size_t broken = w.bonds.broken_count();
    row += fmt::format(",{},{},{}", w.bonds.size() - broken, broken, count_fragments(w.bonds, s.bond_index, w.p));
  }
  if (electric_) {
    if (net && net->solved)
      row += fmt::format(",{:.12e},{:.12e},{:.12e},{},{},{:.3e}", net->resistance, net->current, net->voltage, net->active,
                         net->branches.size(), net->kirchhoff_error);
    else
      row += ",nan,nan,nan,0,0,nan";
  }
  row += "\n";
  const int fd = ::open(path_.c_str(), O_WRONLY | O_APPEND);
  if (fd < 0) throw Error(path_, "cannot append to series file", "check the output directory");
  const ssize_t n = ::write(fd, row.data(), row.size());  // one write: a row is complete or absent
  ::close(fd);
  if (n != static_cast<ssize_t>(row.size())) throw Error(path_, "short write", "check free disk space");
}

// ------------------------------------------------------------------------------------- VTK

namespace {

void data_array(std::string& s, const char* name, int comps, const std::string& values, const char* type = "Float64") {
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

// Start of a PolyData piece: the header, the Piece element with its cell count (`cells` is
// e.g. "NumberOfVerts=\"12\"") and the points.
std::string polydata_begin(const std::vector<Vec3>& points, const std::string& cells) {
  std::string s = "<?xml version=\"1.0\"?>\n<VTKFile type=\"PolyData\" version=\"0.1\" byte_order=\"LittleEndian\">\n"
                  "  <PolyData>\n";
  s += fmt::format("    <Piece NumberOfPoints=\"{}\" {}>\n      <Points>\n", points.size(), cells);
  data_array(s, "Points", 3, vec_values(points));
  s += "      </Points>\n";
  return s;
}

// Triangulated surface of each wall in its current pose, for display.
void wall_surface(const Wall& w, const Domain& d, std::vector<Vec3>& pts, std::vector<std::array<int, 3>>& tris) {
  const double size = norm(d.length());
  const Vec3 centre = (d.lo + d.hi) * 0.5;
  auto basis = [](const Vec3& n, Vec3& u, Vec3& v) {
    u = normalized(std::fabs(n.x) < 0.9 ? cross(n, {1, 0, 0}) : cross(n, {0, 1, 0}));
    v = cross(n, u);
  };
  auto add = [&](const Vec3& p) {
    pts.push_back(w.to_world(p));
    return static_cast<int>(pts.size()) - 1;
  };
  constexpr int seg = 48;
  Vec3 u, v;
  switch (w.type) {
    case WallType::Plane: {
      basis(w.normal, u, v);
      const Vec3 o = w.point + (centre - w.point) - w.normal * dot(centre - w.point, w.normal);
      const double h = 0.5 * size;
      const int a = add(o - u * h - v * h), b = add(o + u * h - v * h), c = add(o + u * h + v * h), e = add(o - u * h + v * h);
      tris.push_back({a, b, c});
      tris.push_back({a, c, e});
      break;
    }
    case WallType::Cylinder: {
      basis(w.normal, u, v);
      const double lo = std::max(w.lo, -size), hi = std::min(w.hi, size);
      for (int k = 0; k < seg; ++k) {
        const double t0 = 2 * std::numbers::pi * k / seg, t1 = 2 * std::numbers::pi * (k + 1) / seg;
        const Vec3 r0 = (u * std::cos(t0) + v * std::sin(t0)) * w.radius, r1 = (u * std::cos(t1) + v * std::sin(t1)) * w.radius;
        const int a = add(w.point + w.normal * lo + r0), b = add(w.point + w.normal * lo + r1);
        const int c = add(w.point + w.normal * hi + r1), e = add(w.point + w.normal * hi + r0);
        tris.push_back({a, b, c});
        tris.push_back({a, c, e});
      }
      break;
    }
    case WallType::Annulus: {
      basis(w.normal, u, v);
      for (int k = 0; k < seg; ++k) {
        const double t0 = 2 * std::numbers::pi * k / seg, t1 = 2 * std::numbers::pi * (k + 1) / seg;
        const Vec3 e0 = u * std::cos(t0) + v * std::sin(t0), e1 = u * std::cos(t1) + v * std::sin(t1);
        const int a = add(w.point + e0 * w.r_in), b = add(w.point + e1 * w.r_in);
        const int c = add(w.point + e1 * w.r_out), e = add(w.point + e0 * w.r_out);
        tris.push_back({a, b, c});
        tris.push_back({a, c, e});
      }
      break;
    }
    case WallType::Mesh:
      for (const Triangle& t : w.mesh.tris) {
        const int a = add(t.a), b = add(t.b), c = add(t.c);
        tris.push_back({a, b, c});
      }
      break;
  }
}

std::string pvd(const std::vector<std::pair<double, std::string>>& items) {
  std::string s = "<?xml version=\"1.0\"?>\n<VTKFile type=\"Collection\" version=\"0.1\">\n  <Collection>\n";
  for (const auto& [t, f] : items) s += fmt::format("    <DataSet timestep=\"{:.9e}\" file=\"{}\"/>\n", t, f);
  s += "  </Collection>\n</VTKFile>\n";
  return s;
}

}  // namespace

std::string lines_vtp(const std::vector<Vec3>& ends, const std::vector<std::pair<const char*, std::vector<double>>>& cells) {
  const std::size_t nl = ends.size() / 2;
  std::string s = polydata_begin(ends, fmt::format("NumberOfLines=\"{}\"", nl));
  s += fmt::format("      <CellData Scalars=\"{}\">\n", cells.empty() ? "" : cells[0].first);
  for (const auto& [name, values] : cells) {
    std::string v;
    for (double x : values) v += fmt::format("{:.9g} ", x);
    data_array(s, name, 1, v);
  }
  s += "      </CellData>\n      <Lines>\n";
  std::string c, o;
  for (std::size_t k = 0; k < nl; ++k) {
    c += fmt::format("{} {} ", 2 * k, 2 * k + 1);
    o += fmt::format("{} ", 2 * (k + 1));
  }
  data_array(s, "connectivity", 1, c, "Int64");
  data_array(s, "offsets", 1, o, "Int64");
  s += "      </Lines>\n    </Piece>\n  </PolyData>\n</VTKFile>\n";
  return s;
}

namespace {

// The <Verts> section of n points, one vertex cell each.
void verts_section(std::string& s, std::size_t n) {
  s += "      <Verts>\n";
  std::string c, o;
  for (std::size_t i = 0; i < n; ++i) {
    c += fmt::format("{} ", i);
    o += fmt::format("{} ", i + 1);
  }
  data_array(s, "connectivity", 1, c, "Int64");
  data_array(s, "offsets", 1, o, "Int64");
  s += "      </Verts>\n";
}

}  // namespace

void write_particles_csv(const std::string& path, const World& w) {
  std::string s = "x,y,z,radius,material\n";
  s.reserve(w.p.size() * 64);
  for (std::size_t i = 0; i < w.p.size(); ++i)
    s += fmt::format("{:.12g},{:.12g},{:.12g},{:.12g},{}\n", w.p.x[i].x, w.p.x[i].y, w.p.x[i].z, w.p.r[i],
                     w.materials[w.p.mat[i]].name);
  atomic_write(path, s);
}

std::string spheres_vtp(const std::vector<Vec3>& x, const std::vector<double>& radius) {
  std::string s = polydata_begin(x, fmt::format("NumberOfVerts=\"{}\"", x.size()));
  s += "      <PointData Scalars=\"radius\">\n";
  std::string v;
  for (double r : radius) v += fmt::format("{:.9g} ", r);
  data_array(s, "radius", 1, v);
  s += "      </PointData>\n";
  verts_section(s, x.size());
  s += "    </Piece>\n  </PolyData>\n</VTKFile>\n";
  return s;
}

void VtkWriter::write(const World& w, std::int64_t index, const NetworkResult* net) {
  const Particles& p = w.p;
  const std::size_t n = p.size();
  std::string s = polydata_begin(p.x, fmt::format("NumberOfVerts=\"{}\"", n));
  s += "      <PointData Scalars=\"radius\" Vectors=\"velocity\">\n";
  {
    std::string v;
    for (double r : p.r) v += fmt::format("{:.9g} ", r);
    data_array(s, "radius", 1, v);
    v.clear();
    for (auto id : p.id) v += fmt::format("{} ", id);
    data_array(s, "id", 1, v, "Int64");
    v.clear();
    for (int m : p.mat) v += fmt::format("{} ", m);
    data_array(s, "material", 1, v, "Int32");
    v.clear();
    for (int c : p.cluster) v += fmt::format("{} ", c);
    data_array(s, "cluster", 1, v, "Int32");
  }
  data_array(s, "velocity", 3, vec_values(p.v));
  data_array(s, "angular_velocity", 3, vec_values(p.w));
  data_array(s, "force", 3, vec_values(p.f));
  if (net && net->solved) {
    std::string v;
    for (double x : net->potential) v += fmt::format("{:.12g} ", x);
    data_array(s, "potential_V", 1, v);
    v.clear();
    for (double x : net->particle_current) v += fmt::format("{:.9g} ", x);
    data_array(s, "current_A", 1, v);
    v.clear();
    for (auto x : net->electroactive) v += fmt::format("{} ", static_cast<int>(x));
    data_array(s, "electroactive", 1, v, "UInt8");
  }
  s += "      </PointData>\n";
  verts_section(s, n);
  s += "    </Piece>\n  </PolyData>\n</VTKFile>\n";
  const std::string pname = fmt::format("particles_{:09d}.vtp", index);
  atomic_write((fs::path(dir_) / pname).string(), s);

  std::vector<Vec3> pts;
  std::vector<std::array<int, 3>> tris;
  std::vector<int> owner;
  for (std::size_t k = 0; k < w.walls.size(); ++k) {
    const std::size_t before = tris.size();
    wall_surface(w.walls[k], w.domain, pts, tris);
    owner.resize(tris.size(), static_cast<int>(k));
    (void)before;
  }
  std::string ws = polydata_begin(pts, fmt::format("NumberOfPolys=\"{}\"", tris.size()));
  ws += "      <CellData Scalars=\"wall\">\n";
  {
    std::string v;
    for (int o : owner) v += fmt::format("{} ", o);
    data_array(ws, "wall", 1, v, "Int32");
  }
  ws += "      </CellData>\n      <Polys>\n";
  {
    std::string c, o;
    for (std::size_t k = 0; k < tris.size(); ++k) {
      c += fmt::format("{} {} {} ", tris[k][0], tris[k][1], tris[k][2]);
      o += fmt::format("{} ", 3 * (k + 1));
    }
    data_array(ws, "connectivity", 1, c, "Int64");
    data_array(ws, "offsets", 1, o, "Int64");
  }
  ws += "      </Polys>\n    </Piece>\n  </PolyData>\n</VTKFile>\n";
  const std::string wname = fmt::format("walls_{:09d}.vtp", index);
  atomic_write((fs::path(dir_) / wname).string(), ws);

  particles_.emplace_back(w.time, pname);
  walls_.emplace_back(w.time, wname);
  if (w.bonds.size()) {  // intact bonds as lines with their normal (tension > 0) and shear force
    std::unordered_map<std::int64_t, std::size_t> slot;
    for (std::size_t i = 0; i < p.size(); ++i) slot[p.id[i]] = i;
    std::vector<Vec3> ends;
    std::vector<double> fnv, ftv;
    for (std::size_t k = 0; k < w.bonds.size(); ++k) {
      auto ia = slot.find(w.bonds.a[k]), ib = slot.find(w.bonds.b[k]);
      if (w.bonds.broken[k] || ia == slot.end() || ib == slot.end()) continue;
      ends.push_back(p.x[ia->second]);
      ends.push_back(p.x[ib->second]);
      fnv.push_back(w.bonds.fn[k]);
      ftv.push_back(norm(w.bonds.ft[k]));
    }
    atomic_write((fs::path(dir_) / fmt::format("bonds_{:09d}.vtp", index)).string(),
                 lines_vtp(ends, {{"normal_force_N", fnv}, {"shear_force_N", ftv}}));
  }
  if (net && net->solved) {  // conducting contacts as lines with current and normal force
    std::vector<Vec3> ends;
    std::vector<double> cur, fnv, g;
    for (const Branch& b : net->branches) {
      ends.push_back(b.pa);
      ends.push_back(b.pb);
      cur.push_back(std::fabs(b.current));
      fnv.push_back(b.fn);
      g.push_back(b.conductance);
    }
    const std::string bname = fmt::format("branches_{:09d}.vtp", index);
    atomic_write((fs::path(dir_) / bname).string(),
                 lines_vtp(ends, {{"current_A", cur}, {"normal_force_N", fnv}, {"conductance_S", g}}));
    branches_.emplace_back(w.time, bname);
    atomic_write((fs::path(dir_) / fmt::format("electroactivity_{:09d}.csv", index)).string(), electroactivity_csv(w, *net));
  }
  write_collections();
}

void VtkWriter::write_collections() {
  atomic_write((fs::path(dir_) / "particles.pvd").string(), pvd(particles_));
  atomic_write((fs::path(dir_) / "walls.pvd").string(), pvd(walls_));
  if (!branches_.empty()) atomic_write((fs::path(dir_) / "branches.pvd").string(), pvd(branches_));
}

void VtkWriter::resume(const World& w, std::int64_t up_to_step) {
  particles_.clear();
  walls_.clear();
  branches_.clear();
  std::vector<std::int64_t> steps;
  if (fs::exists(dir_))
    for (const auto& e : fs::directory_iterator(dir_)) {
      const std::string f = e.path().filename().string();
      if (f.rfind("particles_", 0) == 0 && e.path().extension() == ".vtp") {
        const std::int64_t st = std::atoll(f.substr(10).c_str());
        if (st <= up_to_step) steps.push_back(st);
      }
    }
  std::sort(steps.begin(), steps.end());
  for (auto st : steps) {
    particles_.emplace_back(st * w.dt, fmt::format("particles_{:09d}.vtp", st));
    walls_.emplace_back(st * w.dt, fmt::format("walls_{:09d}.vtp", st));
    const std::string b = fmt::format("branches_{:09d}.vtp", st);
    if (fs::exists(fs::path(dir_) / b)) branches_.emplace_back(st * w.dt, b);
  }
  write_collections();
}

// ------------------------------------------------------------------------------ checkpoint

namespace {

// Bump the last character whenever the checkpoint layout changes: an older file is then refused.
constexpr char kMagic[8] = {'E', 'M', 'D', 'E', 'M', 'C', 'K', '2'};

// Writes straight to the file: building the whole checkpoint in memory first took 2.4-3.2 s
// for a million spheres (288 MB), against 0.4 s for the write itself.
struct Out {
  std::ostream& f;
  void bytes(const void* p, std::size_t n) { f.write(static_cast<const char*>(p), static_cast<std::streamsize>(n)); }
  template <class T>
  void put(const T& v) {
    bytes(&v, sizeof(T));
  }
  void put(const std::string& s) {
    put<std::uint64_t>(s.size());
    bytes(s.data(), s.size());
  }
  template <class T>
  void put(const std::vector<T>& v) {
    put<std::uint64_t>(v.size());
    bytes(v.data(), v.size() * sizeof(T));
  }
};

struct In {
  std::string buf;
  std::size_t pos = 0;
  std::string path;
  void need(std::size_t n) {
    if (pos + n > buf.size()) throw Error(path, "checkpoint is truncated or corrupt", "restart from an earlier checkpoint");
  }
  template <class T>
  void get(T& v) {
    need(sizeof(T));
    std::memcpy(&v, buf.data() + pos, sizeof(T));
    pos += sizeof(T);
  }
  void get(std::string& s) {
    std::uint64_t n;
    get(n);
    need(n);
    s.assign(buf.data() + pos, n);
    pos += n;
  }
  template <class T>
  void get(std::vector<T>& v) {
    std::uint64_t n;
    get(n);
    need(n * sizeof(T));
    v.resize(n);
    std::memcpy(v.data(), buf.data() + pos, n * sizeof(T));
    pos += n * sizeof(T);
  }
};

In load(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  if (!f) throw Error(path, "cannot open checkpoint", "give a checkpoint_*.bin file from an output directory");
  In in;
  in.path = path;
  in.buf.assign((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
  if (in.buf.size() < 8 || std::memcmp(in.buf.data(), kMagic, 8) != 0)
    throw Error(path, "not an emdem checkpoint of this version", "give a checkpoint_*.bin written by this build of emdem run");
  in.pos = 8;
  return in;
}

template <class S>
void state(S& io, Case& c, Stepper& s) {
  World& w = c.world;
  Particles& p = w.p;
  io(w.step); io(w.time); io(w.dt);
  io(p.x); io(p.v); io(p.w); io(p.f); io(p.t); io(p.r); io(p.m); io(p.inv_m); io(p.inv_i); io(p.mat); io(p.id);
  std::uint64_t nw = w.walls.size();
  io(nw);
  if (nw != w.walls.size()) throw Error("checkpoint", "wall count differs from the case", "restart with the same case");
  for (Wall& wl : w.walls) { io(wl.disp); io(wl.angle); io(wl.vel); io(wl.force); io(wl.torque); io(wl.servo_load); }
  io(s.pairs.row); io(s.pairs.j); io(s.pairs.spring);
  io(s.wc.row); io(s.wc.wall); io(s.wc.tri); io(s.wc.spring);
  io(s.x_ref); io(s.wall_travel);
  Bonds& b = w.bonds;
  io(b.a); io(b.b); io(b.param); io(b.rb); io(b.fn); io(b.mn); io(b.ft); io(b.mt); io(b.broken);
  io(p.cluster);
}

}  // namespace

void write_checkpoint(const std::string& path, const Case& c, const Stepper& s) {
  atomic_write(path, [&](std::ostream& f) {
    Out o{f};
    o.bytes(kMagic, 8);
    o.put(c.path);
    o.put(c.text);
    auto put = [&](const auto& v) { o.put(v); };
    state(put, const_cast<Case&>(c), const_cast<Stepper&>(s));
  });
}

Case read_checkpoint_case(const std::string& path) {
  In in = load(path);
  std::string cpath, text;
  in.get(cpath);
  in.get(text);
  return parse_case(text, cpath);
}

void read_checkpoint_state(const std::string& path, Case& c, Stepper& s) {
  In in = load(path);
  std::string cpath, text;
  in.get(cpath);
  in.get(text);
  auto get = [&](auto& v) { in.get(v); };
  state(get, c, s);
  s.restore_derived();
}

}  // namespace emdem
