// Bonded particle model: stiffnesses, strengths, a bonded cantilever, a crushed grain.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>

#include <unordered_map>

#include "emdem/pack/cluster.hpp"
#include "emdem/core/error.hpp"
#include "emdem/engine/bonds.hpp"
#include "emdem/io/output.hpp"
#include "emdem/scenario/runner.hpp"
#include "helpers_sim.hpp"

using namespace emdem;
using namespace emdem::test;

namespace {

constexpr double kR = 0.5e-3;     // fragment radius
constexpr double kKn = 1e13;      // N/m^3
constexpr double kKt = 0.5e13;    // stiffness ratio 2
constexpr double kSigma = 1e7;    // Pa
constexpr double kTau = 0.8e7;    // strength ratio 1.25
constexpr double kLambda = 0.8;

std::string pair_case(double spacing, double dt, const std::string& extra_sim = "") {
  const std::string csv = temp_file("pair.csv", "x,y,z,radius\n" + fmt_num(-spacing / 2) + ",0,0," + fmt_num(kR) + "\n" +
                                                    fmt_num(spacing / 2) + ",0,0," + fmt_num(kR) + "\n");
  return "[simulation]\nsteps = 1\ndt = " + fmt_num(dt) + "\ngravity = [0, 0, 0]\nskin = 1e-4\n" + extra_sim +
         "[domain]\nmin = [-0.05, -0.05, -0.05]\nmax = [0.05, 0.05, 0.05]\n"
         "[[materials]]\nname = \"m\"\nyoungs_modulus = 1e6\npoisson_ratio = 0.3\ndensity = 2500\n"
         "[[interactions]]\nmaterials = [\"m\", \"m\"]\nrestitution = 0.5\nfriction = 0.5\n"
         "[[clusters]]\nmaterial = \"m\"\ntemplate = { type = \"csv\", file = \"" + csv + "\" }\n"
         "bond = { normal_stiffness = " + fmt_num(kKn) + ", stiffness_ratio = " + fmt_num(kKn / kKt) +
         ", tensile_strength = " + fmt_num(kSigma) + ", strength_ratio = " + fmt_num(kSigma / kTau) +
         ", disk_scale = " + fmt_num(kLambda) + ", contact_radius_factor = 1.05 }\npositions = [[0, 0, 0]]\n";
}

// Holds both fragments kinematic (no response to forces) and drives fragment 2.
void drive(Sim& s, const Vec3& v2, const Vec3& w2) {
  for (std::size_t i = 0; i < s.p().size(); ++i) {
    s.p().inv_m[i] = 0;
    s.p().inv_i[i] = 0;
    s.p().v[i] = s.p().id[i] == 2 ? v2 : Vec3{};
    s.p().w[i] = s.p().id[i] == 2 ? w2 : Vec3{};
  }
}

const double kRB = kLambda * kR, kA = std::numbers::pi * kRB * kRB, kJ = 0.5 * kA * kRB * kRB;

}  // namespace

TEST(Bonds, FormBetweenTouchingFragmentsOfOneCluster) {
  Sim s(pair_case(2 * kR, 1e-8));
  ASSERT_EQ(s.w().bonds.size(), 1u);
  EXPECT_DOUBLE_EQ(s.w().bonds.rb[0], kRB);
  Sim far(pair_case(2 * kR * 1.06, 1e-8));  // beyond the contact radius factor 1.05
  EXPECT_EQ(far.w().bonds.size(), 0u);
}

// Each stiffness of the bond against its hand calculation: axial k_n A, shear k_t A,
// twist k_t J, bending k_n J / 2 (eq. 2.27-2.30), over a displacement well below breakage.
TEST(Bonds, StiffnessesMatchHandCalculation) {
  const double dt = 1e-8;
  const int n = 100;
  {  // axial: pull fragment 2 along +x
    Sim s(pair_case(2 * kR, dt));
    const double u = 1e-4;
    drive(s, {u, 0, 0}, {});
    s.step(n);
    const double delta = u * n * dt;
    EXPECT_NEAR(s.w().bonds.fn[0] / (kKn * kA * delta), 1.0, 1e-9);
    EXPECT_NEAR(s.p().f[s.slot(1)].x / (kKn * kA * delta), 1.0, 1e-9);  // fragment 1 pulled towards 2
  }
  {  // shear
    Sim s(pair_case(2 * kR, dt));
    const double u = 1e-4;
    drive(s, {0, u, 0}, {});
    s.step(n);
    EXPECT_NEAR(norm(s.w().bonds.ft[0]) / (kKt * kA * u * n * dt), 1.0, 1e-6);
  }
  {  // twist about the bond axis
    Sim s(pair_case(2 * kR, dt));
    const double w = 1e-1;
    drive(s, {}, {w, 0, 0});
    s.step(n);
    EXPECT_NEAR(s.w().bonds.mn[0] / (kKt * kJ * w * n * dt), 1.0, 1e-9);
    EXPECT_NEAR(s.p().t[s.slot(1)].x / (kKt * kJ * w * n * dt), 1.0, 1e-9);
  }
  {  // bending
    Sim s(pair_case(2 * kR, dt));
    const double w = 1e-1;
    drive(s, {}, {0, 0, w});
    s.step(n);
    EXPECT_NEAR(norm(s.w().bonds.mt[0]) / (kKn * 0.5 * kJ * w * n * dt), 1.0, 1e-6);
  }
}

namespace {
// Drives until the bond breaks; returns the largest stress of the given kind seen while
// intact: the strength it broke at, to within one increment.
double break_value(const Vec3& v2, const Vec3& w2, int kind) {
  Sim s(pair_case(2 * kR, 1e-8));
  drive(s, v2, w2);
  double last = 0;
  for (int k = 0; k < 200000; ++k) {
    s.step();
    const Bonds& b = s.w().bonds;
    if (b.broken[0]) return last;
    switch (kind) {
      case 0: last = b.fn[0] / kA; break;                        // tension
      case 1: last = norm(b.ft[0]) / kA; break;                  // shear
      case 2: last = std::fabs(b.mn[0]) * kRB / kJ; break;       // twist (shear stress)
      case 3: last = norm(b.mt[0]) * kRB / (0.5 * kJ); break;    // bending (tensile stress)
    }
  }
  return -1;
}
}  // namespace

// Breakage (eq. 2.31, 2.32) in tension at sigma_max, in shear at tau_max, in twist at
// M_n = tau_max J / R_B and in bending at M_t = sigma_max (J/2) / R_B. Increments are 0.1 % of
// the threshold, so the stress at the last intact step is within 0.1 % below it (bending: the
// moving contact point also loads the shear spring, which must not break the bond first).
TEST(Bonds, BreakAtTheirStrengths) {
  const double dt = 1e-8;
  const double u_t = kSigma / kKn / 1000 / dt, u_s = kTau / kKt / 1000 / dt;
  EXPECT_NEAR(break_value({u_t, 0, 0}, {}, 0) / kSigma, 1.0, 0.01);
  EXPECT_NEAR(break_value({0, u_s, 0}, {}, 1) / kTau, 1.0, 0.01);
  const double w_twist = kTau / (kKt * kRB) / 1000 / dt, w_bend = kSigma / (kKn * kRB) / 1000 / dt;
  EXPECT_NEAR(break_value({}, {w_twist, 0, 0}, 2) / kTau, 1.0, 0.01);
  const double bend = break_value({}, {0, 0, w_bend}, 3);
  std::printf("bending break stress / sigma_max = %.6f\n", bend / kSigma);
  EXPECT_NEAR(bend / kSigma, 1.0, 0.01);
}

// Two clusters with bonds of two strengths (two parameter sets, as a mixture of two sands has),
// pulled apart alike: each bond breaks in tension at its own set's sigma_max.
TEST(Bonds, EachParameterSetBreaksAtItsOwnStrength) {
  std::string text = pair_case(2 * kR, 1e-8);
  const auto at = text.find("[[clusters]]");
  std::string second = text.substr(at);
  second = replace(second, "tensile_strength = " + fmt_num(kSigma), "tensile_strength = " + fmt_num(2 * kSigma));
  second = replace(second, "strength_ratio = " + fmt_num(kSigma / kTau), "strength_ratio = " + fmt_num(2 * kSigma / kTau));
  second = replace(second, "positions = [[0, 0, 0]]", "positions = [[0, 0.01, 0]]");
  Sim s(text + second);
  ASSERT_EQ(s.w().bonds.size(), 2u);
  ASSERT_EQ(s.w().bonds.params.size(), 2u);
  const double dt = 1e-8, u = kSigma / kKn / 1000 / dt;
  for (std::size_t i = 0; i < s.p().size(); ++i) {
    s.p().inv_m[i] = 0;
    s.p().inv_i[i] = 0;
    s.p().v[i] = s.p().x[i].x > 0 ? Vec3{u, 0, 0} : Vec3{};
    s.p().w[i] = Vec3{};
  }
  std::map<double, double> at_break;  // sigma_max of the bond's set -> its last intact tensile stress
  std::map<double, double> last;
  for (int k = 0; k < 5000 && at_break.size() < 2; ++k) {
    s.step();
    const Bonds& b = s.w().bonds;
    for (std::size_t q = 0; q < b.size(); ++q) {
      const double strength = b.params[b.param[q]].sigma_max;
      if (b.broken[q] && !at_break.count(strength)) at_break[strength] = last[strength];
      if (!b.broken[q]) last[strength] = b.fn[q] / kA;
    }
  }
  ASSERT_EQ(at_break.size(), 2u);
  EXPECT_NEAR(at_break[kSigma] / kSigma, 1.0, 0.01);
  EXPECT_NEAR(at_break[2 * kSigma] / (2 * kSigma), 1.0, 0.01);
}

// A straight chain of bonded fragments clamped at one end, loaded at the tip (a heavy tip
// fragment under gravity), settles to the deflection of a chain of rotational (k_n J/2) and
// shear (k_t A) springs; the Euler-Bernoulli cantilever P l^3 / (3 EI) with EI = (k_n J/2) L
// differs from that by -1/(4 N^2) (discrete bending) + 3 (J/2) k_n / (A k_t L^2 N^2) (shear),
// 0.3 % and 0.7 % for N = 10 here, so it is checked within 1.5 %.
TEST(Bonds, CantileverDeflectsAsEulerBernoulli) {
  const int N = 10;
  const double L = 2 * kR * 1.02;  // a small gap: no Hertz contact in parallel
  std::string csv = "x,y,z,radius\n";
  for (int k = 0; k <= N; ++k) csv += fmt_num(k * L) + ",0,0," + fmt_num(kR) + "\n";
  const std::string file = temp_file("chain.csv", csv);
  const double kn = 1e12, kt = 1e12;
  const std::string c = std::string("[simulation]\nsteps = 1\ndt = 5e-7\ngravity = [0, 0, -9.81]\nskin = 1e-4\nlocal_damping = 0.7\n") +
                        "[domain]\nmin = [-0.05, -0.05, -0.05]\nmax = [0.05, 0.05, 0.05]\n"
                        "[[materials]]\nname = \"m\"\nyoungs_modulus = 1e6\npoisson_ratio = 0.3\ndensity = 2500\n"
                        "[[interactions]]\nmaterials = [\"m\", \"m\"]\nrestitution = 0.5\nfriction = 0.5\n"
                        "[[clusters]]\nmaterial = \"m\"\ntemplate = { type = \"csv\", file = \"" + file + "\" }\n"
                        "bond = { normal_stiffness = 1e12, stiffness_ratio = 1.0, tensile_strength = 1e12, disk_scale = 1.0 }\n"
                        "positions = [[0, 0, 0]]\n";
  Sim s(c);
  ASSERT_EQ(s.w().bonds.size(), static_cast<std::size_t>(N));
  const double mf = s.p().m[0];
  const double m_tip = 1000 * mf;
  for (std::size_t i = 0; i < s.p().size(); ++i) {
    if (s.p().id[i] == 1) {  // clamped
      s.p().inv_m[i] = 0;
      s.p().inv_i[i] = 0;
    }
    if (s.p().id[i] == N + 1) {
      s.p().m[i] = m_tip;
      s.p().inv_m[i] = 1 / m_tip;
    }
  }
  s.s->compute_forces();
  s.step(600000);
  const double tip = s.p().x[s.slot(N + 1)].z;
  // discrete solution: loads m g at fragments 1..N (tip m_tip), rotational springs at the bond
  // points x_b = (k + 1/2) L, shear springs k_t A per bond
  const double rb = kR, A = std::numbers::pi * rb * rb, J = 0.5 * A * rb * rb, ktheta = kn * J / 2;
  double defl = 0;
  for (int k = 0; k < N; ++k) {
    double M = 0, V = 0;
    for (int m = k + 1; m <= N; ++m) {
      const double w = (m == N ? m_tip : mf) * 9.81;
      M += w * (m - k - 0.5) * L;
      V += w;
    }
    defl += M / ktheta * (N - k - 0.5) * L + V / (kt * A);
  }
  EXPECT_NEAR(-tip / defl, 1.0, 0.01);
  const double P = m_tip * 9.81, l = N * L;
  const double euler_bernoulli = P * l * l * l / (3 * ktheta * L);
  EXPECT_NEAR(-tip / euler_bernoulli, 1.0, 0.015);
}

namespace {
struct Crush {
  double peak = 0;          // largest platen force, N
  std::size_t broken = 0;   // bonds broken at the end
  std::size_t bonds = 0;
  double worst_balance = 0; // max over steps of (KE + stored bond energy - platen work) / platen work
};

// A 0.6 mm bonded grain (0.1 mm fragments) between two platens, the top one moving down at
// 0.05 m/s by 0.3 mm.
Crush crush(double sigma) {
  const std::string c = std::string("[simulation]\nsteps = 1\ndt_fraction = 0.2\ngravity = [0, 0, 0]\nskin = 2e-5\n") +
                        "[domain]\nmin = [-0.002, -0.002, -0.001]\nmax = [0.002, 0.002, 0.002]\n"
                        "[[materials]]\nname = \"silica\"\nyoungs_modulus = 7e8\npoisson_ratio = 0.3\ndensity = 26500\n"
                        "[[materials]]\nname = \"steel\"\nyoungs_modulus = 2.1e11\npoisson_ratio = 0.3\ndensity = 7850\n"
                        "[[interactions]]\nmaterials = [\"silica\", \"silica\"]\nrestitution = 0.8\nfriction = 0.5\n"
                        "[[interactions]]\nmaterials = [\"silica\", \"steel\"]\nrestitution = 0.8\nfriction = 0.5\n"
                        "[[clusters]]\nmaterial = \"silica\"\ntemplate = { type = \"sphere\", diameter = 0.6e-3, fragment_diameter = 0.1e-3 }\n"
                        "bond = { normal_stiffness = 1e13, stiffness_ratio = 1.0, tensile_strength = " + fmt_num(sigma) +
                        ", strength_ratio = 1.0, disk_scale = 1.0 }\npositions = [[0, 0, 0.3e-3]]\n"
                        "[[walls]]\nname = \"bottom\"\ntype = \"plane\"\nmaterial = \"steel\"\npoint = [0, 0, 0]\nnormal = [0, 0, 1]\n"
                        "[[walls]]\nname = \"top\"\ntype = \"plane\"\nmaterial = \"steel\"\npoint = [0, 0, 0.6e-3]\nnormal = [0, 0, -1]\n"
                        "motion = { type = \"velocity\", velocity = [0, 0, -0.05] }\n";
  Sim s(c);
  Crush out;
  out.bonds = s.w().bonds.size();
  const double dt = s.w().dt;
  const auto steps = static_cast<std::int64_t>(0.3e-3 / 0.05 / dt);
  double work = 0;
  for (std::int64_t k = 0; k < steps; ++k) {
    s.step();
    const Wall& top = s.w().walls[1];
    work += -top.force.z * 0.05 * dt;  // the platen pushes down (+ work) against the grain's upward force
    out.peak = std::max(out.peak, top.force.z);
    if (work > 0)
      out.worst_balance = std::max(out.worst_balance, (s.s->kinetic_energy() + s.w().bonds.stored_energy() - work) / work);
  }
  out.broken = s.w().bonds.broken_count();
  return out;
}
}  // namespace

// The grain breaks, a stronger grain needs a larger platen force, and the kinetic plus bond
// energy never exceeds the work the platen has done (breakage and damping only remove energy).
TEST(Bonds, CrushedGrainBreaksAndDissipates) {
  const Crush weak = crush(2e5), strong = crush(8e5);
  EXPECT_GT(weak.bonds, 100u);
  EXPECT_GT(weak.broken, weak.bonds / 10);
  EXPECT_GT(strong.peak, 1.2 * weak.peak);
  EXPECT_LT(weak.worst_balance, 1e-3);
  EXPECT_LT(strong.worst_balance, 1e-3);
  std::printf("peak platen force %.4g N (sigma 2e5 Pa, %zu of %zu bonds broken), %.4g N (8e5 Pa, %zu broken)\n",
              weak.peak, weak.broken, weak.bonds, strong.peak, strong.broken);
}

TEST(Clusters, StlShellFillAndWindingNumber) {
  const Mesh cube = read_stl(temp_file("cube.stl", box_stl(-0.5e-3, 0.5e-3)));
  EXPECT_NEAR(winding_number(cube, {0, 0, 0}), 1.0, 1e-12);
  EXPECT_NEAR(winding_number(cube, {0.4e-3, -0.49e-3, 0.1e-3}), 1.0, 1e-9);
  EXPECT_NEAR(winding_number(cube, {0.6e-3, 0, 0}), 0.0, 1e-12);
  // 0.2 mm fragments wholly inside a 1 mm cube: centres at 0, +-0.2, +-0.4 mm on each axis
  const auto frags = fill_mesh(cube, 0.2e-3, "cube.stl");
  EXPECT_EQ(frags.size(), 125u);
  for (const auto& fr : frags)
    for (int a = 0; a < 3; ++a) EXPECT_LE(std::fabs(fr.x[a]) + fr.r, 0.5e-3 + 1e-12);
  Mesh open = cube;
  open.tris.pop_back();
  EXPECT_THROW(fill_mesh(open, 0.2e-3, "open.stl"), Error);
  // the same through a case file
  Sim s("[simulation]\nsteps = 1\ndt = 1e-8\ngravity = [0, 0, 0]\n[domain]\nmin = [-0.01, -0.01, -0.01]\nmax = [0.01, 0.01, 0.01]\n"
        "[[materials]]\nname = \"m\"\nyoungs_modulus = 1e8\npoisson_ratio = 0.3\ndensity = 2500\n"
        "[[interactions]]\nmaterials = [\"m\", \"m\"]\nrestitution = 0.5\nfriction = 0.5\n"
        "[[clusters]]\nmaterial = \"m\"\ntemplate = { type = \"stl\", file = \"" + temp_file("cube_mm.stl", box_stl(-0.5, 0.5)) +
        "\", scale = 0.001, fragment_diameter = 0.2e-3 }\nbond = { normal_stiffness = 1e10, tensile_strength = 1e8 }\npositions = [[0, 0, 0]]\n");
  EXPECT_EQ(s.p().size(), 125u);
  EXPECT_EQ(s.w().bonds.size(), 300u);  // 3 x 5 x 5 x 4 lattice edges
}

// Clusters inserted into the HPT bin (cylindrical shell, inner d 10.5 mm, outer 18 mm, height
// 2 mm) at random positions and orientations: every fragment inside, no two clusters overlap.
TEST(Clusters, RandomInsertionIntoTheHptBin) {
  Sim s("[simulation]\nsteps = 1\ndt_fraction = 0.2\ngravity = [0, 0, 0]\n[domain]\nmin = [-0.01, -0.01, -0.001]\nmax = [0.01, 0.01, 0.003]\n"
        "[[materials]]\nname = \"m\"\nyoungs_modulus = 7e8\npoisson_ratio = 0.3\ndensity = 26500\n"
        "[[interactions]]\nmaterials = [\"m\", \"m\"]\nrestitution = 0.5\nfriction = 0.5\n"
        "[[clusters]]\nmaterial = \"m\"\ntemplate = { type = \"sphere\", diameter = \"1 mm\", fragment_diameter = \"0.1 mm\" }\n"
        "bond = { normal_stiffness = 1e10, tensile_strength = 1e8, disk_scale = 1.25 }\ncount = 16\n"
        "region = { type = \"cylinder\", base = [0, 0, 0], radius = \"9 mm\", inner_radius = \"5.25 mm\", height = \"2 mm\" }\n");
  const Particles& p = s.p();
  ASSERT_EQ(p.size(), 16u * 389u);
  EXPECT_EQ(s.w().bonds.size(), 16u * 960u);
  for (std::size_t i = 0; i < p.size(); ++i) {
    const double rho = std::hypot(p.x[i].x, p.x[i].y);
    EXPECT_LE(rho + p.r[i], 9e-3 + 1e-9);
    EXPECT_GE(rho - p.r[i], 5.25e-3 - 1e-9);
    EXPECT_GE(p.x[i].z - p.r[i], -1e-9);
    EXPECT_LE(p.x[i].z + p.r[i], 2e-3 + 1e-9);
  }
  for (std::size_t i = 0; i < p.size(); ++i)
    for (std::size_t j = i + 1; j < p.size(); ++j)
      if (p.cluster[i] != p.cluster[j]) {
        ASSERT_GE(norm(p.x[i] - p.x[j]), p.r[i] + p.r[j] - 1e-12);
      }
  // bonds only inside a cluster
  std::unordered_map<std::int64_t, int> cl;
  for (std::size_t i = 0; i < p.size(); ++i) cl[p.id[i]] = p.cluster[i];
  for (std::size_t k = 0; k < s.w().bonds.size(); ++k) EXPECT_EQ(cl[s.w().bonds.a[k]], cl[s.w().bonds.b[k]]);
}

// Bond forces and moments, broken flags and cluster ids go through a checkpoint: a restarted
// crush ends bit-identical to an uninterrupted one.
TEST(Bonds, RestartIsBitIdentical) {
  const std::string c = std::string("[simulation]\nsteps = 1\ndt_fraction = 0.2\ngravity = [0, 0, 0]\nskin = 2e-5\n") +
                        "[domain]\nmin = [-0.002, -0.002, -0.001]\nmax = [0.002, 0.002, 0.002]\n"
                        "[[materials]]\nname = \"silica\"\nyoungs_modulus = 7e8\npoisson_ratio = 0.3\ndensity = 26500\n"
                        "[[interactions]]\nmaterials = [\"silica\", \"silica\"]\nrestitution = 0.8\nfriction = 0.5\n"
                        "[[clusters]]\nmaterial = \"silica\"\ntemplate = { type = \"sphere\", diameter = 0.6e-3, fragment_diameter = 0.1e-3 }\n"
                        "bond = { normal_stiffness = 1e13, tensile_strength = 2e5 }\npositions = [[0, 0, 0.3e-3]]\n"
                        "[[walls]]\nname = \"bottom\"\ntype = \"plane\"\nmaterial = \"silica\"\npoint = [0, 0, 0]\nnormal = [0, 0, 1]\n"
                        "[[walls]]\nname = \"top\"\ntype = \"plane\"\nmaterial = \"silica\"\npoint = [0, 0, 0.6e-3]\nnormal = [0, 0, -1]\n"
                        "motion = { type = \"velocity\", velocity = [0, 0, -0.05] }\n";
  Sim full(c), first(c);
  full.step(4000);
  first.step(2000);
  const std::string ck = temp_file("bond_restart.bin", "");
  write_checkpoint(ck, *first.c, *first.s);
  Case c2 = read_checkpoint_case(ck);
  Stepper s2(c2.world);
  read_checkpoint_state(ck, c2, s2);
  for (int k = 0; k < 2000; ++k) s2.step();
  EXPECT_GT(full.w().bonds.broken_count(), 0u);
  EXPECT_EQ(c2.world.bonds.broken, full.w().bonds.broken);
  EXPECT_EQ(c2.world.bonds.fn, full.w().bonds.fn);
  EXPECT_EQ(c2.world.p.cluster, full.w().p.cluster);
  EXPECT_EQ(c2.world.p.x, full.p().x);
}

// A bonded pair that flies out of the domain takes its bond with it: the series shows no
// particle, no intact bond and no broken one (the bond did not fail).
TEST(Bonds, BondsOfParticlesThatLeaveAreNotCountedAsBroken) {
  const std::string frag = test::temp_file("leaving_pair.csv", "x,y,z,radius\n-0.0005,0,0,0.0005\n0.0005,0,0,0.0005\n");
  const std::string c =
      "[simulation]\nduration = \"2 ms\"\ndt = \"1e-7 s\"\ngravity = [0, 0, 0]\nlost_particles = \"remove\"\n"
      "[domain]\nmin = [-0.003, -0.003, -0.003]\nmax = [0.003, 0.003, 0.003]\n"
      "[[materials]]\nname = \"m\"\nyoungs_modulus = \"1 GPa\"\npoisson_ratio = 0.3\ndensity = \"2650 kg/m^3\"\n"
      "[[interactions]]\nmaterials = [\"m\", \"m\"]\nrestitution = 0.5\nfriction = 0.5\n"
      "[[clusters]]\nmaterial = \"m\"\ntemplate = { type = \"csv\", file = \"" + frag + "\" }\n"
      "bond = { normal_stiffness = \"1e12 N/m^3\", tensile_strength = \"1e12 Pa\" }\npositions = [[0, 0, 0]]\n"
      "velocity = [\"10 m/s\", 0, 0]\n"
      "[output]\nseries_interval = \"0.1 ms\"\nvtk_interval = 0\n";
  Case cs = test::make_case(c, "leaving_pair.toml");
  ASSERT_EQ(cs.world.bonds.size(), 1u);
  RunOptions opt = test::quiet_run("leaving_pair");
  run_case(cs, opt);
  const auto rows = test::read_series(opt.out_dir + "/series.csv");
  EXPECT_EQ(rows.front().at("bonds"), 1);
  EXPECT_EQ(rows.back().at("particles"), 0);
  EXPECT_EQ(rows.front().at("lost_particles"), 0);
  EXPECT_EQ(rows.back().at("lost_particles"), 2);
  EXPECT_EQ(rows.back().at("bonds"), 0);
  EXPECT_EQ(rows.back().at("broken_bonds"), 0);
  EXPECT_EQ(cs.world.bonds.lost_count(), 1u);
}

// The index's shares: a share begins where a slot's bonds as a end begin, at a multiple of 8
// bonds (or at live), so that no particle's a-end bonds are split between two threads and the
// vectors of eight bonds are the same for every split; the loads on the a ends summed per slot
// equal the per-bond forces summed over that slot's range.
TEST(Bonds, SharesHoldWholeAEndsAndStartAtMultiplesOfEight) {
  Particles p;
  const int n = 400;
  for (int i = 0; i < n; ++i) p.add(i, {1e-3 * i, 0.2e-3 * (i % 7), 0}, 0.6e-3, 2500, 0);
  Bonds bonds;
  bonds.params.push_back({1e10, 5e9, 1e12, 1e12, 1.0, 1.05});
  for (int i = 0; i < n; ++i)
    for (int q = 1; q <= i % 6; ++q)
      if (i + q < n) bonds.add(i, i + q, 0.2e-3, 0);
  BondIndex idx;
  idx.build(bonds, p);
  ASSERT_EQ(idx.live, bonds.size());
  std::size_t last = 0;
  for (std::size_t s = 0; s <= static_cast<std::size_t>(n); ++s) {
    const std::size_t b = idx.share_begin(s);
    EXPECT_GE(b, last);  // shares do not overlap
    last = b;
    EXPECT_TRUE(b == idx.live || b % 8 == 0) << "slot " << s;
    EXPECT_TRUE(std::find(idx.a_row.begin(), idx.a_row.end(), b) != idx.a_row.end()) << "slot " << s;
    std::size_t first = idx.live;  // the first slot from s on whose bonds begin at a multiple of 8
    for (std::size_t t = s; t < static_cast<std::size_t>(n); ++t)
      if (idx.a_row[t] % 8 == 0) {
        first = idx.a_row[t];
        break;
      }
    EXPECT_EQ(b, first) << "slot " << s;
  }
  EXPECT_EQ(idx.share_begin(0), 0u);
  EXPECT_EQ(idx.share_begin(n), idx.live);
  for (std::size_t s = 0; s < static_cast<std::size_t>(n); ++s)
    for (std::uint32_t k = idx.a_row[s]; k < idx.a_row[s + 1]; ++k) EXPECT_EQ(idx.slot_a[k], s);
  // one update, moving particle 5 only: the per-slot sums against the per-bond forces
  p.v[5] = {0.01, 0.02, -0.03};
  p.w[5] = {5, -3, 1};
  BondLoads out;
  update_bonds(bonds, idx, p, Domain{}, 1e-7, out);
  update_bonds(bonds, idx, p, Domain{}, 1e-7, out);  // the second writes its sums afresh
  for (std::size_t s = 0; s < static_cast<std::size_t>(n); ++s) {
    if (idx.a_row[s] == idx.a_row[s + 1]) continue;
    Vec3 f{};
    for (std::uint32_t k = idx.a_row[s]; k < idx.a_row[s + 1]; ++k) f += out.force[k];
    EXPECT_EQ(out.sum_f[s].x, f.x);
    EXPECT_EQ(out.sum_f[s].y, f.y);
    EXPECT_EQ(out.sum_f[s].z, f.z);
  }
  EXPECT_GT(norm(out.sum_f[5]), 0.0);  // particle 5 is the a end of five bonds
}
