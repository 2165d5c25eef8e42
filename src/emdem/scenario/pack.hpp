// `emdem pack`: a Voro-Pack cluster for a shape and a fragment size distribution, written in
// the formats asked for, with the produced distribution and the relaxation's convergence.
#pragma once
#include <cstdint>
#include <string>
#include <vector>

#include "emdem/pack/voropack.hpp"

namespace emdem {

struct PackArgs {
  std::string shape, psd, out;
  std::uint64_t seed = 1;
  std::vector<std::string> formats;  // besides the emdem CSV at `out`
  double stl_scale = 1.0;
  double density_kg = 2650.0;        // for the LAMMPS masses
  double band_lo = 0, band_hi = 100;  // % passing: the part of the distribution to fill from (psd_band)
  VoroPackOptions opt;
};

// Writes OUT (x,y,z,radius), OUT_bonds.csv (i,j: fragments whose cells share a face), OUT_fsd.csv (size, target and produced % passing),
// OUT_convergence.csv (gamma per Lloyd step) and one file per format. Returns the exit code.
int pack_command(const PackArgs& a);

}  // namespace emdem
