// The rig registry: one row per rig type, each rig in a file of its own.
#include <utility>

#include "emdem/rigs/rig.hpp"

namespace emdem {

std::shared_ptr<Rig> make_contact_chain(const Section& s, const World& w);
std::shared_ptr<Rig> make_piston_bed(const Section& s, const World& w);
std::shared_ptr<Rig> make_hpt(const Section& s, const World& w);
std::shared_ptr<Rig> make_compression_test(const Section& s, const World& w);
std::shared_ptr<Rig> make_triaxial(const Section& s, const World& w);

namespace {

struct Entry {
  const char* type;
  std::shared_ptr<Rig> (*make)(const Section&, const World&);
  bool needs_electric;
};

const Entry kRigs[] = {
    {"contact_chain", make_contact_chain, true},  // thesis 4.4.1-4.4.2.1: chain resistance vs eq. 4.11/4.15
    {"piston_bed", make_piston_bed, false},       // thesis 4.4.2.2, 4.6.2: bed under a piston
    {"hpt", make_hpt, false},                     // thesis 3.2: high-pressure torsion, CoT (eqs. 3.1, 3.2)
    {"compression_test", make_compression_test, true},  // thesis 4.6.2: a slice of a piston face, R of the face
    {"triaxial", make_triaxial, false},           // thesis 5.2: drained triaxial in a periodic cell, stress and fabric
};

const std::string kTypes = [] {
  std::string s;
  for (const Entry& e : kRigs) s += (s.empty() ? "" : " | ") + std::string(e.type);
  return s;
}();
const KeyTable kKeys{"rig", nullptr, {
    {"type", KeyKind::Choice, dims::none, "", kTypes.c_str(), "the rig; its other keys are in the table rig.TYPE"},
}};
const KeyTableRegistrar kRegistered{kKeys};

}  // namespace

std::shared_ptr<Rig> make_rig(const Section& s, const World& w, bool electric) {
  const std::string type = s.choice("type");
  for (const Entry& e : kRigs)
    if (type == e.type) {
      if (e.needs_electric && !electric)
        throw s.error("type", "the '" + type + "' rig compares resistances and needs an [electric] section",
                      "add [electric] naming the source and sink electrodes");
      return e.make(s, w);
    }
  return nullptr;
}

}  // namespace emdem
