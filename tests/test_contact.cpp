// Contact-law physics against closed-form solutions (thesis ch. 2.2; SPEC §1).
#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <numbers>
#include <vector>

#include "emdem/model/hertz_mindlin.hpp"
#include "emdem/core/rng.hpp"
#include "emdem/engine/pair_kernel.hpp"
#include "emdem/engine/wall_kernel.hpp"
#include "emdem/geometry/wall.hpp"
#include "helpers_sim.hpp"

using namespace emdem;
using namespace emdem::test;

namespace {

constexpr double kR = 1e-3, kRho = 2500;

std::string material_block(double E, double nu, double e, double mu, double mur, const std::string& model = "edem") {
  return "[[materials]]\nname = \"m\"\nyoungs_modulus = " + fmt_num(E) + "\npoisson_ratio = " + fmt_num(nu) +
         "\ndensity = " + fmt_num(kRho) + "\n[[interactions]]\nmaterials = [\"m\", \"m\"]\nrestitution = " + fmt_num(e) +
         "\nfriction = " + fmt_num(mu) + "\nrolling_friction = " + fmt_num(mur) + "\nrolling_model = \"" + model + "\"\n";
}

std::string sim_block(double dt_fraction, double g, double skin = 1e-4) {
  return "[simulation]\nsteps = 1\ndt_fraction = " + fmt_num(dt_fraction) + "\ngravity = [0, 0, " + fmt_num(g) +
         "]\nskin = " + fmt_num(skin) + "\n[domain]\nmin = [-0.5, -0.5, -0.5]\nmax = [0.5, 0.5, 0.5]\n";
}

std::string two_spheres(double v) {
  const double gap = 1e-6;
  return "[[particles]]\nsource = \"list\"\nmaterial = \"m\"\nradius = " + fmt_num(kR) + "\npositions = [[" +
         fmt_num(-kR - gap) + ", 0, 0], [" + fmt_num(kR + gap) + ", 0, 0]]\nvelocities = [[" + fmt_num(v / 2) +
         ", 0, 0], [" + fmt_num(-v / 2) + ", 0, 0]]\n";
}

std::string sphere_on_floor(const Vec3& x, const Vec3& v, const Vec3& w) {
  auto vec = [](const Vec3& a) { return fmt_vec(a.x, a.y, a.z); };
  return "[[particles]]\nsource = \"list\"\nmaterial = \"m\"\nradius = " + fmt_num(kR) + "\npositions = [" + vec(x) +
         "]\nvelocities = [" + vec(v) + "]\nangular_velocities = [" + vec(w) +
         "]\n[[walls]]\nname = \"floor\"\ntype = \"plane\"\nmaterial = \"m\"\npoint = [0, 0, 0]\nnormal = [0, 0, 1]\n";
}

double mass() { return 4.0 / 3.0 * std::numbers::pi * kR * kR * kR * kRho; }

// Runs a binary collision to separation; returns relative normal velocity after, and
// records contact duration and maximum overlap.
struct Collision {
  double v_after = 0, duration = 0, max_overlap = 0, ke_before = 0, ke_after = 0;
};

Collision collide_pair(double E, double nu, double e, double v, double dt_fraction, double skin = 1e-4,
                       double* skin_in_flight = nullptr) {
  Sim sim(sim_block(dt_fraction, 0, skin) + material_block(E, nu, e, 0.0, 0.0) + two_spheres(v));
  if (skin_in_flight) *skin_in_flight = sim.s->skin();
  Collision c;
  c.ke_before = sim.s->kinetic_energy();
  bool touched = false;
  for (int k = 0; k < 10000000; ++k) {
    sim.step();
    const std::size_t a = sim.slot(1), b = sim.slot(2);
    const double ov = 2 * kR - norm(sim.p().x[a] - sim.p().x[b]);
    if (ov > 0) {
      touched = true;
      c.duration += sim.w().dt;
      c.max_overlap = std::max(c.max_overlap, ov);
    } else if (touched) {
      c.v_after = sim.p().v[b].x - sim.p().v[a].x;
      break;
    }
  }
  c.ke_after = sim.s->kinetic_energy();
  return c;
}

}  // namespace

// Hertz impact of two equal spheres, e = 1: delta_max = (15 m* v^2 / (16 E* sqrt(R*)))^(2/5) and
// t_c = 2 (delta_max / v) * Int_0^1 (1 - x^(5/2))^(-1/2) dx (Johnson 1985, ch. 11).
TEST(HertzImpact, DurationAndMaxOverlapMatchClosedForm) {
  const double E = 7e10, nu = 0.25, v = 0.5;
  const Collision c = collide_pair(E, nu, 1.0, v, 0.01);
  const double e_star = E / (2 * (1 - nu * nu));
  const double r_star = kR / 2, m_star = mass() / 2;
  const double dmax = std::pow(15 * m_star * v * v / (16 * e_star * std::sqrt(r_star)), 0.4);
  const double a = 2.5;
  const double integral = std::tgamma(1 / a) * std::tgamma(0.5) / (a * std::tgamma(1 / a + 0.5));
  const double tc = 2 * dmax / v * integral;
  EXPECT_NEAR(c.max_overlap / dmax, 1.0, 0.01);
  EXPECT_NEAR(c.duration / tc, 1.0, 0.01);
  // elastic, frictionless: kinetic energy after equals before
  EXPECT_NEAR(c.ke_after / c.ke_before, 1.0, 1e-4);
  EXPECT_NEAR(c.v_after, v, 1e-4 * v);
}

class Restitution : public ::testing::TestWithParam<double> {};

TEST_P(Restitution, ParticleParticle) {
  const double e = GetParam();
  for (double v : {0.1, 1.0}) {
    const Collision c = collide_pair(7e10, 0.3, e, v, 0.02);
    EXPECT_NEAR(c.v_after / v, e, 0.01 * e) << "impact speed " << v;
  }
}

TEST_P(Restitution, ParticleWall) {
  const double e = GetParam();
  const double v = 0.5;
  Sim sim(sim_block(0.02, 0) + material_block(7e10, 0.3, e, 0.0, 0.0) +
          sphere_on_floor({0, 0, kR + 1e-6}, {0, 0, -v}, {}));
  bool touched = false;
  for (int k = 0; k < 1000000; ++k) {
    sim.step();
    if (sim.s->wall_contacts() > 0) touched = true;
    else if (touched) break;
  }
  ASSERT_TRUE(touched);
  EXPECT_NEAR(sim.p().v[0].z / v, e, 0.01 * e);
}

// Spheres that close by more than the case's skin in one step (a fragment shot out of a
// squeezed layer) get a list with a larger skin: the impact is met as with an ample skin, the
// same rebound to the last digits, instead of a missed contact or a stopped run.
TEST(FastParticle, ListFollowsItWithALargerSkin) {
  const double v = 1.0, thin = 1e-8;  // each sphere moves about one thin skin per step
  double in_flight = 0;
  const Collision fast = collide_pair(7e10, 0.3, 0.5, v, 0.02, thin, &in_flight);
  const Collision ample = collide_pair(7e10, 0.3, 0.5, v, 0.02);
  EXPECT_GT(in_flight, 4 * thin);
  EXPECT_GT(fast.duration, 0);
  EXPECT_NEAR(fast.v_after / v, 0.5, 0.005);
  EXPECT_NEAR(fast.v_after, ample.v_after, 1e-12 * v);
  EXPECT_NEAR(fast.max_overlap, ample.max_overlap, 1e-12 * ample.max_overlap);
}

INSTANTIATE_TEST_SUITE_P(Coefficients, Restitution, ::testing::Values(0.3, 0.5, 0.8, 0.95));

// A sphere launched sliding (v0, no spin) on a plane: friction mu m g decelerates it and spins
// it up until the contact point sticks, at v = 5/7 v0 after t = 2 v0 / (7 mu g).
TEST(Friction, SlidingSphereStartsRollingAtFiveSevenths) {
  const double E = 1e7, nu = 0.3, mu = 0.3, g = 9.81, v0 = 0.5;
  const double e_star = E / (2 * (1 - nu * nu));
  const double overlap = std::pow(3 * mass() * g / (4 * e_star * std::sqrt(kR)), 2.0 / 3.0);
  Sim sim(sim_block(0.1, -g) + material_block(E, nu, 0.5, mu, 0.0) +
          sphere_on_floor({0, 0, kR - overlap}, {v0, 0, 0}, {}));
  const double dt = sim.w().dt;
  const double t_roll = 2 * v0 / (7 * mu * g);
  // deceleration while sliding, measured over the middle half of the sliding phase
  sim.step(static_cast<std::int64_t>(0.25 * t_roll / dt));
  const double v1 = sim.p().v[0].x, t1 = sim.w().time;
  sim.step(static_cast<std::int64_t>(0.5 * t_roll / dt));
  const double v2 = sim.p().v[0].x, t2 = sim.w().time;
  EXPECT_NEAR((v1 - v2) / (t2 - t1) / (mu * g), 1.0, 0.01);
  sim.step(static_cast<std::int64_t>(0.5 * t_roll / dt));
  const double vf = sim.p().v[0].x;
  const double slip = vf - sim.p().w[0].y * kR;
  EXPECT_NEAR(vf / (5.0 / 7.0 * v0), 1.0, 0.01);
  EXPECT_LT(std::fabs(slip), 1e-3 * v0);
}

// Constant directional torque rolling friction: a rolling sphere decelerates at
// (5/7) mu_r g and stops after s = v0^2 / (2 (5/7) mu_r g).
TEST(RollingFriction, RollingSphereStopsAtPredictedDistance) {
  for (const char* model : {"edem", "relative"}) {
    const double E = 1e7, nu = 0.3, mu = 0.5, mur = 0.05, g = 9.81, v0 = 0.1;
    const double e_star = E / (2 * (1 - nu * nu));
    const double overlap = std::pow(3 * mass() * g / (4 * e_star * std::sqrt(kR)), 2.0 / 3.0);
    Sim sim(sim_block(0.1, -g) + material_block(E, nu, 0.5, mu, mur, model) +
            sphere_on_floor({0, 0, kR - overlap}, {v0, 0, 0}, {0, v0 / kR, 0}));
    const double expected = v0 * v0 / (2 * (5.0 / 7.0) * mur * g);
    double x_stop = -1;
    for (int k = 0; k < 2000000; ++k) {
      sim.step();
      if (sim.p().v[0].x <= 0) {
        x_stop = sim.p().x[0].x;
        break;
      }
    }
    // contact-point arm is R - delta/2 and the normal force is the elastic one: both within 0.1 %
    EXPECT_NEAR(x_stop / expected, 1.0, 0.01) << model;
  }
}

// Oblique impact on a flat wall (Thornton & Wu benchmark). Non-spinning sphere, impact
// normal speed vn, tangential vt. For vt/vn > 3.5 mu (1+e) the contact slides throughout.
namespace {
struct Rebound {
  double vt, wR, vn;
};
Rebound oblique(double vn, double vt, double mu, double e) {
  Sim sim(sim_block(0.02, 0) + material_block(7e10, 0.3, e, mu, 0.0) +
          sphere_on_floor({0, 0, kR + 1e-7}, {vt, 0, -vn}, {}));
  bool touched = false;
  for (int k = 0; k < 1000000; ++k) {
    sim.step();
    if (sim.s->wall_contacts() > 0) touched = true;
    else if (touched) break;
  }
  // rolling in +x on a floor spins about +y
  return {sim.p().v[0].x, sim.p().w[0].y * kR, sim.p().v[0].z};
}
}  // namespace

TEST(ObliqueImpact, GrossSlidingRegime) {
  const double mu = 0.3, e = 0.5, vn = 1.0;
  for (double psi : {2.0, 3.0, 5.0}) {
    ASSERT_GT(psi, 3.5 * mu * (1 + e));
    const Rebound r = oblique(vn, psi * vn, mu, e);
    const double vt_expected = psi * vn - mu * (1 + e) * vn;
    const double wr_expected = 2.5 * mu * (1 + e) * vn;
    EXPECT_NEAR(r.vt / vt_expected, 1.0, 0.02) << psi;
    EXPECT_NEAR(r.wR / wr_expected, 1.0, 0.02) << psi;
    EXPECT_NEAR(r.vn / (e * vn), 1.0, 0.01);
  }
}

// Below the threshold the contact sticks for part of the impact. Closed-form expectations that
// hold whatever the stick/slip history: (1) angular momentum about the contact point is
// conserved, so w'R = (5/2)(vt - vt') up to the arm R - delta/2 (delta/R < 1e-3 here, so
// 0.1 %); (2) the tangential impulse never exceeds the Coulomb bound, |vt - vt'| <= mu (1+e) vn;
// (3) the tangential force reverses, so the contact point leaves slower than rigid sliding
// would give: vt' - w'R < vt - 3.5 mu (1+e) vn is false, i.e. the slip velocity at exit is
// smaller in magnitude than the impact slip velocity.
TEST(ObliqueImpact, StickingRegime) {
  const double mu = 0.3, e = 0.5, vn = 1.0;
  for (double psi : {0.2, 0.5, 1.0, 1.4}) {
    ASSERT_LT(psi, 3.5 * mu * (1 + e));
    const double vt = psi * vn;
    const Rebound r = oblique(vn, vt, mu, e);
    EXPECT_NEAR(r.wR, 2.5 * (vt - r.vt), 1e-3 * std::fabs(2.5 * (vt - r.vt)) + 1e-12) << psi;
    EXPECT_LE(vt - r.vt, mu * (1 + e) * vn * 1.005) << psi;
    EXPECT_GT(vt - r.vt, 0) << psi;
    EXPECT_LT(std::fabs(r.vt - r.wR), vt) << psi;
  }
}

// --- the pair kernel's stages (src/emdem/engine/pair_kernel.hpp) ---------------------------

namespace {

// Random particles (3 materials) and a block of random pairs between them.
struct KernelData {
  std::vector<Vec3> x, v, w, spring;
  std::vector<double> r, m;
  std::vector<int> mat;
  std::vector<std::uint32_t> pi, pj;
  KernelData(std::size_t particles, std::size_t pairs, std::uint64_t seed) {
    Rng rng(seed);
    auto vec = [&](double s) { return Vec3{rng.uniform(-s, s), rng.uniform(-s, s), rng.uniform(-s, s)}; };
    for (std::size_t i = 0; i < particles; ++i) {
      x.push_back(vec(2e-3));
      v.push_back(vec(0.5));
      w.push_back(vec(300));
      r.push_back(rng.uniform(0.5e-3, 1.5e-3));
      m.push_back(kRho * 4.0 / 3.0 * std::numbers::pi * std::pow(r.back(), 3));
      mat.push_back(static_cast<int>(rng.next() % 3));
    }
    for (std::size_t k = 0; k < pairs; ++k) {
      const auto i = static_cast<std::uint32_t>(rng.next() % particles);
      auto j = static_cast<std::uint32_t>(rng.next() % particles);
      if (j == i) j = (j + 1) % particles;
      pi.push_back(i);
      pj.push_back(j);
      spring.push_back(vec(1e-6));
    }
  }
  PairSource source() const {
    return {x.data(), v.data(), w.data(), r.data(), m.data(), mat.data(), 3, pi.data(), pj.data()};
  }
};

}  // namespace

// The transposing AVX-512 gather and the portable one write the same block, bit for bit, for a
// block that is not a multiple of eight pairs.
TEST(PairKernel, VectorisedGatherEqualsPortable) {
  if (!gather_pairs_vectorised()) GTEST_SKIP() << "this build has only the portable gather";
  const KernelData d(97, 300, 7);
  for (std::size_t q0 : {std::size_t{0}, std::size_t{13}, std::size_t{300 - 125}}) {
    const std::size_t n = std::min<std::size_t>(kPairBlock, 300 - q0) - (q0 == 13 ? 3 : 0);
    auto a = std::make_unique<PairInputs>(), b = std::make_unique<PairInputs>();
    gather_pairs(d.source(), q0, n, *a);
    gather_pairs_portable(d.source(), q0, n, *b);
    for (int f = 0; f < PairInputs::kCount; ++f)
      for (std::size_t o = 0; o < n; ++o) ASSERT_EQ(a->a[f][o], b->a[f][o]) << "quantity " << f << " pair " << o;
    for (std::size_t o = 0; o < n; ++o) ASSERT_EQ(a->pp[o], b->pp[o]) << "pair " << o;
    // the portable gather against the particle data themselves
    for (std::size_t o = 0; o < n; ++o) {
      const std::uint32_t i = d.pi[q0 + o], j = d.pj[q0 + o];
      ASSERT_EQ(b->a[PairInputs::DY][o], d.x[i].y - d.x[j].y);
      ASSERT_EQ(b->a[PairInputs::WJZ][o], d.w[j].z);
      ASSERT_EQ(b->a[PairInputs::MJ][o], d.m[j]);
      ASSERT_EQ(b->pp[o], static_cast<std::uint32_t>(d.mat[i] * 3 + d.mat[j]));
    }
  }
}

// The block kernel against the contact law evaluated pair by pair from its own geometry
// (unit normal, overlap, effective radius and mass, contact-point velocity): forces, torques,
// springs and elastic normal forces agree to rounding, touching or not. The three materials'
// pairs differ in friction and damping; a block of pairs of one row (which the kernel reads
// once) too.
TEST(PairKernel, BlockMatchesContactLaw) {
  Sim sim(sim_block(0.1, 0) + material_block(5e6, 0.3, 0.6, 0.4, 0.05) + two_spheres(0.1));
  // without rolling friction, and with each rolling model; mixed rows, then one row alone
  for (int run = 0; run < 6; ++run) {
    const int model = run % 3;
    const bool one_row = run >= 3;
    PairParams base = sim.w().materials.pair(0, 0);
    base.rolling = model == 0 ? RollingModel::None : (model == 1 ? RollingModel::CdtOwn : RollingModel::CdtRelative);
    std::vector<PairParams> table(9, base);  // three materials: their pairs' friction and damping differ
    for (int k = 0; k < 9; ++k) {
      table[k].friction = 0.2 + 0.05 * k;
      table[k].damp = base.damp * (0.5 + 0.1 * k);
    }
    const KernelData d(40, kPairBlock, 11);
    auto in = std::make_unique<PairInputs>();
    auto out = std::make_unique<PairOutputs>();
    gather_pairs(d.source(), 0, kPairBlock, *in);
    if (one_row)
      for (std::size_t o = 0; o < kPairBlock; ++o) in->pp[o] = 5;
    std::vector<double> sx, sy, sz;  // the springs, updated in place
    for (const Vec3& s : d.spring) {
      sx.push_back(s.x);
      sy.push_back(s.y);
      sz.push_back(s.z);
    }
    double* const springs[3] = {sx.data(), sy.data(), sz.data()};
    const double dt = 1e-7;
    if (model == 0) compute_pairs<false, false>(*in, springs, table.data(), sim.w().domain, dt, kPairBlock, *out);
    else compute_pairs<false, true>(*in, springs, table.data(), sim.w().domain, dt, kPairBlock, *out);
    int touching = 0;
    auto near = [](double a, double b, double scale) { return std::fabs(a - b) <= 1e-12 * scale; };
    for (std::size_t o = 0; o < kPairBlock; ++o) {
      const std::uint32_t i = d.pi[o], j = d.pj[o];
      const Vec3 dx = d.x[i] - d.x[j];
      const double dist = norm(dx), rs = d.r[i] + d.r[j];
      ContactGeom g;
      g.n = dx / dist;
      g.delta = dist < rs ? rs - dist : 0.0;
      g.r_star = d.r[i] * d.r[j] / rs;
      g.m_star = d.m[i] * d.m[j] / (d.m[i] + d.m[j]);
      g.arm_i = d.r[i] - 0.5 * g.delta;
      g.arm_j = d.r[j] - 0.5 * g.delta;
      g.v_rel = (d.v[i] + cross(d.w[i], g.n * -g.arm_i)) - (d.v[j] + cross(d.w[j], g.n * g.arm_j));
      g.w_i = d.w[i];
      g.w_j = d.w[j];
      Vec3 s = d.spring[o];
      const PairParams& pp = table[in->pp[o]];
      const ContactOut want = contact_force(pp, g, dt, s, true);
      touching += g.delta > 0;
      const double fs = norm(want.force) + 1e-30, ts = norm(want.torque_i) + norm(want.torque_j) + 1e-30;
      using O = PairOutputs;
      EXPECT_TRUE(near(out->a[O::FX][o], want.force.x, fs) && near(out->a[O::FY][o], want.force.y, fs) &&
                  near(out->a[O::FZ][o], want.force.z, fs))
          << "pair " << o << ", rolling model " << model;
      EXPECT_TRUE(near(out->a[O::TIX][o], want.torque_i.x, ts) && near(out->a[O::TIY][o], want.torque_i.y, ts) &&
                  near(out->a[O::TJX][o], want.torque_j.x, ts) && near(out->a[O::TJZ][o], want.torque_j.z, ts))
          << "pair " << o << ", rolling model " << model;
      EXPECT_TRUE(near(out->a[O::FN][o], want.fn_elastic, std::fabs(want.fn_elastic) + 1e-30)) << "pair " << o;
      const double ss = norm(s) + 1e-30;
      EXPECT_TRUE(near(sx[o], s.x, ss) && near(sy[o], s.y, ss) && near(sz[o], s.z, ss)) << "pair " << o;
    }
    EXPECT_GT(touching, 10);  // the block holds touching and separated pairs
    EXPECT_LT(touching, static_cast<int>(kPairBlock) - 10);
  }
}

// The wall kernel over a block of random contacts (overlaps, velocities, spins, springs, a
// turning wall) against contact_force() with the wall as j, for each rolling-friction model:
// a block mixing the three, and blocks of one (whose parameters the kernel reads once).
TEST(WallKernel, BlockMatchesContactLaw) {
  Sim sim(sim_block(0.1, 0) + material_block(5e6, 0.3, 0.6, 0.4, 0.05) + two_spheres(0.1));
  const PairParams base = sim.w().materials.pair(0, 0);
  std::vector<PairParams> table(3, base);
  table[0].rolling = RollingModel::None;
  table[1].rolling = RollingModel::CdtOwn;
  table[2].rolling = RollingModel::CdtRelative;
  int rolled = 0;
  for (int only : {-1, 0, 1, 2}) {  // -1: the three mixed
    auto row = [&](std::size_t o) { return only < 0 ? static_cast<int>(o % 3) : only; };
    Rng rng(5);
    auto in = std::make_unique<WallInputs>();
    auto out = std::make_unique<WallOutputs>();
    using In = WallInputs;
    std::vector<ContactGeom> geoms(kWallBlock);
    std::vector<Vec3> springs(kWallBlock);
    auto rvec = [&](double s) { return Vec3{rng.uniform(-s, s), rng.uniform(-s, s), rng.uniform(-s, s)}; };
    for (std::size_t o = 0; o < kWallBlock; ++o) {
      ContactGeom& g = geoms[o];
      g.n = normalized(rvec(1));
      g.r_star = kR;
      g.m_star = mass();
      g.delta = o % 7 == 0 ? 0.0 : rng.uniform(0, 1e-5);  // some not touching
      g.arm_i = kR - 0.5 * g.delta;
      g.v_rel = rvec(0.1);
      g.w_i = o % 5 == 0 ? Vec3{} : rvec(50);  // some not spinning
      g.w_j = {0, 0, o % 2 ? 3.0 : 0.0};
      springs[o] = rvec(1e-6);
      put_wall_contact(*in, o, g, springs[o], static_cast<std::uint32_t>(row(o)));
    }
    const double dt = 1e-7;
    compute_walls(*in, table.data(), dt, kWallBlock, *out);
    auto near = [](double a, double b, double scale) { return std::fabs(a - b) <= 1e-12 * scale; };
    for (std::size_t o = 0; o < kWallBlock; ++o) {
      Vec3 s = springs[o];
      const ContactOut want = contact_force(table[row(o)], geoms[o], dt, s, false);
      using O = WallOutputs;
      const double fs = norm(want.force) + 1e-30, ts = norm(want.torque_i) + 1e-30, ss = norm(s) + 1e-30;
      EXPECT_TRUE(near(out->a[O::FX][o], want.force.x, fs) && near(out->a[O::FY][o], want.force.y, fs) &&
                  near(out->a[O::FZ][o], want.force.z, fs)) << "contact " << o << ", rows " << only;
      EXPECT_TRUE(near(out->a[O::TX][o], want.torque_i.x, ts) && near(out->a[O::TY][o], want.torque_i.y, ts) &&
                  near(out->a[O::TZ][o], want.torque_i.z, ts)) << "contact " << o << ", rows " << only;
      EXPECT_TRUE(near(out->a[O::FN][o], want.fn_elastic, std::fabs(want.fn_elastic) + 1e-30)) << "contact " << o;
      EXPECT_TRUE(near(in->a[In::SX][o], s.x, ss) && near(in->a[In::SY][o], s.y, ss) && near(in->a[In::SZ][o], s.z, ss))
          << "contact " << o;
      rolled += row(o) != 0 && want.fn_elastic > 0 && norm(geoms[o].w_i - (row(o) == 2 ? geoms[o].w_j : Vec3{})) > 0;
    }
  }
  EXPECT_GT(rolled, 60);  // the rolling torque was exercised
}

// The wall kernel's inputs computed over a block (wall_block_inputs) against Wall::query and one
// contact's geometry written out here: a moved plane, cylinders met from inside and outside
// with an axial extent, a tilted annulus (particles over its face, beyond its rims and on its
// axis), each moving and turning about its own axis (met unturned); particles in reach, beyond
// it and beyond the cylinder's extent. A second block on the annulus has every centre in front
// of its face and over it, which the kernel meets as the face's plane.
TEST(WallKernel, BlockInputsMatchWallQuery) {
  Rng rng(11);
  auto rvec = [&](double s) { return Vec3{rng.uniform(-s, s), rng.uniform(-s, s), rng.uniform(-s, s)}; };
  std::vector<Wall> walls(5);
  walls[0].type = WallType::Plane;
  walls[0].point = {0.001, 0, 0.002};
  walls[0].normal = normalized(Vec3{0.1, 0.2, 1});
  walls[1].type = walls[2].type = WallType::Cylinder;
  walls[1].point = walls[2].point = {0, 0.001, 0};
  walls[1].normal = walls[2].normal = {0, 0, 1};
  walls[1].radius = walls[2].radius = 0.004;
  walls[1].lo = walls[2].lo = -0.003;
  walls[1].hi = walls[2].hi = 0.003;
  walls[2].inside = false;
  walls[3].type = WallType::Annulus;
  walls[3].point = {0.0005, 0, 0.001};
  walls[3].normal = normalized(Vec3{0, 0.3, 1});
  walls[3].r_in = 0.002;
  walls[3].r_out = 0.004;
  walls[4] = walls[3];
  for (Wall& w : walls) {
    w.motion.axis = w.normal;
    w.motion.axis_point = w.point;
    w.motion.angular_velocity = 2.0;
    w.vel = {0.01, -0.02, 0.03};
    for (int k = 0; k < 3; ++k) w.advance(1e-3);
    ASSERT_TRUE(w.met_unturned());
    ASSERT_NE(w.angle, 0.0);
  }
  const double r = 2e-4;
  int hits = 0, misses = 0;
  for (std::size_t wi = 0; wi < walls.size(); ++wi) {
    const Wall& w = walls[wi];
    const bool over_face = wi == 4;
    Particles p;
    std::vector<Vec3> springs;
    std::uint32_t owner[kWallBlock], slot[kWallBlock];
    for (std::size_t o = 0; o < kWallBlock; ++o) {
      // a point of the surface, then off it along the normal by up to 1.5 r either way
      const double t = rng.uniform(0, 2 * std::numbers::pi);
      Vec3 at;
      WallHit h;
      const Vec3 c = w.to_world(w.point);
      const Vec3 n = w.dir_to_world(w.normal);
      const Vec3 e1 = normalized(cross(n, std::fabs(n.x) < 0.9 ? Vec3{1, 0, 0} : Vec3{0, 1, 0})), e2 = cross(n, e1);
      if (w.type == WallType::Plane) at = c + rvec(0.003);
      else if (w.type == WallType::Cylinder) at = c + (e1 * std::cos(t) + e2 * std::sin(t)) * w.radius + n * rng.uniform(-0.004, 0.004);
      else if (over_face) at = c + (e1 * std::cos(t) + e2 * std::sin(t)) * rng.uniform(0.00201, 0.00399);
      else at = c + (e1 * std::cos(t) + e2 * std::sin(t)) * (o % 9 == 0 ? 0.0 : rng.uniform(0.0015, 0.0045));
      Vec3 x = at;
      if (w.query(at, 1.0, h)) x = at + h.normal * (over_face ? rng.uniform(0, 1.5 * r) : rng.uniform(-1.5 * r, 1.5 * r));
      p.add(static_cast<std::int64_t>(o), x, r, 2500, 0, rvec(0.5), rvec(100));
      springs.push_back(rvec(1e-6));
      owner[o] = static_cast<std::uint32_t>(o);
      slot[o] = static_cast<std::uint32_t>(o);
    }
    auto in = std::make_unique<WallInputs>();
    auto cp = std::make_unique<WallPoints>();
    switch (w.type) {
      case WallType::Plane: wall_block_inputs<WallType::Plane>(w, p, springs.data(), owner, slot, kWallBlock, *in, *cp); break;
      case WallType::Cylinder: wall_block_inputs<WallType::Cylinder>(w, p, springs.data(), owner, slot, kWallBlock, *in, *cp); break;
      default: wall_block_inputs<WallType::Annulus>(w, p, springs.data(), owner, slot, kWallBlock, *in, *cp); break;
    }
    auto near = [](double a, double b, double scale) { return std::fabs(a - b) <= 1e-12 * scale; };
    for (std::size_t o = 0; o < kWallBlock; ++o) {
      using In = WallInputs;
      using P = WallPoints;
      WallHit h;
      const bool touches = w.query(p.x[o], r, h) && h.gap < r;
      ASSERT_EQ(cp->a[P::HIT][o], touches ? 1.0 : 0.0) << "wall " << static_cast<int>(w.type) << ", particle " << o;
      if (!touches) {
        ++misses;
        EXPECT_EQ(in->a[In::DELTA][o], 0.0);
        continue;
      }
      ++hits;
      const double delta = r - h.gap, arm = r - 0.5 * delta;
      const Vec3 c = p.x[o] - h.normal * arm;
      const Vec3 vr = p.v[o] + cross(p.w[o], h.normal * (-arm)) - w.velocity_at(c);
      const Vec3 got_n{in->a[In::NX][o], in->a[In::NY][o], in->a[In::NZ][o]};
      const Vec3 got_v{in->a[In::VX][o], in->a[In::VY][o], in->a[In::VZ][o]};
      const Vec3 got_c{cp->a[P::X][o], cp->a[P::Y][o], cp->a[P::Z][o]};
      EXPECT_LT(norm(got_n - h.normal), 1e-12) << "particle " << o;
      EXPECT_TRUE(near(in->a[In::DELTA][o], delta, r)) << "particle " << o;
      EXPECT_TRUE(near(in->a[In::ARM][o], arm, r)) << "particle " << o;
      EXPECT_LT(norm(got_c - c), 1e-12 * norm(c)) << "particle " << o;
      EXPECT_LT(norm(got_v - vr), 1e-12 * norm(vr)) << "particle " << o;
      EXPECT_EQ(in->a[In::R][o], r);
      EXPECT_EQ(in->a[In::SX][o], springs[o].x);
      EXPECT_EQ(in->a[In::WJZ][o], (w.motion.axis * w.motion.angular_velocity).z);
    }
  }
  EXPECT_GT(hits, 90);
  EXPECT_GT(misses, 40);
}

// The watchdog's energy check: two spheres meeting at 0.01 m/s without damping (e = 1), with
// the time step raised past the case reader's limit to about the contact's duration (1.5e-5
// s), rebound with more energy than they brought (one step takes them deep into each other);
// the row after is stopped with the step and the fastest particle named. The same meeting at the
// reader's step (the control) keeps its energy and is never stopped.
TEST(Watchdog, EnergyMadeByTheIntegrationIsStopped) {
  auto meet = [](double dt_factor, std::string& error) {
    Sim sim(sim_block(0.02, 0) + material_block(7e10, 0.3, 1.0, 0.0, 0.0) + two_spheres(0.01));
    sim.w().max_overlap = 100;  // only the energy check may stop it
    sim.w().dt *= dt_factor;
    const double ke0 = sim.s->kinetic_energy();
    try {
      for (int k = 0; k < 200000 && error.empty(); ++k) {
        sim.s->watch();
        sim.step();
        if (norm(sim.p().x[0] - sim.p().x[1]) > 2 * kR + 4e-6) break;  // apart again
      }
    } catch (const Error& e) {
      error = e.what();
    }
    return sim.s->kinetic_energy() / ke0;
  };
  std::string stopped, control;
  const double made = meet(1000.0, stopped);  // dt about the contact's duration
  EXPECT_GT(made, 2.0);  // the energy it was stopped for is there: more than twice what it had
  EXPECT_NE(stopped.find("the integration made energy"), std::string::npos) << stopped;
  EXPECT_NE(stopped.find("step "), std::string::npos) << stopped;
  EXPECT_NE(stopped.find("particle "), std::string::npos) << stopped;
  const double kept = meet(1.0, control);
  EXPECT_TRUE(control.empty()) << control;
  EXPECT_NEAR(kept, 1.0, 1e-3);  // e = 1: the control's rebound keeps the energy
}
