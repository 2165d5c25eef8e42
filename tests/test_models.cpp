// The contact models of thesis 2.2.2 beyond Hertz-Mindlin (HMD, HMT, HMDT) against the closed
// forms of Mindlin and Deresiewicz at a constant normal force, then through the engine: the
// twisting couple between two spheres and between a sphere and two walls, and bit-identical
// results across thread counts and restarts with the models' history.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <numbers>

#include <omp.h>

#include "emdem/engine/neighbor_list.hpp"
#include "emdem/model/registry.hpp"
#include "emdem/scenario/runner.hpp"
#include "helpers_sim.hpp"

using namespace emdem;
using namespace emdem::test;
namespace fs = std::filesystem;

namespace {

// A contact at constant normal force fn and contact radius a, its tangential displacement
// driven along x (and its twist about n = z) by the caller.
struct Contact {
  PairParams p;
  ContactKinematics k;
  double h[kMaxHistory] = {};
  Contact(double mu, double g_star, double fn, double a, double dt) {
    p.friction = mu;
    p.g_star = g_star;
    k.n = {0, 0, 1};
    k.a = a;
    k.fn = fn;
    k.dt = dt;
  }
  // Advances by a tangential displacement step d (along x); returns the force's x component.
  template <class M>
  double slide(double d) {
    k.vt = {d / k.dt, 0, 0};
    k.spin = 0;
    Vec3 ft;
    double tw = 0;
    M::apply(p, k, h, ft, tw);
    return ft.x;
  }
  // Advances by a twist step dphi (of i relative to j about n); returns the moment on i.
  template <class M>
  double twist(double dphi) {
    k.vt = {};
    k.spin = dphi / k.dt;
    Vec3 ft;
    double tw = 0;
    M::apply(p, k, h, ft, tw);
    return tw;
  }
};

constexpr double kMu = 0.5, kG = 1e10, kFn = 1.0, kA = 1e-5, kDt = 1e-5;
const double kK0 = 8 * kG * kA;                 // initial tangential stiffness, eq. 2.19
const double kSlip = 3 * kMu * kFn / (2 * kK0);  // displacement at full slip on first loading

// Mindlin's first loading at constant N: T = mu N [1 - (1 - 2 k0 d / (3 mu N))^(3/2)]
double virgin(double d) { return kMu * kFn * (1 - std::pow(std::max(0.0, 1 - d / kSlip), 1.5)); }

}  // namespace

TEST(Hmd, FirstLoadingFollowsMindlin) {
  Contact c(kMu, kG, kFn, kA, kDt);
  const int n = 20000;
  const double dd = kSlip / n;
  double worst = 0;
  for (int s = 1; s <= n; ++s) {
    const double T = -c.slide<Hmd>(dd);  // the force on i opposes its displacement
    worst = std::max(worst, std::fabs(T - virgin(s * dd)));
  }
  EXPECT_LT(worst, 2e-4 * kMu * kFn);  // explicit steps of 1/20000 of the slip distance
  // past full slip the force stays at mu N
  for (int s = 0; s < 100; ++s) EXPECT_NEAR(-c.slide<Hmd>(dd), kMu * kFn, 1e-12);
  // the HM limit: at small loads the stiffness is 8 G* a
  Contact d(kMu, kG, kFn, kA, kDt);
  EXPECT_NEAR(-d.slide<Hmd>(1e-12) / 1e-12, kK0, 1e-9 * kK0);
}

// Loading to T*, then cycling between -T* and T*: every unloading branch follows
// T = T' - 2 mu N [1 - (1 - k0 (d' - d) / (3 mu N))^(3/2)] (eq. 2.17 integrated), every
// reloading branch the mirror image (2.18), and a cycle dissipates (derived in docs/theory.md)
// W = 36/5 (mu N)^2 / k0 [1 - (1 - q)^(5/3) - 5q/6 (1 + (1 - q)^(2/3))], q = T* / (mu N).
TEST(Hmd, LoadUnloadReloadLoopAndItsEnergy) {
  const double q = 0.6, Ts = q * kMu * kFn;
  Contact c(kMu, kG, kFn, kA, kDt);
  const double dd = kSlip / 40000;
  double d = 0, T = 0;
  while (T < Ts) {
    d += dd;
    T = -c.slide<Hmd>(dd);
  }
  double worst = 0, area = 0;
  for (int half = 0; half < 4; ++half) {
    const double dir = half % 2 == 0 ? -1.0 : 1.0;  // unload, reload, unload, reload
    const double d0 = d, T0 = T;
    for (;;) {
      d += dir * dd;
      const double Tn = -c.slide<Hmd>(dir * dd);
      const double x = std::fabs(d - d0);
      const double expect = T0 + dir * 2 * kMu * kFn * (1 - std::pow(std::max(0.0, 1 - kK0 * x / (3 * kMu * kFn)), 1.5));
      worst = std::max(worst, std::fabs(Tn - expect));
      if (half >= 2) area += 0.5 * (T + Tn) * dir * dd;
      T = Tn;
      if (dir * T >= Ts) break;
    }
  }
  EXPECT_LT(worst, 5e-4 * kMu * kFn);
  const double W = 36.0 / 5.0 * kMu * kMu * kFn * kFn / kK0 *
                   (1 - std::pow(1 - q, 5.0 / 3.0) - 5 * q / 6 * (1 + std::pow(1 - q, 2.0 / 3.0)));
  EXPECT_NEAR(area / W, 1.0, 5e-3);  // the work done on the contact over a cycle, dissipated
}

// HMT: M = -k_r phi with k_r = 16/3 G* a^3 (eq. 2.26), sliding at 3/16 pi mu N a (2.25).
TEST(Hmt, TwistIsLinearUpToTheLimit) {
  Contact c(kMu, kG, kFn, kA, kDt);
  const double kr = 16.0 / 3.0 * kG * kA * kA * kA, mmax = 3.0 / 16.0 * std::numbers::pi * kMu * kFn * kA;
  const double dphi = (mmax / kr) / 1000;
  for (int s = 1; s <= 2000; ++s) {
    const double M = c.twist<Hmt>(dphi);
    EXPECT_NEAR(-M, std::min(kr * s * dphi, mmax), 1e-9 * mmax) << "step " << s;
  }
  // the tangential force is Hertz-Mindlin's: HMT leaves it alone
  Vec3 ft{1, 2, 0};
  double tw = 0;
  Hmt::apply(c.p, c.k, c.h, ft, tw);
  EXPECT_EQ(ft, (Vec3{1, 2, 0}));
}

// HMDT twisting on first loading: dM/dphi = k_r theta_r with theta_r of eq. 2.22 integrates to
// phi(M) = (mu N a / k_r) [8/3 (1 - sqrt(1 - 3x/2)) - x], x = M / (mu N a), up to M_r^max.
TEST(Hmdt, TwistFollowsEq222UpToTheLimit) {
  Contact c(kMu, kG, kFn, kA, kDt);
  const double kr = 16.0 / 3.0 * kG * kA * kA * kA, m0 = kMu * kFn * kA;
  const double mmax = 3.0 / 16.0 * std::numbers::pi * m0;
  const double phi_max = m0 / kr * (8.0 / 3.0 * (1 - std::sqrt(1 - 1.5 * mmax / m0)) - mmax / m0);
  const int n = 20000;
  const double dphi = phi_max / n;
  double worst = 0;
  for (int s = 1; s < n; ++s) {
    const double M = -c.twist<Hmdt>(dphi), x = M / m0;
    const double phi = m0 / kr * (8.0 / 3.0 * (1 - std::sqrt(1 - 1.5 * x)) - x);
    worst = std::max(worst, std::fabs(phi - s * dphi));
  }
  EXPECT_LT(worst, 1e-3 * phi_max);
  for (int s = 0; s < 200; ++s) EXPECT_NEAR(-c.twist<Hmdt>(dphi), mmax, 1e-9 * mmax);
  // its initial stiffness is HMT's
  Contact d(kMu, kG, kFn, kA, kDt);
  EXPECT_NEAR(-d.twist<Hmdt>(1e-9) / 1e-9, kr, 1e-6 * kr);
}

// A fall of the normal force after a reversal (the unloading branch then reaches past the new
// slip limit): both partial-slip laws stay finite and within their new limits.
TEST(Hmdt, NormalForceFallAfterReversalStaysBounded) {
  Contact c(kMu, kG, kFn, kA, kDt);
  const double kr = 16.0 / 3.0 * kG * kA * kA * kA, m0 = kMu * kFn * kA;
  const double dphi = m0 / kr / 2000, dd = kSlip / 2000;
  // load the couple to 0.5 mu N a (below its cap) and the force to 0.5 mu N, then unload both
  while (-c.twist<Hmdt>(dphi) < 0.5 * m0) c.slide<Hmdt>(dd);
  while (-c.twist<Hmdt>(-dphi) > 0.1 * m0) c.slide<Hmdt>(-dd);
  // N falls to 0.35: the unloading branch's (M' - M) / (2 mu N a) is now past 2/3
  c.k.fn = 0.35 * kFn;
  c.k.a = kA * std::cbrt(0.35);
  const double cap = 3.0 / 16.0 * std::numbers::pi * kMu * c.k.fn * c.k.a;
  for (int s = 0; s < 4000; ++s) {
    const double M = c.twist<Hmdt>(-dphi), F = c.slide<Hmdt>(-dd);
    ASSERT_TRUE(std::isfinite(M) && std::isfinite(F)) << "step " << s;
    ASSERT_LE(std::fabs(M), cap * (1 + 1e-12)) << "step " << s;
    ASSERT_LE(std::fabs(F), kMu * c.k.fn * (1 + 1e-12)) << "step " << s;
  }
}

namespace {

constexpr double kE = 7e10, kNu = 0.3, kR = 1e-3, kRho = 2500, kLoad = 1.0;

double e_star_same() { return kE / (2 * (1 - kNu * kNu)); }
double hertz_overlap(double F, double rs) { return std::pow(3 * F / (4 * e_star_same() * std::sqrt(rs)), 2.0 / 3.0); }

// Two glass spheres stacked between two fixed planes, every contact at kLoad (the overlaps of
// Hertz at that force), no gravity; `pp` and `pw` the models of the sphere-sphere and
// sphere-wall pairs; the upper sphere spins about z at w0.
std::string stack(const std::string& pp, const std::string& pw, int spheres, double w0) {
  const double dpw = hertz_overlap(kLoad, kR), dpp = hertz_overlap(kLoad, kR / 2);
  const double z1 = kR - dpw, z2 = z1 + 2 * kR - dpp, top = (spheres == 2 ? z2 : z1) + kR - dpw;
  std::string s = "[simulation]\nsteps = 1\ndt_fraction = 0.1\ngravity = [0, 0, 0]\n"
                  "[domain]\nmin = [-0.01, -0.01, -0.01]\nmax = [0.01, 0.01, 0.01]\n";
  for (const char* m : {"glass", "plate"})
    s += std::string("[[materials]]\nname = \"") + m + "\"\nyoungs_modulus = " + fmt_num(kE) +
         "\npoisson_ratio = " + fmt_num(kNu) + "\ndensity = " + fmt_num(kRho) + "\n";
  s += "[[interactions]]\nmaterials = [\"glass\", \"glass\"]\nrestitution = 0.5\nfriction = 0.5\nmodel = \"" + pp + "\"\n";
  s += "[[interactions]]\nmaterials = [\"glass\", \"plate\"]\nrestitution = 0.5\nfriction = 0.5\nmodel = \"" + pw + "\"\n";
  s += "[[particles]]\nsource = \"list\"\nmaterial = \"glass\"\nradius = " + fmt_num(kR) + "\npositions = [" +
       fmt_vec(0, 0, z1) + (spheres == 2 ? ", " + fmt_vec(0, 0, z2) : "") + "]\nangular_velocities = [" +
       (spheres == 2 ? fmt_vec(0, 0, 0) + ", " + fmt_vec(0, 0, w0) : fmt_vec(0, 0, w0)) + "]\n";
  s += "[[walls]]\nname = \"base\"\ntype = \"plane\"\nmaterial = \"plate\"\npoint = [0, 0, 0]\nnormal = [0, 0, 1]\n";
  s += "[[walls]]\nname = \"lid\"\ntype = \"plane\"\nmaterial = \"plate\"\npoint = " + fmt_vec(0, 0, top) +
       "\nnormal = [0, 0, -1]\n";
  return s;
}

double spin_of(Sim& s, std::int64_t id) { return s.p().w[s.slot(id)].z; }

}  // namespace

// HMT between two spheres, through the pair kernel: after the twisting spring reaches
// M_r^max the spheres' relative spin falls at 2 M_r^max / I while their total spin is kept
// (the walls, Hertz-Mindlin, exert no twist); with Hertz-Mindlin nothing changes.
TEST(ContactModels, TwistBetweenTwoSpheresSlidesAtTheLimit) {
  const double w0 = 2000, m = kRho * 4.0 / 3.0 * std::numbers::pi * kR * kR * kR, I = 0.4 * m * kR * kR;
  const double a = std::sqrt(kR / 2 * hertz_overlap(kLoad, kR / 2));
  const double mmax = 3.0 / 16.0 * std::numbers::pi * 0.5 * kLoad * a;
  for (const char* model : {"hmt", "hmdt"}) {
    Sim s(stack(model, "hm", 2, w0));
    const double dt = s.w().dt;
    s.step(static_cast<int>(50e-6 / dt));  // the spring has reached the limit after about 10 us
    const double t1 = s.w().time, r1 = spin_of(s, 2) - spin_of(s, 1);
    s.step(static_cast<int>(400e-6 / dt));
    const double t2 = s.w().time, r2 = spin_of(s, 2) - spin_of(s, 1);
    EXPECT_NEAR((r1 - r2) / (t2 - t1), 2 * mmax / I, 2e-3 * 2 * mmax / I) << model;
    EXPECT_NEAR(spin_of(s, 1) + spin_of(s, 2), w0, 1e-9 * w0) << model;
    EXPECT_GT(r2, 0) << model;  // still sliding
  }
  Sim hm(stack("hm", "hm", 2, w0));
  hm.step(1000);
  EXPECT_EQ(spin_of(hm, 2), w0);
  EXPECT_EQ(spin_of(hm, 1), 0.0);
}

// The same couple through the wall contacts: one sphere spinning between two planes slows at
// 2 M_r^max / I, M_r^max now with the sphere-plane contact radius.
TEST(ContactModels, TwistAgainstWallsSlidesAtTheLimit) {
  const double w0 = 2000, m = kRho * 4.0 / 3.0 * std::numbers::pi * kR * kR * kR, I = 0.4 * m * kR * kR;
  const double a = std::sqrt(kR * hertz_overlap(kLoad, kR));
  const double mmax = 3.0 / 16.0 * std::numbers::pi * 0.5 * kLoad * a;
  Sim s(stack("hm", "hmt", 1, w0));
  const double dt = s.w().dt;
  s.step(static_cast<int>(50e-6 / dt));
  const double t1 = s.w().time, w1 = spin_of(s, 1);
  s.step(static_cast<int>(300e-6 / dt));
  const double t2 = s.w().time, w2 = spin_of(s, 1);
  EXPECT_NEAR((w1 - w2) / (t2 - t1), 2 * mmax / I, 2e-3 * 2 * mmax / I);
  EXPECT_GT(w2, 0);
}

namespace {

// 400 spheres poured onto a floor in a box, every contact HMDT (tangential and twisting
// history carried across rebuilds, slot reorderings and swapped pair ends).
std::string hmdt_pour() {
  return "[simulation]\nduration = \"0.03 s\"\ndt_fraction = 0.2\nseed = 5\nskin = 1e-4\n"
         "[domain]\nmin = [0, 0, 0]\nmax = [0.012, 0.012, 0.03]\n"
         "[[materials]]\nname = \"m\"\nyoungs_modulus = 5e6\npoisson_ratio = 0.3\ndensity = 2500\n"
         "[[interactions]]\nmaterials = [\"m\", \"m\"]\nrestitution = 0.6\nfriction = 0.5\nmodel = \"hmdt\"\n"
         "[[particles]]\nsource = \"insert\"\ncount = 400\nmaterial = \"m\"\n"
         "region = { type = \"box\", min = [0, 0, 0], max = [0.012, 0.012, 0.02] }\n"
         "diameter = { type = \"uniform\", min = \"0.8 mm\", max = \"1.2 mm\" }\nvelocity = [0.1, 0, -0.2]\n"
         "[[walls]]\nname = \"floor\"\ntype = \"plane\"\nmaterial = \"m\"\npoint = [0, 0, 0]\nnormal = [0, 0, 1]\n"
         "[[walls]]\nname = \"x0\"\ntype = \"plane\"\nmaterial = \"m\"\npoint = [0, 0, 0]\nnormal = [1, 0, 0]\n"
         "[[walls]]\nname = \"x1\"\ntype = \"plane\"\nmaterial = \"m\"\npoint = [0.012, 0, 0]\nnormal = [-1, 0, 0]\n"
         "[[walls]]\nname = \"y0\"\ntype = \"plane\"\nmaterial = \"m\"\npoint = [0, 0, 0]\nnormal = [0, 1, 0]\n"
         "[[walls]]\nname = \"y1\"\ntype = \"plane\"\nmaterial = \"m\"\npoint = [0, 0.012, 0]\nnormal = [0, -1, 0]\n"
         "[output]\nseries_interval = \"1 ms\"\nvtk_interval = 0\ncheckpoint_interval = \"10 ms\"\n";
}


}  // namespace

TEST(ContactModels, HistoryIsThreadIndependentAndRestartsExactly) {
  const std::string base = (fs::temp_directory_path() / "emdem_tests").string();
  auto run = [&](const std::string& dir, int threads) {
    Case c = make_case(hmdt_pour(), "hmdt_pour.toml");
    fs::remove_all(dir);
    RunOptions opt;
    opt.out_dir = dir;
    opt.progress = false;
    opt.threads = threads;
    run_case(c, opt);
  };
  const int saved = omp_get_max_threads();
  run(base + "/hmdt_1", 1);
  run(base + "/hmdt_2", 2);
  std::vector<fs::path> cks;
  for (const auto& e : fs::directory_iterator(base + "/hmdt_1"))
    if (e.path().extension() == ".bin" && e.path().filename().string().rfind("checkpoint_", 0) == 0) cks.push_back(e.path());
  std::sort(cks.begin(), cks.end());
  ASSERT_GE(cks.size(), 3u);
  const std::string final_name = cks.back().filename().string();
  EXPECT_TRUE(test::slurp(base + "/hmdt_1/series.csv") == test::slurp(base + "/hmdt_2/series.csv"));
  EXPECT_TRUE(test::slurp(base + "/hmdt_1/" + final_name) == test::slurp(base + "/hmdt_2/" + final_name));
  // from the first mid-run checkpoint, with two threads
  const std::string dir = base + "/hmdt_restart";
  fs::remove_all(dir);
  fs::create_directories(dir);
  fs::copy_file(base + "/hmdt_1/series.csv", dir + "/series.csv");
  RunOptions opt;
  opt.out_dir = dir;
  opt.progress = false;
  opt.threads = 2;
  restart_run(cks[0].string(), opt);
  omp_set_num_threads(saved);
  EXPECT_TRUE(test::slurp(dir + "/series.csv") == test::slurp(base + "/hmdt_1/series.csv"));
  EXPECT_TRUE(test::slurp(dir + "/" + final_name) == test::slurp(base + "/hmdt_1/" + final_name));
  // every row finite (a partial-slip law must never yield NaN, whatever f_n does)
  for (const auto& row : read_series(base + "/hmdt_1/series.csv")) ASSERT_TRUE(std::isfinite(row.at("kinetic_energy_J")));
  // the history is in use: the series differs from the same pour with Hertz-Mindlin
  std::string hm = hmdt_pour();
  hm.replace(hm.find("model = \"hmdt\""), 14, "model = \"hm\"  ");
  Case c = make_case(hm, "hm_pour.toml");
  fs::remove_all(base + "/hm_pour");
  opt.out_dir = base + "/hm_pour";
  opt.threads = 1;
  run_case(c, opt);
  EXPECT_TRUE(test::slurp(base + "/hm_pour/series.csv") != test::slurp(base + "/hmdt_1/series.csv"));
}

// A rebuild that swaps a pair's ends (new slot order) negates the plane vectors of its model
// history, as it negates the spring, and keeps the rest (moments about n, branches).
TEST(ContactModels, HistoryFollowsSwappedEnds) {
  auto list = [](std::vector<double> hist) {
    PairList l;
    l.row = {0, 1, 1};
    l.j = {1};
    l.spring = {Vec3{1, 2, 3}};
    l.history_width = 3;
    l.hist = std::move(hist);
    l.fill_first(2);
    return l;
  };
  const PairList old = list({1, 2, 5});
  for (const bool swap : {true, false}) {
    PairList now = list({0, 0, 0});
    now.spring = {Vec3{}};
    const std::vector<std::uint32_t> perm = swap ? std::vector<std::uint32_t>{1, 0} : std::vector<std::uint32_t>{0, 1};
    transfer_history(old, perm, 2, now, [](std::uint32_t, std::uint32_t) { return 2; });
    const double s = swap ? -1 : 1;
    EXPECT_EQ(now.spring[0], (Vec3{s, 2 * s, 3 * s}));
    EXPECT_EQ(now.hist, (std::vector<double>{s, 2 * s, 5}));
  }
}

namespace {

// A glass sphere striking a glass plane at 0.1 m/s with tangential speed vt, no gravity; its
// velocity after the impact (120 us: long past separation).
Vec3 rebound(const std::string& model, double restitution, double friction, double vt) {
  std::string s = "[simulation]\nduration = \"120 us\"\ndt_fraction = 0.1\ngravity = [0, 0, 0]\nlocal_damping = 0\n"
                  "[domain]\nmin = [-0.01, -0.01, -0.01]\nmax = [0.01, 0.01, 0.01]\n"
                  "[[materials]]\nname = \"glass\"\nyoungs_modulus = " + fmt_num(kE) + "\npoisson_ratio = " + fmt_num(kNu) +
                  "\ndensity = " + fmt_num(kRho) + "\n";
  s += "[[interactions]]\nmaterials = [\"glass\", \"glass\"]\nrestitution = " + fmt_num(restitution) +
       "\nfriction = " + fmt_num(friction) + "\nmodel = \"" + model + "\"\n";
  s += "[[particles]]\nsource = \"list\"\nmaterial = \"glass\"\nradius = " + fmt_num(kR) + "\npositions = [" +
       fmt_vec(0, 0, kR * 1.001) + "]\nvelocities = [" + fmt_vec(vt, 0, -0.1) + "]\n";
  s += "[[walls]]\nname = \"base\"\ntype = \"plane\"\nmaterial = \"glass\"\npoint = [0, 0, 0]\nnormal = [0, 0, 1]\n";
  Sim sim(s);
  sim.step(static_cast<int>(std::llround(120e-6 / sim.w().dt)));
  return sim.p().v[0];
}

}  // namespace

// HML (LAMMPS' friction cap). Without damping the total normal force is the elastic one: a
// sphere that slides throughout loses mu times its normal momentum change in tangential
// momentum, to rounding, in both laws. With damping the caps differ, the normal law does not;
// while nothing slides the two laws are the same. (Sliding with damping HML is checked against
// LAMMPS itself: tests/lammps/check.sh law.)
TEST(Hml, SlidesAtTheTotalNormalForce) {
  const double mu = 0.3, vt = 1.0;
  for (const char* model : {"hm", "hml"}) {
    const Vec3 v = rebound(model, 1.0, mu, vt);
    EXPECT_NEAR(vt - v.x, mu * (v.z + 0.1), 1e-12) << model;
    EXPECT_NEAR(v.z, 0.1, 1e-6) << model;  // elastic, to the integration error
  }
  const Vec3 hml = rebound("hml", 0.5, mu, 0.2), hm = rebound("hm", 0.5, mu, 0.2);
  EXPECT_EQ(hml.z, hm.z);
  EXPECT_GT(std::fabs(hml.x - hm.x), 1e-3 * 0.2);
  const Vec3 stick_hml = rebound("hml", 0.5, 10.0, 0.002), stick_hm = rebound("hm", 0.5, 10.0, 0.002);
  EXPECT_NEAR(stick_hml.x, stick_hm.x, 1e-12 * 0.002);
  EXPECT_LT(stick_hml.x, 0.002 * 0.9);  // it did stick: the rebound turned the tangential speed
}
