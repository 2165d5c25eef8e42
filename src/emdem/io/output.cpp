#include "emdem/io/output.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <sstream>
#include <unordered_map>

#include <zlib.h>

#include <fmt/format.h>
#include <fmt/ranges.h>

#include "emdem/core/error.hpp"
#include "emdem/util/csv.hpp"
#include "emdem/util/files.hpp"
#include "emdem/engine/packing.hpp"
#include "emdem/util/section.hpp"
#include "emdem/util/vtk_xml.hpp"

namespace emdem {

namespace fs = std::filesystem;
using namespace vtk;

// ---------------------------------------------------------------------------------- series

std::vector<std::string> series_columns(const World& w, bool electric, bool stages,
                                        const std::vector<std::string>& rig_columns,
                                        const std::vector<SeriesProbe>& probes) {
  std::vector<std::string> c = {"time_s", "step", "kinetic_energy_J", "translational_energy_J", "contacts",
                                "pair_contacts", "wall_contacts", "particles", "lost_particles"};
  for (const Wall& wl : w.walls)
    for (const char* q : {"fx_N", "fy_N", "fz_N", "tx_Nm", "ty_Nm", "tz_Nm", "dx_m", "dy_m", "dz_m"}) c.push_back(wl.name + "_" + q);
  if (w.bonds.size() > 0) c.insert(c.end(), {"bonds", "broken_bonds", "fragments"});
  if (electric)
    c.insert(c.end(), {"resistance_ohm", "current_A", "voltage_V", "conducting_particles", "branches", "kirchhoff_error", "open_circuit"});
  if (stages) c.push_back("stage");
  c.insert(c.end(), rig_columns.begin(), rig_columns.end());
  for (const SeriesProbe& pr : probes) {
    const std::vector<std::string> q =
        pr.kind == SeriesProbe::Kind::Particle
            ? std::vector<std::string>{"x_m", "y_m", "z_m", "vx_m_per_s", "vy_m_per_s", "vz_m_per_s", "fx_N", "fy_N", "fz_N"}
            : std::vector<std::string>{"particles", "solid_fraction", "coordination_number", "mean_stress_Pa",
                                       "sigma_xx_Pa", "sigma_yy_Pa", "sigma_zz_Pa"};
    for (const std::string& s : q) c.push_back(pr.name + "_" + s);
  }
  return c;
}

SeriesWriter::SeriesWriter(std::string path, const World& w, bool electric, bool stages,
                           const std::vector<std::string>& rig_columns, std::vector<SeriesProbe> probes)
    : path_(std::move(path)), electric_(electric), stages_(stages), bonded_(w.bonds.size() > 0),
      probes_(std::move(probes)), names_(series_columns(w, electric, stages, rig_columns, probes_)) {
  for (const std::string& n : names_) header_ += (header_.empty() ? "" : ",") + n;
  header_ += "\n";
}

void SeriesWriter::open(bool resume, std::int64_t up_to_step) {
  std::string content = header_;
  if (resume) {
    std::ifstream f(path_);
    std::string line;
    bool first = true;
    while (std::getline(f, line)) {
      if (first) {
        first = false;
        if (line + "\n" != header_)  // rows of other columns cannot go on in this file
          throw Error(path_, "was written with other columns (by another version of emdem, or another case)",
                      "continue into a new folder: emdem run --restart CHECKPOINT --out NEW_FOLDER");
        continue;
      }
      const auto c1 = line.find(',');
      if (c1 == std::string::npos) continue;
      const auto c2 = line.find(',', c1 + 1);
      const long long st = std::atoll(line.substr(c1 + 1, c2 - c1 - 1).c_str());
      if (st <= up_to_step && line.size() > 0) content += line + "\n";
    }
  }
  atomic_write(path_, content);
}

void SeriesWriter::write(const World& w, const Stepper& s, const NetworkResult* net, int stage,
                         const std::vector<double>& rig_values, std::map<std::string, double>* named) {
  const std::size_t pc = s.pair_contacts(), wcn = s.wall_contacts();
  std::string row = fmt::format("{:.9e},{},{:.9e},{:.9e},{},{},{},{}", w.time, w.step, s.kinetic_energy(),
                                s.translational_energy(), pc + wcn, pc,
                                wcn, w.p.size());
  // since the start: removed when they left the domain (lost_particles = "remove") or were
  // engulfed by another (engulfed_particles = "remove")
  row += fmt::format(",{}", w.initial_particles - std::min(w.initial_particles, w.p.size()));
  for (const Wall& wl : w.walls)
    row += fmt::format(",{:.9e},{:.9e},{:.9e},{:.9e},{:.9e},{:.9e},{:.9e},{:.9e},{:.9e}", wl.force.x, wl.force.y,
                       wl.force.z, wl.torque.x, wl.torque.y, wl.torque.z, wl.disp.x, wl.disp.y, wl.disp.z);
  if (bonded_) {
    const std::size_t broken = w.bonds.broken_count();
    row += fmt::format(",{},{},{}", w.bonds.size() - broken - w.bonds.lost_count(), broken,
                       count_fragments(w.bonds, s.bond_index, w.p));
  }
  if (electric_) {
    if (net && net->solved)
      row += fmt::format(",{:.12e},{:.12e},{:.12e},{},{},{:.3e},{}", net->resistance, net->current, net->voltage,
                         net->active, net->branches.size(), net->kirchhoff_error, net->open ? 1 : 0);
    else
      row += ",nan,nan,nan,0,0,nan,nan";
  }
  if (stages_) row += fmt::format(",{}", stage);
  for (double v : rig_values) row += fmt::format(",{:.12e}", v);
  for (const SeriesProbe& pr : probes_) {
    if (pr.kind == SeriesProbe::Kind::Particle) {
      const auto it = std::find(w.p.id.begin(), w.p.id.end(), pr.id);
      if (it == w.p.id.end()) {  // it left the domain
        row += ",nan,nan,nan,nan,nan,nan,nan,nan,nan";
        continue;
      }
      const std::size_t i = static_cast<std::size_t>(it - w.p.id.begin());
      for (const Vec3& v : {w.p.x[i], w.p.v[i], w.p.f[i]}) row += fmt::format(",{:.12e},{:.12e},{:.12e}", v.x, v.y, v.z);
    } else {
      const RegionState r = region_state(w, s.contacts(), pr.region);
      const double p = (r.stress[0][0] + r.stress[1][1] + r.stress[2][2]) / 3;
      row += fmt::format(",{},{:.12e},{:.12e},{:.12e},{:.12e},{:.12e},{:.12e}", r.particles, r.solid_fraction, r.coordination_number,
                         p, r.stress[0][0], r.stress[1][1], r.stress[2][2]);
    }
  }
  if (named) {
    const std::vector<std::string> fields = split_fields(row);
    named->clear();
    for (std::size_t k = 0; k < fields.size() && k < names_.size(); ++k)
      (*named)[names_[k]] = std::strtod(fields[k].c_str(), nullptr);
  }
  row += "\n";
  append_row(path_, row);
}

// ------------------------------------------------------------------------------------- VTK

namespace {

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

}  // namespace

void write_particles_csv(const std::string& path, const World& w) {
  std::string s = "x,y,z,radius,material\n";
  s.reserve(w.p.size() * 64);
  for (std::size_t i = 0; i < w.p.size(); ++i)
    s += fmt::format("{:.12g},{:.12g},{:.12g},{:.12g},{}\n", w.p.x[i].x, w.p.x[i].y, w.p.x[i].z, w.p.r[i],
                     w.materials[w.p.mat[i]].name);
  atomic_write(path, s);
}

void write_particles_lammps(const std::string& path, const World& w, const std::string& comment) {
  const Particles& p = w.p;
  const Domain& d = w.domain;
  std::string s = fmt::format("LAMMPS data file from emdem: {}\n\n{} atoms\n{} atom types\n\n", comment, p.size(),
                              std::max(1, w.materials.size()));
  const char* ax[3] = {"x", "y", "z"};
  for (int a = 0; a < 3; ++a) s += fmt::format("{:.17g} {:.17g} {}lo {}hi\n", d.lo[a], d.hi[a], ax[a], ax[a]);
  s += "\nAtoms # sphere\n\n";
  for (std::size_t i = 0; i < p.size(); ++i) {
    Vec3 x = p.x[i];
    d.wrap(x);
    const double vol = 4.0 / 3.0 * std::numbers::pi * p.r[i] * p.r[i] * p.r[i];
    s += fmt::format("{} {} {:.17g} {:.17g} {:.17g} {:.17g} {:.17g}\n", i + 1, p.mat[i] + 1, 2 * p.r[i], p.m[i] / vol, x.x,
                     x.y, x.z);
  }
  s += "\nVelocities\n\n";
  for (std::size_t i = 0; i < p.size(); ++i)
    s += fmt::format("{} {:.17g} {:.17g} {:.17g} {:.17g} {:.17g} {:.17g}\n", i + 1, p.v[i].x, p.v[i].y, p.v[i].z, p.w[i].x,
                     p.w[i].y, p.w[i].z);
  atomic_write(path, s);
}

void VtkWriter::write(const World& w, std::int64_t index, const NetworkResult* net, const ContactView* contacts) {
  const Particles& p = w.p;
  const std::size_t n = p.size();
  std::vector<double> compressive;
  std::vector<Vec3> branch_ends;
  std::vector<double> branch_fn;
  if (contacts) {
    compressive.assign(n, 0.0);
    const PairList& pl = contacts->pairs;
    for (std::size_t i = 0; i < n && i + 1 < pl.row.size(); ++i)
      for (std::uint32_t k = pl.row[i]; k < pl.row[i + 1]; ++k) {
        const double fn = contacts->pair_fn[k];
        if (fn <= 0) continue;
        const std::uint32_t j = pl.j[k];
        compressive[i] += fn;
        compressive[j] += fn;
        branch_ends.push_back(p.x[i]);
        branch_ends.push_back(p.x[i] + w.domain.min_image(p.x[j] - p.x[i]));
        branch_fn.push_back(fn);
      }
    const WallContacts& wc = contacts->walls;
    for (std::size_t i = 0; i < n && i + 1 < wc.row.size(); ++i)
      for (std::uint32_t k = wc.row[i]; k < wc.row[i + 1]; ++k) compressive[i] += std::max(wc.fn[k], 0.0);
  }
  vtk::PolyData pd(format_);
  pd.points(p.x);
  pd.point_data("radius", p.r);
  pd.point_data("id", p.id);
  pd.point_data("material", p.mat);
  pd.point_data("cluster", p.cluster);
  pd.point_data("velocity", p.v);
  pd.point_data("angular_velocity", p.w);
  pd.point_data("force", p.f);
  if (contacts) pd.point_data("compressive_force_N", compressive);
  if (net && net->solved) {
    pd.point_data("potential_V", net->potential);
    pd.point_data("current_A", net->particle_current);
    pd.point_data("electroactive", net->electroactive);
  }
  pd.verts(n);
  const std::string pname = fmt::format("particles_{:09d}.vtp", index);
  atomic_write((fs::path(dir_) / pname).string(), pd.str());

  std::vector<Vec3> pts;
  std::vector<std::array<int, 3>> tris;
  std::vector<int> owner;
  for (std::size_t k = 0; k < w.walls.size(); ++k) {
    wall_surface(w.walls[k], w.domain, pts, tris);
    owner.resize(tris.size(), static_cast<int>(k));
  }
  const std::string wname = fmt::format("walls_{:09d}.vtp", index);
  atomic_write((fs::path(dir_) / wname).string(), triangles_vtp(pts, tris, "wall", owner, format_));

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
    const std::string bname = fmt::format("bonds_{:09d}.vtp", index);
    atomic_write((fs::path(dir_) / bname).string(),
                 lines_vtp(ends, {{"normal_force_N", fnv}, {"shear_force_N", ftv}}, format_));
    bonds_.emplace_back(w.time, bname);
  }
  if (contacts) {
    const std::string cname = fmt::format("contacts_{:09d}.vtp", index);
    atomic_write((fs::path(dir_) / cname).string(), lines_vtp(branch_ends, {{"normal_force_N", branch_fn}}, format_));
    contacts_.emplace_back(w.time, cname);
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
                 lines_vtp(ends, {{"current_A", cur}, {"normal_force_N", fnv}, {"conductance_S", g}}, format_));
    branches_.emplace_back(w.time, bname);
    atomic_write((fs::path(dir_) / fmt::format("electroactivity_{:09d}.csv", index)).string(), electroactivity_csv(w, *net));
  }
  write_collections();
}

void VtkWriter::write_collections() {
  atomic_write((fs::path(dir_) / "particles.pvd").string(), pvd(particles_));
  atomic_write((fs::path(dir_) / "walls.pvd").string(), pvd(walls_));
  if (!branches_.empty()) atomic_write((fs::path(dir_) / "branches.pvd").string(), pvd(branches_));
  if (!contacts_.empty()) atomic_write((fs::path(dir_) / "contacts.pvd").string(), pvd(contacts_));
  if (!bonds_.empty()) atomic_write((fs::path(dir_) / "bonds.pvd").string(), pvd(bonds_));
}

SnapshotsAt::SnapshotsAt(const std::string& dir, const OutputSettings::SnapshotsAt& s, int from_stage)
    : path_((fs::path(dir) / "snapshots_at.csv").string()), s_(s), from_stage_(from_stage) {}

void SnapshotsAt::open(bool resume, std::int64_t up_to_step) {
  if (!active()) return;
  text_ = "value,step,time_s," + s_.column + "\n";
  next_ = 0;
  if (resume) {
    std::ifstream f(path_);
    std::string line;
    std::getline(f, line);  // the header
    while (std::getline(f, line) && next_ < s_.values.size()) {
      const auto c1 = line.find(',');
      if (c1 == std::string::npos) continue;
      if (std::atoll(line.substr(c1 + 1).c_str()) > up_to_step) break;
      text_ += line + "\n";
      ++next_;
    }
  }
  atomic_write(path_, text_);
}

bool SnapshotsAt::due(const World& w, int stage, const std::map<std::string, double>& row) {
  if (next_ >= s_.values.size() || stage < from_stage_) return false;
  const auto it = row.find(s_.column);
  if (it == row.end() || !(it->second >= s_.values[next_])) return false;
  for (; next_ < s_.values.size() && it->second >= s_.values[next_]; ++next_)
    text_ += fmt::format("{:.9g},{},{:.9e},{:.12e}\n", s_.values[next_], w.step, w.time, it->second);
  atomic_write(path_, text_);
  return true;
}

void VtkWriter::resume(const World& w, std::int64_t up_to_step) {
  particles_.clear();
  walls_.clear();
  branches_.clear();
  contacts_.clear();
  bonds_.clear();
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
    const std::string c = fmt::format("contacts_{:09d}.vtp", st);
    if (fs::exists(fs::path(dir_) / c)) contacts_.emplace_back(st * w.dt, c);
    const std::string bo = fmt::format("bonds_{:09d}.vtp", st);
    if (fs::exists(fs::path(dir_) / bo)) bonds_.emplace_back(st * w.dt, bo);
  }
  write_collections();
}

// ------------------------------------------------------------------------------ checkpoint

namespace {

// Bump the last character whenever the checkpoint layout changes: an older file is then refused.
// python/emdem/checkpoint.py reads the same layout: change it with this one.
// Version 5 added the deforming cell (its strain rate, the stepper's stretch since the rebuild);
// version 4 files, without them, are read as a cell at rest. Version 6 added the trailer: the
// file's length and the CRC-32 of every byte before the trailer, checked before anything is read.
// Version 7 added the skin of the stored neighbour list (older files: the case's).
constexpr char kMagic[8] = {'E', 'M', 'D', 'E', 'M', 'C', 'K', '7'};
constexpr char kTrailer[8] = {'E', 'M', 'D', 'E', 'M', 'E', 'N', 'D'};
constexpr std::size_t kTrailerSize = 8 + 8 + 4;  // mark, length before the trailer, CRC-32
constexpr int kVersion = 7, kOldestVersion = 4;

// The CRC-32 of n bytes continued from crc (zlib takes at most a uInt of bytes at once).
uLong crc32_of(uLong crc, const void* p, std::size_t n) {
  for (std::size_t at = 0; at < n;) {
    const uInt k = static_cast<uInt>(std::min<std::size_t>(n - at, 1u << 30));
    crc = crc32(crc, static_cast<const Bytef*>(p) + at, k);
    at += k;
  }
  return crc;
}

// Writes straight to the file: a copy of the whole checkpoint in memory first would cost
// several times the write itself and double the peak memory of a large run. Keeps the CRC-32
// and the length of what it wrote, for the trailer.
struct Out {
  std::ostream& f;
  uLong crc = crc32(0L, Z_NULL, 0);
  std::uint64_t length = 0;
  void bytes(const void* p, std::size_t n) {
    f.write(static_cast<const char*>(p), static_cast<std::streamsize>(n));
    crc = crc32_of(crc, p, n);
    length += n;
  }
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
  int version = kVersion;
  void need(std::size_t n) {  // (n compared with what is left: pos + n may overflow)
    if (n > buf.size() - pos) throw Error(path, "checkpoint is truncated or corrupt", "restart from an earlier checkpoint");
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
    if (n > (buf.size() - pos) / sizeof(T)) need(buf.size() + 1);  // a length beyond the file (no overflow)
    v.resize(n);
    if (n) std::memcpy(v.data(), buf.data() + pos, n * sizeof(T));
    pos += n * sizeof(T);
  }
};

In load(const std::string& path) {
  In in;
  in.path = path;
  if (!read_file(path, in.buf)) throw Error(path, "cannot open checkpoint", "give a checkpoint_*.bin file from an output directory");
  const int version = in.buf.size() >= 8 ? in.buf[7] - '0' : -1;
  if (!is_checkpoint(in.buf))
    throw Error(path, "not an emdem checkpoint", "give a checkpoint_*.bin from a run's output folder (a case file is run as emdem run CASE)");
  if (version < kOldestVersion || version > kVersion)
    throw Error(path, fmt::format("a checkpoint of version {}, which this build does not read (it reads {} to {})", version, kOldestVersion, kVersion),
                "give a checkpoint_*.bin written by this build of emdem run");
  in.version = version;
  in.pos = 8;
  if (version >= 6) {  // the trailer: the length and CRC-32 of everything before it
    const std::size_t n = in.buf.size();
    std::uint64_t length = 0;
    std::uint32_t crc = 0;
    if (n >= 8 + kTrailerSize) {
      std::memcpy(&length, in.buf.data() + n - 12, 8);
      std::memcpy(&crc, in.buf.data() + n - 4, 4);
    }
    if (n < 8 + kTrailerSize || std::memcmp(in.buf.data() + n - kTrailerSize, kTrailer, 8) != 0 || length != n - kTrailerSize)
      throw Error(path, "checkpoint is truncated or has bytes after its end", "restart from an earlier checkpoint");
    if (static_cast<std::uint32_t>(crc32_of(crc32(0L, Z_NULL, 0), in.buf.data(), length)) != crc)
      throw Error(path, "checkpoint is corrupt (its checksum does not match its contents)", "restart from an earlier checkpoint");
    in.buf.resize(length);  // the state ends where the trailer begins
  }
  return in;
}

// The stored state must fit together before the stepper touches it: every per-particle array
// one entry per particle, every index inside what it points to.
void check_state(const Case& c, const Stepper& s, const std::string& path) {
  const World& w = c.world;
  const Particles& p = w.p;
  const std::size_t n = p.x.size();
  auto bad = [&](const std::string& what) {
    return Error(path, "checkpoint is inconsistent: " + what, "restart from an earlier checkpoint, with the case that wrote it");
  };
  for (std::size_t k : {p.v.size(), p.w.size(), p.f.size(), p.t.size(), p.r.size(), p.m.size(), p.inv_m.size(),
                        p.inv_i.size(), p.mat.size(), p.id.size(), p.cluster.size(), s.x_ref.size()})
    if (k != n) throw bad("particle arrays of different lengths");
  for (std::size_t i = 0; i < n; ++i)
    if (p.mat[i] < 0 || p.mat[i] >= w.materials.size() || !(p.r[i] > 0) || !(p.m[i] > 0))
      throw bad(fmt::format("particle {} has material {} or radius {} or mass {}", p.id[i], p.mat[i], p.r[i], p.m[i]));
  auto rows = [&](const std::vector<std::uint32_t>& row, std::size_t entries, const char* what) {
    if (row.size() != n + 1 || row.front() != 0 || row.back() != entries || !std::is_sorted(row.begin(), row.end()))
      throw bad(std::string("the ") + what + " rows do not match the particles");
  };
  rows(s.pairs.row, s.pairs.j.size(), "pair list");
  if (s.pairs.spring.size() != s.pairs.j.size()) throw bad("pair springs of another length");
  for (std::uint32_t j : s.pairs.j)
    if (j >= n) throw bad(fmt::format("a listed pair names particle slot {} of {}", j, n));
  rows(s.wc.row, s.wc.wall.size(), "wall contact");
  if (s.wc.tri.size() != s.wc.wall.size() || s.wc.spring.size() != s.wc.wall.size()) throw bad("wall contact arrays of different lengths");
  for (std::size_t q = 0; q < s.wc.wall.size(); ++q) {
    if (s.wc.wall[q] >= w.walls.size()) throw bad(fmt::format("a wall contact names wall {} of {}", s.wc.wall[q], w.walls.size()));
    const Wall& wl = w.walls[s.wc.wall[q]];
    const std::int32_t t = s.wc.tri[q];
    if (wl.type == WallType::Mesh ? (t < 0 || static_cast<std::size_t>(t) >= wl.mesh.tris.size()) : t != -1)
      throw bad(fmt::format("a wall contact names triangle {} of wall '{}'", t, wl.name));
  }
  if (!(s.skin() >= w.skin && s.skin() <= s.largest_skin()))
    throw bad(fmt::format("its neighbour list's skin {} m is outside [{}, {}] m", s.skin(), w.skin, s.largest_skin()));
  const Bonds& b = w.bonds;
  for (std::size_t k : {b.b.size(), b.param.size(), b.rb.size(), b.fn.size(), b.mn.size(), b.ft.size(), b.mt.size(), b.broken.size()})
    if (k != b.a.size()) throw bad("bond arrays of different lengths");
  for (std::uint16_t q : b.param)
    if (q >= b.params.size()) throw bad(fmt::format("a bond names parameter set {} of {}", q, b.params.size()));
  if (!c.stages.fits(w.walls.size())) throw bad("its stage state does not fit the case's stages and walls");
}

// The two directions of state(): every field goes through io(field).
struct Writer {
  Out& o;
  static constexpr bool reading = false;
  int version() const { return kVersion; }
  template <class T>
  void operator()(const T& v) { o.put(v); }
};
struct Reader {
  In& in;
  static constexpr bool reading = true;
  int version() const { return in.version; }
  template <class T>
  void operator()(T& v) { in.get(v); }
};

// Field by field, so that no padding byte (whose value is undefined) reaches the file.
template <class S>
void domain_state(S& io, Domain& d) {
  io(d.lo); io(d.hi);
  for (bool& p : d.periodic) {
    std::uint8_t b = p;
    io(b);
    p = b != 0;
  }
  if (io.version() >= 5) io(d.strain_rate);
}
static_assert(sizeof(WallMotion) == 168, "a new WallMotion field must be saved here too");
template <class S>
void motion_state(S& io, WallMotion& m) {
  std::uint8_t servo = m.servo;
  io(m.velocity); io(m.axis_point); io(m.axis); io(m.angular_velocity); io(servo); io(m.servo_direction);
  io(m.target_force); io(m.target_force_end); io(m.ramp_time); io(m.ramp_start); io(m.gain); io(m.max_speed);
  io(m.approach_speed);
  m.servo = servo != 0;
}

// with_stages false (reading only): the stages' and the rig's bytes are read past, not applied
template <class S>
void state(S& io, Case& c, Stepper& s, bool with_stages = true) {
  World& w = c.world;
  Particles& p = w.p;
  io(w.step); io(w.time); io(w.dt);
  domain_state(io, w.domain);
  io(p.x); io(p.v); io(p.w); io(p.f); io(p.t); io(p.r); io(p.m); io(p.inv_m); io(p.inv_i); io(p.mat); io(p.id);
  std::uint64_t nw = w.walls.size();
  io(nw);
  if (nw != w.walls.size()) throw Error("checkpoint", "wall count differs from the case", "restart with the same case");
  for (Wall& wl : w.walls) { motion_state(io, wl.motion); io(wl.disp); io(wl.angle); io(wl.vel); io(wl.force); io(wl.torque); io(wl.servo_load); }
  io(s.pairs.row); io(s.pairs.j); io(s.pairs.spring); io(s.pairs.hist);
  io(s.wc.row); io(s.wc.wall); io(s.wc.tri); io(s.wc.spring); io(s.wc.hist);
  io(s.x_ref); io(s.wall_travel); io(s.displacement_bound());
  if (io.version() >= 5) { io(s.cell_stretch); io(s.cell_strain); }
  if (io.version() >= 7) io(s.skin());
  else s.skin() = w.skin;
  Bonds& b = w.bonds;
  io(b.a); io(b.b); io(b.param); io(b.rb); io(b.fn); io(b.mn); io(b.ft); io(b.mt); io(b.broken);
  io(p.cluster);
  // stages and rig: their own bytes
  std::string stages = c.stages.save(), rig = c.rig ? c.rig->save() : std::string();
  io(stages);
  io(rig);
  if constexpr (S::reading) {
    if (!with_stages) return;
    c.stages.load(stages);
    c.stages.resume(c.world);
    if (c.rig) c.rig->load(rig);
  }
}

// The names of a case text's [[NAME]] tables, in order (materials, walls).
std::vector<std::string> names_of(const toml::table& t, const char* what) {
  std::vector<std::string> out;
  if (const toml::array* a = t[what].as_array())
    for (const toml::node& n : *a)
      if (const toml::table* e = n.as_table()) out.push_back((*e)["name"].value_or(std::string()));
  return out;
}

}  // namespace

void write_checkpoint(const std::string& path, const Case& c, const Stepper& s) {
  atomic_write(path, [&](std::ostream& f) {
    Out o{f};
    o.bytes(kMagic, 8);
    o.put(c.path);
    o.put(c.text);
    Writer put{o};
    state(put, const_cast<Case&>(c), const_cast<Stepper&>(s));
    const std::uint64_t length = o.length;
    const std::uint32_t crc = static_cast<std::uint32_t>(o.crc);
    f.write(kTrailer, 8);
    f.write(reinterpret_cast<const char*>(&length), 8);
    f.write(reinterpret_cast<const char*>(&crc), 4);
  });
}

void read_checkpoint_mechanics(const std::string& path, Case& c, Stepper& s) {
  In in = load(path);
  std::string cpath, text;
  in.get(cpath);
  in.get(text);
  // the state's material and wall indices mean what they meant in the case that wrote it
  const toml::table saved = parse_toml(text, cpath);
  World& w = c.world;
  std::vector<std::string> mats, walls;
  for (int k = 0; k < w.materials.size(); ++k) mats.push_back(w.materials[k].name);
  for (const Wall& wl : w.walls) walls.push_back(wl.name);
  const auto list = [](const std::vector<std::string>& v) { return v.empty() ? std::string("none") : fmt::format("{}", fmt::join(v, ", ")); };
  if (names_of(saved, "materials") != mats)
    throw Error(path, fmt::format("its case's materials ({}) are not {}'s ({})", list(names_of(saved, "materials")), c.path, list(mats)),
                "give the case the same [[materials]], in the same order, as the case that wrote the checkpoint");
  if (names_of(saved, "walls") != walls)
    throw Error(path, fmt::format("its case's walls ({}) are not {}'s ({})", list(names_of(saved, "walls")), c.path, list(walls)),
                "give the case the same [[walls]], in the same order, as the case that wrote the checkpoint");
  const auto periodic = w.domain.periodic;
  const double dt = w.dt;
  std::vector<WallMotion> motions;
  for (const Wall& wl : w.walls) motions.push_back(wl.motion);
  Reader get{in};
  state(get, c, s, false);
  if (in.pos != in.buf.size())
    throw Error(path, fmt::format("checkpoint has {} bytes after its state", in.buf.size() - in.pos), "give another checkpoint");
  if (w.domain.periodic != periodic)
    throw Error(path, "its domain is periodic along other axes than the case's", "give the case the checkpoint's [domain] periodic");
  // the case's time step and wall motions (its stages begin afresh); the state's time and step,
  // and its particles as those the run starts with (lost_particles counts from them)
  w.dt = dt;
  w.initial_particles = w.p.size();
  for (std::size_t k = 0; k < w.walls.size(); ++k) w.walls[k].motion = motions[k];
  c.stages.begin(w);  // the case's first stage, from the state's time
  const double tr = w.rayleigh_step();
  if (tr > 0 && w.dt > tr)
    throw Error(c.path + ": simulation.dt", fmt::format("time step {:.4g} s exceeds the Rayleigh step {:.4g} s of the smallest particle in {}", w.dt, tr, path),
                fmt::format("use dt <= {:.3g} s", 0.2 * tr));
  const double bond_limit = w.bond_step_limit();  // a pass over every bond: once
  if (w.dt > bond_limit)
    throw Error(c.path + ": simulation.dt", fmt::format("time step {:.4g} s exceeds the stability limit {:.4g} s of the stiffest bond in {}", w.dt, bond_limit, path),
                fmt::format("use dt <= {:.3g} s", 0.5 * bond_limit));
  check_state(c, s, path);
  s.restore_derived();
}

std::string checkpoint_path(const std::string& dir, std::int64_t step) {
  return (fs::path(dir) / fmt::format("checkpoint_{:09d}.bin", step)).string();
}

std::string stage_checkpoint_path(const std::string& dir, int stage, const std::string& name) {
  std::string n = name;
  for (char& ch : n)
    if (!std::isalnum(static_cast<unsigned char>(ch)) && ch != '-' && ch != '_') ch = '_';
  return (fs::path(dir) / fmt::format("stage{}_{}.bin", stage, n)).string();
}

std::string latest_checkpoint(const std::string& dir) {
  std::string best;  // the step is zero-padded, so the latest name is the greatest
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(dir, ec)) {
    const std::string n = e.path().filename().string();
    if (n.rfind("checkpoint_", 0) == 0 && e.path().extension() == ".bin" && n > fs::path(best).filename().string())
      best = e.path().string();
  }
  return best;
}

namespace {

// The case file a checkpoint names, found from wherever the checkpoint is read: a relative name
// is relative to the folder its run started in, which is the working folder or, when that has
// moved (a user in the output folder), the nearest folder above the checkpoint that holds it.
std::string stored_case_path(const std::string& stored, const std::string& checkpoint) {
  const fs::path p(stored);
  std::error_code ec;
  if (p.is_absolute() || fs::exists(p, ec)) return stored;
  for (fs::path d = fs::absolute(checkpoint, ec).parent_path(); !d.empty(); d = d.parent_path()) {
    if (fs::exists(d / p, ec)) return (d / p).string();
    if (d == d.root_path()) break;
  }
  return stored;
}

}  // namespace

bool is_checkpoint(const std::string& contents) {
  return contents.size() >= 8 && std::memcmp(contents.data(), kMagic, 7) == 0;
}

Case read_checkpoint_case(const std::string& path) {
  In in = load(path);
  std::string cpath, text;
  in.get(cpath);
  in.get(text);
  return parse_case(text, stored_case_path(cpath, path));
}

void read_checkpoint_state(const std::string& path, Case& c, Stepper& s) {
  In in = load(path);
  std::string cpath, text;
  in.get(cpath);
  in.get(text);
  Reader get{in};
  state(get, c, s);
  if (in.pos != in.buf.size())
    throw Error(path, fmt::format("checkpoint has {} bytes after its state", in.buf.size() - in.pos), "restart from an earlier checkpoint");
  check_state(c, s, path);
  s.restore_derived();
}

}  // namespace emdem
