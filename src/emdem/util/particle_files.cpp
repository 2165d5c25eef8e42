#include "emdem/util/particle_files.hpp"

#include <algorithm>
#include <fstream>
#include <sstream>

#include "emdem/core/error.hpp"
#include "emdem/util/files.hpp"
#include "emdem/util/csv.hpp"

namespace emdem {


std::vector<ParticleRecord> read_particle_csv(const std::string& path, double scale) {
  std::ifstream f = open_input(path, "cannot open particle CSV", "check the path (relative to the case file)");
  std::string line;
  if (!std::getline(f, line)) throw Error(path + ":1", "empty file", "write a header x,y,z,radius[,material]");
  const auto head = split_fields(line);
  auto col = [&](const std::string& name) {
    auto it = std::find(head.begin(), head.end(), name);
    return it == head.end() ? -1 : static_cast<int>(it - head.begin());
  };
  const int cx = col("x"), cy = col("y"), cz = col("z"), cr = col("radius"), cm = col("material");
  if (cx < 0 || cy < 0 || cz < 0 || cr < 0)
    throw Error(path + ":1", "header must name columns x, y, z, radius (and optionally material)",
                "write the first line as x,y,z,radius,material");
  std::vector<ParticleRecord> out;
  int ln = 1;
  while (std::getline(f, line)) {
    ++ln;
    if (line.find_first_not_of(" \t\r") == std::string::npos || line[0] == '#') continue;
    const auto c = split_fields(line);
    const std::string where = path + ":" + std::to_string(ln);
    if (static_cast<int>(c.size()) < static_cast<int>(head.size()))
      throw Error(where, "has " + std::to_string(c.size()) + " columns, the header has " + std::to_string(head.size()),
                  "give every row all columns");
    ParticleRecord r;
    r.x = {parse_number(c[cx], where) * scale, parse_number(c[cy], where) * scale, parse_number(c[cz], where) * scale};
    r.radius = parse_number(c[cr], where) * scale;
    if (!(r.radius > 0)) throw Error(where, "radius must be positive", "fix the radius");
    if (cm >= 0) r.material = c[cm];
    out.push_back(r);
  }
  return out;
}

std::vector<ParticleRecord> read_lammps_data(const std::string& path) {
  std::ifstream f = open_input(path, "cannot open LAMMPS data file", "check the path (relative to the case file)");
  std::string line;
  long long natoms = -1;
  int ln = 0;
  std::vector<ParticleRecord> out;
  bool in_atoms = false;
  while (std::getline(f, line)) {
    ++ln;
    if (ln == 1) continue;  // the title line, whatever it says
    const std::string body = line.substr(0, line.find('#'));
    std::istringstream ls(body);
    if (!in_atoms) {
      if (body.find("atoms") != std::string::npos && natoms < 0) {
        ls >> natoms;
        continue;
      }
      if (body.find("Atoms") != std::string::npos) {
        if (line.find('#') != std::string::npos && line.find("sphere") == std::string::npos)
          throw Error(path + ":" + std::to_string(ln), "Atoms section is not atom_style sphere",
                      "write the data file with atom_style sphere (id type diameter density x y z)");
        in_atoms = true;
      }
      continue;
    }
    if (body.find_first_not_of(" \t\r") == std::string::npos) {
      if (!out.empty()) break;
      continue;
    }
    long long id;
    int type;
    double d, rho, x, y, z;
    if (!(ls >> id >> type >> d >> rho >> x >> y >> z))
      throw Error(path + ":" + std::to_string(ln), "malformed atom line", "expected: id type diameter density x y z");
    if (!(d > 0)) throw Error(path + ":" + std::to_string(ln), "diameter must be positive", "fix the diameter");
    out.push_back({{x, y, z}, 0.5 * d, std::to_string(type), rho});
  }
  if (!in_atoms) throw Error(path, "no Atoms section", "write a LAMMPS data file with an 'Atoms # sphere' section");
  if (natoms >= 0 && static_cast<long long>(out.size()) != natoms)
    throw Error(path, "header says " + std::to_string(natoms) + " atoms but " + std::to_string(out.size()) +
                          " were read", "fix the atom count or the Atoms section");
  return out;
}

}  // namespace emdem
