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

// Per-slot lookup of bonds, rebuilt when slots change: for slot s the bonds of which it is the
// a end (a range of bonds) and those of which it is the b end.
struct BondIndex {
  std::size_t live = 0;  // bonds [0, live) were intact at the build, in the order of their a ends' slots
  std::vector<std::uint32_t> slot_a, slot_b;  // per bond, current slots of its ends
  std::vector<std::uint32_t> a_row{0};        // per slot s: bonds [a_row[s], a_row[s + 1]) have s as a end
  std::vector<std::uint32_t> b_row{0};        // per slot s: b_entry[b_row[s] .. b_row[s + 1]) have s as b end
  std::vector<std::uint32_t> b_entry;         // bond indices
  std::vector<std::uint32_t> share_at;        // per slot: share_begin's answer, made by build
  // per bond, in words the vectorised update reads: its parameter set, and 1 while it is intact
  // with both ends present (the update clears it when the bond breaks)
  std::vector<std::int32_t> param, intact;
  // Slots of the particles' current order; a bond whose end has left the domain is marked
  // Bonds::kLost here. The bonds themselves are put in the order of their a ends' slots
  // (stable), broken and lost ones last: the bonds of a range of particles are then a range of
  // bonds (share_begin), which a thread updates reading the particles it integrates.
  void build(Bonds& bonds, const Particles& p);
  // Where the share of the bonds of particles [slot, ...) begins: the first bond of the first
  // slot from `slot` on whose bonds begin at a multiple of 8 (live if none does). A particle's
  // bonds as the a end are then all in one share, so one thread sums them; and the update's
  // vectors of eight bonds are the same whatever the shares, so a bond rounds alike in the
  // vector loop and in its remainder for any thread count.
  std::size_t share_begin(std::size_t slot) const;
};

// What a bond update leaves for the particles: per bond the force on its a end (the b end takes
// its negative) and the torque on its b end; per slot the force and torque summed over the
// bonds of which it is the a end (written only for slots that have such bonds).
struct BondLoads {
  std::vector<Vec3> force, torque_b;  // per bond
  std::vector<Vec3> sum_f, sum_t;     // per slot
  void resize(std::size_t bonds, std::size_t slots) {
    force.resize(bonds);
    torque_b.resize(bonds);
    sum_f.resize(slots);
    sum_t.resize(slots);
  }
};

// Bond forces: updates every intact bond's forces from the relative motion over dt, breaks
// bonds whose stresses exceed their strengths, and writes the loads on the bonds' ends. Returns
// the number of bonds broken this step. (Bonds [live, size) are broken: not updated.)
std::size_t update_bonds(Bonds& bonds, BondIndex& idx, const Particles& p, const Domain& dom, double dt, BondLoads& out);
// The same for bonds [k0, k1) only, for a thread inside a parallel region (out already sized);
// k0 and k1 from share_begin, so that the range holds whole a ends.
std::size_t update_bond_range(Bonds& bonds, BondIndex& idx, const Particles& p, const Domain& dom, double dt,
                              BondLoads& out, std::size_t k0, std::size_t k1);

// Pieces of the clustered particles held together by intact bonds (a fragment alone counts).
std::size_t count_fragments(const Bonds& bonds, const BondIndex& idx, const Particles& p);

}  // namespace emdem
