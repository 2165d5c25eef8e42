// The deforming periodic cell and the triaxial rig (thesis ch. 5.2): particles with no contacts
// follow the cell's affine motion exactly; the Love-Weber stress and the fabric of a simple
// cubic lattice equal their closed forms; a stress-held cell reaches and holds its target; a
// restart in the middle of shearing ends bit-identically.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>

#include <omp.h>

#include "emdem/engine/packing.hpp"
#include "emdem/scenario/runner.hpp"
#include "helpers.hpp"

using namespace emdem;
namespace fs = std::filesystem;

namespace {

const std::string kSoft = R"([[materials]]
name = "soft"
youngs_modulus = "10 MPa"
poisson_ratio = 0.23
density = "2700 kg/m^3"

[[interactions]]
materials = ["soft", "soft"]
restitution = 0.5
friction = 0.15

)";

}  // namespace

// Eight spheres at rest far apart in a cell strained along x, y and z at different rates: with
// no contact their velocities (the fluctuations about the affine field) stay zero and their
// positions are the affine map of the start, c + (x0 - c) prod(1 + rate dt), like the cell's.
TEST(Cell, ParticlesWithoutContactsFollowTheAffineMotion) {
  std::string pos;
  for (int k = 0; k < 8; ++k)
    pos += (k ? ", " : "") + test::fmt_vec(2e-3 + 5e-3 * (k & 1), 2e-3 + 5e-3 * ((k >> 1) & 1), 3e-3 + 4e-3 * (k >> 2));
  const std::string c = "[simulation]\nduration = \"20 ms\"\ndt = \"1e-5 s\"\ngravity = [0, 0, 0]\n"
                        "[domain]\nmin = [0, 0, 0]\nmax = [\"10 mm\", \"10 mm\", \"10 mm\"]\nperiodic = [true, true, true]\n" +
                        kSoft +
                        "[[particles]]\nsource = \"list\"\nmaterial = \"soft\"\nradius = \"0.5 mm\"\npositions = [" + pos + "]\n"
                        "[[stages]]\nname = \"strain\"\ncell = { x = { strain_rate = \"0.5 1/s\" }, y = { strain_rate = \"-0.3 1/s\" }, "
                        "z = { strain_rate = \"-1 1/s\" } }\nuntil = { time = \"20 ms\" }\n"
                        "[output]\nseries_interval = \"1 ms\"\nvtk_interval = 0\ncheckpoint_interval = 0\nfinal_csv = true\n";
  Case cs = test::make_case(c, "cell_affine.toml");
  const std::vector<Vec3> x0 = cs.world.p.x;
  RunOptions opt = test::quiet_run("cell_affine");
  run_case(cs, opt);
  const World& w = cs.world;
  const double steps = 2000;
  const Vec3 f{std::pow(1 + 0.5e-5, steps), std::pow(1 - 0.3e-5, steps), std::pow(1 - 1e-5, steps)};
  const Vec3 L = w.domain.length();
  EXPECT_NEAR(L.x / (10e-3 * f.x), 1.0, 1e-12);
  EXPECT_NEAR(L.y / (10e-3 * f.y), 1.0, 1e-12);
  EXPECT_NEAR(L.z / (10e-3 * f.z), 1.0, 1e-12);
  const Vec3 c0{5e-3, 5e-3, 5e-3};
  ASSERT_EQ(w.p.size(), 8u);
  for (std::size_t i = 0; i < w.p.size(); ++i) {
    const Vec3 a = x0[w.p.id[i] - 1] - c0;
    const Vec3 expect = c0 + Vec3{a.x * f.x, a.y * f.y, a.z * f.z};
    EXPECT_NEAR(norm(w.p.x[i] - expect), 0.0, 1e-15) << "particle " << w.p.id[i];
    EXPECT_EQ(norm(w.p.v[i]), 0.0);
  }
}

// A simple cubic lattice (3 x 3 x 3 spheres of radius r at spacing a = 2 r - delta, filling the
// periodic box 3a): every sphere has six contacts of Hertz force F = 4/3 E* sqrt(r/2) delta^1.5,
// each carried by one face a^2 of its cell, so sigma = F / a^2 on the diagonal and 0 off it;
// the fabric tensor is I / 3, CN = 6, and the mean contact area is pi r_c^2 (eq. 4.3).
TEST(Packing, LoveWeberStressOfASimpleCubicLatticeIsItsClosedForm) {
  const double r = 1e-3, delta = 1e-6, a = 2 * r - delta;
  std::string pos;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j)
      for (int k = 0; k < 3; ++k) pos += std::string(pos.empty() ? "" : ", ") + test::fmt_vec((i + 0.5) * a, (j + 0.5) * a, (k + 0.5) * a);
  const std::string c = "[simulation]\nsteps = 1\ndt = 1e-9\ngravity = [0, 0, 0]\n[domain]\nmin = [0, 0, 0]\nmax = [" +
                        test::fmt_vec(3 * a, 3 * a, 3 * a).substr(1) + "\nperiodic = [true, true, true]\n" + kSoft +
                        "[[particles]]\nsource = \"list\"\nmaterial = \"soft\"\nradius = " + test::fmt_num(r) +
                        "\npositions = [" + pos + "]\n";
  Case cs = test::make_case(c, "lattice.toml");
  Stepper s(cs.world);
  s.setup();
  const PackingState ps = packing_state(cs.world, s.contacts());
  const double es = 10e6 / (2 * (1 - 0.23 * 0.23));
  const double F = 4.0 / 3.0 * es * std::sqrt(r / 2) * std::pow(delta, 1.5);
  ASSERT_EQ(ps.contacts, 81u);
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) {
      EXPECT_NEAR(ps.stress[i][j], i == j ? F / (a * a) : 0.0, 1e-9 * F / (a * a)) << i << j;
      EXPECT_NEAR(ps.fabric[i][j], i == j ? 1.0 / 3 : 0.0, 1e-12) << i << j;
    }
  const double rc = std::cbrt(3 * F * (r / 2) / (4 * es));
  EXPECT_NEAR(ps.mean_contact_area / (M_PI * rc * rc), 1.0, 1e-9);
  EXPECT_NEAR(ps.void_ratio(), (27 * a * a * a - 27 * 4.0 / 3.0 * M_PI * r * r * r) / (27 * 4.0 / 3.0 * M_PI * r * r * r), 1e-12);
}

namespace {

// The bulk resistance of an m x m x n simple cubic lattice (spacing a = 2 r - delta) in the
// triaxial circuit: 0.5 V on the layer cut by the top face, 0 V on the layer cut by the bottom
// face, no branch across the vertical boundary. Every layer is at one potential, so the lateral
// branches carry nothing and each of the m^2 columns is n - 1 equal branches in series:
// R = (n - 1) R_branch / m^2. Returns the first series row.
std::map<std::string, double> lattice_row(int m, int n, double r, double delta) {
  const double a = 2 * r - delta;
  std::string pos;
  for (int i = 0; i < m; ++i)
    for (int j = 0; j < m; ++j)
      for (int k = 0; k < n; ++k) pos += std::string(pos.empty() ? "" : ", ") + test::fmt_vec((i + 0.5) * a, (j + 0.5) * a, (k + 0.5) * a);
  const std::string name = "lattice_" + std::to_string(m) + "x" + std::to_string(n);
  const std::string c = "[simulation]\nsteps = 2\ndt = 1e-9\ngravity = [0, 0, 0]\n[domain]\nmin = [0, 0, 0]\nmax = [" +
                        test::fmt_vec(m * a, m * a, n * a).substr(1) + "\nperiodic = [true, true, true]\n" +
                        test::replace(kSoft, "density = \"2700 kg/m^3\"\n", "density = \"2700 kg/m^3\"\nresistivity = \"1e-6 ohm m\"\n") +
                        "[[particles]]\nsource = \"list\"\nmaterial = \"soft\"\nradius = " + test::fmt_num(r) +
                        "\npositions = [" + pos + "]\n"
                        "[electric]\nsource = \"top\"\nsink = \"bottom\"\nmode = \"voltage\"\nvoltage = \"0.5 V\"\ninsulate_across = [\"z\"]\n"
                        "[[electric.particle_sets]]\nname = \"top\"\ncell_face = \"+z\"\n"
                        "[[electric.particle_sets]]\nname = \"bottom\"\ncell_face = \"-z\"\n"
                        "[rig]\ntype = \"triaxial\"\n"
                        "[output]\nseries_interval = 1e-9\nvtk_interval = 0\ncheckpoint_interval = 0\n";
  Case cs = test::make_case(c, name + ".toml");
  RunOptions opt = test::quiet_run(name);
  run_case(cs, opt);
  return test::read_series(opt.out_dir + "/series.csv").front();
}

}  // namespace

// The lattices' resistances stand in the ratios of (n - 1) / m^2, their common branch
// resistance cancelling; the rig's cell lengths are the lattices' and its bulk resistivity is
// R Lx Ly / Lz.
TEST(Triaxial, BulkResistanceOfLatticesScalesWithTheirShape) {
  const double r = 1e-3, delta = 2e-6, a = 2 * r - delta;
  const auto base = lattice_row(3, 3, r, delta), tall = lattice_row(3, 5, r, delta), wide = lattice_row(4, 3, r, delta);
  ASSERT_EQ(base.at("open_circuit"), 0);
  const double R = base.at("resistance_ohm");
  EXPECT_NEAR(tall.at("resistance_ohm") / R, (4.0 / 9) / (2.0 / 9), 1e-9);
  EXPECT_NEAR(wide.at("resistance_ohm") / R, (2.0 / 16) / (2.0 / 9), 1e-9);
  for (const auto* row : {&base, &tall, &wide}) {
    const auto& x = *row;
    EXPECT_NEAR(x.at("cell_x_m"), x.at("cell_y_m"), 1e-15);
    EXPECT_NEAR(x.at("bulk_resistivity_ohm_m"), x.at("resistance_ohm") * x.at("cell_x_m") * x.at("cell_y_m") / x.at("cell_z_m"),
                1e-12 * x.at("bulk_resistivity_ohm_m"));
  }
  EXPECT_NEAR(base.at("cell_x_m"), 3 * a, 1e-15);
  EXPECT_NEAR(tall.at("cell_z_m"), 5 * a, 1e-15);
  EXPECT_NEAR(wide.at("cell_x_m"), 4 * a, 1e-15);
}

namespace {

// 300 soft spheres (d 1.2-2.2 mm) placed without contacts, compressed isotropically to 100 kPa
// by the stress servo, then held; then sheared (z at -2 /s, x and y held at 100 kPa).
std::string servo_case(const std::string& extra_stage) {
  return "[simulation]\nduration = \"1 s\"\ndt = \"1e-5 s\"\ngravity = [0, 0, 0]\nlocal_damping = 0.2\nseed = 4\n"
         "stage_check_interval = \"0.1 ms\"\n"
         "[domain]\nmin = [0, 0, 0]\nmax = [\"15 mm\", \"15 mm\", \"15 mm\"]\nperiodic = [true, true, true]\n" +
         kSoft +
         "[[particles]]\nsource = \"insert\"\nmaterial = \"soft\"\ncount = 300\n"
         "diameter = { type = \"uniform\", min = \"1.2 mm\", max = \"2.2 mm\" }\n"
         "region = { type = \"box\", min = [0, 0, 0], max = [\"15 mm\", \"15 mm\", \"15 mm\"] }\n"
         "[[stages]]\nname = \"compress\"\n"
         "cell = { x = { stress = \"100 kPa\", max_rate = \"5 1/s\" }, y = { stress = \"100 kPa\", max_rate = \"5 1/s\" }, "
         "z = { stress = \"100 kPa\", max_rate = \"5 1/s\" } }\nuntil = { stress_within = 0.002 }\ngive_up_after = \"0.5 s\"\n"
         "[[stages]]\nname = \"hold\"\n"
         "cell = { x = { stress = \"100 kPa\", max_rate = \"5 1/s\" }, y = { stress = \"100 kPa\", max_rate = \"5 1/s\" }, "
         "z = { stress = \"100 kPa\", max_rate = \"5 1/s\" } }\nuntil = { time = \"5 ms\" }\n" +
         extra_stage +
         "[rig]\ntype = \"triaxial\"\nstrain_from_stage = 2\n"
         "[output]\nseries_interval = \"0.5 ms\"\nvtk_interval = 0\ncheckpoint_interval = \"2 ms\"\n";
}

// the shear at the thesis' mu = 0.4 (prepared at 0.15): a restart must put the stage's friction back
const std::string kShear =
    "[[stages]]\nname = \"shear\"\nfriction = 0.4\n"
    "cell = { x = { stress = \"100 kPa\", max_rate = \"5 1/s\" }, y = { stress = \"100 kPa\", max_rate = \"5 1/s\" }, "
    "z = { strain_rate = \"-2 1/s\" } }\nuntil = { column = \"axial_strain\", at_least = 0.02 }\n";

}  // namespace

// The servo reaches 100 kPa on every axis and holds it: over the hold stage p' stays within
// 0.5 % of the target and q within 1 % of it (an isotropic state).
TEST(Cell, StressServoHoldsTheSampleAt100kPa) {
  Case cs = test::make_case(servo_case(""), "cell_servo.toml");
  RunOptions opt = test::quiet_run("cell_servo");
  run_case(cs, opt);
  const auto rows = test::read_series(opt.out_dir + "/series.csv");
  int held = 0;
  for (const auto& r : rows) {
    if (r.at("stage") != 1) continue;
    EXPECT_NEAR(r.at("p_Pa") / 1e5, 1.0, 0.005) << "t = " << r.at("time_s");
    EXPECT_LT(std::fabs(r.at("q_Pa")), 1e3) << "t = " << r.at("time_s");
    EXPECT_GT(r.at("coordination_number"), 3.0);
    ++held;
  }
  EXPECT_GE(held, 9);
}

// At a low target (1 kPa, the Ver and Hor preparations) the servo's gain, max_rate over
// slow_within x target, is large against the packing's stiffness: checked every 0.1 ms it swings
// from one side of the target to the other and creeps (the stage gives up); checked ten times as
// often it gets there and holds it.
TEST(Cell, StressServoReachesALowTarget) {
  std::string c = servo_case("");
  for (std::size_t at; (at = c.find("100 kPa")) != std::string::npos;) c.replace(at, 7, "1 kPa");
  c.replace(c.find("stage_check_interval = \"0.1 ms\""), 31, "stage_check_interval = \"0.01 ms\"");
  Case cs = test::make_case(c, "cell_servo_low.toml");
  RunOptions opt = test::quiet_run("cell_servo_low");
  run_case(cs, opt);  // the compression stage gives up (an error) after 0.5 s if it never gets there
  const auto rows = test::read_series(opt.out_dir + "/series.csv");
  int held = 0;
  for (const auto& r : rows) {
    if (r.at("stage") != 1) continue;
    EXPECT_NEAR(r.at("p_Pa") / 1e3, 1.0, 0.02) << "t = " << r.at("time_s");
    ++held;
  }
  EXPECT_GE(held, 9);
}

// Shearing restarted from each checkpoint taken during the shear ends bit-identically with the
// run that went straight through (the cell, its strain rates and the servo's state are in the
// checkpoint; the shear stage's friction is set again from the stages).
TEST(Cell, RestartInMidShearIsBitIdentical) {
  const std::string text = servo_case(kShear);
  Case cs = test::make_case(text, "cell_shear.toml");
  RunOptions opt = test::quiet_run("cell_shear");
  run_case(cs, opt);
  const auto rows = test::read_series(opt.out_dir + "/series.csv");
  ASSERT_GE(rows.back().at("axial_strain"), 0.02);
  EXPECT_EQ(rows.back().at("stage"), 2);  // the shear's last row ends the run
  std::vector<fs::path> cks;
  for (const auto& e : fs::directory_iterator(opt.out_dir))
    if (e.path().extension() == ".bin" && e.path().filename().string().rfind("checkpoint_", 0) == 0) cks.push_back(e.path());
  std::sort(cks.begin(), cks.end());
  const fs::path last = cks.back();
  int restarted = 0;
  for (const fs::path& ck : cks) {
    if (ck == last) continue;
    RunOptions o = test::quiet_run("cell_shear_restart");
    fs::create_directories(o.out_dir);
    fs::copy_file(opt.out_dir + "/series.csv", o.out_dir + "/series.csv");
    // only checkpoints inside the shear (the series' row at that step is in stage 2)
    const long long step = std::stoll(ck.stem().string().substr(11));
    bool in_shear = false;
    for (const auto& r : rows)
      if (static_cast<long long>(r.at("step")) == step) in_shear = r.at("stage") == 2;
    if (!in_shear) continue;
    restart_run(ck.string(), o);
    EXPECT_TRUE(test::slurp(o.out_dir + "/series.csv") == test::slurp(opt.out_dir + "/series.csv")) << "from " << ck;
    EXPECT_TRUE(test::slurp(o.out_dir + "/" + last.filename().string()) == test::slurp(last.string())) << "from " << ck;
    ++restarted;
  }
  EXPECT_GE(restarted, 1);
}

// Probes ([[probes]]): a region probe over 2 x 2 x 2 cells of a 4 x 4 x 4 simple cubic lattice
// (placed so that 8 centres and 24 contact points lie inside and no point on its faces) gives
// the lattice's closed forms: sigma = F / a^2 on the diagonal, CN = 6, solid fraction
// (4/3) pi r^3 / a^3; a particle probe follows one sphere of it at rest.
TEST(Probes, RegionProbeOfALatticeIsItsClosedForm) {
  const double r = 1e-3, delta = 1e-6, a = 2 * r - delta;
  std::string pos;
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 4; ++j)
      for (int k = 0; k < 4; ++k) pos += std::string(pos.empty() ? "" : ", ") + test::fmt_vec((i + 0.5) * a, (j + 0.5) * a, (k + 0.5) * a);
  const std::string lo = test::fmt_vec(1.25 * a, 1.25 * a, 1.25 * a), hi = test::fmt_vec(3.25 * a, 3.25 * a, 3.25 * a);
  const std::string c = "[simulation]\nsteps = 2\ndt = 1e-9\ngravity = [0, 0, 0]\n[domain]\nmin = [0, 0, 0]\nmax = [" +
                        test::fmt_vec(4 * a, 4 * a, 4 * a).substr(1) + "\nperiodic = [true, true, true]\n" + kSoft +
                        "[[particles]]\nsource = \"list\"\nmaterial = \"soft\"\nradius = " + test::fmt_num(r) +
                        "\npositions = [" + pos + "]\n[[probes]]\nname = \"core\"\ntype = \"region\"\n"
                        "region = { type = \"box\", min = " + lo + ", max = " + hi + " }\n"
                        "[[probes]]\nname = \"p22\"\ntype = \"particle\"\nid = 22\n[output]\nseries_interval = 1e-9\n";
  Case cs = test::make_case(c, "probe_lattice.toml");
  RunOptions opt = test::quiet_run("probe_lattice");
  run_case(cs, opt);
  const auto rows = test::read_series(opt.out_dir + "/series.csv");
  ASSERT_FALSE(rows.empty());
  const auto& row = rows.front();
  const double es = 10e6 / (2 * (1 - 0.23 * 0.23));
  const double F = 4.0 / 3.0 * es * std::sqrt(r / 2) * std::pow(delta, 1.5);
  EXPECT_EQ(row.at("core_particles"), 8);
  EXPECT_NEAR(row.at("core_coordination_number"), 6.0, 1e-12);
  EXPECT_NEAR(row.at("core_solid_fraction"), 4.0 / 3.0 * M_PI * r * r * r / (a * a * a), 1e-12);
  for (const char* col : {"core_sigma_xx_Pa", "core_sigma_yy_Pa", "core_sigma_zz_Pa", "core_mean_stress_Pa"})
    EXPECT_NEAR(row.at(col) / (F / (a * a)), 1.0, 1e-9) << col;
  // particle 22 (ids from 1, in the order listed) is the sphere at lattice (1, 1, 1): at rest,
  // the six contact forces cancel
  for (const char* q : {"x_m", "y_m", "z_m"}) EXPECT_NEAR(row.at(std::string("p22_") + q), 1.5 * a, 1e-15) << q;
  for (const char* q : {"vx_m_per_s", "fx_N", "fz_N"}) EXPECT_NEAR(row.at(std::string("p22_") + q), 0.0, 1e-9 * F) << q;
}

// A particle probe on a sphere in free fall: z = z0 - g t^2 / 2, v_z = -g t, f_z = -m g.
TEST(Probes, ParticleProbeFollowsFreeFall) {
  const std::string c = "[simulation]\nduration = \"2 ms\"\ndt = \"1e-6 s\"\ngravity = [0, 0, \"-9.81 m/s^2\"]\n"
                        "[domain]\nmin = [\"-5 mm\", \"-5 mm\", \"-50 mm\"]\nmax = [\"5 mm\", \"5 mm\", \"5 mm\"]\n" + kSoft +
                        "[[particles]]\nsource = \"list\"\nmaterial = \"soft\"\nradius = \"1 mm\"\npositions = [[0, 0, 0]]\n"
                        "[[probes]]\nname = \"ball\"\ntype = \"particle\"\nid = 1\n[output]\nseries_interval = \"0.1 ms\"\n";
  Case cs = test::make_case(c, "probe_fall.toml");
  const double m = cs.world.p.m[0];
  RunOptions opt = test::quiet_run("probe_fall");
  run_case(cs, opt);
  const auto rows = test::read_series(opt.out_dir + "/series.csv");
  ASSERT_GE(rows.size(), 20u);
  for (const auto& row : rows) {
    const double t = row.at("time_s");
    EXPECT_NEAR(row.at("ball_z_m"), -0.5 * 9.81 * t * t, 1e-12) << t;
    EXPECT_NEAR(row.at("ball_vz_m_per_s"), -9.81 * t, 1e-9) << t;
    EXPECT_NEAR(row.at("ball_fz_N"), -m * 9.81, 1e-9 * m * 9.81) << t;
  }
  // a probe on a particle the case does not make is refused when the case is read
  try {
    test::make_case(c.substr(0, c.find("id = 1")) + "id = 5\n", "probe_bad.toml");
    ADD_FAILURE() << "no error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("probes[0].id"), std::string::npos) << e.what();
  }
}

// The compression, hold and shear of a 300-sphere sample in a deforming cell on one, two and
// four threads: the same series to the last digit (the force sums keep their order for any
// thread count, and each thread carries its particles with the cell before the cell moves).
TEST(Cell, ThreadCountDoesNotChangeAShear) {
  const int saved = omp_get_max_threads();
  std::vector<std::string> series;
  for (int threads : {1, 2, 4}) {
    omp_set_num_threads(threads);
    Case cs = test::make_case(servo_case(kShear), "cell_threads.toml");
    RunOptions opt = test::quiet_run("cell_threads_" + std::to_string(threads));
    run_case(cs, opt);
    series.push_back(test::slurp(opt.out_dir + "/series.csv"));
  }
  omp_set_num_threads(saved);
  ASSERT_GT(series[0].size(), 1000u);
  EXPECT_TRUE(series[0] == series[1]);
  EXPECT_TRUE(series[0] == series[2]);
}
