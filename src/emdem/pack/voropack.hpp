// Voro-Pack (thesis ch. 3.6.2, SPEC §5): a grain's volume filled with polydisperse spherical
// fragments whose size distribution follows a target, by Laguerre-Voronoi relaxation.
//   1. diameters sampled bin by bin to `density` x the bounding box volume (psd.hpp);
//   2. centres scattered uniformly in the shell's bounding box;
//   3. periodic radical tessellation of the box, Lloyd steps (each generator moved to its
//      cell's centroid) with the weights (s r_i)^2, s grown linearly from 0 to 1 over
//      `grow_iterations` so that small cells are not swallowed, then at full weight until the
//      mean centroid shift gamma (eq. 3.5) falls below `tolerance` x the mean radius;
//   4. the largest inscribed sphere (Chebyshev centre) of each final cell;
//   5. the spheres kept whose centres lie inside the shell (or, with Trim::Whole, that lie
//      wholly inside it).
#pragma once
#include <cstdint>
#include <vector>

#include "emdem/pack/cluster.hpp"
#include "emdem/pack/psd.hpp"
#include "emdem/pack/shell.hpp"

namespace emdem {

struct VoroPackOptions {
  double density = 0.64;     // solid fraction of the sampled spheres in the box
  int grow_iterations = 20;  // Lloyd steps over which the weights grow to full size
  double tolerance = 0.05;   // gamma / mean radius at which the relaxation stops
  int max_iterations = 300;  // Lloyd steps in all, at most
  bool match_volumes = true;  // false: the thesis' plain Lloyd with weights (s r_i)^2
  bool match_spheres = true;  // at full size, steer the inscribed radii (not the volumes)
  double weight_relaxation = 0.5;
  double over_relaxation = 1.8;   // Lloyd step x += omega (centroid - x), over-relaxed
  enum class Trim { Centre, Whole } trim = Trim::Centre;
  int threads = 0;           // 0: all cores
  std::size_t max_generators = 2000000;  // refuse a distribution that would need more (about 0.8 ms each)
};

struct VoroPackStep {
  int iteration;
  double weight_scale;  // s: the weights are (s r_i)^2
  double gamma;         // eq. 3.5, m
  int empty_cells;
  double volume_error;  // rms of (V_i - V_i*) / V_i*
};

struct VoroPackResult {
  std::vector<Fragment> fragments;   // centres relative to the shell's centre
  // Pairs of fragments (indices, first < second) whose cells share a face, not across the
  // periodic boundary: the bonds of a bonded-cell grain.
  FragmentPairs neighbours;
  std::vector<VoroPackStep> convergence;
  bool converged = false;
  std::size_t sampled = 0;           // generators in the box
  std::size_t empty_cells = 0;       // swallowed at the end (no sphere)
  std::vector<double> target;        // % passing at psd.size
  std::vector<double> produced;      // % passing of the fragments at psd.size
  double r2 = 0, rmse = 0;           // eq. 3.6, 3.7
};

VoroPackResult voro_pack(const Shell& shell, const Psd& psd, std::uint64_t seed, const VoroPackOptions& opt);

}  // namespace emdem
