// The shipped validation rigs of the electro-mechanical model (thesis 4.4), run end to end
// from their case files; resistance against load compared with the closed forms, evaluated
// independently here from the measured wall force (Hertz overlap from the force).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <numbers>
#include <sstream>

#include "emdem/core/error.hpp"
#include "emdem/electric/network.hpp"
#include "emdem/io/case.hpp"
#include "emdem/scenario/runner.hpp"
#include "helpers.hpp"

using namespace emdem;
namespace fs = std::filesystem;

namespace {

std::vector<std::map<std::string, double>> run_rig(const std::string& name) {
  Case c = load_case(std::string(EMDEM_SOURCE_DIR) + "/cases/" + name + ".toml");
  RunOptions opt;
  opt.out_dir = (fs::temp_directory_path() / "emdem_tests" / name).string();
  opt.progress = false;
  fs::remove_all(opt.out_dir);
  const std::int64_t steps = c.steps;
  const RunSummary sum = run_case(c, opt);
  EXPECT_EQ(sum.steps, steps);
  // the stepper's share of the loop's time (outputs and checkpoints the rest)
  EXPECT_GT(sum.step_seconds, 0.0);
  EXPECT_LE(sum.step_seconds, sum.seconds);
  return test::read_series(opt.out_dir + "/series.csv");
}

double e_star(double E1, double n1, double E2, double n2) { return 1 / ((1 - n1 * n1) / E1 + (1 - n2 * n2) / E2); }
double hertz_overlap(double F, double es, double rs) { return std::pow(3 * F / (4 * es * std::sqrt(rs)), 2.0 / 3.0); }

// eq. 4.15 for one particle-wall contact at force F
double r_pw(double rho, double rho_w, double r, double es, double F) {
  const double d = hertz_overlap(F, es, r);
  return rho / (2 * std::numbers::pi * r) * std::log(2 * r / d - 1) + 0.5 * (rho + rho_w) * std::cbrt(es / (6 * F * r));
}
// eq. 4.11 for two equal spheres at force F
double r_pp(double rho, double r, double es, double F) {
  const double rs = r / 2, L = 2 * r - hertz_overlap(F, es, rs), D = L / 2;
  return 2 * rho / (2 * std::numbers::pi * r) * std::log((r + D) / (r - D)) + rho * std::cbrt(es / (6 * F * rs));
}

}  // namespace

// Quasi-static rows: both walls carry the same load (within 0.2 %), so the single-force closed
// forms apply. While the servo first closes on the sample the two forces differ, and the wall
// force then also holds damping, while the resistance follows the elastic force.
bool quasi_static(const std::map<std::string, double>& r) {
  const double top = r.at("top_fz_N"), bottom = -r.at("bottom_fz_N");
  return top > 0 && std::fabs(top - bottom) < 2e-3 * top;
}

// The contact_chain rig's own columns on a quasi-static row: its load is the mean of the two
// walls' loads, its closed form the one evaluated here at that load (printed with 13 digits).
void expect_rig_columns(const std::map<std::string, double>& r, double closed_at_load) {
  EXPECT_EQ(r.at("quasi_static"), 1.0);
  EXPECT_NEAR(r.at("load_N"), 0.5 * (r.at("top_fz_N") - r.at("bottom_fz_N")), 1e-9 * r.at("load_N"));
  EXPECT_NEAR(r.at("closed_form_ohm") / closed_at_load, 1.0, 1e-10);
}

// Rig 1 (Table 4.1): nickel ball between copper pads; R against eq. 4.21 = 2 x eq. 4.15.
TEST(Rigs, SingleParticleCompressionMatchesEq421) {
  const auto rows = run_rig("rig_single_particle");
  const double es = e_star(199.5e9, 0.312, 129.8e9, 0.343);
  int checked = 0, open = 0;
  double fmax = 0, fmin = 1e9;
  for (const auto& r : rows) {
    // before the pads touch the ball there is no path: an open circuit, said as such
    EXPECT_EQ(r.at("open_circuit"), std::isinf(r.at("resistance_ohm")) ? 1.0 : 0.0);
    open += r.at("open_circuit") == 1.0;
    const double F = r.at("top_fz_N");
    if (F < 0.1) continue;
    if (!quasi_static(r)) continue;
    const double R421 = 8e-8 / (std::numbers::pi * 0.5e-3) * std::log(2 * 0.5e-3 / hertz_overlap(F, es, 0.5e-3) - 1) +
                        (8e-8 + 1.8e-8) * std::cbrt(es / (6 * F * 0.5e-3));
    EXPECT_NEAR(r.at("resistance_ohm") / R421, 1.0, 0.01) << "F = " << F;
    EXPECT_NEAR(R421 / (2 * r_pw(8e-8, 1.8e-8, 0.5e-3, es, F)), 1.0, 1e-12);
    expect_rig_columns(r, 2 * r_pw(8e-8, 1.8e-8, 0.5e-3, es, r.at("load_N")));
    fmax = std::max(fmax, F);
    fmin = std::min(fmin, F);
    ++checked;
  }
  EXPECT_GT(checked, 150);
  EXPECT_GT(open, 0);
  EXPECT_LT(fmin, 1.0);    // the low-load end of the range ...
  EXPECT_GT(fmax, 195.0);  // ... and the high-load end are both covered
}

// Rig 2 (Table 4.1): nickel-nickel contact; the electrodes are the two balls, R = eq. 4.11.
TEST(Rigs, ParticleParticleContactMatchesEq411) {
  const auto rows = run_rig("rig_particle_pair");
  const double es = e_star(199.5e9, 0.312, 199.5e9, 0.312);
  int checked = 0;
  for (const auto& r : rows) {
    const double F = r.at("top_fz_N");
    if (F < 0.1 || !quasi_static(r)) continue;
    EXPECT_NEAR(r.at("resistance_ohm") / r_pp(8e-8, 0.5e-3, es, F), 1.0, 0.01) << "F = " << F;
    expect_rig_columns(r, r_pp(8e-8, 0.5e-3, es, r.at("load_N")));
    ++checked;
  }
  EXPECT_GT(checked, 150);
}

// Rig 3 (Table 4.2): 41 stainless beads; R = 2 R_iw + 40 R_ij; the imposed current gives
// the electrode voltage.
TEST(Rigs, BeadChainMatchesSeriesSum) {
  const auto rows = run_rig("rig_bead_chain");
  const double es = e_star(1.95e11, 0.27, 1.95e11, 0.27), rho = 72e-8, r = 4e-3;
  int checked = 0;
  for (const auto& row : rows) {
    const double F = row.at("top_fz_N");
    if (F < 1 || !quasi_static(row)) continue;
    const double R = 2 * r_pw(rho, rho, r, es, F) + 40 * r_pp(rho, r, es, F);
    const double Fr = row.at("load_N");
    expect_rig_columns(row, 2 * r_pw(rho, rho, r, es, Fr) + 40 * r_pp(rho, r, es, Fr));
    EXPECT_NEAR(row.at("resistance_ohm") / R, 1.0, 0.01) << "F = " << F;
    EXPECT_NEAR(row.at("voltage_V"), 1e-4 * row.at("resistance_ohm"), 1e-9 * row.at("voltage_V"));
    EXPECT_EQ(row.at("conducting_particles"), 41);
    ++checked;
  }
  EXPECT_GT(checked, 150);
}

// The compression test's slice (ch. 4.6.2): one steel ball pressed between base and piston in
// a 3 mm x 3 mm periodic column. Its pressure is the load over the slice; the whole face's load
// is that pressure times pressure_scale times the 35 mm face; the face's resistance is the
// slice's (2 x eq. 4.15 at the load, from the closed form here) over the face's many slices in
// parallel, times slice / face.
TEST(Rigs, CompressionTestSliceScalesToTheFace) {
  const std::string text = std::string(R"([simulation]
steps = 1
dt = 1e-9
gravity = [0, 0, 0]
[domain]
min = [0, 0, "-1 mm"]
max = ["3 mm", "3 mm", "3 mm"]
periodic = [true, true, false]
[[materials]]
name = "steel"
youngs_modulus = "200 GPa"
poisson_ratio = 0.3
density = "7800 kg/m^3"
resistivity = "2e-7 ohm m"
[[interactions]]
materials = ["steel", "steel"]
restitution = 0.5
friction = 0.3
[[particles]]
source = "list"
material = "steel"
radius = "1 mm"
positions = [["1.5 mm", "1.5 mm", "1 mm"]]
[[walls]]
name = "base"
type = "plane"
material = "steel"
point = [0, 0, "0.001 mm"]
normal = [0, 0, 1]
[[walls]]
name = "piston"
type = "plane"
material = "steel"
point = [0, 0, "1.999 mm"]
normal = [0, 0, -1]
[electric]
source = "piston"
sink = "base"
mode = "voltage"
voltage = "0.5 V"
[rig]
type = "compression_test"
piston = "piston"
base = "base"
piston_diameter = "35 mm"
pressure_scale = 100
)");
  Case c = test::make_case(text, "compression_slice.toml");
  Stepper s(c.world);
  s.setup();
  Network net(c.electric);
  const NetworkResult r = net.solve(c.world, s.contacts());
  ASSERT_FALSE(r.open);
  const auto cols = c.rig->columns();
  const auto v = c.rig->values({c.world, s.contacts(), &r});
  auto col = [&](const char* name) { return v[std::find(cols.begin(), cols.end(), name) - cols.begin()]; };
  const double es = e_star(200e9, 0.3, 200e9, 0.3), d = 1e-6;
  const double F = 4.0 / 3.0 * es * std::sqrt(1e-3) * std::pow(d, 1.5);  // Hertz at 1 um overlap
  const double slice = 9e-6, face = std::numbers::pi * 0.035 * 0.035 / 4;
  EXPECT_NEAR(col("pressure_Pa") / (F / slice), 1.0, 1e-9);
  EXPECT_NEAR(col("face_load_N") / (F / slice * 100 * face), 1.0, 1e-9);
  EXPECT_NEAR(col("layer_height_m"), 1.998e-3, 1e-12);
  EXPECT_NEAR(col("face_resistance_ohm") / (2 * r_pw(2e-7, 2e-7, 1e-3, es, F) * slice / face), 1.0, 1e-9);
  // a slice needs the periodic column: a closed box is refused, naming the fix
  std::string closed = text;
  closed.replace(closed.find("periodic = [true, true, false]"), 30, "periodic = [false, false, false]");
  try {
    test::make_case(closed, "compression_closed.toml");
    ADD_FAILURE() << "a non-periodic slice was accepted";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("periodic"), std::string::npos) << e.what();
  }
}
