// Engine-level properties: conservation, periodic images, restart, thread independence,
// particle sources.
#include <gtest/gtest.h>

#include <omp.h>

#include <cmath>
#include <filesystem>

#include "emdem/core/error.hpp"
#include "emdem/core/rng.hpp"
#include "emdem/io/output.hpp"
#include "emdem/util/particle_files.hpp"
#include "emdem/engine/neighbor_list.hpp"
#include "helpers_sim.hpp"

using namespace emdem;
using namespace emdem::test;

namespace {

const char* kMat = R"(
[[materials]]
name = "m"
youngs_modulus = 5e6
poisson_ratio = 0.3
density = 2500
[[interactions]]
materials = ["m", "m"]
restitution = 0.6
friction = 0.5
rolling_friction = 0.02
)";

// A periodic gas: particles on a jittered lattice with random velocities.
std::string periodic_gas(int n_side, double L, std::uint64_t seed) {
  Rng rng(seed);
  std::string pos, vel;
  const double h = L / n_side;
  for (int i = 0; i < n_side; ++i)
    for (int j = 0; j < n_side; ++j)
      for (int k = 0; k < n_side; ++k) {
        const double x = (i + 0.5) * h + rng.uniform(-0.1, 0.1) * h;
        pos += fmt_vec(x, (j + 0.5) * h, (k + 0.5) * h) + ",";
        const double vx = rng.uniform(-1, 1.5), vy = rng.uniform(-1, 1), vz = rng.uniform(-1, 1);
        vel += fmt_vec(vx, vy, vz) + ",";
      }
  return "[simulation]\nsteps = 1\ndt_fraction = 0.1\ngravity = [0, 0, 0]\n[domain]\nmin = [0, 0, 0]\nmax = [" +
         fmt_num(L) + ", " + fmt_num(L) + ", " + fmt_num(L) + "]\nperiodic = [true, true, true]\n" + kMat +
         "[[particles]]\nsource = \"list\"\nmaterial = \"m\"\nradius = " + fmt_num(0.42 * h) + "\npositions = [" + pos +
         "]\nvelocities = [" + vel + "]\n";
}

// Small poured bed with walls, a servo lid and rolling friction: exercises every code path.
std::string poured_bed(int count, const std::string& width = "0.01") {
  return std::string("[simulation]\nsteps = 1\ndt_fraction = 0.2\nseed = 3\nskin = 1e-4\n[domain]\nmin = [0, 0, 0]\nmax = [") + width + ", " + width + ", 0.03]\n" +
         kMat +
         "[[particles]]\nsource = \"insert\"\ncount = " + std::to_string(count) +
         "\nmaterial = \"m\"\nregion = { type = \"box\", min = [0, 0, 0], max = [" + width + ", " + width + ", 0.02] }\n"
         "diameter = { type = \"uniform\", min = \"0.8 mm\", max = \"1.2 mm\" }\nvelocity = [0.1, 0, -0.2]\n"
         "[[walls]]\nname = \"floor\"\ntype = \"plane\"\nmaterial = \"m\"\npoint = [0, 0, 0]\nnormal = [0, 0, 1]\n"
         "[[walls]]\nname = \"x0\"\ntype = \"plane\"\nmaterial = \"m\"\npoint = [0, 0, 0]\nnormal = [1, 0, 0]\n"
         "[[walls]]\nname = \"x1\"\ntype = \"plane\"\nmaterial = \"m\"\npoint = [" + width + ", 0, 0]\nnormal = [-1, 0, 0]\n"
         "[[walls]]\nname = \"y0\"\ntype = \"plane\"\nmaterial = \"m\"\npoint = [0, 0, 0]\nnormal = [0, 1, 0]\n"
         "[[walls]]\nname = \"y1\"\ntype = \"plane\"\nmaterial = \"m\"\npoint = [0, " + width + ", 0]\nnormal = [0, -1, 0]\n"
         "[[walls]]\nname = \"lid\"\ntype = \"plane\"\nmaterial = \"m\"\npoint = [0, 0, 0.025]\nnormal = [0, 0, -1]\n"
         "motion = { type = \"servo\", target_force = \"0.01 N\", gain = 0.05, max_speed = \"0.2 m/s\" }\n";
}

Vec3 momentum(Sim& s) {
  Vec3 p;
  for (std::size_t i = 0; i < s.p().size(); ++i) p += s.p().v[i] * s.p().m[i];
  return p;
}

// state keyed by id, for exact comparisons across slot orders
std::vector<double> state_by_id(Sim& s) {
  std::vector<std::pair<std::int64_t, std::size_t>> order;
  for (std::size_t i = 0; i < s.p().size(); ++i) order.push_back({s.p().id[i], i});
  std::sort(order.begin(), order.end());
  std::vector<double> out;
  for (auto [id, i] : order)
    for (const Vec3* v : {&s.p().x[i], &s.p().v[i], &s.p().w[i]}) {
      out.push_back(v->x);
      out.push_back(v->y);
      out.push_back(v->z);
    }
  return out;
}

}  // namespace

// Pair forces are equal and opposite, also across periodic images: total linear momentum of
// a periodic gas is conserved to round-off (1e-12 of the sum of |m v|).
TEST(Periodic, MomentumConservedAcrossImages) {
  const double L = 0.01;
  Sim s(periodic_gas(6, L, 11));
  const Vec3 p0 = momentum(s);
  double scale = 0;
  for (std::size_t i = 0; i < s.p().size(); ++i) scale += norm(s.p().v[i]) * s.p().m[i];
  std::size_t contacts = 0;
  for (int k = 0; k < 4000; ++k) {
    s.step();
    contacts += s.s->pair_contacts();
  }
  EXPECT_GT(contacts, 1000u);
  EXPECT_GT(s.s->rebuild_count(), 10);
  EXPECT_LT(norm(momentum(s) - p0), 1e-12 * scale);
  for (std::size_t i = 0; i < s.p().size(); ++i) {
    // wrapped back into the box at every rebuild: never further out than the skin
    for (int a = 0; a < 3; ++a) {
      EXPECT_GT(s.p().x[i][a], -s.w().skin);
      EXPECT_LT(s.p().x[i][a], L + s.w().skin);
    }
  }
  EXPECT_EQ(s.p().size(), 216u);
}

TEST(Periodic, ContactAcrossTheBoundary) {
  // two spheres touching through the x boundary repel each other
  const std::string c = std::string("[simulation]\nsteps = 1\ndt_fraction = 0.1\ngravity = [0, 0, 0]\n[domain]\nmin = [0, 0, 0]\nmax = [0.01, 0.01, 0.01]\nperiodic = [true, false, false]\n") +
                        kMat + "[[particles]]\nsource = \"list\"\nmaterial = \"m\"\nradius = 0.001\npositions = [[0.00095, 0.005, 0.005], [0.00905, 0.005, 0.005]]\n";
  Sim s(c);
  EXPECT_EQ(s.s->pair_contacts(), 1u);
  const std::size_t a = s.slot(1);
  EXPECT_GT(s.p().f[a].x, 0);  // pushed in +x, away from its image neighbour at x = -0.00095
}

// The cell-grid half list holds exactly the pairs closer than r_i + r_j + skin that an
// all-pairs search finds (minimum image on periodic axes), each once with j > i and rows
// increasing: random polydisperse spheres in a box of 6 x 7 x 8 cells (inner cells, faces,
// edges, corners), with no, one and two periodic axes.
TEST(Neighbours, HalfListMatchesAllPairs) {
  for (int case_ = 0; case_ < 3; ++case_) {
    Domain d;
    d.lo = {0, 0, 0};
    d.hi = {0.06, 0.07, 0.08};
    d.periodic = {case_ >= 1, case_ >= 2, false};
    Rng rng(40 + case_);
    Particles p;
    const std::size_t n = 3000;
    double rmax = 0;
    for (std::size_t k = 0; k < n; ++k) {
      const double r = 0.002 + 0.002 * rng.uniform();
      rmax = std::max(rmax, r);
      p.add(static_cast<std::int64_t>(k), {d.hi.x * rng.uniform(), d.hi.y * rng.uniform(), d.hi.z * rng.uniform()}, r,
            2500, 0);
    }
    const double skin = 0.001;
    CellGrid grid;
    grid.setup(d, 2 * rmax + skin, n);
    p.permute(grid.sort_order(p.x));
    grid.bin(p.x);
    PairList list;
    build_pairs(grid, p, d, skin, list);
    std::size_t expected = 0;
    for (std::size_t i = 0; i < n; ++i) {
      std::vector<std::uint32_t> want;
      for (std::size_t j = i + 1; j < n; ++j) {
        const double cut = p.r[i] + p.r[j] + skin;
        if (norm2(d.min_image(p.x[i] - p.x[j])) < cut * cut) want.push_back(static_cast<std::uint32_t>(j));
      }
      const std::vector<std::uint32_t> got(list.j.begin() + list.row[i], list.j.begin() + list.row[i + 1]);
      ASSERT_EQ(got, want) << "row " << i << ", periodic axes " << case_;
      expected += want.size();
    }
    EXPECT_EQ(list.size(), expected);
    EXPECT_GT(expected, 3 * n);  // dense enough that every kind of cell holds pairs
  }
}

TEST(Engine, ThreadCountDoesNotChangeResults) {
  const int saved = omp_get_max_threads();
  omp_set_num_threads(1);
  Sim a(poured_bed(300));
  a.step(3000);
  omp_set_num_threads(2);
  Sim b(poured_bed(300));
  b.step(3000);
  omp_set_num_threads(saved);
  EXPECT_GT(a.s->pair_contacts(), 50u);
  EXPECT_EQ(state_by_id(a), state_by_id(b));  // bit-identical: forces are gathered in a fixed order
}

// 3,000 particles: five force chunks, pairs reaching across chunks, sparse chunks (touching
// pairs selected first) and dense ones, and uneven thread runs with three threads.
TEST(Engine, ThreadCountDoesNotChangeResultsAcrossChunks) {
  const int saved = omp_get_max_threads();
  std::vector<std::vector<double>> states;
  std::size_t contacts = 0;
  for (int threads : {1, 2, 3}) {
    omp_set_num_threads(threads);
    Sim s(poured_bed(3000, "0.02"));
    s.step(3000);
    contacts = s.s->pair_contacts();
    states.push_back(state_by_id(s));
  }
  omp_set_num_threads(saved);
  EXPECT_GT(contacts, 1000u);
  EXPECT_EQ(states[0], states[1]);
  EXPECT_EQ(states[0], states[2]);
}

// A bonded grain crushed by a plane pressing down onto an annulus turning under it (bonds
// breaking, wall contacts in blocks, each thread updating the bonds of its own particles), in
// batches of steps: the same bits at one, two and three threads.
TEST(Engine, ThreadCountDoesNotChangeABondedCrush) {
  const std::string c = std::string("[simulation]\nsteps = 1\ndt_fraction = 0.2\ngravity = [0, 0, 0]\nskin = 2e-5\n") +
                        "[domain]\nmin = [-0.003, -0.003, -0.001]\nmax = [0.003, 0.003, 0.002]\n"
                        "[[materials]]\nname = \"silica\"\nyoungs_modulus = 7e8\npoisson_ratio = 0.3\ndensity = 26500\n"
                        "[[interactions]]\nmaterials = [\"silica\", \"silica\"]\nrestitution = 0.8\nfriction = 0.5\nrolling_friction = 0.01\n"
                        "[[clusters]]\nmaterial = \"silica\"\ntemplate = { type = \"sphere\", diameter = 1.2e-3, fragment_diameter = 0.1e-3 }\n"
                        "bond = { normal_stiffness = 1e13, tensile_strength = 2e5 }\npositions = [[0, 0, 0.6e-3]]\n"
                        "[[walls]]\nname = \"bottom\"\ntype = \"annulus\"\nmaterial = \"silica\"\ncenter = [0, 0, 0]\nnormal = [0, 0, 1]\n"
                        "inner_radius = 1e-4\nouter_radius = 2.5e-3\nmotion = { type = \"rotation\", angular_velocity = 50 }\n"
                        "[[walls]]\nname = \"top\"\ntype = \"plane\"\nmaterial = \"silica\"\npoint = [0, 0, 1.2e-3]\nnormal = [0, 0, -1]\n"
                        "motion = { type = \"velocity\", velocity = [0, 0, -0.05] }\n";
  const int saved = omp_get_max_threads();
  std::vector<std::vector<double>> states;
  std::vector<std::size_t> broken;
  for (int threads : {1, 2, 3}) {
    omp_set_num_threads(threads);
    Sim s(c);
    s.s->steps(2500);
    s.s->steps(2500);
    states.push_back(state_by_id(s));
    broken.push_back(s.w().bonds.broken_count());
  }
  omp_set_num_threads(saved);
  EXPECT_GT(states[0].size(), 9u * 700);
  EXPECT_GT(broken[0], 20u);
  EXPECT_EQ(broken[0], broken[1]);
  EXPECT_EQ(broken[0], broken[2]);
  EXPECT_EQ(states[0], states[1]);
  EXPECT_EQ(states[0], states[2]);
}

// The force kernel runs over the pairs selected with a margin, kept for several steps: a pair
// left out must never come into contact before the next selection. Margins from tiny (a new
// selection nearly every step) to wider than the skin (every listed pair, the kernel over all
// of them) give the same bits.
TEST(Engine, SelectionMarginDoesNotChangeResults) {
  std::vector<std::vector<double>> states;
  std::vector<std::size_t> contacts;
  for (double fraction : {0.1, 1e-3, 1e9}) {
    Sim s(poured_bed(3000, "0.02"));
    s.s->set_selection_margin(fraction);
    s.step(3000);
    contacts.push_back(s.s->pair_contacts());
    states.push_back(state_by_id(s));
  }
  EXPECT_GT(contacts[0], 1000u);
  EXPECT_EQ(contacts[0], contacts[2]);
  EXPECT_EQ(states[0], states[2]);
  EXPECT_EQ(states[1], states[2]);
}

// steps(n) runs a whole batch in one parallel region, each finishing pass fused with the next
// step's drift, the master thread moving the walls and servos in between, and leaves it for a
// rebuild: the same bits as n single steps, at one and at two threads.
TEST(Engine, BatchedStepsEqualSingleSteps) {
  const int saved = omp_get_max_threads();
  for (int threads : {1, 2}) {
    omp_set_num_threads(threads);
    Sim one(poured_bed(300));
    one.step(3000);
    Sim batch(poured_bed(300));
    batch.s->steps(1234);
    batch.s->steps(1766);
    EXPECT_EQ(batch.w().step, 3000);
    EXPECT_GT(batch.s->rebuild_count(), 3);
    EXPECT_EQ(state_by_id(batch), state_by_id(one)) << threads << " threads";
    EXPECT_EQ(batch.w().walls[5].disp, one.w().walls[5].disp);  // servo lid
    EXPECT_EQ(batch.w().walls[0].force, one.w().walls[0].force);  // floor load
    EXPECT_EQ(batch.s->pair_contacts(), one.s->pair_contacts());
  }
  omp_set_num_threads(saved);
}

// The rebuild criterion runs on a bound on the displacement since the rebuild and computes
// the displacement itself only near the criterion: at every force evaluation no particle has
// moved more than half the skin, nor the skin less the walls' travel, since the list was built;
// the list then holds every touching pair (against an all-pairs count), and the bound does not
// rebuild at every step.
TEST(Engine, NeighbourListStaysValid) {
  Sim s(poured_bed(3000, "0.02"));
  const double skin = s.w().skin;
  double closest = 0;  // largest 2 * displacement / skin seen
  for (int k = 0; k < 3000; ++k) {
    s.step();
    double m2 = 0;
    for (std::size_t i = 0; i < s.p().size(); ++i) m2 = std::max(m2, norm2(s.p().x[i] - s.s->x_ref[i]));
    const double disp = std::sqrt(m2);
    ASSERT_LE(2 * disp, skin) << "step " << k;
    ASSERT_LE(disp + s.s->wall_travel, skin) << "step " << k;
    closest = std::max(closest, 2 * disp / skin);
    if (k % 100 == 99) {
      std::size_t touching = 0;
      for (std::size_t i = 0; i < s.p().size(); ++i)
        for (std::size_t j = i + 1; j < s.p().size(); ++j)
          touching += norm(s.w().domain.min_image(s.p().x[i] - s.p().x[j])) < s.p().r[i] + s.p().r[j];
      ASSERT_EQ(s.s->pair_contacts(), touching) << "step " << k;
    }
  }
  EXPECT_GT(s.s->pair_contacts(), 100u);
  EXPECT_GT(s.s->rebuild_count(), 3);
  EXPECT_LT(s.s->rebuild_count(), 300);
  EXPECT_GT(closest, 0.9);  // rebuilds came near the criterion, not far ahead of it
}

// The paths chosen by the data size (beyond the cache: j prefetched, kicks and drift in the
// finishing pass itself; within it: kicks and drift in a vectorised loop of their own) give
// the same bits, at one and two threads.
TEST(Engine, DataSizePathsGiveSameResults) {
  const int saved = omp_get_max_threads();
  for (int threads : {1, 2}) {
    omp_set_num_threads(threads);
    std::vector<std::vector<double>> states;
    for (int beyond : {0, 1}) {
      Sim s(poured_bed(300));
      s.s->set_beyond_cache(beyond);
      s.s->rebuild();  // the forced path from the first step on
      s.s->compute_forces();
      s.s->steps(1500);
      s.step(500);
      states.push_back(state_by_id(s));
      EXPECT_GT(s.s->pair_contacts(), 20u);
    }
    EXPECT_EQ(states[0], states[1]) << threads << " threads";
  }
  omp_set_num_threads(saved);
}

TEST(Engine, RestartIsBitIdentical) {
  Sim full(poured_bed(300));
  full.step(3000);

  Sim first(poured_bed(300));
  first.step(1500);
  const std::string ck = (std::filesystem::temp_directory_path() / "emdem_tests" / "restart.bin").string();
  write_checkpoint(ck, *first.c, *first.s);
  Case c2 = read_checkpoint_case(ck);
  Stepper s2(c2.world);
  read_checkpoint_state(ck, c2, s2);
  for (int k = 0; k < 1500; ++k) s2.step();
  Sim view(poured_bed(1));  // reuse the id-keyed comparison on the restarted world
  view.c->world = c2.world;
  EXPECT_EQ(c2.world.step, 3000);
  EXPECT_EQ(state_by_id(view), state_by_id(full));
  EXPECT_EQ(c2.world.walls[5].disp, full.w().walls[5].disp);  // servo lid too
}

// A checkpoint taken while a fast sphere has the list on a larger skin (it crosses half the
// case's skin per step) restarts onto the same skin and ends bit-identical to the run that went
// straight through its collisions with two resting spheres.
TEST(Engine, RestartWithAnEnlargedSkinIsBitIdentical) {
  const std::string text = std::string("[simulation]\nsteps = 1\ndt = 1e-5\ngravity = [0, 0, 0]\nskin = 2e-5\n"
                                       "[domain]\nmin = [-0.01, -0.01, -0.01]\nmax = [0.01, 0.01, 0.01]\n") +
                           kMat +
                           "[[particles]]\nsource = \"list\"\nmaterial = \"m\"\nradius = 1e-3\n"
                           "positions = [[-0.004, 0, 0], [-0.0015, 0, 0], [0.001, 0, 0]]\n"
                           "velocities = [[1, 0, 0], [0, 0, 0], [0, 0, 0]]\n";
  Sim full(text);
  full.step(600);
  Sim first(text);
  first.step(40);
  EXPECT_GT(first.s->skin(), 2 * first.w().skin);  // in flight: the larger skin
  const std::string ck = (std::filesystem::temp_directory_path() / "emdem_tests" / "restart_skin.bin").string();
  write_checkpoint(ck, *first.c, *first.s);
  Case c2 = read_checkpoint_case(ck);
  Stepper s2(c2.world);
  read_checkpoint_state(ck, c2, s2);
  EXPECT_EQ(s2.skin(), first.s->skin());
  for (int k = 0; k < 560; ++k) s2.step();
  Sim view(text);
  view.c->world = c2.world;
  EXPECT_EQ(state_by_id(view), state_by_id(full));
  // the collisions happened: the first sphere gave most of its momentum on down the row
  const Particles& p = full.p();
  double px = 0, far = -1;
  for (std::size_t i = 0; i < p.size(); ++i) {
    px += p.m[i] * p.v[i].x;
    if (p.id[i] == 3) far = p.v[i].x;
  }
  EXPECT_NEAR(px, p.m[0] * 1.0, 1e-9 * p.m[0]);
  EXPECT_GT(far, 0.3);
}

TEST(Engine, MomentumBalanceWithWalls) {
  // Bed at rest: floor carries the weight minus what the side walls carry by friction.
  Sim s(poured_bed(300));
  s.step(30000);
  double weight = 0;
  for (double m : s.p().m) weight += m * 9.81;
  double fz = 0;
  for (const Wall& w : s.w().walls) fz += w.force.z;
  EXPECT_LT(s.s->kinetic_energy(), 1e-9);
  // walls + servo lid balance gravity; KE ~ 0 so net particle force ~ 0
  EXPECT_NEAR(-fz / weight, 1.0, 0.01);
}

TEST(Insertion, NonOverlappingInsideRegion) {
  Sim s(poured_bed(500));
  const Particles& p = s.p();
  ASSERT_EQ(p.size(), 500u);
  double dmin = 1;
  for (std::size_t i = 0; i < p.size(); ++i) {
    EXPECT_GE(p.r[i], 0.4e-3);
    EXPECT_LE(p.r[i], 0.6e-3);
    for (int a = 0; a < 2; ++a) {
      EXPECT_GE(p.x[i][a] - p.r[i], 0);
      EXPECT_LE(p.x[i][a] + p.r[i], 0.01);
    }
    for (std::size_t j = i + 1; j < p.size(); ++j) dmin = std::min(dmin, norm(p.x[i] - p.x[j]) - p.r[i] - p.r[j]);
  }
  EXPECT_GE(dmin, 0);
  // same seed, same packing
  Sim t(poured_bed(500));
  EXPECT_EQ(state_by_id(s), state_by_id(t));
}

TEST(ParticleFiles, ReadsLammpsDataAndCsv) {
  const auto recs = read_lammps_data(std::string(EMDEM_SOURCE_DIR) + "/bench/data/bed_settled.data");
  ASSERT_EQ(recs.size(), 20160u);
  EXPECT_DOUBLE_EQ(recs[0].radius, 0.001);
  EXPECT_DOUBLE_EQ(recs[0].density, 2500);
  EXPECT_DOUBLE_EQ(recs[0].x.x, 0.00207401);
  const std::string csv = temp_file("p.csv", "x,y,z,radius,material\n1,2,3,0.5,m\n4,5,6,0.25,m\n");
  const auto c = read_particle_csv(csv, 1e-3);
  ASSERT_EQ(c.size(), 2u);
  EXPECT_DOUBLE_EQ(c[1].x.z, 6e-3);
  EXPECT_DOUBLE_EQ(c[1].radius, 0.25e-3);
  EXPECT_THROW(read_particle_csv(temp_file("q.csv", "x,y,z,radius\n1,2,3,-1\n"), 1.0), Error);
}
