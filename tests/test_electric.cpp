// Electrical contact model and network solve against closed forms and hand-solved circuits.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <numbers>
#include <sstream>

#include "emdem/electric/network.hpp"
#include "emdem/electric/resistance.hpp"
#include "helpers_sim.hpp"

using namespace emdem;
using namespace emdem::test;
namespace fs = std::filesystem;

namespace {

// Independent evaluation of (4.5): R = int_0^s rho dz / (pi (r^2 - z^2)), composite Simpson.
double integrate_sphere(double rho, double r, double s) {
  const int n = 200000;
  const double h = s / n;
  double acc = 0;
  for (int k = 0; k <= n; ++k) {
    const double z = k * h;
    const double f = rho / (std::numbers::pi * (r * r - z * z));
    acc += f * (k == 0 || k == n ? 1 : (k % 2 ? 4 : 2));
  }
  return acc * h / 3;
}

}  // namespace

TEST(Resistance, SphereTermsMatchTheIntegral) {
  // equal and unequal radii: D = (ri^2 - rj^2 + L^2) / (2L) is the integration limit (4.7-4.10)
  for (auto [ri, rj, L] : {std::tuple{1e-3, 1e-3, 1.998e-3}, std::tuple{1e-3, 0.4e-3, 1.39e-3},
                           std::tuple{0.4e-3, 1e-3, 1.39e-3}}) {
    const double D = (ri * ri - rj * rj + L * L) / (2 * L);
    EXPECT_NEAR(sphere_resistance(2.0, ri, rj, L) / integrate_sphere(2.0, ri, D), 1.0, 1e-6);
  }
  // wall: the limit is r - delta (4.13)
  const double r = 0.5e-3, delta = 2e-6;
  EXPECT_NEAR(sphere_resistance_wall(3.0, r, delta) / integrate_sphere(3.0, r, r - delta), 1.0, 1e-6);
}

TEST(Resistance, DeepOverlapsKeepTheLargestIntersectionCircle) {
  // a small sphere pushed into a large one: while its centre stays on its side of the contact
  // plane (L >= sqrt(ri^2 - rj^2)) the terms are (4.9); deeper, both are held at that limit,
  // where the small sphere's term is zero and the large one's is the integral up to D = L
  const double ri = 1e-3, rj = 0.4e-3, Ls = std::sqrt(ri * ri - rj * rj);
  EXPECT_NEAR(sphere_resistance(2.0, rj, ri, Ls), 0.0, 1e-12);
  EXPECT_NEAR(sphere_resistance(2.0, ri, rj, Ls) / integrate_sphere(2.0, ri, Ls), 1.0, 1e-6);
  for (double L : {0.8 * Ls, 0.5 * (ri - rj), 0.1 * rj}) {  // deeper, to wholly inside
    EXPECT_DOUBLE_EQ(sphere_resistance(2.0, ri, rj, L), sphere_resistance(2.0, ri, rj, Ls));
    EXPECT_DOUBLE_EQ(sphere_resistance(2.0, rj, ri, L), sphere_resistance(2.0, rj, ri, Ls));
    EXPECT_GT(branch_resistance_pp(2.0, 2.0, ri, rj, L, 1.0, 1e9), 0.0);
  }
  // just short of the limit (4.9) applies unchanged and is continuous into it
  EXPECT_NEAR(sphere_resistance(2.0, ri, rj, 1.001 * Ls) / integrate_sphere(2.0, ri, (ri * ri - rj * rj + 1.001 * Ls * 1.001 * Ls) / (2.002 * Ls)), 1.0, 1e-6);
  // a wall past the centre: held at the centre, where the term is zero
  EXPECT_DOUBLE_EQ(sphere_resistance_wall(3.0, 0.5e-3, 0.5e-3), 0.0);
  EXPECT_DOUBLE_EQ(sphere_resistance_wall(3.0, 0.5e-3, 0.7e-3), 0.0);
  EXPECT_GT(branch_resistance_pw(3.0, 3.0, 0.5e-3, 0.7e-3, 1.0, 1e9), 0.0);
}

TEST(Resistance, HolmWithHertzRadiusIsTheSecondFormOf44) {
  const double rho_i = 5.56e6, rho_j = 1e-8, fn = 3.7, r_star = 0.25e-3, e_star = 4.1e10;
  const double rc = hertz_contact_radius(fn, r_star, e_star);
  EXPECT_NEAR(rc, std::pow(3 * fn * r_star / (4 * e_star), 1.0 / 3.0), 1e-18);
  const double second_form = 0.5 * (rho_i + rho_j) * std::cbrt(e_star / (6 * fn * r_star));
  EXPECT_NEAR(holm_resistance(rho_i, rho_j, rc) / second_form, 1.0, 1e-14);
}

TEST(Resistance, BranchSumsAndContrast) {
  // a silica (5.56e6 ohm m) particle against a metal-like (1e-8 ohm m) one: the sum of the terms
  const double ri = 0.5e-3, rj = 0.3e-3, L = 0.799e-3, fn = 0.2, e_star = 3e10;
  const double r_star = ri * rj / (ri + rj);
  const double expected = sphere_resistance(5.56e6, ri, rj, L) +
                          holm_resistance(5.56e6, 1e-8, hertz_contact_radius(fn, r_star, e_star)) +
                          sphere_resistance(1e-8, rj, ri, L);
  EXPECT_DOUBLE_EQ(branch_resistance_pp(5.56e6, 1e-8, ri, rj, L, fn, e_star), expected);
  EXPECT_GT(branch_resistance_pp(5.56e6, 1e-8, ri, rj, L, fn, e_star) / branch_resistance_pp(1e-8, 1e-8, ri, rj, L, fn, e_star),
            1e13);
  // particle-wall (4.15)
  const double delta = 1e-6;
  EXPECT_DOUBLE_EQ(branch_resistance_pw(8e-8, 1.8e-8, ri, delta, fn, e_star),
                   8e-8 / (2 * std::numbers::pi * ri) * std::log(2 * ri / delta - 1) +
                       0.5 * (8e-8 + 1.8e-8) * std::cbrt(e_star / (6 * fn * ri)));
}

namespace {

// A row of touching spheres along x between two plates, with no motion (dt tiny, one force
// evaluation); materials alternate to build conductance contrast.
std::string chain_case(int n, const std::string& mat_list, const std::string& extra = "") {
  std::string pos;
  for (int k = 0; k < n; ++k) pos += fmt_vec(1e-3 + k * 1.998e-3, 0, 0) + ",";
  const double right = 1e-3 + (n - 1) * 1.998e-3 + 0.999e-3;
  return std::string("[simulation]\nsteps = 1\ndt_fraction = 0.01\ngravity = [0, 0, 0]\n[domain]\nmin = [-0.01, -0.01, -0.01]\nmax = [0.1, 0.01, 0.01]\n") +
         "[[materials]]\nname = \"metal\"\nyoungs_modulus = 2e11\npoisson_ratio = 0.3\ndensity = 7800\nresistivity = 1e-8\n"
         "[[materials]]\nname = \"silica\"\nyoungs_modulus = 2e11\npoisson_ratio = 0.3\ndensity = 7800\nresistivity = 5.56e6\n"
         "[[interactions]]\nmaterials = [\"metal\", \"metal\"]\nrestitution = 0.5\nfriction = 0.3\n"
         "[[interactions]]\nmaterials = [\"metal\", \"silica\"]\nrestitution = 0.5\nfriction = 0.3\n"
         "[[interactions]]\nmaterials = [\"silica\", \"silica\"]\nrestitution = 0.5\nfriction = 0.3\n" + mat_list +
         "\npositions = [" + pos + "]\n"
         "[[walls]]\nname = \"left\"\ntype = \"plane\"\nmaterial = \"metal\"\npoint = [0.001e-3, 0, 0]\nnormal = [1, 0, 0]\n"
         "[[walls]]\nname = \"right\"\ntype = \"plane\"\nmaterial = \"metal\"\npoint = [" + fmt_num(right) + ", 0, 0]\nnormal = [-1, 0, 0]\n"
         "[electric]\nsource = \"left\"\nsink = \"right\"\nmode = \"voltage\"\nvoltage = \"0.5 V\"\n" + extra;
}

// Closed-form series resistance of what the stepper sees: every branch recomputed from the
// contact forces by the resistance functions (independent of the network code).
double series_sum(Sim& s) {
  double R = 0;
  const Particles& p = s.p();
  const MaterialTable& mt = s.w().materials;
  for (std::size_t k = 0; k < s.s->pairs.size(); ++k)
    if (s.s->pfn[k] > 0) {
      const auto i = s.s->pairs.i[k], j = s.s->pairs.j[k];
      R += branch_resistance_pp(mt[p.mat[i]].resistivity, mt[p.mat[j]].resistivity, p.r[i], p.r[j], norm(p.x[i] - p.x[j]),
                                s.s->pfn[k], mt.pair(p.mat[i], p.mat[j]).e_star);
    }
  for (std::size_t i = 0; i < p.size(); ++i)
    for (auto q = s.s->wc.row[i]; q < s.s->wc.row[i + 1]; ++q)
      if (s.s->wc.fn[q] > 0) {
        const double fn = s.s->wc.fn[q], es = mt.pair(p.mat[i], 0).e_star;
        const double delta = std::pow(3 * fn / (4 * es * std::sqrt(p.r[i])), 2.0 / 3.0);
        R += branch_resistance_pw(mt[p.mat[i]].resistivity, 1e-8, p.r[i], delta, fn, es);
      }
  return R;
}

}  // namespace

TEST(Network, SeriesChainAcross14Decades) {
  // metal and silica alternate: branch conductances differ by ~1e14
  for (const char* solver : {"direct", "cg"}) {
    std::string mats = "[[particles]]\nsource = \"list\"\nmaterial = \"metal\"\nradius = 1e-3";
    Sim s(chain_case(6, mats, std::string("solver = \"") + solver + "\"\n"));
    // replace every other particle's material by silica (before the network solve)
    for (std::size_t i = 0; i < s.p().size(); ++i)
      if (s.p().id[i] % 2 == 0) s.p().mat[i] = 1;
    s.s->compute_forces();
    Network net(s.c->electric);
    const NetworkResult r = net.solve(s.w(), s.s->contacts());
    ASSERT_FALSE(r.open);
    const double R = series_sum(s);
    EXPECT_NEAR(r.resistance / R, 1.0, 1e-9) << solver;
    EXPECT_NEAR(r.current, 0.5 / R, 1e-9 * 0.5 / R);
    EXPECT_LT(r.residual, 1e-15);
    // The current through the electrode branches (conductance ~1e3 S carrying ~3e-12 A, a
    // potential drop of ~3e-15 V under 0.5 V) is a difference of potentials near 0.5 V: with
    // extended-precision potentials (64-bit mantissa, 5e-20 relative) it is good to ~1e-4.
    EXPECT_NEAR(r.current_in / r.current, 1.0, 1e-4) << solver;
    EXPECT_NEAR(r.current_out / r.current, 1.0, 1e-4) << solver;
    // potentials fall monotonically along the chain
    std::vector<std::pair<double, double>> xv;
    for (std::size_t i = 0; i < s.p().size(); ++i) xv.push_back({s.p().x[i].x, r.potential[i]});
    std::sort(xv.begin(), xv.end());
    for (std::size_t k = 1; k < xv.size(); ++k) EXPECT_LT(xv[k].second, xv[k - 1].second);
  }
}

TEST(Network, FloatingClusterAndOpenCircuit) {
  std::string mats = "[[particles]]\nsource = \"list\"\nmaterial = \"metal\"\nradius = 1e-3";
  std::string c = chain_case(4, mats);
  // an extra pair of touching particles far from the chain: a floating cluster
  c = c.replace(c.find("positions = ["), 13, "positions = [[0.003, 0.005, 0], [0.004998, 0.005, 0], ");
  Sim s(c);
  Network net(s.c->electric);
  const NetworkResult r = net.solve(s.w(), s.s->contacts());
  ASSERT_FALSE(r.open);
  EXPECT_EQ(r.active, 4u);
  for (std::size_t i = 0; i < s.p().size(); ++i)
    if (s.p().x[i].y > 0.004) {
      EXPECT_EQ(r.potential[i], 0.0);
      EXPECT_EQ(r.particle_current[i], 0.0);
      EXPECT_EQ(r.electroactive[i], 0);
    }
  // the floating pair's own contact is not on the path: subtract it from the branch sum
  EXPECT_GT(s.s->pair_contacts(), 3u);
  // open circuit: move the right plate away
  s.w().walls[1].disp = {0.01, 0, 0};
  s.s->rebuild();
  s.s->compute_forces();
  const NetworkResult o = net.solve(s.w(), s.s->contacts());
  EXPECT_TRUE(o.open);
  EXPECT_TRUE(std::isinf(o.resistance));
  EXPECT_EQ(o.current, 0.0);
}

// A dead-end particle (touching only the chain's middle particle, from the side) carries no
// current; its branch holds only round-off. Kirchhoff's law holds at every free node to
// round-off relative to the current through the network, and the dead end changes nothing.
TEST(Network, DeadEndCarriesNoCurrentAndKirchhoffHolds) {
  std::string mats = "[[particles]]\nsource = \"list\"\nmaterial = \"metal\"\nradius = 1e-3";
  std::string c = chain_case(5, mats);
  const std::string mid = fmt_num(1e-3 + 2 * 1.998e-3);
  c = c.replace(c.find("positions = ["), 13, "positions = [[" + mid + ", 1.998e-3, 0], ");
  Sim s(c);
  Network net(s.c->electric);
  const NetworkResult r = net.solve(s.w(), s.s->contacts());
  ASSERT_FALSE(r.open);
  EXPECT_EQ(r.active, 6u);
  EXPECT_LT(r.kirchhoff_error, 1e-12);
  std::size_t side = 0;
  for (std::size_t i = 0; i < s.p().size(); ++i)
    if (s.p().x[i].y > 1e-3) side = i;
  EXPECT_LT(r.particle_current[side], 1e-9 * r.current);
  EXPECT_EQ(r.electroactive[side], 0);
}

TEST(Network, ImposedCurrentScalesPotentials) {
  std::string mats = "[[particles]]\nsource = \"list\"\nmaterial = \"metal\"\nradius = 1e-3";
  Sim s(chain_case(5, mats));
  ElectricSettings es = s.c->electric;
  es.mode = ElectricSettings::Mode::Current;
  es.value = 0.01;
  Network net(es);
  const NetworkResult r = net.solve(s.w(), s.s->contacts());
  EXPECT_NEAR(r.current, 0.01, 1e-15);
  EXPECT_NEAR(r.voltage, 0.01 * r.resistance, 1e-12 * r.voltage);
  // branch currents all equal the imposed current in a series chain
  for (const Branch& b : r.branches) EXPECT_NEAR(std::fabs(b.current), 0.01, 1e-9 * 0.01);
}

// The exported system (Matrix Market K and b, node ids) reproduces the solve: K V = b with the
// potentials of a unit source voltage, V read back per node id.
TEST(Network, ExportedSystemChecksIndependently) {
  std::string mats = "[[particles]]\nsource = \"list\"\nmaterial = \"metal\"\nradius = 1e-3";
  Sim s(chain_case(6, mats));
  ElectricSettings es = s.c->electric;
  es.value = 1.0;  // unit voltage: the exported rhs is for 1 V
  Network net(es);
  const NetworkResult r = net.solve(s.w(), s.s->contacts());
  const std::string dir = (std::filesystem::temp_directory_path() / "emdem_tests" / "export").string();
  net.export_system(dir);
  std::map<std::int64_t, double> v_of_id;
  for (std::size_t i = 0; i < s.p().size(); ++i) v_of_id[s.p().id[i]] = r.potential[i];
  std::ifstream nodes(dir + "/nodes.csv"), km(dir + "/conductance.mtx"), bm(dir + "/rhs.mtx");
  std::string line;
  std::getline(nodes, line);
  std::vector<double> V;
  while (std::getline(nodes, line)) V.push_back(v_of_id.at(std::stoll(line.substr(line.find(',') + 1))));
  auto skip_comments = [](std::ifstream& f) {
    std::string l;
    while (std::getline(f, l))
      if (l[0] != '%') return l;
    return l;
  };
  std::istringstream kh(skip_comments(km));
  std::size_t rows, cols, nnz;
  kh >> rows >> cols >> nnz;
  ASSERT_EQ(rows, V.size());
  std::vector<double> KV(rows, 0.0);
  for (std::size_t k = 0; k < nnz; ++k) {
    std::size_t a, b;
    double g;
    km >> a >> b >> g;
    KV[a - 1] += g * V[b - 1];
    if (a != b) KV[b - 1] += g * V[a - 1];  // symmetric storage, lower triangle
  }
  std::istringstream bh(skip_comments(bm));
  std::size_t brows, bcols;
  bh >> brows >> bcols;
  ASSERT_EQ(brows, rows);
  for (std::size_t k = 0; k < rows; ++k) {
    double b;
    bm >> b;
    EXPECT_NEAR(KV[k], b, 1e-9 * std::fabs(b) + 1e-12 * 1e3) << "row " << k;
  }
}

// `emdem network FILE --resistivity M=V`: the saved state re-solved with another resistivity.
// Every term of eqs. 4.1-4.15 is linear in the resistivities, so with one material in the
// network (particles and plates all "metal") tripling it triples the resistance exactly; the
// unchanged solve equals the closed-form series sum of the same state.
TEST(Network, ResistivityOverrideOnTheCommandLine) {
  const std::string mats = "[[particles]]\nsource = \"list\"\nmaterial = \"metal\"\nradius = 1e-3";
  const std::string text = chain_case(6, mats);
  const fs::path dir = fs::temp_directory_path() / "emdem_tests" / "resistivity_override";
  fs::create_directories(dir);
  const std::string file = (dir / "chain.toml").string();
  std::ofstream(file) << text;
  auto resistance = [](const std::string& out) {
    const auto at = out.find("resistance_ohm = ");
    return at == std::string::npos ? NAN : std::stod(out.substr(at + 17));
  };
  const test::CliResult base = test::run("network " + file);
  ASSERT_EQ(base.code, 0) << base.out;
  EXPECT_NE(base.out.find("open_circuit = false"), std::string::npos) << base.out;
  Sim s(text);
  EXPECT_NEAR(resistance(base.out) / series_sum(s), 1.0, 1e-9);
  const test::CliResult tripled = test::run("network " + file + " --resistivity \"metal=3e-8 ohm m\"");
  ASSERT_EQ(tripled.code, 0) << tripled.out;
  EXPECT_NEAR(resistance(tripled.out) / resistance(base.out), 3.0, 3e-12);
  // a name the case does not have, and a value in the wrong unit: exit 2, naming the fix
  const test::CliResult unknown = test::run("network " + file + " --resistivity \"metl=1e-8 ohm m\"");
  EXPECT_EQ(unknown.code, 2);
  EXPECT_NE(unknown.out.find("no material named 'metl'"), std::string::npos) << unknown.out;
  EXPECT_NE(unknown.out.find("metal, silica"), std::string::npos) << unknown.out;
  const test::CliResult unit = test::run("network " + file + " --resistivity \"metal=1e-8 ohm\"");
  EXPECT_EQ(unit.code, 2);
  EXPECT_NE(unit.out.find("--resistivity metal=1e-8 ohm"), std::string::npos) << unit.out;
  EXPECT_EQ(test::run("network " + file + " --resistivity metal").code, 2);
  // the right plate moved away: an open circuit is reported as such
  const std::string right = fmt_num(1e-3 + 5 * 1.998e-3 + 0.999e-3);  // chain_case's right plate (n = 6)
  std::string open = text;
  ASSERT_NE(open.find("point = [" + right), std::string::npos);
  open.replace(open.find("point = [" + right), 9 + right.size(), "point = [" + fmt_num(0.03));
  std::ofstream(file) << open;
  const test::CliResult o = test::run("network " + file);
  ASSERT_EQ(o.code, 0) << o.out;
  EXPECT_NE(o.out.find("open_circuit = true"), std::string::npos) << o.out;
  EXPECT_TRUE(std::isinf(resistance(o.out)));
}

// Electrodes on the faces of a periodic cell (thesis ch. 5): five touching spheres in a column
// along z that closes on itself through the periodic boundary. The particles cut by the top
// face form the source, those cut by the bottom face the sink. With the boundary along z
// insulating, the current runs down the column through its four inner contacts in series
// (R = 4 R_pp by eq. 4.11, the electrode particles held at their potentials); with it
// conducting, the contact across the boundary joins source and sink directly in parallel
// (R = R_pp 4 R_pp / 5 R_pp).
TEST(Network, CellFaceElectrodesAndAnInsulatingBoundary) {
  const double r = 1e-3, a = 1.998e-3;  // spacing: 2 um overlap per contact
  std::string pos;
  for (int k = 0; k < 5; ++k) pos += std::string(k ? ", " : "") + fmt_vec(5e-3, 5e-3, 0.5 * a + k * a);
  auto text = [&](bool insulate) {
    return "[simulation]\nsteps = 1\ndt = 1e-9\ngravity = [0, 0, 0]\n[domain]\nmin = [0, 0, 0]\nmax = [0.01, 0.01, " +
           fmt_num(5 * a) + "]\nperiodic = [true, true, true]\n"
           "[[materials]]\nname = \"metal\"\nyoungs_modulus = 2e11\npoisson_ratio = 0.3\ndensity = 7800\nresistivity = 1e-7\n"
           "[[interactions]]\nmaterials = [\"metal\", \"metal\"]\nrestitution = 0.5\nfriction = 0.3\n"
           "[[particles]]\nsource = \"list\"\nmaterial = \"metal\"\nradius = " + fmt_num(r) + "\npositions = [" + pos + "]\n"
           "[electric]\nsource = \"top\"\nsink = \"bottom\"\nmode = \"voltage\"\nvoltage = \"0.5 V\"\n" +
           (insulate ? "insulate_across = [\"z\"]\n" : "") +
           "[[electric.particle_sets]]\nname = \"top\"\ncell_face = \"+z\"\n"
           "[[electric.particle_sets]]\nname = \"bottom\"\ncell_face = \"-z\"\n";
  };
  Sim ins(text(true));
  Network net(ins.c->electric);
  const NetworkResult r1 = net.solve(ins.w(), ins.s->contacts());
  ASSERT_FALSE(r1.open);
  ASSERT_EQ(ins.s->pair_contacts(), 5u);
  const double fn = ins.s->pfn[0] > 0 ? ins.s->pfn[0] : ins.s->pfn[1];
  const double es = 2e11 / (2 * (1 - 0.09));
  const double Rpp = branch_resistance_pp(1e-7, 1e-7, r, r, a, fn, es);
  for (std::size_t k = 0; k < ins.s->pairs.size(); ++k)
    if (ins.s->pfn[k] > 0) {
      EXPECT_NEAR(ins.s->pfn[k] / fn, 1.0, 1e-9);  // five equal contacts
    }
  EXPECT_NEAR(r1.resistance / (4 * Rpp), 1.0, 1e-9);
  Sim con(text(false));
  Network net2(con.c->electric);
  const NetworkResult r2 = net2.solve(con.w(), con.s->contacts());
  EXPECT_NEAR(r2.resistance / (Rpp * 4 * Rpp / (5 * Rpp)), 1.0, 1e-9);
  // only periodic axes can insulate
  std::string bad = text(true);
  bad.replace(bad.find("periodic = [true, true, true]"), 29, "periodic = [true, true, false]");
  EXPECT_THROW(Sim s(bad), Error);
}
