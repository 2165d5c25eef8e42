// Rig: drained triaxial compression in a periodic cell (thesis ch. 5.2). The stages prepare the
// sample (isotropic or one-dimensional compression to p'0) and shear it (the vertical axis z at
// a strain rate, the lateral axes x and y held at their stress); the rig reports, from the
// contacts, the Love-Weber stresses, p' = (sigma_v + 2 sigma_h) / 3, q = sigma_v - sigma_h and
// q/p' (eq. 5.9); the axial strain (shortening positive) and the volumetric strain (dilation
// positive) from the cell's lengths when the stage `strain_from_stage` began; the void ratio
// (eq. 5.1), the coordination number (eq. 5.2), the mean contact area A, the fabric Phi_v and
// Phi_h (eqs. 5.3-5.5), the anisotropy a (eq. 5.8) and a x A; and the quasi-static checks: the
// inertial number of the fastest axis and the unbalanced-force ratio (mean resultant force on a
// particle over the mean contact force). With a network it also reports the cell's lengths and the
// bulk resistivity R Lx Ly / Lz: the preparations leave the cells in different shapes (Ver's short
// and wide, Hor's tall and narrow), and the resistivity is the resistance with that shape taken out.
#include <algorithm>
#include <cmath>
#include <cstring>

#include "emdem/core/error.hpp"
#include "emdem/engine/packing.hpp"
#include "emdem/rigs/rig.hpp"
#include "emdem/rigs/stages.hpp"

namespace emdem {

namespace {

const KeyTable kKeys{"rig.triaxial", "rig", {
    {"strain_from_stage", KeyKind::Integer, dims::none, "0", ">= 0", "strains are measured from the cell when this stage began (0-based, as series.csv's stage column)"},
}};
const KeyTableRegistrar kRegistered{kKeys};

class Triaxial final : public Rig {
 public:
  Triaxial(const Section& rig, const World& w) {
    const Section s = rig.as(kKeys.name);
    from_ = static_cast<int>(s.integer("strain_from_stage"));
    for (int a = 0; a < 3; ++a)
      if (!w.domain.periodic[a])
        throw s.error("type", "needs a cell periodic along x, y and z", "set [domain] periodic = [true, true, true]");
    s.finish();
  }

  std::vector<std::string> columns() const override {
    return {"sigma_x_Pa", "sigma_y_Pa", "sigma_z_Pa", "p_Pa", "q_Pa", "q_over_p", "axial_strain", "volumetric_strain",
            "void_ratio", "coordination_number", "mean_contact_area_m2", "phi_v", "phi_h", "anisotropy_a", "a_times_A",
            "inertial_number", "unbalanced_force_ratio", "cell_x_m", "cell_y_m", "cell_z_m", "bulk_resistivity_ohm_m"};
  }

  std::vector<double> values(const Probe& pr) override {
    const World& w = pr.world;
    const PackingState ps = packing_state(w, pr.contacts);
    const Vec3 L = w.domain.length();
    if (!have_ref_ && pr.stage >= from_) {  // the reference cell: when the stage began (its first row)
      ref_ = L;
      have_ref_ = true;
    }
    const Vec3 L0 = have_ref_ ? ref_ : L;
    const double sx = ps.stress[0][0], sy = ps.stress[1][1], sz = ps.stress[2][2];
    const double sh = 0.5 * (sx + sy), p = (sz + 2 * sh) / 3, q = sz - sh;
    const double ea = 1 - L.z / L0.z;
    const double ev = L.x * L.y * L.z / (L0.x * L0.y * L0.z) - 1;
    const double n = static_cast<double>(w.p.size());
    const double cn = n > 0 ? 2.0 * static_cast<double>(ps.contacts) / n : 0;
    const double phi_v = ps.fabric[2][2], phi_h = 0.5 * (ps.fabric[0][0] + ps.fabric[1][1]);
    const double a = ps.contacts ? 5 * (3 * phi_v - 1) / (5 * phi_v + 1) : NAN;
    // quasi-static checks
    double dsum = 0, mass = 0, fsum = 0;
    for (std::size_t i = 0; i < w.p.size(); ++i) {
      dsum += 2 * w.p.r[i];
      mass += w.p.m[i];
      fsum += norm(w.p.f[i] - w.gravity * w.p.m[i]);
    }
    double csum = 0;
    for (std::size_t k = 0; k < pr.contacts.pairs.size(); ++k)
      if (pr.contacts.pair_fn[k] > 0) csum += norm(pr.contacts.pair_force[k]);
    const Vec3 r = w.domain.strain_rate;
    const double rate = std::max({std::fabs(r.x), std::fabs(r.y), std::fabs(r.z)});
    const double rho = ps.solids > 0 ? mass / ps.solids : 0;
    const double inertial = p > 0 && n > 0 ? rate * (dsum / n) * std::sqrt(rho / p) : NAN;
    const double unbalanced = csum > 0 ? (fsum / n) / (csum / static_cast<double>(ps.contacts)) : NAN;
    // the electrodes are the layers cut by the top and bottom faces: the current crosses Lz over Lx Ly
    // (inf on an open circuit, as the resistance; nan where no network was solved)
    const bool solved = pr.network && pr.network->solved;
    const double resistivity = !solved ? NAN : pr.network->open ? INFINITY : pr.network->resistance * L.x * L.y / L.z;
    return {sx, sy, sz, p, q, p > 0 ? q / p : NAN, ea, ev, ps.void_ratio(), cn, ps.mean_contact_area, phi_v, phi_h, a,
            a * ps.mean_contact_area, inertial, unbalanced, L.x, L.y, L.z, resistivity};
  }

  std::string save() const override {
    std::string s(sizeof(ref_) + 1, '\0');
    std::memcpy(s.data(), &ref_, sizeof(ref_));
    s[sizeof(ref_)] = have_ref_ ? 1 : 0;
    return s;
  }
  void load(const std::string& s) override {
    if (s.size() != sizeof(ref_) + 1) throw Error("checkpoint", "triaxial rig state has the wrong size", "restart with the case that wrote it");
    std::memcpy(&ref_, s.data(), sizeof(ref_));
    have_ref_ = s[sizeof(ref_)] != 0;
  }

 private:
  int from_ = 0;
  Vec3 ref_{};
  bool have_ref_ = false;
};

}  // namespace

std::shared_ptr<Rig> make_triaxial(const Section& s, const World& w) { return std::make_shared<Triaxial>(s, w); }

}  // namespace emdem
