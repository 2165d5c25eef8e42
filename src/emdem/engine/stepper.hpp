// Velocity-Verlet stepper: neighbour update -> contact forces -> wall forces -> integrate ->
// servo controllers. Particles are split into chunks of equal work whose count depends on the
// particle count alone; each chunk sums its own pairs in pair order, and the pairs that reach
// into a later chunk are added afterwards, so results are identical for any thread count.
#pragma once
#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "emdem/engine/contacts.hpp"
#include "emdem/engine/neighbor_list.hpp"
#include "emdem/engine/pair_kernel.hpp"
#include "emdem/engine/spin_barrier.hpp"
#include "emdem/engine/thread_split.hpp"
#include "emdem/engine/world.hpp"

namespace emdem {

// A cross-chunk pair's j side: the pair's force on i (j gets minus it) and its torque on j.
struct CrossSide {
  Vec3 f, tj;
};

class Stepper {
 public:
  explicit Stepper(World& w) : w_(w) {}
  // Builds neighbour data and computes the initial forces. Call once before step().
  void setup();
  void step();
  // n steps, the same as n calls of step() (the runner calls it between outputs): each step's
  // finishing pass also drifts the particles for the next one.
  void steps(std::int64_t n);
  // Neighbour rebuild now (also used after restoring a checkpoint without a stored list).
  void rebuild();
  // Forces and torques on every particle and wall; with kick > 0 also v += kick f/m (and w).
  // Needs the neighbour data of setup(), rebuild() or restore_derived() (chunks included).
  void compute_forces(double kick = 0);

  std::size_t pair_contacts() const;   // touching particle pairs
  std::size_t wall_contacts() const;   // touching particle-wall contacts
  double kinetic_energy() const;       // translational + rotational, J
  // The watchdog at an output: throws an Error naming the step and a particle when the state
  // has a non-finite position or velocity, a contact overlaps more than World::max_overlap
  // of its smaller radius, or the kinetic energy exceeds twice the energy the particles held
  // and the walls gave them since the last call (or the first: watch_energy). (Every step also
  // stops when a particle would cross half the skin in one step with the skin at its largest:
  // a blow-up the neighbour list cannot follow.)
  void watch();
  double translational_energy() const; // sum of m v^2 / 2, J
  std::int64_t rebuild_count() const { return rebuilds_; }
  // Pairs whose surfaces are closer than this fraction of the skin are selected for the force
  // kernel, anew whenever the particles may have closed half of it. Only speed depends on it.
  void set_selection_margin(double fraction_of_skin) {
    select_fraction_ = fraction_of_skin;
    select_ = true;
  }
  // Forces the code paths chosen by the data size (prefetching, one-pass finishing): 0 or 1,
  // -1 back to the size. For tests and tuning; results do not depend on it.
  void set_beyond_cache(int forced) {
    force_beyond_cache_ = forced;
    if (forced >= 0) beyond_cache_ = forced == 1;
  }
  std::size_t lost_particles() const { return lost_; }
  // The contacts of the last force evaluation, for probes (network, analyses).
  ContactView contacts() const { return {pairs, pfn, pforce, wc}; }

  // State carried by checkpoints.
  PairList pairs;
  WallContacts wc;
  std::vector<Vec3> x_ref;
  double wall_travel = 0;
  // Elastic normal force of every listed pair at the last force evaluation (0 when not touching),
  // and the whole contact force on i from j (valid where pfn > 0).
  std::vector<double> pfn;
  std::vector<Vec3> pforce;
  // A deforming periodic cell since the last rebuild: the product of its steps' stretches (the
  // affine map of x_ref, so that displacements are measured about the affine motion) and the
  // sum of its largest strain rate times dt (pairs close by that times their distance).
  Vec3 cell_stretch{1, 1, 1};
  double cell_strain = 0;
  // Bonds: slot lookup (rebuilt with the neighbour list) and the loads on their ends.
  BondIndex bond_index;
  BondLoads bond_loads;
  // The bound on any particle's displacement since the last rebuild, which decides when the
  // next one is due: checkpoints carry it, so a restarted run rebuilds at the same steps.
  double& displacement_bound() { return disp_bound_; }
  // The skin of the current neighbour list: the case's, or larger while a particle moves a
  // quarter of the case's skin or more in one step (a fragment shot out of a squeezed layer),
  // so that the list still follows it (largest_skin()); checkpoints carry it.
  double& skin() { return skin_; }
  double skin() const { return skin_; }
  double largest_skin() const;
  // After restoring `pairs`, `wc`, `x_ref` (and the bound) from a checkpoint: rebuild the
  // derived indexes.
  void restore_derived();
  // Whether the contact forces of the present state are computed (false after a restore until
  // the first step: a checkpoint holds the springs, not the forces they give).
  bool forces_known() const { return forces_known_; }

 private:
  void build_wall_contacts(const std::vector<std::uint32_t>& perm, std::size_t old_n);
  void wall_forces_of(std::uint32_t i, Vec3& f, Vec3& t);
  // wall forces of chunk c's particles [p0, p1), and the chunk's loads on the walls
  void wall_chunk(std::size_t c, std::uint32_t p0, std::uint32_t p1, Vec3* f, Vec3* t, bool record);
  struct WallLoad {
    Vec3 force, torque;  // on the wall (torque about its torque point)
  };
  std::vector<WallLoad> chunk_load_;  // per chunk, per wall: the chunk's particles' loads, summed in wall_loads
  void compute_extent();
  void find_models();  // the contact-model rows the pair table uses, the history they keep
  std::uint32_t models_ = 0;
  int hist_w_ = 0;                          // history doubles per contact: the largest of the models'
  std::vector<std::uint8_t> hist_vectors_;  // per pair type, how many of them are plane vectors
  // a wall contact's history (null without extended models); a candidate that does not touch
  double* wall_hist(std::size_t k);
  void clear_wall_contact(std::size_t k);
  template <bool Periodic>
  void extended_models(const PairInputs& in, PairOutputs& out, std::size_t b0, std::size_t b1, bool compact);
  void build_chunks();  // chunk ranges (equal work) and the cross-chunk pair lists
  // chunks: one per kChunkParticles particles, at most kChunks; a small problem at least
  // kChunksToShare of kChunkMin particles or more, so that threads can share it evenly
  static constexpr std::size_t kChunks = 64, kChunkParticles = 512, kChunksToShare = 12, kChunkMin = 128;
  template <bool Periodic>
  void chunk_forces(std::size_t c, bool select, bool record);  // forces of chunk c (selecting its pairs first; record: pfn)
  // kicks and drift of particles [i0, i1) (or of particle i under f, t); the largest squared speed raises v2
  void kick_drift(std::size_t i0, std::size_t i1, double kick, bool drift, double& v2);
  void kick_drift_one(std::size_t i, const Vec3& f, const Vec3& t, double kick, bool drift, double& v2);
  double max_displacement2(std::size_t i0, std::size_t i1) const;  // largest squared, since the rebuild (x_ref)
  // a thread's part of the passes of a step (th: thread number in the team)
  void displacement_pass(std::size_t th);
  void drift_pass(std::size_t th);
  void chunk_pass(std::size_t th, bool select, bool record);
  void finish_pass(std::size_t th, double kick, bool drift);
  std::int64_t segment(std::int64_t n);  // up to n steps in one parallel region
  void advance_walls();  // the walls' rigid motion and the cell's deformation over one step, the clock
  void carry_with_cell(std::size_t i0, std::size_t i1);  // particles [i0, i1) mapped with one step of the cell's deformation
  double list_reach_ = 0;  // the neighbour list's listing distance (largest diameter + skin)
  void servo();          // servo walls' velocities from their loads
  void watch_energy(const std::string& at, double stored);  // stored: sum of f_n delta over the contacts
  // The energy check's books: the walls' work on the particles since the last watch() (summed
  // in wall_loads), the bound on the energy held at the last and at the first watched row
  // and the work since the first. A deforming cell (whose work is not summed) or gravity along
  // a periodic axis start the books again at the next row. Not in checkpoints: a restarted run
  // starts them at its first row.
  double wall_work_ = 0, energy_row_ = 0, energy_first_ = 0, work_first_ = 0;
  struct WallMove {
    Vec3 shift;
    double turn = 0;
  };
  std::vector<WallMove> wall_move_;  // each wall's move since its loads were last summed
  bool energy_open_ = false, energy_untracked_ = false;
  void wall_loads();  // wall forces and torques from the wall contacts' results
  void reset_pair_results();  // per-pair records (touching selection, normal force) sized to the pair list
  World& w_;
  CellGrid grid_;
  double extent_ = 0;  // farthest domain corner from any wall axis (rotation travel)
  std::int64_t rebuilds_ = 0;
  std::size_t lost_ = 0;
  std::vector<std::uint8_t> doomed_;  // per slot: engulfed, left out of the rebuild that follows
  std::vector<std::uint32_t> chunk_;  // chunk c holds particles [chunk_[c], chunk_[c + 1])
  // pairs (i in an earlier chunk, j): their j sides (force on i, torque on j) of the last
  // evaluation grouped by j (CSR cross_row_, in pair order), and each listed pair's slot there
  std::vector<std::uint32_t> cross_row_, cross_slot_;
  std::vector<CrossSide> cross_side_;
  // the data of a force evaluation exceed the cache: the force pass prefetches j particles and
  // the finishing pass runs in one pass (set at every rebuild unless forced, see below)
  bool beyond_cache_ = false;
  int force_beyond_cache_ = -1;  // -1: by the data size; 0, 1: forced
  // which thread takes which chunks and which particles (integration, finishing pass)
  ThreadSplit chunk_split_, particle_split_;
  SpinBarrier barrier_;
  struct alignas(64) DriftMax {  // per thread, a cache line each
    double m2, v2;  // largest squared displacement since the rebuild (when asked for), squared speed
  };
  std::vector<DriftMax> drift_max_;
  double disp_bound_ = 0;  // bound on any particle's displacement since the rebuild, m
  // the listed pairs selected as possibly touching (pair index, particles), compacted per chunk
  // (chunk c's from pairs.row[chunk_[c]] to chunk_selected_[c]); kept from one selection to the
  // next, made when select_ is set: after a rebuild or restore, by compute_forces(), and when the
  // particles may have drifted by half the margin since the last one
  std::vector<std::uint32_t> touching_, touching_i_, touching_j_;
  std::vector<std::size_t> chunk_selected_;
  // chunk c's kernel runs over its compacted selection (else over all its listed pairs in place)
  bool compacted(std::size_t c) const;
  // the springs of the pairs a chunk's kernel runs over live in sel_spring_ (x, y, z; at the
  // kernel's slots: selection order when compacted, the listed order otherwise) while the
  // chunk's spring_live_ is set: the kernel reads and writes them there in sequence.
  // pairs.spring gets them back at every new selection of the chunk and at the end of every
  // steps() and force evaluation (checkpoints and rebuilds read it)
  std::array<std::vector<double>, 3> sel_spring_;
  std::vector<char> spring_live_;
  void put_back_springs(std::size_t c);
  void sync_springs();
  bool select_ = true;
  bool forces_known_ = false;
  double select_travel_ = 0;  // bound on any particle's travel since the last selection, m
  double select_fraction_ = 0.1;  // margin, as a fraction of the skin (only speed depends on it)
  double select_margin() const { return select_fraction_ * skin_; }
  double skin_ = 0;  // the current list's skin (see skin())
  void choose_skin();  // skin_ for a new list, from the particles' largest speed
  void evaluate(double kick, bool select);  // compute_forces, selecting anew or not
};

}  // namespace emdem
