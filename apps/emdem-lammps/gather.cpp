#include "gather.hpp"

#define LAMMPS_LIB_MPI
#include <lammps/library.h>

#include <algorithm>
#include <cmath>
#include <numeric>
#include <string>
#include <unordered_map>

#include "emdem/core/error.hpp"
#include "emdem/electric/resistance.hpp"

namespace emdem::lmp {

namespace {

// An atom-style variable's values on the local atoms (LAMMPS allocates them; freed here).
std::vector<double> atom_variable(void* lmp, const std::string& name, int nlocal) {
  std::vector<double> out(static_cast<std::size_t>(nlocal), 0.0);
  auto* v = static_cast<double*>(lammps_extract_variable(lmp, name.c_str(), "all"));
  if (!v) throw Error("variable " + name, "is not an atom-style variable of the LAMMPS input", "define it with variable NAME atom ...");
  std::copy(v, v + nlocal, out.begin());
  lammps_free(v);
  return out;
}

double equal_variable(void* lmp, const std::string& name) {
  auto* v = static_cast<double*>(lammps_extract_variable(lmp, name.c_str(), nullptr));
  if (!v) throw Error("variable " + name, "is not an equal-style variable of the LAMMPS input", "define it with variable NAME equal ...");
  const double x = *v;
  lammps_free(v);
  return x;
}

}  // namespace

Gathered gather(void* lmp, MPI_Comm comm, const Config& c, const std::string& source_var, const std::string& sink_var) {
  const int nlocal = lammps_extract_setting(lmp, "nlocal"), nghost = lammps_extract_setting(lmp, "nghost");
  const int nall = nlocal + nghost;
  auto** x = static_cast<double**>(lammps_extract_atom(lmp, "x"));
  auto* radius = static_cast<double*>(lammps_extract_atom(lmp, "radius"));
  auto* type = static_cast<int*>(lammps_extract_atom(lmp, "type"));
  auto* tag = static_cast<int*>(lammps_extract_atom(lmp, "id"));
  // the one collective call, before anything that may throw on some ranks only
  double rmax = 0;
  for (int i = 0; radius && i < nall; ++i) rmax = std::max(rmax, radius[i]);
  double rmax_all = 0;
  MPI_Allreduce(&rmax, &rmax_all, 1, MPI_DOUBLE, MPI_MAX, comm);
  if (!radius) throw Error("LAMMPS input", "its atoms have no radius", "use atom_style sphere (or another style with a radius)");
  if (nall > 0 && (!x || !type || !tag)) throw Error("LAMMPS input", "its atoms have no positions, types or ids", "define the atoms before the run");
  double boxlo[3], boxhi[3], xy, yz, xz;
  int periodic[3], box_change;
  lammps_extract_box(lmp, boxlo, boxhi, &xy, &yz, &xz, periodic, &box_change);
  if (lammps_extract_setting(lmp, "triclinic")) throw Error("LAMMPS input", "the box is triclinic", "emdem-lammps handles orthogonal boxes");

  // each atom's material (ghosts too), once, before the loops that read it
  std::vector<int> mat(static_cast<std::size_t>(nall));
  for (int i = 0; i < nall; ++i) {
    const int t = type[i];
    const int m = t >= 0 && t < static_cast<int>(c.type_material.size()) ? c.type_material[static_cast<std::size_t>(t)] : -1;
    if (m < 0)
      throw Error(c.file, "atom type " + std::to_string(t) + " has no material", "add " + std::to_string(t) + " to the types of a [[materials]] entry");
    mat[static_cast<std::size_t>(i)] = m;
  }

  Gathered g;
  g.nodes.resize(static_cast<std::size_t>(nlocal));
  std::vector<double> src, snk;
  if (!source_var.empty()) src = atom_variable(lmp, source_var, nlocal);
  if (!sink_var.empty()) snk = atom_variable(lmp, sink_var, nlocal);
  // a cell-face electrode: the atoms the face cuts (emdem's cell_face particle sets)
  auto cut = [&](const ElectrodeConfig& e, int i) {
    if (e.kind != ElectrodeConfig::Kind::CellFace) return false;
    const int a = e.face_axis;
    return e.face_side > 0 ? x[i][a] + radius[i] > boxhi[a] : x[i][a] - radius[i] < boxlo[a];
  };
  for (int i = 0; i < nlocal; ++i) {
    const bool s = (!src.empty() && src[i] != 0) || cut(c.source, i), k = (!snk.empty() && snk[i] != 0) || cut(c.sink, i);
    if (s && k)
      throw Error(c.file, "atom " + std::to_string(tag[i]) + " is in both the source and the sink", "make the two electrodes disjoint");
    g.nodes[i] = {tag[i], static_cast<std::uint8_t>(s ? 1 : (k ? 2 : 0))};
  }

  // branches to the electrode planes: the overlap from the geometry, the Hertz force from it
  const MaterialTable& mt = c.materials;
  for (int e = 0; e < 2; ++e) {
    const ElectrodeConfig& el = e == 0 ? c.source : c.sink;
    if (el.kind != ElectrodeConfig::Kind::Plane) continue;
    Vec3 p = el.point;
    if (!el.offset_variable.empty()) p += el.normal * equal_variable(lmp, el.offset_variable);
    for (int i = 0; i < nlocal; ++i) {
      const double r = radius[i];
      const double delta = r - dot(el.normal, Vec3{x[i][0], x[i][1], x[i][2]} - p);
      if (!(delta > 0)) continue;
      const int mi = mat[static_cast<std::size_t>(i)];
      const double e_star = mt.pair(mi, el.material).e_star;
      const double fn = 4.0 / 3.0 * e_star * std::sqrt(r) * std::pow(delta, 1.5);
      const double R = branch_resistance_pw(mt[mi].resistivity, mt[el.material].resistivity, r, delta, fn, e_star);
      g.branches.push_back({static_cast<std::uint32_t>(i), -1 - e, 1.0 / R});
      g.plane_force[e] += fn;
    }
  }

  // touching pairs: local atoms against local and ghost atoms, on a grid of cells one
  // largest diameter wide
  if (nall == 0 || !(rmax_all > 0)) return g;
  const double h = 2 * rmax_all;
  double lo[3] = {x[0][0], x[0][1], x[0][2]};
  for (int i = 0; i < nall; ++i)
    for (int a = 0; a < 3; ++a) lo[a] = std::min(lo[a], x[i][a]);
  auto cell = [&](int i, int a) { return static_cast<std::int64_t>(std::floor((x[i][a] - lo[a]) / h)); };
  constexpr std::int64_t B = 1 << 20;  // cells per axis in the key (2^60 keys)
  auto key = [&](std::int64_t cx, std::int64_t cy, std::int64_t cz) { return (cx * B + cy) * B + cz; };
  std::vector<std::int64_t> k_of(static_cast<std::size_t>(nall));
  for (int i = 0; i < nall; ++i) k_of[i] = key(cell(i, 0), cell(i, 1), cell(i, 2));
  std::vector<int> order(static_cast<std::size_t>(nall));
  std::iota(order.begin(), order.end(), 0);
  std::sort(order.begin(), order.end(), [&](int a, int b) { return k_of[a] < k_of[b]; });
  std::unordered_map<std::int64_t, std::pair<int, int>> cells;  // key -> [begin, end) in order
  cells.reserve(static_cast<std::size_t>(nall));
  for (int q = 0; q < nall;) {
    int e = q;
    while (e < nall && k_of[order[e]] == k_of[order[q]]) ++e;
    cells.emplace(k_of[order[q]], std::make_pair(q, e));
    q = e;
  }
  // the periodic image of the cell a position lies in, along an insulated axis
  auto image = [&](int i, int a) { return std::floor((x[i][a] - boxlo[a]) / (boxhi[a] - boxlo[a])); };
  for (int i = 0; i < nlocal; ++i) {
    const std::int64_t cx = cell(i, 0), cy = cell(i, 1), cz = cell(i, 2);
    const int mi = mat[static_cast<std::size_t>(i)];
    for (std::int64_t dx = -1; dx <= 1; ++dx)
      for (std::int64_t dy = -1; dy <= 1; ++dy)
        for (std::int64_t dz = -1; dz <= 1; ++dz) {
          const auto it = cells.find(key(cx + dx, cy + dy, cz + dz));
          if (it == cells.end()) continue;
          for (int q = it->second.first; q < it->second.second; ++q) {
            const int j = order[q];
            if (j == i || tag[j] == tag[i]) continue;
            const Vec3 d{x[i][0] - x[j][0], x[i][1] - x[j][1], x[i][2] - x[j][2]};
            const double L = norm(d), overlap = radius[i] + radius[j] - L;
            if (!(overlap > 0)) continue;
            bool insulated = false;
            for (int a = 0; a < 3; ++a)
              if (c.insulate_across[a] && periodic[a] && image(i, a) != image(j, a)) insulated = true;
            if (insulated) continue;
            const int mj = mat[static_cast<std::size_t>(j)];
            // the branch in one order (the lower id first) on both of its ends, so that the two
            // rows hold the same bits and the matrix is exactly symmetric
            const bool first = tag[i] < tag[j];
            const int a = first ? i : j, b = first ? j : i, ma = first ? mi : mj, mb = first ? mj : mi;
            const double ra = radius[a], rb = radius[b];
            const double r_star = ra * rb / (ra + rb);
            const double e_star = mt.pair(ma, mb).e_star;
            const double fn = 4.0 / 3.0 * e_star * std::sqrt(r_star) * std::pow(overlap, 1.5);
            const double R = branch_resistance_pp(mt[ma].resistivity, mt[mb].resistivity, ra, rb, L, fn, e_star);
            g.branches.push_back({static_cast<std::uint32_t>(i), tag[j], 1.0 / R});
          }
        }
  }
  return g;
}

}  // namespace emdem::lmp
