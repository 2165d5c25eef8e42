// Bonded particle model (Potyondy & Cundall, as EDEM's; thesis 2.3.1, 3.2.3, SPEC §2).
// A bond joins two fragments of one cluster: a disc of radius R_B = lambda min(r_i, r_j),
// area A = pi R_B^2, polar moment J = pi R_B^4 / 2, carrying a normal force, a shear force,
// a twisting and a bending moment, all updated incrementally from the relative motion
// (2.27-2.30). It breaks when the tensile stress F_n/A + |M_t| R_B / (J/2) exceeds sigma_max or
// the shear stress |F_t|/A + |M_n| R_B / J exceeds tau_max (2.31, 2.32), and never reforms.
// Bonds act in parallel with the Hertz-Mindlin contact of the two fragments.
#pragma once
#include <cstdint>
#include <vector>

#include "emdem/core/particles.hpp"
#include "emdem/engine/domain.hpp"

namespace emdem {

struct BondParams {
  double kn = 0;         // normal stiffness per unit area, N/m^3
  double kt = 0;         // shear stiffness per unit area, N/m^3
  double sigma_max = 0;  // tensile strength, Pa
  double tau_max = 0;    // shear strength, Pa
  double lambda = 1.0;   // bonded disk scale: R_B = lambda min(r_i, r_j)
  double contact_factor = 1.05;  // fragments bond when |x_i - x_j| <= c (r_i + r_j)
};

struct Bonds {
  std::vector<BondParams> params;
  // per bond
  std::vector<std::int64_t> a, b;  // particle ids (bonds survive slot reordering)
  std::vector<std::uint16_t> param;
  std::vector<double> rb;          // bond radius
  std::vector<double> fn;          // normal force on a, along n (a -> b); > 0 tension
  std::vector<double> mn;          // twisting moment on a, along n
  std::vector<Vec3> ft;            // shear force on a
  std::vector<Vec3> mt;            // bending moment on a
  std::vector<std::uint8_t> broken;  // 0 intact, kBroken, or kLost (an end left the domain)
  static constexpr std::uint8_t kBroken = 1, kLost = 2;
  std::size_t size() const { return a.size(); }
  std::size_t broken_count() const;  // broken by their stresses (eqs. 2.31, 2.32)
  std::size_t lost_count() const;    // gone with a particle that left the domain
  void add(std::int64_t ia, std::int64_t ib, double radius, std::uint16_t param_index);
  // Elastic energy stored in the intact bonds, J.
  double stored_energy() const;
};

// Per-slot lookup of bonds, rebuilt when slots change: for slot k the bonds where it is the
// a end (sign +1) or the b end (sign -1).
struct BondIndex {
  std::size_t live = 0;  // bonds [0, live) were intact at the build, in the order of their a ends' slots
  std::vector<std::uint32_t> slot_a, slot_b;  // per bond, current slots of its ends
  std::vector<std::uint32_t> row{0};          // per slot
  std::vector<std::int32_t> entry;            // bond index + 1, negated for the b end
  // per bond, in words the vectorised update reads: its parameter set, and 1 while it is intact
  // with both ends present (the update clears it when the bond breaks)
  std::vector<std::int32_t> param, intact;
  // Slots of the particles' current order; a bond whose end has left the domain is marked
  // Bonds::kLost here. The bonds themselves are put in the order of their a ends' slots
  // (stable), broken and lost ones last: the bonds of a range of particles are then a range of
  // bonds (first_of), which a thread updates reading the particles it integrates.
  void build(Bonds& bonds, const Particles& p);
  // Where the share of the bonds of particles [slot, ...) begins: the first bond whose a end's
  // slot is at least `slot`, rounded down to a multiple of 64 so that no vector of the update
  // and no cache line spans two threads' shares (live for slot = the particle count).
  std::size_t share_begin(std::size_t slot) const;
};

// Bond forces: updates every intact bond's forces from the relative motion over dt, breaks
// bonds whose stresses exceed their strengths, and writes per-bond force/torque records
// (on the a end; torque on b end separately). Returns the number of bonds broken this step.
std::size_t update_bonds(Bonds& bonds, BondIndex& idx, const Particles& p, const Domain& dom, double dt,
                         std::vector<Vec3>& force_a, std::vector<Vec3>& torque_a, std::vector<Vec3>& torque_b);
// (Bonds [live, size) are broken: their records are not updated.)
// The same for bonds [k0, k1) only, for a thread inside a parallel region (the result arrays
// already hold one entry per bond); each bond's update depends on that bond alone.
std::size_t update_bond_range(Bonds& bonds, BondIndex& idx, const Particles& p, const Domain& dom, double dt,
                              std::vector<Vec3>& force_a, std::vector<Vec3>& torque_a, std::vector<Vec3>& torque_b,
                              std::size_t k0, std::size_t k1);

// Pieces of the clustered particles held together by intact bonds (a fragment alone counts).
std::size_t count_fragments(const Bonds& bonds, const BondIndex& idx, const Particles& p);

}  // namespace emdem
