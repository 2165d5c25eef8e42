// The HPT rig (thesis 3.2) against closed forms: ERF_avg (eq. 3.1) of fragments spread evenly
// over the contact annulus is the annulus' uniform-pressure ERF, 2/3 (R_o^3 - R_i^3) /
// (R_o^2 - R_i^2) = 7.29 mm; a bonded pair of fragments held by a high-friction wheel and
// sliding on the turning rail gives CoT (eq. 3.2) = the rail's friction coefficient; a monolayer
// of free spheres rolling between the specimens gives CoT = the rolling-friction coefficient and,
// with current (ch. 4.5), the resistance of six equal wheel-sphere-rail paths in parallel.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>

#include "emdem/engine/stepper.hpp"
#include "emdem/scenario/runner.hpp"
#include "helpers.hpp"

using namespace emdem;
namespace fs = std::filesystem;

namespace {

const char* kHead = R"(
[simulation]
gravity = [0, 0, 0]
[domain]
min = ["-12 mm", "-12 mm", "-1 mm"]
max = ["12 mm", "12 mm", "2 mm"]
[[materials]]
name = "sand"
youngs_modulus = "1 GPa"
poisson_ratio = 0.3
density = "2650 kg/m^3"
[[materials]]
name = "steel"
youngs_modulus = "210 GPa"
poisson_ratio = 0.3
density = "7850 kg/m^3"
[[materials]]
name = "r260"
youngs_modulus = "210 GPa"
poisson_ratio = 0.3
density = "7850 kg/m^3"
[[interactions]]
materials = ["sand", "sand"]
restitution = 0.8
friction = 0.5
[[interactions]]
materials = ["sand", "steel"]
restitution = 0.8
friction = 5.0
[[interactions]]
materials = ["sand", "r260"]
restitution = 0.8
friction = 0.5
[rig]
type = "hpt"
wheel = "wheel"
rail = "rail"
)";

}  // namespace

TEST(Hpt, ErfOfFragmentsSpreadOverTheAnnulus) {
  const double ri = 5.25e-3, ro = 9e-3;
  std::string pos;
  const int n = 2000;
  for (int k = 0; k < n; ++k) {  // equal-area rings, golden-angle spiral in angle
    const double r = std::sqrt(ri * ri + (k + 0.5) / n * (ro * ro - ri * ri)), t = 2.399963229728653 * k;
    pos += (k ? ", " : "") + test::fmt_vec(r * std::cos(t), r * std::sin(t), 0.05e-3);
  }
  // outside the bin: inside the inner radius, beyond the outer one, above the wheel
  pos += ", " + test::fmt_vec(3e-3, 0, 0.05e-3) + ", " + test::fmt_vec(0, 10e-3, 0.05e-3) + ", " +
         test::fmt_vec(7e-3, 0, 0.5e-3);
  const std::string c = std::string("[simulation]\nsteps = 1\ndt = 1e-8\n") + (kHead + std::string(kHead).find("gravity")) +
                        "[[particles]]\nsource = \"list\"\nmaterial = \"sand\"\nradius = \"0.01 mm\"\npositions = [" + pos + "]\n"
                        "[[walls]]\nname = \"rail\"\ntype = \"plane\"\nmaterial = \"r260\"\npoint = [0, 0, 0]\nnormal = [0, 0, 1]\n"
                        "[[walls]]\nname = \"wheel\"\ntype = \"plane\"\nmaterial = \"steel\"\npoint = [0, 0, \"0.1 mm\"]\nnormal = [0, 0, -1]\n";
  Case cs = test::make_case(c, "hpt_erf.toml");
  Stepper s(cs.world);
  s.setup();
  ASSERT_TRUE(cs.rig);
  const auto cols = cs.rig->columns();
  const auto v = cs.rig->values({cs.world, s.contacts(), nullptr});
  auto col = [&](const char* name) { return v[std::find(cols.begin(), cols.end(), name) - cols.begin()]; };
  EXPECT_EQ(col("fragments_in_bin"), n);
  const double erf = 2.0 / 3.0 * (ro * ro * ro - ri * ri * ri) / (ro * ro - ri * ri);
  EXPECT_NEAR(erf, 7.29e-3, 0.005e-3);
  EXPECT_NEAR(col("erf_avg_m") / erf, 1.0, 1e-6);
}

// Two 0.5 mm fragments bonded side by side along the circle at r0 = 7 mm, between a wheel
// (friction 5, servo at 0.2 N) and a rail (friction 0.5) that turns at 1 rad/s: the pair
// sticks to the wheel and cannot roll (it would have to pitch against the platens), so both
// fragments slide on the rail: T = 0.5 F_N r, ERF_avg = r = sqrt(r0^2 + a^2), CoT = 0.5.
TEST(Hpt, BondedPairHeldByTheWheelSlidesOnTheRail) {
  const double a = 0.25e-3, r0 = 7e-3;
  const std::string frag = test::temp_file("hpt_pair.csv", "x,y,z,radius\n0," + test::fmt_num(-a) + ",0," + test::fmt_num(a) +
                                                           "\n0," + test::fmt_num(a) + ",0," + test::fmt_num(a) + "\n");
  const std::string c =
      std::string("[simulation]\nduration = \"30 ms\"\ndt_fraction = 0.2\nstage_check_interval = \"10 us\"\n") +
      (kHead + std::string(kHead).find("gravity")) +
      "[[clusters]]\nmaterial = \"sand\"\ntemplate = { type = \"csv\", file = \"" + frag + "\" }\n"
      "bond = { normal_stiffness = \"1e12 N/m^3\", tensile_strength = \"1e12 Pa\" }\npositions = [" +
      test::fmt_vec(r0, 0, a) + "]\n"
      "[[walls]]\nname = \"rail\"\ntype = \"plane\"\nmaterial = \"r260\"\npoint = [0, 0, 0]\nnormal = [0, 0, 1]\n"
      "[[walls]]\nname = \"wheel\"\ntype = \"plane\"\nmaterial = \"steel\"\npoint = [0, 0, " + test::fmt_num(2 * a + 1e-6) +
      "]\nnormal = [0, 0, -1]\n"
      "[[stages]]\nname = \"load\"\nwalls = [{ wall = \"wheel\", type = \"servo\", target_force = \"0.2 N\", gain = 0.05, max_speed = \"0.01 m/s\", approach_speed = \"0.005 m/s\" }]\n"
      "until = { wall = \"wheel\", steady = 0.002, window = \"0.5 ms\" }\n"
      "[[stages]]\nname = \"turn\"\nwalls = [{ wall = \"rail\", type = \"rotation\", angular_velocity = \"1 rad/s\", axis_point = [0, 0, 0] }]\n"
      "until = { wall = \"rail\", rotation = \"0.01 rad\" }\n"
      "[output]\nseries_interval = \"0.1 ms\"\nvtk_interval = 0\n";
  Case cs = test::make_case(c, "hpt_pair.toml");
  RunOptions opt = test::quiet_run("hpt_pair");
  run_case(cs, opt);
  ASSERT_TRUE(cs.stages.finished());
  const auto rows = test::read_series(opt.out_dir + "/series.csv");
  const double erf = std::sqrt(r0 * r0 + a * a);
  int checked = 0;
  double t_turn = -1;
  for (const auto& r : rows) {
    if (r.at("stage") != 1) continue;
    if (t_turn < 0) t_turn = r.at("time_s");
    if (r.at("time_s") - t_turn < 2e-3) continue;  // past the first elastic loading of the contacts
    EXPECT_EQ(r.at("fragments_in_bin"), 2);
    EXPECT_NEAR(r.at("erf_avg_m") / erf, 1.0, 1e-4);
    EXPECT_NEAR(r.at("normal_force_N"), 0.2, 0.002);
    EXPECT_NEAR(r.at("cot"), 0.5, 0.005) << "t = " << r.at("time_s");
    EXPECT_GT(r.at("inertial_number"), 0.0);
    ++checked;
  }
  EXPECT_GT(checked, 50);
  EXPECT_NEAR(rows.back().at("sweep_m"), 0.01 * rows.back().at("erf_avg_m"), 1e-3 * 0.01 * erf);
}

// A monolayer of six free 0.1 mm spheres on the circle r0 = 7 mm, squeezed between a fixed
// wheel and a rail turning at 10 deg/s, both annuli. Each sphere rolls without sliding; in
// steady rolling the two contact forces are equal and opposite along the path and their couple
// 2 F_t R balances the two rolling-friction torques 2 mu_r F_n R (EDEM's rolling model, the
// torque opposing the sphere's own spin), so F_t = mu_r F_n at the rail: T = mu_r F_N r0 and
// CoT (eq. 3.2) = mu_r, with ERF_avg = r0.
TEST(Hpt, MonolayerOfFreeSpheresRollsWithCotEqualToRollingFriction) {
  const double r0 = 7e-3, R = 0.05e-3;
  const double es = 1 / ((1 - 0.09) / 0.7e9 + (1 - 0.09) / 210e9);
  for (double mu_r : {0.005, 0.01}) {  // Table 3.1 has 0.01
    std::string pos;
    for (int k = 0; k < 6; ++k)
      pos += (k ? ", " : "") + test::fmt_vec(r0 * std::cos(k * M_PI / 3), r0 * std::sin(k * M_PI / 3), R);
    const std::string mr = test::fmt_num(mu_r);
    const std::string c =
        "[simulation]\nduration = \"6 ms\"\ndt = \"2e-8 s\"\ngravity = [0, 0, 0]\nskin = \"0.02 mm\"\n"
        "[domain]\nmin = [\"-11 mm\", \"-11 mm\", \"-0.5 mm\"]\nmax = [\"11 mm\", \"11 mm\", \"1 mm\"]\n"
        "[[materials]]\nname = \"sand\"\nyoungs_modulus = \"0.7 GPa\"\npoisson_ratio = 0.3\ndensity = \"2.65e4 kg/m^3\"\n"
        "resistivity = \"1e-6 ohm m\"\n"
        "[[materials]]\nname = \"steel\"\nyoungs_modulus = \"210 GPa\"\npoisson_ratio = 0.3\ndensity = \"7850 kg/m^3\"\n"
        "resistivity = \"1.7e-7 ohm m\"\n"
        "[[interactions]]\nmaterials = [\"sand\", \"sand\"]\nrestitution = 0.1\nfriction = 0.5\nrolling_friction = " + mr + "\n"
        "[[interactions]]\nmaterials = [\"sand\", \"steel\"]\nrestitution = 0.1\nfriction = 0.5\nrolling_friction = " + mr + "\n"
        "[[particles]]\nsource = \"list\"\nmaterial = \"sand\"\nradius = \"0.05 mm\"\npositions = [" + pos + "]\n"
        "[[walls]]\nname = \"rail\"\ntype = \"annulus\"\nmaterial = \"steel\"\ncenter = [0, 0, 0]\nnormal = [0, 0, 1]\n"
        "inner_radius = \"5.25 mm\"\nouter_radius = \"9 mm\"\n"
        "motion = { type = \"rotation\", angular_velocity = \"10 deg/s\", axis_point = [0, 0, 0] }\n"
        "[[walls]]\nname = \"wheel\"\ntype = \"annulus\"\nmaterial = \"steel\"\ncenter = [0, 0, \"0.098 mm\"]\n"
        "normal = [0, 0, -1]\ninner_radius = \"5.25 mm\"\nouter_radius = \"9 mm\"\n"
        "[rig]\ntype = \"hpt\"\nwheel = \"wheel\"\nrail = \"rail\"\n"
        "[electric]\nsource = \"wheel\"\nsink = \"rail\"\nmode = \"voltage\"\nvoltage = \"0.5 V\"\n"
        "[output]\nseries_interval = \"0.05 ms\"\nvtk_interval = 0\ncheckpoint_interval = 0\n";
    Case cs = test::make_case(c, "hpt_monolayer.toml");
    RunOptions opt = test::quiet_run("hpt_monolayer");
    run_case(cs, opt);
    const auto rows = test::read_series(opt.out_dir + "/series.csv");
    int checked = 0;
    for (const auto& r : rows) {
      if (r.at("time_s") < 2e-3) continue;  // past the start of rolling
      EXPECT_NEAR(r.at("cot"), mu_r, 1e-4 * mu_r) << "mu_r " << mu_r << ", t = " << r.at("time_s");
      EXPECT_NEAR(r.at("erf_avg_m") / r0, 1.0, 1e-6);
      EXPECT_EQ(r.at("fragments_in_bin"), 6);
      // HPT with current: six equal paths wheel-sphere-rail in parallel, each two branches of
      // eq. 4.15 at the load per sphere F = F_N / 6 (Hertz overlap from F, E* sand-steel)
      const double F = r.at("normal_force_N") / 6;
      const double d = std::pow(3 * F / (4 * es * std::sqrt(R)), 2.0 / 3.0);
      const double r_iw = 1e-6 / (2 * M_PI * R) * std::log((2 * R - d) / d) + 0.5 * (1e-6 + 1.7e-7) * std::cbrt(es / (6 * F * R));
      EXPECT_EQ(r.at("open_circuit"), 0.0);
      EXPECT_NEAR(r.at("resistance_ohm") / (2 * r_iw / 6), 1.0, 1e-3) << "t = " << r.at("time_s");
      ++checked;
    }
    EXPECT_GT(checked, 50);
  }
}
