// Case keys are declared once (util/keys.hpp): docs/cases.md's key tables are generated from
// the declarations and must be fresh, every declared default must read back through its own
// declaration, and reading an undeclared key is an error.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "emdem/io/case.hpp"
#include "helpers.hpp"

using namespace emdem;

namespace {


// A minimal valid case, so that every table's reader (and its declarations) is linked in.
const char* kTiny = R"(
[simulation]
steps = 1
dt = 1e-6
[domain]
min = [-1, -1, -1]
max = [1, 1, 1]
[[materials]]
name = "m"
youngs_modulus = 1e9
poisson_ratio = 0.3
density = 2500
)";

}  // namespace

TEST(Keys, DocsCasesMdIsFresh) {
  test::make_case(kTiny, "keys_tiny.toml");
  const std::string path = std::string(EMDEM_SOURCE_DIR) + "/docs/cases.md";
  const std::string text = test::slurp(path);
  ASSERT_FALSE(text.empty());
  const std::string fresh = refresh_case_keys(text);
  EXPECT_TRUE(fresh == text) << "docs/cases.md's key tables are stale: run build/emdem keys --update docs/cases.md";
  EXPECT_GE(key_tables().size(), 20u);
}

// Every literal default is read back through its declaration: it parses as the declared
// kind, lies in the declared range and, for a choice, is one of the words.
TEST(Keys, DeclaredDefaultsReadBack) {
  test::make_case(kTiny, "keys_tiny.toml");
  int checked = 0;
  for (const KeyTable* t : key_tables())
    for (const KeyDecl& d : t->keys) {
      const std::string def = d.def;
      if (def.empty() || def[0] == '=' || d.kind == KeyKind::Table || d.kind == KeyKind::Tables) continue;
      toml::table tbl = toml::parse(std::string(d.key) + " = " + def);
      const Section s(&tbl, t->name, "defaults.toml", 1);
      try {
        switch (d.kind) {
          case KeyKind::Quantity: s.quantity(d.key); break;
          case KeyKind::Number: s.number(d.key); break;
          case KeyKind::Integer: s.integer(d.key); break;
          case KeyKind::Bool: s.boolean(d.key); break;
          case KeyKind::String: s.str(d.key); break;
          case KeyKind::Choice: s.choice(d.key); break;
          case KeyKind::Vec3: s.vec3(d.key); break;
          case KeyKind::Direction: s.direction(d.key); break;
          case KeyKind::Quantities: s.quantities(d.key); break;
          case KeyKind::Vec3s: s.vec3s(d.key); break;
          case KeyKind::Value: EXPECT_NE(s.raw(d.key), nullptr); break;
          case KeyKind::Strings:  // domain.periodic, three booleans, is read by its own code
          case KeyKind::Table:
          case KeyKind::Tables: continue;
        }
        ++checked;
      } catch (const Error& e) {
        ADD_FAILURE() << t->name << "." << d.key << " = " << def << ": " << e.what();
      }
    }
  EXPECT_GE(checked, 30);  // the loop reached the declarations
}

TEST(Keys, RangesAndUndeclaredKeys) {
  test::make_case(kTiny, "keys_tiny.toml");
  toml::table tbl = toml::parse("restitution = 1.5\nfriction = -1\nfrictoin = 0.2\n");
  const Section s(&tbl, "interactions[0]", "bad.toml", 1);
  try {
    s.number("restitution");
    ADD_FAILURE() << "restitution 1.5 accepted";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("must be in (0, 1]"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("interactions[0].restitution"), std::string::npos) << e.what();
  }
  EXPECT_THROW(s.number("friction"), Error);
  try {
    s.number("frictoin");
    ADD_FAILURE() << "an undeclared key was read";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("not declared"), std::string::npos) << e.what();
  }
  // a default the reader must compute cannot be read without one
  toml::table empty;
  const Section sim(&empty, "simulation", "bad.toml", 1);
  EXPECT_THROW(sim.quantity("skin"), Error);
  EXPECT_EQ(sim.quantity("skin", 0.25), 0.25);
  EXPECT_EQ(sim.number("dt_fraction"), 0.2);
}

// The key an error names is read back from its place: what `emdem sweep` maps to the sweep
// file's line that set the key.
TEST(Keys, TheKeyOfAPlaceReadsBack) {
  toml::table tbl = toml::parse("dt = 1e-6\n");
  const Section sim(&tbl, "simulation", "case.toml", 1);
  EXPECT_EQ(Section::key_of(sim.where("dt")), "simulation.dt");
  EXPECT_EQ(Section::key_of(Section(&tbl, "clusters[1].template", "c.toml", 3).where("psd")), "clusters[1].template.psd");
  EXPECT_EQ(Section::key_of("particle 17"), "");
  EXPECT_EQ(Section::key_of("mesh.stl"), "");
}
