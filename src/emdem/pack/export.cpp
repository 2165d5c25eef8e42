#include "emdem/pack/export.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include <fmt/format.h>

#include "emdem/core/error.hpp"
#include "emdem/util/files.hpp"

namespace emdem {

const std::vector<std::string>& cluster_formats() {
  static const std::vector<std::string> f{"emdem", "edem", "pfc3d", "yade", "lammps", "lammps-mol"};
  return f;
}

std::string cluster_stem(const std::string& out) {
  const auto dot = out.find_last_of('.');
  const auto slash = out.find_last_of('/');
  return dot != std::string::npos && (slash == std::string::npos || dot > slash) ? out.substr(0, dot) : out;
}

std::string cluster_file_for(const std::string& out, const std::string& format) {
  const std::string stem = cluster_stem(out);
  if (format == "emdem") return out;
  if (format == "edem") return stem + "_edem.csv";
  if (format == "pfc3d") return stem + "_pfc3d.p3dat";
  if (format == "yade") return stem + "_yade.py";
  if (format == "lammps") return stem + ".data";
  if (format == "lammps-mol") return stem + ".mol";
  throw Error("--format " + format, "unknown format", "use one of emdem, edem, pfc3d, yade, lammps, lammps-mol");
}

void write_cluster(const std::string& path, const std::string& format, const std::vector<Fragment>& f,
                   double density, const std::string& comment) {
  std::string s;
  auto mass = [&](double r) { return density * 4.0 / 3.0 * std::numbers::pi * r * r * r; };
  if (format == "emdem") {
    // read back by [[clusters]] file = ... (and [[particles]] csv)
    s = "x,y,z,radius\n";
    if (!comment.empty()) s += "# " + comment + "\n";
    for (const auto& q : f) s += fmt::format("{:.9g},{:.9g},{:.9g},{:.9g}\n", q.x.x, q.x.y, q.x.z, q.r);
  } else if (format == "edem") {
    s = "X (m),Y (m),Z (m),Radius (m)\n";
    for (const auto& q : f) s += fmt::format("{:.9g},{:.9g},{:.9g},{:.9g}\n", q.x.x, q.x.y, q.x.z, q.r);
  } else if (format == "pfc3d") {
    s = "; emdem Voro-Pack cluster: " + comment + "\n; bond the balls of group 'cluster' with a contact model of your choice\n";
    for (std::size_t i = 0; i < f.size(); ++i)
      s += fmt::format("ball create id {} radius {:.9g} position ({:.9g},{:.9g},{:.9g}) group 'cluster'\n", i + 1,
                       f[i].r, f[i].x.x, f[i].x.y, f[i].x.z);
  } else if (format == "yade") {
    s = "# emdem Voro-Pack cluster: " + comment + "\n# ((x, y, z), radius) in metres\nfrom yade import utils\n"
        "cluster = [\n";
    for (const auto& q : f) s += fmt::format("    (({:.9g}, {:.9g}, {:.9g}), {:.9g}),\n", q.x.x, q.x.y, q.x.z, q.r);
    s += "]\n# loose spheres (bond them with an interaction law), or O.bodies.appendClumped(...) for a clump\n"
         "ids = O.bodies.append([utils.sphere(c, r) for c, r in cluster])\n";
  } else if (format == "lammps") {
    Vec3 lo{1e300, 1e300, 1e300}, hi{-1e300, -1e300, -1e300};
    for (const auto& q : f)
      for (int k = 0; k < 3; ++k) {
        lo[k] = std::min(lo[k], q.x[k] - q.r);
        hi[k] = std::max(hi[k], q.x[k] + q.r);
      }
    if (f.empty()) lo = hi = Vec3{};
    s = fmt::format("LAMMPS data file: emdem Voro-Pack cluster {}\n\n{} atoms\n1 atom types\n\n", comment, f.size());
    s += fmt::format("{:.9g} {:.9g} xlo xhi\n{:.9g} {:.9g} ylo yhi\n{:.9g} {:.9g} zlo zhi\n\nAtoms # sphere\n\n",
                     lo.x, hi.x, lo.y, hi.y, lo.z, hi.z);
    for (std::size_t i = 0; i < f.size(); ++i)
      s += fmt::format("{} 1 {:.9g} {:.9g} {:.9g} {:.9g} {:.9g}\n", i + 1, 2 * f[i].r, density, f[i].x.x, f[i].x.y,
                       f[i].x.z);
  } else if (format == "lammps-mol") {
    s = fmt::format("# emdem Voro-Pack cluster {}\n\n{} atoms\n\nCoords\n\n", comment, f.size());
    for (std::size_t i = 0; i < f.size(); ++i)
      s += fmt::format("{} {:.9g} {:.9g} {:.9g}\n", i + 1, f[i].x.x, f[i].x.y, f[i].x.z);
    s += "\nTypes\n\n";
    for (std::size_t i = 0; i < f.size(); ++i) s += fmt::format("{} 1\n", i + 1);
    s += "\nDiameters\n\n";
    for (std::size_t i = 0; i < f.size(); ++i) s += fmt::format("{} {:.9g}\n", i + 1, 2 * f[i].r);
    s += "\nMasses\n\n";
    for (std::size_t i = 0; i < f.size(); ++i) s += fmt::format("{} {:.9g}\n", i + 1, mass(f[i].r));
  } else {
    throw Error("--format " + format, "unknown format", "use one of emdem, edem, pfc3d, yade, lammps, lammps-mol");
  }
  atomic_write(path, s);
}

}  // namespace emdem
