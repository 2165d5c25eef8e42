// The resistor network of a packing (thesis 4.16-4.20): one node per particle plus one per
// electrode, one branch per conducting contact, Kirchhoff's current law at every particle
// node. Nodes not connected to both electrodes are dropped (they carry no current); an open
// circuit gives infinite resistance. The reduced Laplacian is symmetrically diagonally
// scaled and solved by a sparse LDL^T factorisation (Eigen, AMD ordering; default) or
// preconditioned CG with a warm start, refined in extended precision; every solve checks
// its residual.
#pragma once
#include <array>
#include <cstdint>
#include <limits>
#include <string>
#include <tuple>
#include <vector>

#include "emdem/geometry/insertion.hpp"
#include "emdem/engine/contacts.hpp"
#include "emdem/engine/world.hpp"

namespace emdem {

struct Electrode {
  std::string name;
  int wall = -1;          // a wall, or
  Region region;          // the particles whose centres lie in this region (wall < 0), or
  int face_axis = -1;     // the particles cut by a face of the (periodic) cell along this axis:
  int face_side = 0;      // +1 the upper face (x + r above it), -1 the lower (x - r below it)
  bool contains(const Vec3& x, double r, const Domain& d) const {
    if (face_axis < 0) return region.contains(x);
    return face_side > 0 ? x[face_axis] + r > d.hi[face_axis] : x[face_axis] - r < d.lo[face_axis];
  }
};

struct ElectricSettings {
  bool enabled = false;
  Electrode source, sink;  // current enters at source, leaves at sink (sink at 0 V)
  enum class Mode { Voltage, Current } mode = Mode::Voltage;
  double value = 1.0;      // V or A
  enum class Solver { Direct, CG } solver = Solver::Direct;
  double tolerance = 1e-12;  // CG relative residual
  std::int64_t every = 0;    // solve every N steps (0: at output times)
  std::array<bool, 3> insulate_across{false, false, false};  // no branch across the periodic boundary of these axes
};

struct Branch {
  std::uint32_t a;           // particle slot
  std::int64_t b;            // particle slot, or -1 - electrode index (0 source, 1 sink)
  double conductance;        // S
  double fn;                 // elastic normal force, N
  Vec3 pa, pb;               // end points for display (centre, centre or contact point)
  double current = 0;        // A, from a to b
};

struct NetworkResult {
  bool solved = false;
  bool open = true;          // no conducting path between the electrodes
  double resistance = std::numeric_limits<double>::infinity();  // Ohm
  double current = 0;        // A
  double voltage = 0;        // V (source - sink)
  std::size_t active = 0;    // particle nodes in the solved network
  std::vector<double> potential;  // per particle slot, V (0 for inactive)
  std::vector<double> particle_current;  // per slot: half the sum of |branch currents|, A
  std::vector<std::uint8_t> electroactive;  // per slot
  std::vector<Branch> branches;
  double kirchhoff_error = 0;  // max over free nodes |sum I| / current through the network
  double residual = 0;         // max-norm residual of the scaled system / max-norm of its rhs
  double current_in = 0, current_out = 0;  // A through the source and the sink electrode (diagnostic)
  int iterations = 0;          // CG
};

class Network {
 public:
  explicit Network(const ElectricSettings& s) : s_(s) {}
  // Builds branches from the current contacts and solves.
  NetworkResult solve(const World& w, const ContactView& c);
  // Writes the last reduced system K V = b (Matrix Market) with the node list, for checking
  // a solve independently.
  void export_system(const std::string& dir) const;

 private:
  ElectricSettings s_;
  // last system
  std::vector<std::int64_t> node_id_;  // particle id of each unknown
  std::vector<std::tuple<int, int, double>> triplets_;
  std::vector<double> rhs_;
  std::vector<double> last_solution_;
  std::vector<std::int64_t> last_ids_;
  std::vector<double> g_pair_;  // work buffer
};

// BS 1377-2 test sieve apertures (m), ascending.
const std::vector<double>& bs1377_sieves();
// Electroactivity index per sieve class (4.22): rows of (lower aperture, upper aperture,
// fragments, electroactive fragments, index).
std::string electroactivity_csv(const World& w, const NetworkResult& r);

}  // namespace emdem
