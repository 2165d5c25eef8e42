// Voro-Pack building blocks (thesis ch. 3.6.2): Chebyshev centre, size distribution fit.
#include <gtest/gtest.h>

#include <cmath>

#include "emdem/core/error.hpp"
#include "emdem/core/rng.hpp"
#include "emdem/pack/chebyshev.hpp"
#include "emdem/pack/psd.hpp"
#include "helpers.hpp"

using namespace emdem;

namespace {
// Appends the faces of the box |x_a| <= h, so a random cell is bounded.
void add_box(std::vector<HalfSpace>& f, double h) {
  for (int a = 0; a < 3; ++a) {
    Vec3 n;
    n[a] = 1;
    f.push_back({n, h});
    f.push_back({-n, h});
  }
}
}  // namespace

TEST(Chebyshev, CubeGivesHalfItsSide) {
  const double L = 2.0;
  std::vector<HalfSpace> cube;
  for (int a = 0; a < 3; ++a) {
    Vec3 n;
    n[a] = 1;
    cube.push_back({n, 1.0 + L});   // x_a <= 1 + L
    cube.push_back({-n, -1.0});     // x_a >= 1
  }
  const Sphere s = chebyshev_centre(cube, {1.2, 2.9, 1.5});  // any inside point
  EXPECT_NEAR(s.r, L / 2, 1e-12);
  EXPECT_NEAR(norm(s.c - Vec3{1 + L / 2, 1 + L / 2, 1 + L / 2}), 0, 1e-12);
}

// Random convex cells (random tangent planes of a unit sphere, shifted): the LP optimum matches
// a brute-force search over a fine grid to within the grid spacing, and never exceeds it.
TEST(Chebyshev, RandomCellsAgreeWithBruteForce) {
  Rng rng(5);
  for (int cell = 0; cell < 5; ++cell) {
    std::vector<HalfSpace> f;
    for (int k = 0; k < 10; ++k) {
      const double z = rng.uniform(-1, 1), ph = rng.uniform(0, 2 * 3.141592653589793);
      const Vec3 n{std::sqrt(1 - z * z) * std::cos(ph), std::sqrt(1 - z * z) * std::sin(ph), z};
      f.push_back({n * rng.uniform(0.5, 2.0), rng.uniform(0.6, 1.4)});  // normals of any length
    }
    add_box(f, 1.5);  // so it is bounded
    const Sphere s = chebyshev_centre(f, {0, 0, 0});
    ASSERT_GT(s.r, 0);
    const int g = 60;
    const double h = 3.0 / g;
    double best = -1;
    for (int i = 0; i <= g; ++i)
      for (int j = 0; j <= g; ++j)
        for (int k = 0; k <= g; ++k) {
          const Vec3 x{-1.5 + i * h, -1.5 + j * h, -1.5 + k * h};
          double d = 1e9;
          for (const auto& hs : f) d = std::min(d, (hs.b - dot(hs.n, x)) / norm(hs.n));
          best = std::max(best, d);
        }
    EXPECT_GE(s.r, best - 1e-12);                  // the exact optimum is never worse
    EXPECT_LE(s.r - best, std::sqrt(3.0) * h / 2);  // and a grid point lies within half a diagonal
  }
}

// Reference: every vertex of the LP's feasible set (4 active constraints) checked; the best
// feasible one is the optimum. Slow (m^4) but independent of the simplex.
static Sphere chebyshev_by_enumeration(const std::vector<HalfSpace>& f) {
  Sphere best;
  const std::size_t m = f.size();
  for (std::size_t i = 0; i < m; ++i)
    for (std::size_t j = i + 1; j < m; ++j)
      for (std::size_t k = j + 1; k < m; ++k)
        for (std::size_t l = k + 1; l < m; ++l) {
          const std::size_t idx[4] = {i, j, k, l};
          double a[4][5];
          for (int q = 0; q < 4; ++q) {
            const double len = norm(f[idx[q]].n);
            a[q][0] = f[idx[q]].n.x / len, a[q][1] = f[idx[q]].n.y / len, a[q][2] = f[idx[q]].n.z / len;
            a[q][3] = 1, a[q][4] = f[idx[q]].b / len;
          }
          bool ok = true;
          for (int c = 0; c < 4 && ok; ++c) {
            int p = c;
            for (int r = c + 1; r < 4; ++r)
              if (std::fabs(a[r][c]) > std::fabs(a[p][c])) p = r;
            if (std::fabs(a[p][c]) < 1e-12) ok = false;
            if (!ok) break;
            for (int k2 = 0; k2 < 5; ++k2) std::swap(a[p][k2], a[c][k2]);
            for (int r = 0; r < 4; ++r)
              if (r != c) {
                const double g = a[r][c] / a[c][c];
                for (int k2 = c; k2 < 5; ++k2) a[r][k2] -= g * a[c][k2];
              }
          }
          if (!ok) continue;
          const Vec3 c{a[0][4] / a[0][0], a[1][4] / a[1][1], a[2][4] / a[2][2]};
          const double r = a[3][4] / a[3][3];
          if (r <= best.r) continue;
          bool feasible = true;
          for (const auto& h : f) feasible = feasible && (dot(h.n, c) + r * norm(h.n) <= h.b + 1e-10);
          if (feasible) best = {c, r};
        }
  return best;
}

// Many random cells with up to 40 faces, many of them redundant or nearly parallel (a
// degenerate start for the simplex): the simplex radius equals the enumeration's to 1e-10.
TEST(Chebyshev, SimplexMatchesVertexEnumeration) {
  Rng rng(11);
  for (int cell = 0; cell < 200; ++cell) {
    std::vector<HalfSpace> f;
    const int nf = 4 + cell % 37;
    for (int k = 0; k < nf; ++k) {
      const double z = rng.uniform(-1, 1), ph = rng.uniform(0, 2 * 3.141592653589793);
      const Vec3 n{std::sqrt(1 - z * z) * std::cos(ph), std::sqrt(1 - z * z) * std::sin(ph), z};
      f.push_back({n, cell % 3 == 0 ? 1.0 : rng.uniform(0.3, 1.0)});  // every third: all tangent to a sphere
    }
    add_box(f, 1.2);
    const Sphere s = chebyshev_centre(f, {0, 0, 0});
    const Sphere e = chebyshev_by_enumeration(f);
    ASSERT_GT(e.r, 0);
    EXPECT_NEAR(s.r, e.r, 1e-10) << "cell " << cell;
    for (const auto& h : f) EXPECT_LE(dot(h.n, s.c) + s.r * norm(h.n), h.b + 1e-10);
  }
  // a point outside gives no sphere
  std::vector<HalfSpace> box;
  add_box(box, 1.0);
  EXPECT_LT(chebyshev_centre(box, {2, 0, 0}).r, 0);
}

TEST(Psd, FitMeasuresMatchHandCalculation) {
  // actual Y = 10, 40, 80, 100; predicted X = 12, 38, 85, 100
  const std::vector<double> Y{10, 40, 80, 100}, X{12, 38, 85, 100};
  // mean 57.5; SS_tot = 47.5^2 + 17.5^2 + 22.5^2 + 42.5^2 = 4875; SS_res = 4 + 4 + 25 = 33
  EXPECT_NEAR(r_squared(X, Y), 1 - 33.0 / 4875.0, 1e-15);
  EXPECT_NEAR(rmse(X, Y), std::sqrt(33.0 / 4.0), 1e-15);
  // volume passing of spheres 1, 2 (volumes 1, 8): 11.1 % at 1.5, 100 % at 2
  const auto p = passing_of({1, 2}, {0.5, 1.5, 2.0});
  EXPECT_NEAR(p[0], 0, 1e-15);
  EXPECT_NEAR(p[1], 100.0 / 9.0, 1e-12);
  EXPECT_NEAR(p[2], 100, 1e-12);
}

TEST(Psd, ReadsUnitsAndSeparatorsAndRejectsBadFiles) {
  using emdem::test::temp_file;
  const Psd a = read_psd_csv(temp_file("psd_um.csv", "size_um,passing_percent\n63,5\n125,40\n250,100\n"));
  EXPECT_DOUBLE_EQ(a.size[1], 125e-6);
  EXPECT_DOUBLE_EQ(a.passing[1], 40);
  const Psd b = read_psd_csv(temp_file("psd_mm.tsv", "size_mm\tpassing\n0.1\t10\n0.2\t100\n"));
  EXPECT_DOUBLE_EQ(b.size[0], 1e-4);
  EXPECT_THROW(read_psd_csv(temp_file("psd_bad.csv", "size,passing\n1,2\n")), Error);    // no unit
  EXPECT_THROW(read_psd_csv(temp_file("psd_dec.csv", "size_um,p\n100,50\n50,60\n")), Error);  // not sorted
  EXPECT_THROW(read_psd_csv(temp_file("psd_junk.csv", "size_um,p\n50,10\n100abc,100\n")), Error);  // not a number
  const Psd c = read_psd_csv(temp_file("psd_ws.tsv", "size_um\tp\n 50 \t 10\n100\t100\r\n"));  // spaces, CRLF
  EXPECT_DOUBLE_EQ(c.size[1], 100e-6);
}

// A lognormal-like distribution over one decade, 50-500 um (cases/pack/lognormal_50_500um.csv).
Psd one_decade_psd() {
  Psd psd;
  const double sizes_um[] = {50, 75, 100, 150, 200, 300, 400, 500};
  const double passing[] = {2, 8, 20, 45, 65, 88, 97, 100};
  for (int k = 0; k < 8; ++k) {
    psd.size.push_back(sizes_um[k] * 1e-6);
    psd.passing.push_back(passing[k]);
  }
  return psd;
}

// Step 1: a lognormal-like distribution over one decade (50-500 um), sampled to the volume of
// a 1 mm grain: the produced volume distribution fits the target with R^2 >= 0.99, and the
// total volume is within one largest sphere of the target. Same seed, same sizes.
TEST(Psd, SampledDiametersFollowTheTarget) {
  const Psd psd = one_decade_psd();
  const double V = 3.141592653589793 / 6 * 1e-9;  // a 1 mm sphere
  Rng rng(42), rng2(42);
  const auto d = sample_diameters(psd, V, rng);
  double v = 0;
  for (double x : d) v += 3.141592653589793 / 6 * x * x * x;
  // each bin stops within half of its largest sphere: the sum of those halves over these bins
  // (1.15e8 um^3 x pi/6) is below one 500 um sphere
  EXPECT_NEAR(v, V, 3.141592653589793 / 6 * 125e-12);
  const auto produced = passing_of(d, psd.size);
  EXPECT_GE(r_squared(produced, psd.passing), 0.99);
  EXPECT_EQ(d, sample_diameters(psd, V, rng2));
  EXPECT_NEAR(expected_count(psd, V), static_cast<double>(d.size()), 0.1 * d.size());  // the estimate, without drawing
  std::printf("%zu fragments, R^2 = %.4f, RMSE = %.2f %%\n", d.size(), r_squared(produced, psd.passing),
              rmse(produced, psd.passing));
}

// The D30-D70 band of that distribution (thesis ch. 3.6.4), interpolated by hand: D30 lies
// between 100 um (20 %) and 150 um (45 %) at 120 um, D70 between 200 um (65 %) and 300 um (88 %)
// at 200 + 100 x 5/23 um; the rows inside keep their sizes with (P - 30) / 40 of the band. Every
// sphere drawn from the band lies inside it, and a band that is no range is refused.
TEST(Psd, BandKeepsThePartBetweenTwoPercentiles) {
  const Psd psd = one_decade_psd();
  const Psd b = psd_band(psd, 30, 70);
  ASSERT_EQ(b.size.size(), 4u);
  EXPECT_NEAR(b.size[0], 120e-6, 1e-15);
  EXPECT_NEAR(b.size[1], 150e-6, 1e-15);
  EXPECT_NEAR(b.size[2], 200e-6, 1e-15);
  EXPECT_NEAR(b.size[3], (200 + 100 * 5.0 / 23) * 1e-6, 1e-15);
  EXPECT_DOUBLE_EQ(b.passing[0], 0);
  EXPECT_DOUBLE_EQ(b.passing[1], 37.5);
  EXPECT_DOUBLE_EQ(b.passing[2], 87.5);
  EXPECT_DOUBLE_EQ(b.passing[3], 100);
  // the whole range: from half the first size (where sample_diameters' first bin starts) to the last
  const Psd all = psd_band(psd, 0, 100);
  EXPECT_NEAR(all.size.front(), 25e-6, 1e-15);
  EXPECT_NEAR(all.size.back(), 500e-6, 1e-15);
  Rng rng(7);
  for (double d : sample_diameters(b, 3.141592653589793 / 6 * 1e-9, rng)) {
    EXPECT_GT(d, 120e-6);
    EXPECT_LE(d, b.size.back());
  }
  EXPECT_THROW(psd_band(psd, 70, 30), Error);
  EXPECT_THROW(psd_band(psd, 30, 30), Error);
  EXPECT_THROW(psd_band(psd, -1, 50), Error);
}

// ---- Voro-Pack steps 3-5 and the whole pipeline ----
#include <algorithm>
#include <fstream>
#include <set>

#include "emdem/pack/cluster.hpp"
#include "emdem/core/union_find.hpp"
#include "emdem/util/particle_files.hpp"
#include "emdem/pack/export.hpp"
#include "emdem/pack/laguerre.hpp"
#include "emdem/pack/shell.hpp"
#include "emdem/pack/voropack.hpp"

namespace {
const std::string kPsd = std::string(EMDEM_SOURCE_DIR) + "/cases/pack/lognormal_50_500um.csv";

std::vector<Vec3> random_points(Rng& rng, std::size_t n, const Vec3& lo, const Vec3& hi) {
  std::vector<Vec3> x(n);
  for (auto& p : x) p = {rng.uniform(lo.x, hi.x), rng.uniform(lo.y, hi.y), rng.uniform(lo.z, hi.z)};
  return x;
}
}  // namespace

// Periodic radical tessellation: the cells tile the box (volumes sum to it), every centroid
// satisfies its own cell's planes, and the cells do not depend on the thread count. Radii span
// a decade, so some generators are swallowed; those carry no volume.
TEST(Laguerre, PeriodicCellsTileTheBox) {
  Rng rng(3);
  const Vec3 lo{-1, -0.5, 0}, hi{1, 0.5, 0.8};
  const auto x = random_points(rng, 500, lo, hi);
  std::vector<double> r(500);
  for (auto& v : r) v = rng.uniform(0.01, 0.1);
  const auto c1 = laguerre_cells(lo, hi, x, r, true, 1), c2 = laguerre_cells(lo, hi, x, r, true, 2);
  double vol = 0;
  for (std::size_t i = 0; i < x.size(); ++i) {
    vol += c1[i].volume;
    EXPECT_EQ(c1[i].volume, c2[i].volume);
    if (!c1[i].exists) continue;
    ASSERT_GE(c1[i].faces.size(), 4u);
    for (const auto& f : c1[i].faces) EXPECT_LE(dot(f.n, c1[i].centroid), f.b + 1e-12);
  }
  EXPECT_NEAR(vol, 2.0 * 1.0 * 0.8, 1e-10);
  // equal radii: the power diagram is the Voronoi diagram; a generator is nearer its own
  // centroid than any other generator's image is (centroid lies in the cell)
  std::vector<double> req(500, 0.05);
  const auto cv = laguerre_cells(lo, hi, x, req, false, 2);
  for (std::size_t i = 0; i < 50; ++i) {
    ASSERT_TRUE(cv[i].exists);
    const Vec3 c = cv[i].centroid;
    double own = norm(c - x[i]);
    for (std::size_t j = 0; j < x.size(); ++j)
      for (int a = -1; a <= 1; ++a)
        for (int b = -1; b <= 1; ++b)
          for (int d = -1; d <= 1; ++d) {
            const Vec3 img = x[j] + Vec3{2.0 * a, 1.0 * b, 0.8 * d};
            EXPECT_GE(norm(c - img), own - 1e-12);
          }
  }
}

// Distance to an ellipsoid against a brute-force minimum over a fine surface grid (never
// below the exact distance by more than rounding, and within the grid's resolution), and the
// closed forms for a sphere and for points on the axes.
TEST(Shell, EllipsoidDistanceAgreesWithSurfaceSampling) {
  const Vec3 e{1.0, 0.6, 0.3};
  EXPECT_NEAR(ellipsoid_distance(e, {0, 0, 0}), 0.3, 1e-15);        // centre: the short semi-axis
  EXPECT_NEAR(ellipsoid_distance(e, {0.2, 0, 0}), 0.3 * std::sqrt(1 - 0.2 * 0.2 / (1 - 0.09)), 1e-9);
  EXPECT_NEAR(ellipsoid_distance(e, {2.0, 0, 0}), 1.0, 1e-12);      // outside on the long axis
  EXPECT_NEAR(ellipsoid_distance({0.5, 0.5, 0.5}, {0.1, 0.2, -0.1}), 0.5 - std::sqrt(0.06), 1e-12);
  Rng rng(8);
  const int g = 600;
  std::vector<Vec3> surf;
  for (int i = 0; i <= g; ++i)
    for (int j = 0; j < 2 * g; ++j) {
      const double th = 3.141592653589793 * i / g, ph = 3.141592653589793 * j / g;
      surf.push_back({e.x * std::sin(th) * std::cos(ph), e.y * std::sin(th) * std::sin(ph), e.z * std::cos(th)});
    }
  for (int k = 0; k < 12; ++k) {
    const Vec3 p{rng.uniform(-1.2, 1.2), rng.uniform(-0.8, 0.8), rng.uniform(-0.5, 0.5)};
    double brute = 1e9;
    for (const auto& s : surf) brute = std::min(brute, norm(s - p));
    const double d = ellipsoid_distance(e, p);
    EXPECT_LE(d, brute + 1e-12);
    EXPECT_GE(d, brute - 4e-3);  // grid spacing ~ pi / 600
  }
}

TEST(Shell, ParsesShapesAndRefusesOpenMeshes) {
  using emdem::test::temp_file;
  const Shell s = Shell::parse("sphere:1mm");
  EXPECT_NEAR(s.hi().x, 0.5e-3, 1e-18);
  EXPECT_TRUE(s.inside({0.49e-3, 0, 0}));
  EXPECT_FALSE(s.inside({0.3e-3, 0.3e-3, 0.3e-3}));
  EXPECT_NEAR(s.clearance({0.1e-3, 0, 0}), 0.4e-3, 1e-15);
  const Shell el = Shell::parse("ellipsoid:2 mm,1mm,0.5mm");
  EXPECT_NEAR(el.volume(), 4.0 / 3.0 * 3.141592653589793 * 1e-3 * 0.5e-3 * 0.25e-3, 1e-20);
  const Shell box = Shell::parse("stl:" + temp_file("pack_box.stl", emdem::test::box_stl(0, 2)), 1e-3);
  EXPECT_NEAR(box.volume(), 8e-9, 1e-20);          // recentred: [-1, 1] mm
  EXPECT_TRUE(box.inside({0.9e-3, -0.9e-3, 0.9e-3}));
  EXPECT_FALSE(box.inside({1.1e-3, 0, 0}));
  EXPECT_NEAR(box.clearance({0.5e-3, 0, 0.2e-3}), 0.5e-3, 1e-15);
  const std::string open = temp_file("pack_open.stl",
                                     "solid s\n facet normal 0 0 1\n  outer loop\n   vertex 0 0 0\n   vertex 1 0 0\n"
                                     "   vertex 0 1 0\n  endloop\n endfacet\nendsolid s\n");
  EXPECT_THROW(Shell::parse("stl:" + open), Error);
  EXPECT_THROW(Shell::parse("cube:1mm"), Error);
  EXPECT_THROW(Shell::parse("sphere:-1mm"), Error);
  EXPECT_THROW(Shell::parse("ellipsoid:1mm,2mm"), Error);
  EXPECT_THROW(Shell::parse("sphere:1 kg"), Error);
}

namespace {
// No two fragments overlap (beyond rounding of the cell planes), brute force over all pairs.
void expect_no_overlaps(const std::vector<Fragment>& f) {
  double worst = 0;
  for (std::size_t i = 0; i < f.size(); ++i)
    for (std::size_t j = i + 1; j < f.size(); ++j)
      worst = std::max(worst, (f[i].r + f[j].r - norm(f[i].x - f[j].x)) / (f[i].r + f[j].r));
  EXPECT_LT(worst, 1e-9);
}
}  // namespace

// A 1 mm sphere filled from a lognormal-like distribution spanning one decade (50-500 um):
// R^2 >= 0.95 (the bar), no overlaps, centres inside; the same seed gives the same
// cluster and the thread count changes nothing.
TEST(VoroPack, SphereFollowsTheDistribution) {
  const Psd psd = read_psd_csv(kPsd);
  const Shell shell = Shell::sphere(1e-3);
  VoroPackOptions opt;
  opt.threads = 2;
  const VoroPackResult a = voro_pack(shell, psd, 7, opt);
  std::printf("%zu fragments, %zu steps, R^2 = %.4f, RMSE = %.2f %%\n", a.fragments.size(), a.convergence.size(),
              a.r2, a.rmse);
  EXPECT_TRUE(a.converged);
  EXPECT_GT(a.fragments.size(), 300u);
  EXPECT_GE(a.r2, 0.95);
  for (const auto& f : a.fragments) EXPECT_TRUE(shell.inside(f.x));
  expect_no_overlaps(a.fragments);
  // the convergence record: weights grow to full size, then gamma (eq. 3.5) under tolerance
  EXPECT_EQ(a.convergence.back().weight_scale, 1.0);
  EXPECT_LT(a.convergence.back().gamma, a.convergence.front().gamma);
  opt.threads = 1;
  const VoroPackResult b = voro_pack(shell, psd, 7, opt);
  ASSERT_EQ(a.fragments.size(), b.fragments.size());
  for (std::size_t i = 0; i < a.fragments.size(); ++i) {
    EXPECT_EQ(a.fragments[i].r, b.fragments[i].r);
    EXPECT_EQ(norm(a.fragments[i].x - b.fragments[i].x), 0.0);
  }
  const VoroPackResult c = voro_pack(shell, psd, 8, opt);
  EXPECT_TRUE(c.fragments.size() != a.fragments.size() || c.fragments[0].r != a.fragments[0].r);  // another seed
  EXPECT_EQ(a.neighbours, b.neighbours);

  // Face-sharing pairs (the bonds of a bonded-cell grain): unique, ordered, never overlapping
  // spheres, never further apart than the two largest fragments could span (a pair across
  // the periodic boundary would be a box length apart), and they hold the sphere in one piece
  // with a Voronoi-like coordination.
  double rmax = 0;
  for (const auto& f : a.fragments) rmax = std::max(rmax, f.r);
  std::set<std::pair<std::uint32_t, std::uint32_t>> seen;
  UnionFind uf(a.fragments.size());
  for (const auto& [i, j] : a.neighbours) {
    ASSERT_LT(i, j);
    ASSERT_LT(j, a.fragments.size());
    EXPECT_TRUE(seen.insert({i, j}).second);
    const double d = norm(a.fragments[i].x - a.fragments[j].x);
    EXPECT_GE(d, (a.fragments[i].r + a.fragments[j].r) * (1 - 1e-9));
    EXPECT_LE(d, 4 * rmax);
    uf.unite(i, j);
  }
  std::set<std::uint32_t> roots;
  for (std::uint32_t i = 0; i < a.fragments.size(); ++i) roots.insert(uf.find(i));
  EXPECT_EQ(roots.size(), 1u);
  const double coordination = 2.0 * a.neighbours.size() / a.fragments.size();
  EXPECT_GT(coordination, 6.0);
  EXPECT_LT(coordination, 16.0);
}

// Ellipsoid (a flat grain) trimmed to wholly inside fragments; a box STL trimmed by centre.
TEST(VoroPack, EllipsoidWholeTrimAndMesh) {
  using emdem::test::temp_file;
  const Psd psd = read_psd_csv(kPsd);
  VoroPackOptions opt;
  opt.trim = VoroPackOptions::Trim::Whole;
  const Shell el = Shell::ellipsoid({1.4e-3, 1.0e-3, 0.6e-3});
  const VoroPackResult a = voro_pack(el, psd, 3, opt);
  ASSERT_GT(a.fragments.size(), 50u);
  for (const auto& f : a.fragments) EXPECT_GE(el.clearance(f.x), f.r * (1 - 1e-12));
  expect_no_overlaps(a.fragments);
  const Shell box = Shell::parse("stl:" + temp_file("pack_box2.stl", emdem::test::box_stl(0, 0.8)), 1e-3);
  opt.trim = VoroPackOptions::Trim::Centre;
  const VoroPackResult b = voro_pack(box, psd, 3, opt);
  ASSERT_GT(b.fragments.size(), 50u);
  for (const auto& f : b.fragments) EXPECT_TRUE(box.inside(f.x));
  expect_no_overlaps(b.fragments);
  EXPECT_GE(b.r2, 0.9);
}

// Every export format is written, and the emdem CSV and LAMMPS data file read back (by
// emdem's own readers) to the same spheres.
TEST(VoroPack, ExportsReadBack) {
  const std::vector<Fragment> f{{{1e-4, -2e-4, 3e-5}, 5e-5}, {{-1e-4, 2e-4, 0}, 7e-5}};
  const std::string out = ::testing::TempDir() + "/pack_export.csv";
  for (const auto& fmt : cluster_formats()) write_cluster(cluster_file_for(out, fmt), fmt, f, 2650, "test");
  const auto back = read_cluster_csv(out, 1.0);
  ASSERT_EQ(back.size(), 2u);
  EXPECT_NEAR(back[1].r, 7e-5, 1e-14);
  EXPECT_NEAR(back[0].x.y, -2e-4, 1e-13);
  const auto lmp = read_lammps_data(cluster_file_for(out, "lammps"));
  ASSERT_EQ(lmp.size(), 2u);
  EXPECT_NEAR(lmp[0].radius, 5e-5, 1e-14);
  EXPECT_NEAR(lmp[1].x.y, 2e-4, 1e-13);
  const std::pair<std::string, std::string> expect[] = {
      {"edem", "-0.0001,0.0002,0,7e-05"}, {"pfc3d", "radius 7e-05 position (-0.0001,0.0002,0)"},
      {"yade", "((-0.0001, 0.0002, 0), 7e-05)"}, {"lammps-mol", "Diameters\n\n1 0.0001\n2 0.00014"}};
  for (const auto& [fmt, text] : expect) {
    std::ifstream in(cluster_file_for(out, fmt));
    std::string all((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    EXPECT_NE(all.find(text), std::string::npos) << fmt << ":\n" << all;
  }
  EXPECT_THROW(cluster_file_for(out, "abaqus"), Error);
}
