// The network of a running LAMMPS instance, seen by one rank: its atoms as nodes (those of the
// source and sink sets fixed), and a branch for every touching pair it owns an end of and for
// every atom overlapping an electrode plane, with the thesis' branch resistances (eqs. 4.1-4.15,
// electric/resistance.hpp: the same code as emdem's network).
#pragma once
#include <vector>

#include "config.hpp"
#include "par_network.hpp"

namespace emdem::lmp {

struct Gathered {
  std::vector<ParNode> nodes;       // one per local atom, in LAMMPS' local order
  std::vector<ParBranch> branches;
  double plane_force[2] = {0, 0};   // this rank's Hertz load on the source and sink planes, N
};

// Collective over the ranks of the LAMMPS instance (one reduction of the largest radius, made
// before anything that can throw, so that an error on some ranks leaves none waiting). It
// reads the ghost atoms, so LAMMPS must have set up a run before it is called.
Gathered gather(void* lmp, MPI_Comm comm, const Config& c, const std::string& source_var, const std::string& sink_var);

}  // namespace emdem::lmp
