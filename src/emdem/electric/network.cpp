#include "emdem/electric/network.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <numeric>
#include <unordered_map>

#include "emdem/core/intrinsics.hpp"
EMDEM_INTRINSICS_BEGIN  // Eigen's reductions inline them
#include <Eigen/IterativeLinearSolvers>
#include <Eigen/SparseCholesky>
EMDEM_INTRINSICS_END
#include <fmt/format.h>

#include "emdem/core/error.hpp"
#include "emdem/core/union_find.hpp"
#include "emdem/electric/resistance.hpp"
#include "emdem/util/files.hpp"

namespace emdem {


NetworkResult Network::solve(const World& w, const ContactView& st) {
  const auto across_insulated = [&](const Vec3& raw, const Vec3& dx) {
    for (int a = 0; a < 3; ++a)
      if (s_.insulate_across[a] && raw[a] != dx[a]) return true;
    return false;
  };
  const Particles& p = w.p;
  const std::size_t n = p.size();
  const MaterialTable& mt = w.materials;
  NetworkResult res;
  res.solved = true;
  res.potential.assign(n, 0.0);
  res.particle_current.assign(n, 0.0);
  res.electroactive.assign(n, 0);

  // electrode membership of particle sets: 0 none, 1 source, 2 sink
  std::vector<std::uint8_t> fixed(n, 0);
  for (int e = 0; e < 2; ++e) {
    const Electrode& el = e == 0 ? s_.source : s_.sink;
    if (el.wall >= 0) continue;
    for (std::size_t i = 0; i < n; ++i)
      if (el.contains(p.x[i], p.r[i], w.domain)) {
        if (fixed[i] != 0)
          throw Error("electric", "particle " + std::to_string(p.id[i]) + " lies in both electrode sets",
                      "make the source and sink regions disjoint");
        fixed[i] = static_cast<std::uint8_t>(e + 1);
      }
  }

  // branches from touching contacts
  // conductance of every touching pair, in parallel; then compacted in pair order
  const std::size_t np = st.pairs.size();
  g_pair_.resize(np);
#pragma omp parallel for schedule(static)
  for (std::size_t k = 0; k < np; ++k) {
    const double fn = st.pair_fn[k];
    if (fn <= 0) {
      g_pair_[k] = 0;
      continue;
    }
    const std::uint32_t i = st.pairs.i[k], j = st.pairs.j[k];
    const Vec3 raw = p.x[i] - p.x[j], dx = w.domain.min_image(raw);
    if (across_insulated(raw, dx)) {  // a branch through an insulating face of the cell
      g_pair_[k] = 0;
      continue;
    }
    const double L = norm(dx);
    const double R = branch_resistance_pp(mt[p.mat[i]].resistivity, mt[p.mat[j]].resistivity, p.r[i], p.r[j], L, fn,
                                          mt.pair(p.mat[i], p.mat[j]).e_star);
    g_pair_[k] = 1.0 / R;
  }
  res.branches.reserve(np / 2 + st.walls.size());
  for (std::size_t k = 0; k < np; ++k) {
    if (g_pair_[k] <= 0) continue;
    const std::uint32_t i = st.pairs.i[k], j = st.pairs.j[k];
    const Vec3 dx = w.domain.min_image(p.x[i] - p.x[j]);
    res.branches.push_back({i, static_cast<std::int64_t>(j), g_pair_[k], st.pair_fn[k], p.x[i], p.x[i] - dx});
  }
  for (std::size_t i = 0; i < n; ++i)
    for (std::uint32_t q = st.walls.row[i]; q < st.walls.row[i + 1]; ++q) {
      const double fn = st.walls.fn[q];
      if (fn <= 0) continue;
      const int wall = st.walls.wall[q];
      const int e = wall == s_.source.wall ? 0 : (wall == s_.sink.wall ? 1 : -1);
      if (e < 0) continue;  // walls other than the electrodes insulate
      const int wm = w.walls[wall].material;
      const double e_star = mt.pair(p.mat[i], wm).e_star;
      // overlap from the Hertz law the force came from: fn = 4/3 E* sqrt(r) delta^1.5
      const double delta = std::pow(3.0 * fn / (4.0 * e_star * std::sqrt(p.r[i])), 2.0 / 3.0);
      const double R = branch_resistance_pw(mt[p.mat[i]].resistivity, mt[wm].resistivity, p.r[i], delta, fn, e_star);
      res.branches.push_back({static_cast<std::uint32_t>(i), -1 - e, 1.0 / R, fn, p.x[i], st.walls.point[q]});
    }

  // connectivity: node n is the source, n + 1 the sink
  UnionFind uf(n + 2);
  auto node_of = [&](std::int64_t b) { return b >= 0 ? static_cast<std::uint32_t>(b) : static_cast<std::uint32_t>(n + (-1 - b)); };
  for (std::size_t i = 0; i < n; ++i)
    if (fixed[i]) uf.unite(static_cast<std::uint32_t>(i), static_cast<std::uint32_t>(n + fixed[i] - 1));
  for (const Branch& b : res.branches) uf.unite(b.a, node_of(b.b));
  const std::uint32_t root = uf.find(static_cast<std::uint32_t>(n));
  res.open = root != uf.find(static_cast<std::uint32_t>(n + 1));
  node_id_.clear();
  triplets_.clear();
  rhs_.clear();
  if (res.open) {
    res.resistance = std::numeric_limits<double>::infinity();
    res.current = s_.mode == ElectricSettings::Mode::Voltage ? 0.0 : s_.value;
    res.voltage = s_.mode == ElectricSettings::Mode::Voltage ? s_.value : std::numeric_limits<double>::infinity();
    return res;
  }

  // unknowns: active particles not held by an electrode
  std::vector<std::int32_t> unknown(n, -1);
  std::vector<double> known(n + 2, 0.0);  // unit-voltage solve: source 1 V, sink 0 V
  known[n] = 1.0;
  for (std::size_t i = 0; i < n; ++i) {
    if (uf.find(static_cast<std::uint32_t>(i)) != root) continue;
    ++res.active;
    if (fixed[i]) {
      known[i] = fixed[i] == 1 ? 1.0 : 0.0;
      continue;
    }
    unknown[i] = static_cast<std::int32_t>(node_id_.size());
    node_id_.push_back(p.id[i]);
  }
  const std::size_t m = node_id_.size();
  std::vector<double> diag(m, 0.0);
  rhs_.assign(m, 0.0);
  auto add_branch = [&](std::uint32_t a, std::uint32_t b, double g) {
    const std::int32_t ua = a < n ? unknown[a] : -1, ub = b < n ? unknown[b] : -1;
    if (ua >= 0) {
      diag[ua] += g;
      if (ub >= 0) triplets_.emplace_back(ua, ub, -g);
      else rhs_[ua] += g * known[b];
    }
    if (ub >= 0) {
      diag[ub] += g;
      if (ua >= 0) triplets_.emplace_back(ub, ua, -g);
      else rhs_[ub] += g * known[a];
    }
  };
  for (const Branch& b : res.branches)
    if (uf.find(b.a) == root) add_branch(b.a, node_of(b.b), b.conductance);
  for (std::size_t k = 0; k < m; ++k) triplets_.emplace_back(static_cast<int>(k), static_cast<int>(k), diag[k]);

  // symmetric diagonal scaling: unit diagonal whatever the conductance contrast
  std::vector<double> scale(m);
  for (std::size_t k = 0; k < m; ++k) scale[k] = 1.0 / std::sqrt(diag[k]);
  Eigen::SparseMatrix<double> K(static_cast<Eigen::Index>(m), static_cast<Eigen::Index>(m));
  {
    std::vector<Eigen::Triplet<double>> t;
    t.reserve(triplets_.size());
    for (const auto& [a, b, g] : triplets_) t.emplace_back(a, b, g * scale[a] * scale[b]);
    K.setFromTriplets(t.begin(), t.end());
  }
  Eigen::VectorXd bvec(static_cast<Eigen::Index>(m)), y = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(m));
  for (std::size_t k = 0; k < m; ++k) bvec[k] = rhs_[k] * scale[k];
  // potentials are refined in extended precision: in a network with 14 decades of contrast the
  // currents of the most conductive branches are small differences of potentials near 1 V
  std::vector<long double> Vx(m, 0.0L);
  if (m > 0) {
    Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> ldlt;  // AMD ordering
    Eigen::ConjugateGradient<Eigen::SparseMatrix<double>, Eigen::Lower | Eigen::Upper, Eigen::IncompleteCholesky<double>> cg;
    const bool direct = s_.solver == ElectricSettings::Solver::Direct;
    if (direct) {
      ldlt.compute(K);
      if (ldlt.info() != Eigen::Success)
        throw Error("electric", "factorisation of the conductance matrix failed", "report this case");
    } else {
      cg.setTolerance(s_.tolerance);
      cg.setMaxIterations(static_cast<Eigen::Index>(10 * m + 100));
      cg.compute(K);
    }
    auto solve_scaled = [&](const Eigen::VectorXd& rhs, const Eigen::VectorXd& guess) -> Eigen::VectorXd {
      if (direct) return ldlt.solve(rhs);
      Eigen::VectorXd out = cg.solveWithGuess(rhs, guess);
      res.iterations += static_cast<int>(cg.iterations());
      if (cg.info() != Eigen::Success)
        throw Error("electric", fmt::format("CG did not converge in {} iterations (residual {:.3g})", cg.iterations(), cg.error()),
                    "use solver = \"direct\" or a looser tolerance");
      return out;
    };
    Eigen::VectorXd guess = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(m));
    if (!direct && !last_ids_.empty()) {  // warm start from the previous potentials, matched by particle id
      std::unordered_map<std::int64_t, double> prev;
      for (std::size_t k = 0; k < last_ids_.size(); ++k) prev[last_ids_[k]] = last_solution_[k];
      for (std::size_t k = 0; k < m; ++k) {
        auto it = prev.find(node_id_[k]);
        if (it != prev.end()) guess[k] = it->second / scale[k];
      }
    }
    y = solve_scaled(bvec, guess);
    for (std::size_t k = 0; k < m; ++k) Vx[k] = static_cast<long double>(y[k]) * scale[k];
    // iterative refinement: the residual is Kirchhoff's law evaluated branch by branch in
    // extended precision (an assembled diagonal would already have lost the smallest
    // conductances next to the largest), corrected with the same factorisation
    auto potential = [&](std::uint32_t node) -> long double {
      if (node < n && unknown[node] >= 0) return Vx[unknown[node]];
      return node < n ? known[node] : (node == n ? 1.0L : 0.0L);
    };
    Eigen::VectorXd resid(static_cast<Eigen::Index>(m));
    const double bnorm = bvec.cwiseAbs().maxCoeff();
    double rnorm = 0;
    // refinement pays only where conductances span more decades than double precision resolves
    double gmin = std::numeric_limits<double>::infinity(), gmax = 0;
    for (const Branch& b : res.branches) {
      gmin = std::min(gmin, b.conductance);
      gmax = std::max(gmax, b.conductance);
    }
    const int passes = gmax > 1e6 * gmin ? 4 : 1;
    for (int pass = 0; pass < passes; ++pass) {
      std::vector<long double> rr(m, 0.0L);
      for (const Branch& b : res.branches) {
        if (uf.find(b.a) != root) continue;
        const std::uint32_t nb = node_of(b.b);
        const long double i_ab = b.conductance * (potential(b.a) - potential(nb));
        if (unknown[b.a] >= 0) rr[unknown[b.a]] -= i_ab;
        if (nb < n && unknown[nb] >= 0) rr[unknown[nb]] += i_ab;
      }
      for (std::size_t k = 0; k < m; ++k) resid[k] = static_cast<double>(rr[k]) * scale[k];
      rnorm = resid.cwiseAbs().maxCoeff();
      if (pass == passes - 1 || rnorm <= 1e-19 * bnorm) break;
      const Eigen::VectorXd dy = solve_scaled(resid, Eigen::VectorXd::Zero(static_cast<Eigen::Index>(m)));
      for (std::size_t k = 0; k < m; ++k) Vx[k] += static_cast<long double>(dy[k]) * scale[k];
    }
    res.residual = bnorm > 0 ? rnorm / bnorm : 0.0;
    if (!(res.residual < 1e-9))
      throw Error("electric", fmt::format("network solve residual {:.3g} too large", res.residual),
                  direct ? "report this case" : "use solver = \"direct\" or a tighter tolerance");
  }
  std::vector<double> V(n + 2, 0.0);
  std::vector<long double> VL(n + 2, 0.0L);
  for (std::size_t i = 0; i < n; ++i) VL[i] = unknown[i] >= 0 ? Vx[unknown[i]] : known[i];
  VL[n] = 1.0L;
  for (std::size_t i = 0; i < n; ++i) V[i] = static_cast<double>(VL[i]);
  V[n] = 1.0;
  V[n + 1] = 0.0;
  last_ids_ = node_id_;
  last_solution_.assign(m, 0.0);
  for (std::size_t k = 0; k < m; ++k) last_solution_[k] = static_cast<double>(Vx[k]);

  // currents of the unit solve. The resistance comes from the dissipated power, R = (1 V)^2 / P
  // with P = sum G dV^2: a branch with a tiny potential drop (where dV suffers cancellation)
  // contributes only in proportion to that drop, so R stays accurate at any contrast.
  std::vector<double> net(n + 2, 0.0), through(n + 2, 0.0);  // per node: sum of leaving currents, of |I|
  long double power = 0;
  for (Branch& b : res.branches) {
    if (uf.find(b.a) != root) continue;
    const std::uint32_t nb = node_of(b.b);
    const long double dv = VL[b.a] - VL[nb];
    b.current = static_cast<double>(b.conductance * dv);
    power += b.conductance * dv * dv;
    net[b.a] += b.current;
    net[nb] -= b.current;
    through[b.a] += std::fabs(b.current);
    through[nb] += std::fabs(b.current);
  }
  double i_source = net[n], i_sink = -net[n + 1];
  for (std::size_t i = 0; i < n; ++i) {
    if (fixed[i] == 1) i_source += net[i];
    if (fixed[i] == 2) i_sink -= net[i];
  }
  if (!(power > 0)) throw Error("electric", "no power is dissipated in a connected network", "report this case");
  res.resistance = static_cast<double>(1.0L / power);
  res.current_in = i_source * 1.0;
  res.current_out = i_sink * 1.0;
  // worst current imbalance at a free node, as a fraction of the current through the network
  // (per node |sum I| / sum |I| would flag dead-end particles, whose only branch carries
  // round-off)
  for (std::size_t i = 0; i < n; ++i)
    if (unknown[i] >= 0) res.kirchhoff_error = std::max(res.kirchhoff_error, std::fabs(net[i]) / std::fabs(i_source));

  // scale the unit solution to the imposed condition
  const double s = s_.mode == ElectricSettings::Mode::Voltage ? s_.value : s_.value * res.resistance;
  res.voltage = s;
  res.current = s / res.resistance;
  for (std::size_t i = 0; i < n; ++i) {
    res.potential[i] = uf.find(static_cast<std::uint32_t>(i)) == root ? V[i] * s : 0.0;
    res.particle_current[i] = 0.5 * through[i] * s;
    res.electroactive[i] = res.particle_current[i] > 1e-9 * res.current ? 1 : 0;
  }
  for (Branch& b : res.branches) b.current *= s;
  res.current_in *= s;
  res.current_out *= s;
  return res;
}

void Network::export_system(const std::string& dir) const {
  namespace fs = std::filesystem;
  fs::create_directories(dir);
  std::string a = "%%MatrixMarket matrix coordinate real symmetric\n% emdem reduced conductance matrix K (S), lower triangle\n";
  std::size_t lower = 0;
  for (const auto& [r, c, g] : triplets_) lower += r >= c;
  a += fmt::format("{} {} {}\n", node_id_.size(), node_id_.size(), lower);
  // duplicates (several branches between one pair of nodes) are summed by Matrix Market readers
  for (const auto& [r, c, g] : triplets_)
    if (r >= c) a += fmt::format("{} {} {:.17g}\n", r + 1, c + 1, g);
  atomic_write((fs::path(dir) / "conductance.mtx").string(), a);
  std::string b = "%%MatrixMarket matrix array real general\n% right-hand side for a 1 V source, 0 V sink (A)\n";
  b += fmt::format("{} 1\n", rhs_.size());
  for (double v : rhs_) b += fmt::format("{:.17g}\n", v);
  atomic_write((fs::path(dir) / "rhs.mtx").string(), b);
  std::string ids = "row,particle_id\n";
  for (std::size_t k = 0; k < node_id_.size(); ++k) ids += fmt::format("{},{}\n", k + 1, node_id_[k]);
  atomic_write((fs::path(dir) / "nodes.csv").string(), ids);
}

const std::vector<double>& bs1377_sieves() {
  static const std::vector<double> s = {63e-6,  75e-6,  150e-6, 212e-6, 300e-6, 425e-6, 600e-6,
                                        1.18e-3, 2e-3,  3.35e-3, 5e-3,  6.3e-3, 10e-3,  14e-3,
                                        20e-3,  28e-3,  37.5e-3, 50e-3, 63e-3,  75e-3};
  return s;
}

std::string electroactivity_csv(const World& w, const NetworkResult& r) {
  const auto& sv = bs1377_sieves();
  std::vector<std::size_t> all(sv.size() + 1, 0), act(sv.size() + 1, 0);
  for (std::size_t i = 0; i < w.p.size(); ++i) {
    const double d = 2 * w.p.r[i];
    const std::size_t c = static_cast<std::size_t>(std::upper_bound(sv.begin(), sv.end(), d) - sv.begin());
    ++all[c];
    act[c] += i < r.electroactive.size() && r.electroactive[i];
  }
  std::string s = "lower_aperture_m,upper_aperture_m,fragments,electroactive,electroactivity_index\n";
  for (std::size_t c = 0; c <= sv.size(); ++c) {
    if (all[c] == 0) continue;
    const double lo = c == 0 ? 0.0 : sv[c - 1];
    const double hi = c == sv.size() ? std::numeric_limits<double>::infinity() : sv[c];
    s += fmt::format("{:.6g},{:.6g},{},{},{:.6g}\n", lo, hi, all[c], act[c], static_cast<double>(act[c]) / all[c]);
  }
  return s;
}

}  // namespace emdem
