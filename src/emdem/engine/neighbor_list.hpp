// Cell-grid neighbour search with a Verlet skin. Particles are sorted by cell at every
// rebuild (neighbours near in memory); the half pair list is stored row by row (pairs (i, j)
// with j > i, partners increasing), so the stepper can sum forces in pair order without
// atomics. Tangential history lives in the list and is carried across rebuilds.
#pragma once
#include <cstdint>
#include <functional>
#include <vector>

#include "emdem/core/particles.hpp"
#include "emdem/engine/domain.hpp"

namespace emdem {

struct PairList {
  std::vector<std::uint32_t> row{0};  // size n+1: pairs of i are [row[i], row[i+1])
  std::vector<std::uint32_t> j;       // partner slot, j > i
  std::vector<Vec3> spring;           // tangential displacement of i relative to j
  std::vector<double> hist;           // history_width per pair for contact models beyond "hm", else empty
  int history_width = 0;
  std::vector<std::uint32_t> i;       // first slot of each pair (derived from row)
  std::size_t size() const { return j.size(); }
  void fill_first(std::size_t n);  // fills i from row
};

class CellGrid {
 public:
  // Cells of at least `cell` size covering the domain; throws when a periodic length is
  // shorter than two cells' worth of interaction range.
  void setup(const Domain& d, double cell, std::size_t n_particles);
  // Stable counting sort of slots by cell, cells taken in Morton (Z-curve) order so that
  // neighbouring cells in every direction stay near in memory: new slot k <- old slot perm[k].
  std::vector<std::uint32_t> sort_order(const std::vector<Vec3>& x) const;
  // After the particles are in sorted order: fill cell ranges.
  void bin(const std::vector<Vec3>& x);
  int cell_of(const Vec3& x) const;
  int cell_of(const Vec3& x, int cc[3]) const;  // also gives the cell's coordinates
  // Unique neighbour cells (including c itself) of cell c, at coordinates cc, whose Morton
  // rank is not below c's: once bin() has run, the cells that can hold a particle after one
  // of c's, in no order.
  void neighbours(int c, const int cc[3], std::vector<int>& out) const;
  std::uint32_t start(int c) const { return start_[c]; }
  std::uint32_t end(int c) const { return end_[c]; }
  int count() const { return nc_[0] * nc_[1] * nc_[2]; }

 private:
  Domain dom_;
  int nc_[3] = {1, 1, 1};
  double inv_[3] = {1, 1, 1};
  std::vector<std::uint32_t> start_, end_;
  std::vector<std::uint32_t> rank_, order_;  // cell -> Morton rank, rank -> cell
  int stencil_[27] = {};                     // index offsets of the 27 cells around an inner cell
};

// Builds the half list of all pairs closer than r_i + r_j + skin (minimum image on periodic
// axes). `x` must be in the grid's sorted order.
void build_pairs(const CellGrid& grid, const Particles& p, const Domain& d, double skin, PairList& out);

// Copies tangential springs (and the models' history, when both lists have it) from `old`
// (built on old slots) into `now`, where old slot of new slot k is perm[k]. A pair found with
// its ends swapped gets the negated spring and history vectors.
// vectors(a, b): how many leading history doubles of the pair of new slots (a, b) are plane vectors.
void transfer_history(const PairList& old, const std::vector<std::uint32_t>& perm, std::size_t old_n,
                      PairList& now, const std::function<int(std::uint32_t, std::uint32_t)>& vectors = {});

}  // namespace emdem
