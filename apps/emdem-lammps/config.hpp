// The network file of emdem-lammps (docs/lammps.md): the run the driver makes, the network's
// electrodes and supply, and the materials of the LAMMPS atom types, read through emdem's
// key declarations (units, ranges, unknown keys named with their line).
#pragma once
#include <string>
#include <vector>

#include "emdem/core/materials.hpp"
#include "emdem/core/vec3.hpp"
#include "emdem/geometry/wall.hpp"

namespace emdem::lmp {

struct ElectrodeConfig {
  std::string name;
  enum class Kind { Group, Region, Variable, CellFace, Plane } kind = Kind::Group;
  std::string ref;               // the group, region or atom-style variable
  int face_axis = -1, face_side = 0;  // cell face: the atoms cut by the upper (+1) or lower (-1) face along this axis
  Vec3 point, normal;            // plane: a point and the normal towards the atoms
  std::string offset_variable;   // plane: an equal-style variable moving it along the normal (m), or ""
  int material = -1;             // plane: the wall's material
  std::string where;             // the electrode's place in the file, for messages
};

// A wall of the LAMMPS input driven as emdem's servo walls are (the same law, WallMotion's),
// closed by the driver every `interval` steps: it reads the wall's force on the atoms from a
// LAMMPS compute and redefines the equal-style variable the wall's region moves by.
struct ServoConfig {
  bool on = false;
  std::string force;     // the global scalar compute: the wall's force on the atoms along the axis, N
  std::string position;  // the equal-style variable: the wall's displacement along its axis since the run began, m
  int axis = 2, sense = -1;  // the wall compresses moving along sense x axis
  WallMotion motion;     // target, ramp, gain, speed limit, approach (servo_direction unused)
  long long interval = 10;
};

struct Config {
  std::string file;
  long long steps = 0;      // the driver's run after the input (0: solve the input's state once)
  long long interval = 0;   // steps between solves
  ElectrodeConfig source, sink;
  ServoConfig servo;
  bool current_mode = false;
  double value = 1.0;       // V or A
  double tolerance = 1e-12;
  int max_iterations = 2000;
  bool insulate_across[3] = {false, false, false};
  std::string series;       // CSV of the solves (rank 0)
  std::string dump;         // per-atom file of each solve ('*': the step), or ""
  MaterialTable materials;  // every pair defined (for E*)
  std::vector<int> type_material;  // LAMMPS atom type -> material (index 0 unused; -1 none)
};

// Reads and checks the network file; throws emdem::Error naming the file, line and key.
Config read_config(const std::string& path);

}  // namespace emdem::lmp
