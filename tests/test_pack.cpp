// Voro-Pack building blocks (thesis ch. 3.6.2): Chebyshev centre, size distribution fit.
#include <gtest/gtest.h>

#include <cmath>

#include "emdem/core/error.hpp"
#include "emdem/core/rng.hpp"
#include "emdem/pack/chebyshev.hpp"
#include "emdem/pack/psd.hpp"
#include "helpers.hpp"

using namespace emdem;

TEST(Chebyshev, CubeGivesHalfItsSide) {
  const double L = 2.0;
  std::vector<HalfSpace> cube;
  for (int a = 0; a < 3; ++a) {
    Vec3 n;
    n[a] = 1;
    cube.push_back({n, 1.0 + L});   // x_a <= 1 + L
    cube.push_back({-n, -1.0});     // x_a >= 1
  }
  const Sphere s = chebyshev_centre(cube);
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
    // close it with a box so it is bounded
    for (int a = 0; a < 3; ++a) {
      Vec3 n;
      n[a] = 1;
      f.push_back({n, 1.5});
      f.push_back({-n, 1.5});
    }
    const Sphere s = chebyshev_centre(f);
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
}

// Step 1: a lognormal-like distribution over one decade (50-500 um), sampled to the volume of
// a 1 mm grain: the produced volume distribution fits the target with R^2 >= 0.99, and the
// total volume is within one largest sphere of the target. Same seed, same sizes.
TEST(Psd, SampledDiametersFollowTheTarget) {
  Psd psd;
  const double sizes_um[] = {50, 75, 100, 150, 200, 300, 400, 500};
  const double passing[] = {2, 8, 20, 45, 65, 88, 97, 100};
  for (int k = 0; k < 8; ++k) {
    psd.size.push_back(sizes_um[k] * 1e-6);
    psd.passing.push_back(passing[k]);
  }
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
  std::printf("%zu fragments, R^2 = %.4f, RMSE = %.2f %%\n", d.size(), r_squared(produced, psd.passing),
              rmse(produced, psd.passing));
}
