#include "par_network.hpp"

#include <HYPRE.h>
#include <HYPRE_IJ_mv.h>
#include <HYPRE_parcsr_ls.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <string>

#include "emdem/core/error.hpp"
#include "emdem/core/union_find.hpp"

namespace emdem::lmp {

namespace {

int rank_of(MPI_Comm c) {
  int r = 0;
  MPI_Comm_rank(c, &r);
  return r;
}
int size_of(MPI_Comm c) {
  int p = 1;
  MPI_Comm_size(c, &p);
  return p;
}

}  // namespace

void agree(MPI_Comm comm, const std::string& local_error) {
  const int P = size_of(comm), me = rank_of(comm);
  int mine = local_error.empty() ? P : me, first = P;
  MPI_Allreduce(&mine, &first, 1, MPI_INT, MPI_MIN, comm);
  if (first == P) return;
  int len = me == first ? static_cast<int>(local_error.size()) : 0;
  MPI_Bcast(&len, 1, MPI_INT, first, comm);
  std::string msg(static_cast<std::size_t>(len), '\0');
  if (me == first) msg = local_error;
  MPI_Bcast(msg.data(), len, MPI_CHAR, first, comm);
  throw Error("", msg);
}

namespace {

// All-to-all of per-destination buckets of trivially copyable records.
template <class T>
std::vector<std::vector<T>> all_to_all(MPI_Comm comm, const std::vector<std::vector<T>>& out) {
  const int P = size_of(comm);
  std::vector<int> sc(P), rc(P), sd(P, 0), rd(P, 0);
  for (int q = 0; q < P; ++q) sc[q] = static_cast<int>(out[q].size() * sizeof(T));
  MPI_Alltoall(sc.data(), 1, MPI_INT, rc.data(), 1, MPI_INT, comm);
  for (int q = 1; q < P; ++q) {
    sd[q] = sd[q - 1] + sc[q - 1];
    rd[q] = rd[q - 1] + rc[q - 1];
  }
  std::vector<char> sbuf(static_cast<std::size_t>(sd[P - 1] + sc[P - 1])), rbuf(static_cast<std::size_t>(rd[P - 1] + rc[P - 1]));
  for (int q = 0; q < P; ++q)
    if (sc[q]) std::memcpy(sbuf.data() + sd[q], out[q].data(), static_cast<std::size_t>(sc[q]));
  MPI_Alltoallv(sbuf.data(), sc.data(), sd.data(), MPI_BYTE, rbuf.data(), rc.data(), rd.data(), MPI_BYTE, comm);
  std::vector<std::vector<T>> in(P);
  for (int q = 0; q < P; ++q) {
    in[q].resize(static_cast<std::size_t>(rc[q]) / sizeof(T));
    if (rc[q]) std::memcpy(in[q].data(), rbuf.data() + rd[q], static_cast<std::size_t>(rc[q]));
  }
  return in;
}

// The atoms this rank sees at the far end of its branches but does not own ("outside"), and
// for each the rank that owns it and its index there; `values` then copies any per-node array
// of the owners onto them, one all-to-all per call.
class Halo {
 public:
  Halo(MPI_Comm comm, const std::vector<ParNode>& nodes, const std::vector<std::int64_t>& outside) : comm_(comm) {
    const int P = size_of(comm);
    struct Reg {
      std::int64_t tag;
      std::uint32_t index;
    };
    // a directory of tags spread over the ranks by tag: who owns what
    std::vector<std::vector<Reg>> reg(P);
    for (std::size_t i = 0; i < nodes.size(); ++i)
      reg[static_cast<std::size_t>(nodes[i].tag % P)].push_back({nodes[i].tag, static_cast<std::uint32_t>(i)});
    const auto held = all_to_all(comm, reg);
    std::unordered_map<std::int64_t, std::pair<int, std::uint32_t>> dir;
    std::string err;
    for (int q = 0; q < P; ++q)
      for (const Reg& r : held[q])
        if (!dir.emplace(r.tag, std::make_pair(q, r.index)).second && err.empty())
          err = "atom " + std::to_string(r.tag) + " is owned by two ranks";
    agree(comm, err);
    std::vector<std::vector<std::int64_t>> ask(P);
    for (std::int64_t t : outside) ask[static_cast<std::size_t>(t % P)].push_back(t);
    const auto asked = all_to_all(comm, ask);
    struct Owner {
      std::int32_t rank;
      std::uint32_t index;
    };
    std::vector<std::vector<Owner>> answer(P);
    for (int q = 0; q < P; ++q)
      for (std::int64_t t : asked[q]) {
        const auto it = dir.find(t);
        if (it == dir.end()) {
          if (err.empty()) err = "a contact reaches atom " + std::to_string(t) + ", which no rank owns";
          answer[q].push_back({-1, 0});
        } else {
          answer[q].push_back({it->second.first, it->second.second});
        }
      }
    agree(comm, err);
    const auto answered = all_to_all(comm, answer);
    owner_.resize(outside.size());
    index_.resize(outside.size());
    std::vector<std::size_t> next(P, 0);
    for (std::size_t k = 0; k < outside.size(); ++k) {
      const std::size_t home = static_cast<std::size_t>(outside[k] % P);
      const Owner& o = answered[home][next[home]++];
      owner_[k] = o.rank;
      index_[k] = o.index;
    }
    // what each owner sends: the indices its outside copies elsewhere ask for, in their order
    std::vector<std::vector<std::uint32_t>> want(P);
    order_.assign(P, {});
    for (std::size_t k = 0; k < outside.size(); ++k) {
      want[owner_[k]].push_back(index_[k]);
      order_[owner_[k]].push_back(static_cast<std::uint32_t>(k));
    }
    send_ = all_to_all(comm, want);
  }
  int owner(std::size_t k) const { return owner_[k]; }
  std::uint32_t index(std::size_t k) const { return index_[k]; }

  template <class T>
  std::vector<T> values(const std::vector<T>& local) const {
    const int P = size_of(comm_);
    std::vector<std::vector<T>> out(P);
    for (int q = 0; q < P; ++q)
      for (std::uint32_t i : send_[q]) out[q].push_back(local[i]);
    const auto in = all_to_all(comm_, out);
    std::vector<T> v(owner_.size());
    for (int q = 0; q < P; ++q)
      for (std::size_t m = 0; m < order_[q].size(); ++m) v[order_[q][m]] = in[q][m];
    return v;
  }

 private:
  MPI_Comm comm_;
  std::vector<int> owner_;
  std::vector<std::uint32_t> index_;
  std::vector<std::vector<std::uint32_t>> order_;  // per owner: the outside entries it fills, in order
  std::vector<std::vector<std::uint32_t>> send_;   // per rank: the local nodes it wants
};

void hypre_check(HYPRE_Int code, const char* what, std::string& err) {
  if (code != 0 && err.empty()) err = std::string("hypre: ") + what + " failed (code " + std::to_string(code) + ")";
}

}  // namespace

ParResult ParNetwork::solve(const std::vector<ParNode>& nodes, const std::vector<ParBranch>& branches,
                            const ParSettings& s) {
  const int P = size_of(comm_), me = rank_of(comm_);
  const std::size_t nl = nodes.size();
  double clock = MPI_Wtime();
  auto lap = [&]() {
    const double t = MPI_Wtime(), d = t - clock;
    clock = t;
    double slowest = 0;
    MPI_Allreduce(&d, &slowest, 1, MPI_DOUBLE, MPI_MAX, comm_);
    return slowest;
  };
  ParResult res;
  res.potential.assign(nl, 0.0);
  res.particle_current.assign(nl, 0.0);

  // the far ends: local nodes by tag, the outside atoms numbered after them
  std::unordered_map<std::int64_t, std::uint32_t> local;
  local.reserve(nl);
  std::string err;
  for (std::size_t i = 0; i < nl; ++i)
    if (!local.emplace(nodes[i].tag, static_cast<std::uint32_t>(i)).second && err.empty())
      err = "atom " + std::to_string(nodes[i].tag) + " is listed twice on rank " + std::to_string(me);
  agree(comm_, err);
  std::unordered_map<std::int64_t, std::uint32_t> outside_index;
  std::vector<std::int64_t> outside;
  // each branch's far end: kLocal + node, kWall + electrode, or kOutside + outside index
  enum : std::uint8_t { kLocal, kWall, kOutside, kSelf };
  std::vector<std::uint8_t> kind(branches.size());
  std::vector<std::uint32_t> far(branches.size());
  for (std::size_t k = 0; k < branches.size(); ++k) {
    const ParBranch& b = branches[k];
    if (b.tag < 0) {
      kind[k] = kWall;
      far[k] = static_cast<std::uint32_t>(-1 - b.tag);
    } else if (b.tag == nodes[b.a].tag) {
      kind[k] = kSelf;  // a sphere touching its own periodic image carries no current
    } else if (auto it = local.find(b.tag); it != local.end()) {
      kind[k] = kLocal;
      far[k] = it->second;
    } else {
      auto [jt, fresh] = outside_index.emplace(b.tag, static_cast<std::uint32_t>(outside.size()));
      if (fresh) outside.push_back(b.tag);
      kind[k] = kOutside;
      far[k] = jt->second;
    }
  }
  const std::size_t no = outside.size();
  const Halo halo(comm_, nodes, outside);

  // components on this rank: the nodes, the source and sink, the outside atoms
  const std::uint32_t S = static_cast<std::uint32_t>(nl), T = S + 1, O = S + 2;
  UnionFind uf(nl + 2 + no);
  for (std::size_t i = 0; i < nl; ++i)
    if (nodes[i].fixed) uf.unite(static_cast<std::uint32_t>(i), S + nodes[i].fixed - 1);
  auto vertex = [&](std::size_t k) -> std::uint32_t {
    switch (kind[k]) {
      case kLocal: return far[k];
      case kWall: return S + far[k];
      case kOutside: return O + far[k];
      default: return branches[k].a;
    }
  };
  for (std::size_t k = 0; k < branches.size(); ++k) uf.unite(branches[k].a, vertex(k));
  std::vector<std::int64_t> root(nl);
  for (std::size_t i = 0; i < nl; ++i) root[i] = uf.find(static_cast<std::uint32_t>(i));
  const std::vector<std::int64_t> far_root = halo.values(root);

  // components across ranks: the links between this rank's components and the owners' (and
  // the two electrodes) go to rank 0, which joins them and says which lie on the source's
  std::int64_t width = static_cast<std::int64_t>(nl + 2 + no), stride = 0;
  MPI_Allreduce(&width, &stride, 1, MPI_INT64_T, MPI_MAX, comm_);
  const std::int64_t GS = -1, GT = -2;
  auto global_vertex = [&](int rank, std::int64_t r) { return static_cast<std::int64_t>(rank) * stride + r; };
  std::vector<std::int64_t> links;  // pairs (this rank's component, other vertex)
  links.insert(links.end(), {global_vertex(me, uf.find(S)), GS, global_vertex(me, uf.find(T)), GT});
  for (std::size_t k = 0; k < no; ++k)
    links.insert(links.end(), {global_vertex(me, uf.find(O + static_cast<std::uint32_t>(k))),
                               global_vertex(halo.owner(k), far_root[k])});
  int nlinks = static_cast<int>(links.size());
  std::vector<int> counts(P), displs(P, 0);
  MPI_Gather(&nlinks, 1, MPI_INT, counts.data(), 1, MPI_INT, 0, comm_);
  std::vector<std::int64_t> all;
  std::vector<std::uint8_t> keep_all;
  if (me == 0) {
    for (int q = 1; q < P; ++q) displs[q] = displs[q - 1] + counts[q - 1];
    all.resize(static_cast<std::size_t>(displs[P - 1] + counts[P - 1]));
  }
  MPI_Gatherv(links.data(), nlinks, MPI_INT64_T, all.data(), counts.data(), displs.data(), MPI_INT64_T, 0, comm_);
  std::int64_t my_links = nlinks / 2;
  MPI_Allreduce(&my_links, &res.links, 1, MPI_INT64_T, MPI_SUM, comm_);
  int open = 1;
  if (me == 0) {
    std::unordered_map<std::int64_t, std::uint32_t> id;
    auto idx = [&](std::int64_t v) { return id.emplace(v, static_cast<std::uint32_t>(id.size())).first->second; };
    idx(GS);
    idx(GT);
    std::vector<std::pair<std::uint32_t, std::uint32_t>> edges(all.size() / 2);
    for (std::size_t e = 0; e < edges.size(); ++e) edges[e] = {idx(all[2 * e]), idx(all[2 * e + 1])};
    UnionFind g(id.size());
    for (const auto& [a, b] : edges) g.unite(a, b);
    open = g.find(0) != g.find(1);
    keep_all.resize(edges.size());
    for (std::size_t e = 0; e < edges.size(); ++e) keep_all[e] = g.find(edges[e].first) == g.find(0);
    for (int q = 0; q < P; ++q) {
      counts[q] /= 2;
      displs[q] /= 2;
    }
  }
  MPI_Bcast(&open, 1, MPI_INT, 0, comm_);
  std::vector<std::uint8_t> keep_links(links.size() / 2);
  MPI_Scatterv(keep_all.data(), counts.data(), displs.data(), MPI_UINT8_T, keep_links.data(),
               static_cast<int>(keep_links.size()), MPI_UINT8_T, 0, comm_);
  std::vector<std::uint8_t> kept_root(nl + 2 + no, 0);
  for (std::size_t e = 0; e < keep_links.size(); ++e)
    if (keep_links[e]) kept_root[static_cast<std::size_t>(links[2 * e] - global_vertex(me, 0))] = 1;
  std::vector<std::uint8_t> kept(nl);
  for (std::size_t i = 0; i < nl; ++i) kept[i] = kept_root[static_cast<std::size_t>(root[i])];

  // branch count (each atom-atom branch is listed at both ends)
  double rows = 0;
  for (std::size_t k = 0; k < branches.size(); ++k) rows += kind[k] == kWall ? 1.0 : (kind[k] == kSelf ? 0.0 : 0.5);
  double all_rows = 0;
  MPI_Allreduce(&rows, &all_rows, 1, MPI_DOUBLE, MPI_SUM, comm_);
  res.branches = static_cast<std::int64_t>(std::llround(all_rows));
  res.components_seconds = lap();
  if (open) {
    res.open = true;
    res.current = s.current_mode ? s.value : 0.0;
    res.voltage = s.current_mode ? std::numeric_limits<double>::infinity() : s.value;
    return res;
  }
  res.open = false;

  // the unit solve: source 1 V, sink 0 V; unknowns scaled so that the diagonal is one
  std::vector<double> diag(nl, 0.0);
  for (std::size_t k = 0; k < branches.size(); ++k)
    if (kind[k] != kSelf) diag[branches[k].a] += branches[k].conductance;
  std::vector<double> scale(nl, 0.0);  // 1/sqrt(diag) for the free kept nodes, else 0
  std::vector<double> known(nl, 0.0);  // potential of the fixed nodes
  for (std::size_t i = 0; i < nl; ++i) {
    if (!kept[i]) continue;
    if (nodes[i].fixed) known[i] = nodes[i].fixed == 1 ? 1.0 : 0.0;
    else scale[i] = 1.0 / std::sqrt(diag[i]);
  }
  const std::vector<double> far_scale = halo.values(scale), far_known = halo.values(known);
  std::vector<std::uint8_t> fixed_local(nl);
  for (std::size_t i = 0; i < nl; ++i) fixed_local[i] = nodes[i].fixed;
  const std::vector<std::uint8_t> far_fixed = halo.values(fixed_local);

  std::int64_t mine = static_cast<std::int64_t>(nl), offset = 0;
  MPI_Exscan(&mine, &offset, 1, MPI_INT64_T, MPI_SUM, comm_);
  if (me == 0) offset = 0;
  std::vector<std::int64_t> offsets(P);
  MPI_Allgather(&offset, 1, MPI_INT64_T, offsets.data(), 1, MPI_INT64_T, comm_);
  std::int64_t total = 0;
  MPI_Allreduce(&mine, &total, 1, MPI_INT64_T, MPI_SUM, comm_);
  if (total > std::numeric_limits<HYPRE_BigInt>::max())
    agree(comm_, "the network has more nodes than this hypre build's indices hold (use a hypre built with --enable-bigint)");

  // rows: a dropped or fixed node is an identity row (its value known); a free node's row
  // couples it to its free neighbours, its fixed neighbours' potentials going to the right side
  // the column of a branch's far end when it is a free node of the matrix, else -1 (an
  // electrode, a fixed node: its potential goes to the right side)
  auto free_column = [&](std::size_t k) -> HYPRE_BigInt {
    const std::uint32_t j = far[k];
    if (kind[k] == kLocal) return nodes[j].fixed ? -1 : static_cast<HYPRE_BigInt>(offset + j);
    if (kind[k] == kOutside) return far_fixed[j] ? -1 : static_cast<HYPRE_BigInt>(offsets[halo.owner(j)] + halo.index(j));
    return -1;
  };
  auto couples = [&](std::size_t k) {
    const std::uint32_t i = branches[k].a;
    return kept[i] && !nodes[i].fixed && kind[k] != kSelf;
  };
  // rows in CSR order, the diagonal first: sized by a counting pass, then filled
  std::vector<std::size_t> start(nl + 1, 0);
  for (std::size_t i = 0; i < nl; ++i) start[i + 1] = 1;
  for (std::size_t k = 0; k < branches.size(); ++k)
    if (couples(k) && free_column(k) >= 0) ++start[branches[k].a + 1];
  for (std::size_t i = 0; i < nl; ++i) start[i + 1] += start[i];
  std::vector<std::pair<HYPRE_BigInt, double>> entry(start[nl]);
  std::vector<std::size_t> next(start.begin(), start.end() - 1);
  std::vector<double> rhs(nl, 0.0), guess(nl, 0.0);
  for (std::size_t i = 0; i < nl; ++i) {
    const HYPRE_BigInt gi = static_cast<HYPRE_BigInt>(offset + static_cast<std::int64_t>(i));
    if (!kept[i] || nodes[i].fixed) {
      entry[next[i]++] = {gi, 1.0};
      rhs[i] = known[i];
      guess[i] = known[i];
    } else {
      entry[next[i]++] = {gi, diag[i] * scale[i] * scale[i]};
      if (auto it = last_potential_.find(nodes[i].tag); it != last_potential_.end()) guess[i] = it->second / scale[i];
    }
  }
  for (std::size_t k = 0; k < branches.size(); ++k) {
    if (!couples(k)) continue;
    const std::uint32_t i = branches[k].a, j = far[k];
    const double g = branches[k].conductance * scale[i];
    if (const HYPRE_BigInt col = free_column(k); col >= 0)
      entry[next[i]++] = {col, -g * (kind[k] == kLocal ? scale[j] : far_scale[j])};
    else if (kind[k] == kWall)
      rhs[i] += g * (j == 0 ? 1.0 : 0.0);
    else
      rhs[i] += g * (kind[k] == kLocal ? known[j] : far_known[j]);
  }
  std::vector<HYPRE_Int> ncols(nl);
  std::vector<HYPRE_BigInt> rows_g(nl), cols;
  std::vector<double> vals;
  cols.reserve(entry.size());
  vals.reserve(entry.size());
  for (std::size_t i = 0; i < nl; ++i) {
    // several branches between one pair (periodic images of a small cell) add up
    std::sort(entry.begin() + static_cast<std::ptrdiff_t>(start[i]), entry.begin() + static_cast<std::ptrdiff_t>(start[i + 1]));
    const std::size_t first = cols.size();
    for (std::size_t q = start[i]; q < start[i + 1]; ++q) {
      if (cols.size() > first && cols.back() == entry[q].first) vals.back() += entry[q].second;
      else {
        cols.push_back(entry[q].first);
        vals.push_back(entry[q].second);
      }
    }
    rows_g[i] = static_cast<HYPRE_BigInt>(offset + static_cast<std::int64_t>(i));
    ncols[i] = static_cast<HYPRE_Int>(cols.size() - first);
  }

  const HYPRE_BigInt lo = static_cast<HYPRE_BigInt>(offset), hi = static_cast<HYPRE_BigInt>(offset + mine - 1);
  HYPRE_IJMatrix A;
  HYPRE_IJVector b, x;
  HYPRE_ParCSRMatrix pA;
  HYPRE_ParVector pb, px;
  std::string herr;
  hypre_check(HYPRE_IJMatrixCreate(comm_, lo, hi, lo, hi, &A), "IJMatrixCreate", herr);
  HYPRE_IJMatrixSetObjectType(A, HYPRE_PARCSR);
  hypre_check(HYPRE_IJMatrixInitialize(A), "IJMatrixInitialize", herr);
  if (nl) hypre_check(HYPRE_IJMatrixSetValues(A, static_cast<HYPRE_Int>(nl), ncols.data(), rows_g.data(), cols.data(), vals.data()),
                      "IJMatrixSetValues", herr);
  hypre_check(HYPRE_IJMatrixAssemble(A), "IJMatrixAssemble", herr);
  HYPRE_IJMatrixGetObject(A, reinterpret_cast<void**>(&pA));
  for (auto* v : {&b, &x}) {
    HYPRE_IJVectorCreate(comm_, lo, hi, v);
    HYPRE_IJVectorSetObjectType(*v, HYPRE_PARCSR);
    HYPRE_IJVectorInitialize(*v);
  }
  if (nl) {
    HYPRE_IJVectorSetValues(b, static_cast<HYPRE_Int>(nl), rows_g.data(), rhs.data());
    HYPRE_IJVectorSetValues(x, static_cast<HYPRE_Int>(nl), rows_g.data(), guess.data());
  }
  HYPRE_IJVectorAssemble(b);
  HYPRE_IJVectorAssemble(x);
  HYPRE_IJVectorGetObject(b, reinterpret_cast<void**>(&pb));
  HYPRE_IJVectorGetObject(x, reinterpret_cast<void**>(&px));

  res.assembly_seconds = lap();
  HYPRE_Solver pcg, amg;
  HYPRE_ParCSRPCGCreate(comm_, &pcg);
  HYPRE_PCGSetTol(pcg, s.tolerance);
  HYPRE_PCGSetMaxIter(pcg, s.max_iterations);
  HYPRE_PCGSetTwoNorm(pcg, 1);
  HYPRE_PCGSetPrintLevel(pcg, 0);
  HYPRE_BoomerAMGCreate(&amg);
  HYPRE_BoomerAMGSetPrintLevel(amg, 0);
  HYPRE_BoomerAMGSetCoarsenType(amg, 10);  // HMIS
  HYPRE_BoomerAMGSetInterpType(amg, 6);    // extended+i
  HYPRE_BoomerAMGSetPMaxElmts(amg, 4);
  HYPRE_BoomerAMGSetStrongThreshold(amg, 0.5);
  HYPRE_BoomerAMGSetRelaxType(amg, 6);     // symmetric hybrid Gauss-Seidel: keeps the preconditioner symmetric
  HYPRE_BoomerAMGSetNumSweeps(amg, 1);
  HYPRE_BoomerAMGSetMaxIter(amg, 1);
  HYPRE_BoomerAMGSetTol(amg, 0.0);
  HYPRE_PCGSetPrecond(pcg, reinterpret_cast<HYPRE_PtrToSolverFcn>(HYPRE_BoomerAMGSolve),
                      reinterpret_cast<HYPRE_PtrToSolverFcn>(HYPRE_BoomerAMGSetup), amg);
  hypre_check(HYPRE_ParCSRPCGSetup(pcg, pA, pb, px), "PCG setup", herr);
  HYPRE_ParCSRPCGSolve(pcg, pA, pb, px);  // a non-zero code here is non-convergence, checked below
  HYPRE_Int iters = 0;
  HYPRE_Real rel = 0;
  HYPRE_PCGGetNumIterations(pcg, &iters);
  HYPRE_PCGGetFinalRelativeResidualNorm(pcg, &rel);
  res.iterations = static_cast<int>(iters);
  res.residual = rel;
  std::vector<double> y(nl, 0.0);
  if (nl) HYPRE_IJVectorGetValues(x, static_cast<HYPRE_Int>(nl), rows_g.data(), y.data());
  HYPRE_ParCSRPCGDestroy(pcg);
  HYPRE_BoomerAMGDestroy(amg);
  HYPRE_IJMatrixDestroy(A);
  HYPRE_IJVectorDestroy(b);
  HYPRE_IJVectorDestroy(x);
  res.solve_seconds = lap();
  agree(comm_, herr);
  if (!(rel <= s.tolerance))
    agree(comm_, me == 0 ? "the network solve did not converge: relative residual " + std::to_string(rel) + " after " +
                               std::to_string(iters) + " iterations (fix: a looser tolerance or more max_iterations in [electric])"
                         : "");

  // potentials, then the currents of the unit solve; R from the dissipated power, which stays
  // accurate where a branch's potential drop suffers cancellation
  std::vector<double> V(nl, 0.0);
  for (std::size_t i = 0; i < nl; ++i) V[i] = !kept[i] ? 0.0 : (nodes[i].fixed ? known[i] : y[i] * scale[i]);
  const std::vector<double> far_V = halo.values(V);
  long double power = 0;
  double i_source = 0;
  std::vector<double> net(nl, 0.0), through(nl, 0.0);
  for (std::size_t k = 0; k < branches.size(); ++k) {
    const std::uint32_t i = branches[k].a;
    if (!kept[i] || kind[k] == kSelf) continue;
    const double vo = kind[k] == kWall ? (far[k] == 0 ? 1.0 : 0.0) : (kind[k] == kLocal ? V[far[k]] : far_V[far[k]]);
    const long double dv = static_cast<long double>(V[i]) - vo;
    const double cur = static_cast<double>(branches[k].conductance * dv);
    power += (kind[k] == kWall ? 1.0L : 0.5L) * branches[k].conductance * dv * dv;
    net[i] += cur;
    through[i] += std::fabs(cur);
    if (kind[k] == kWall && far[k] == 0) i_source -= cur;  // current from the source wall into i
  }
  for (std::size_t i = 0; i < nl; ++i)
    if (kept[i] && nodes[i].fixed == 1) i_source += net[i];
  long double all_power = 0;
  double all_source = 0;
  MPI_Allreduce(&power, &all_power, 1, MPI_LONG_DOUBLE, MPI_SUM, comm_);
  MPI_Allreduce(&i_source, &all_source, 1, MPI_DOUBLE, MPI_SUM, comm_);
  if (!(all_power > 0)) agree(comm_, me == 0 ? "no power is dissipated in a connected network (report this case)" : "");
  double kirch = 0;
  std::int64_t active = 0;
  for (std::size_t i = 0; i < nl; ++i) {
    if (!kept[i]) continue;
    ++active;
    if (!nodes[i].fixed) kirch = std::max(kirch, std::fabs(net[i]) / std::fabs(all_source));
  }
  MPI_Allreduce(&kirch, &res.kirchhoff_error, 1, MPI_DOUBLE, MPI_MAX, comm_);
  MPI_Allreduce(&active, &res.active, 1, MPI_INT64_T, MPI_SUM, comm_);
  res.resistance = static_cast<double>(1.0L / all_power);

  last_potential_.clear();
  for (std::size_t i = 0; i < nl; ++i)
    if (kept[i] && !nodes[i].fixed) last_potential_[nodes[i].tag] = V[i];
  const double sc = s.current_mode ? s.value * res.resistance : s.value;
  res.voltage = sc;
  res.current = sc / res.resistance;
  for (std::size_t i = 0; i < nl; ++i) {
    res.potential[i] = V[i] * sc;
    res.particle_current[i] = 0.5 * through[i] * sc;
  }
  res.currents_seconds = lap();
  return res;
}

}  // namespace emdem::lmp
