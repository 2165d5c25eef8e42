// Rig: a chain of equal spheres pressed between two loaded walls (thesis 4.4.1.1, 4.4.1.2,
// 4.4.2.1; Tables 4.1, 4.2). Every contact of the chain carries the same force F, so its
// resistance has a closed form: the chain's wall contacts each add eq. 4.15 and its
// particle-particle contacts each add eq. 4.11, with the Hertz overlap taken from F. The rig
// reports F (the mean of the two walls' loads), that closed form, and whether the row is
// quasi-static: the reaction wall carries the load wall's load within 0.2 % (while the servo
// closes in, the loads differ and the wall force also holds damping).
#include <cmath>

#include "emdem/electric/resistance.hpp"
#include "emdem/rigs/rig.hpp"
#include "emdem/rigs/stages.hpp"

namespace emdem {

namespace {

const KeyTable kKeys{"rig.contact_chain", "rig", {
    {"load_wall", KeyKind::String, dims::none, "", "", "the loaded (servo) wall"},
    {"reaction_wall", KeyKind::String, dims::none, "", "", "the wall on the other end of the chain"},
    {"wall_contacts", KeyKind::Integer, dims::none, "", "[0, 2]", "contacts of the chain with the electrode walls (eq. 4.15 each)"},
    {"pair_contacts", KeyKind::Integer, dims::none, "", ">= 0", "particle-particle contacts of the chain (eq. 4.11 each)"},
}};
const KeyTableRegistrar kRegistered{kKeys};

class ContactChain final : public Rig {
 public:
  ContactChain(const Section& rig, const World& w) {
    const Section s = rig.as(kKeys.name);
    load_ = wall_named(s, "load_wall", w);
    reaction_ = wall_named(s, "reaction_wall", w);
    wall_contacts_ = static_cast<int>(s.integer("wall_contacts"));
    pair_contacts_ = static_cast<int>(s.integer("pair_contacts"));
    if (wall_contacts_ + pair_contacts_ == 0)
      throw s.error("pair_contacts", "the chain has no contacts", "count the chain's contacts");
    if (w.p.size() == 0) throw s.error("type", "the chain has no particles", "add the chain's spheres in [[particles]]");
    mat_ = w.p.mat[0];
    r_ = w.p.r[0];
    for (std::size_t i = 0; i < w.p.size(); ++i)
      if (w.p.mat[i] != mat_ || w.p.r[i] != r_)
        throw s.error("type", "the closed form needs equal spheres of one material",
                      "give every sphere of the chain the same radius and material");
    const MaterialTable& mt = w.materials;
    rho_ = mt[mat_].resistivity;
    rho_w_ = mt[w.walls[load_].material].resistivity;
    es_pp_ = mt.pair(mat_, mat_).e_star;
    es_pw_ = mt.pair(mat_, w.walls[load_].material).e_star;
    s.finish();
  }

  std::vector<std::string> columns() const override { return {"load_N", "closed_form_ohm", "quasi_static"}; }

  std::vector<double> values(const Probe& p) override {
    const double a = wall_load(p.world.walls[load_]), b = wall_load(p.world.walls[reaction_]);
    const double F = 0.5 * (a + b);
    const bool qs = a > 0 && b > 0 && std::fabs(a - b) < 2e-3 * a;
    return {F, F > 0 ? closed_form(F) : NAN, qs ? 1.0 : 0.0};
  }

 private:
  // Hertz overlap at force F for effective radius rs and modulus es (eq. 2.8 inverted).
  static double overlap(double F, double es, double rs) { return std::pow(3 * F / (4 * es * std::sqrt(rs)), 2.0 / 3.0); }
  double closed_form(double F) const {
    const double pw = branch_resistance_pw(rho_, rho_w_, r_, overlap(F, es_pw_, r_), F, es_pw_);
    const double L = 2 * r_ - overlap(F, es_pp_, 0.5 * r_);
    const double pp = branch_resistance_pp(rho_, rho_, r_, r_, L, F, es_pp_);
    return wall_contacts_ * pw + pair_contacts_ * pp;
  }
  int load_ = 0, reaction_ = 0, wall_contacts_ = 0, pair_contacts_ = 0, mat_ = 0;
  double r_ = 0, rho_ = 0, rho_w_ = 0, es_pp_ = 0, es_pw_ = 0;
};

}  // namespace

std::shared_ptr<Rig> make_contact_chain(const Section& s, const World& w) { return std::make_shared<ContactChain>(s, w); }

}  // namespace emdem
