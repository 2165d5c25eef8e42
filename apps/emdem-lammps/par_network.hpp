// The resistor network of a packing distributed over MPI ranks (thesis eqs. 4.16-4.20, the
// same network as emdem's own electric/network.hpp): one node per atom, owned by the rank that
// owns the atom; electrode sets fixed at the source (1 V) or sink (0 V) potential; nodes not
// connected to both electrodes dropped; the reduced, symmetrically scaled Laplacian solved by
// hypre's conjugate gradients with a BoomerAMG preconditioner; R from the dissipated power.
#pragma once
#include <mpi.h>

#include <cstdint>
#include <limits>
#include <string>
#include <unordered_map>
#include <vector>

namespace emdem::lmp {

// A node: an atom this rank owns. fixed: 0 free, 1 in the source set, 2 in the sink set.
struct ParNode {
  std::int64_t tag;
  std::uint8_t fixed;
};

// A branch in the row of its local end `a` (an index into the nodes): to the atom with this
// tag (owned here or by another rank), or to an electrode wall (tag -1 source, -2 sink). A
// branch between two atoms is listed once at each end, on one rank or on two.
struct ParBranch {
  std::uint32_t a;
  std::int64_t tag;
  double conductance;  // S
};

struct ParSettings {
  bool current_mode = false;  // false: `value` volts across the electrodes; true: `value` amperes
  double value = 1.0;
  double tolerance = 1e-12;   // PCG relative residual (two-norm)
  int max_iterations = 2000;
};

struct ParResult {
  bool open = true;  // no conducting path between the electrodes
  double resistance = std::numeric_limits<double>::infinity();  // Ohm
  double current = 0;        // A
  double voltage = 0;        // V
  std::int64_t active = 0;   // particle nodes in the solved network, all ranks
  std::int64_t branches = 0; // conducting branches, all ranks
  std::int64_t links = 0;    // links between ranks' components joined at rank 0 (its serial share)
  int iterations = 0;
  double residual = 0;       // final relative residual of the scaled system
  double kirchhoff_error = 0;  // max over free nodes |sum I| / current through the network
  // seconds, the slowest rank's: the far ends' owners and the components (directory, links to
  // rank 0), the rows and hypre's matrix, hypre's setup and solve, the currents
  double components_seconds = 0, assembly_seconds = 0, solve_seconds = 0, currents_seconds = 0;
  std::vector<double> potential;         // per local node, V (0 when dropped)
  std::vector<double> particle_current;  // per local node: half the sum of |branch currents|, A
};

// Every rank throws the same emdem::Error when any rank's `local_error` is not empty (the lowest
// such rank's message), so that no rank is left waiting in a collective call.
void agree(MPI_Comm comm, const std::string& local_error);

class ParNetwork {
 public:
  explicit ParNetwork(MPI_Comm comm) : comm_(comm) {}
  // Collective: every rank calls it with its own nodes and branches. Throws emdem::Error
  // (the same message on every rank) for a tag owned twice or a branch to an atom no rank owns.
  ParResult solve(const std::vector<ParNode>& nodes, const std::vector<ParBranch>& branches, const ParSettings& s);

 private:
  MPI_Comm comm_;
  std::unordered_map<std::int64_t, double> last_potential_;  // unit-solve potentials by tag: the next solve's start
};

}  // namespace emdem::lmp
