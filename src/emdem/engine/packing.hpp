// Measures of a packing from its contacts (thesis ch. 5.2.2-5.2.3): the Love-Weber stress
// tensor, the fabric tensor of contact normals (eq. 5.3), the coordination number (eq. 5.2), the
// void ratio (eq. 5.1) and the mean Hertz contact area.
#pragma once
#include <array>
#include <cstddef>

#include "emdem/engine/contacts.hpp"
#include "emdem/engine/world.hpp"
#include "emdem/geometry/insertion.hpp"

namespace emdem {

using Tensor = std::array<std::array<double, 3>, 3>;

struct PackingState {
  Tensor stress{};        // Pa, compression positive: (1/V) sum over touching pairs of f_i l_j
  Tensor fabric{};        // (1/N_c) sum n_i n_j over touching pairs (eq. 5.3)
  std::size_t contacts = 0;  // touching particle pairs
  double volume = 0;      // m^3, the box
  double solids = 0;      // m^3, the particles' volume
  double mean_contact_area = 0;  // m^2, mean of pi r_c^2 with r_c from eq. 4.3
  double void_ratio() const { return solids > 0 ? (volume - solids) / solids : 0; }  // eq. 5.1
};

// The state of the particle pairs in the box (walls and bonds are not counted).
PackingState packing_state(const World& w, const ContactView& c);
// Its Love-Weber stress alone (what a stress-held cell reads at every stage check).
Tensor contact_stress(const World& w, const ContactView& c);

// Averages over a region (a probe): the particles whose centres lie in it, their volume over
// the region's (solid fraction), their mean number of touching particle contacts (each contact
// counted at each end inside), and the Love-Weber stress of the pair contacts whose contact
// point lies in it over the region's volume.
struct RegionState {
  std::size_t particles = 0;
  double solid_fraction = 0;
  double coordination_number = 0;
  Tensor stress{};  // Pa, compression positive
};
RegionState region_state(const World& w, const ContactView& c, const Region& region);

}  // namespace emdem
