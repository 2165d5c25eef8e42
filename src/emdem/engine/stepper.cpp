#include "emdem/engine/stepper.hpp"

#include <algorithm>
#include <array>
#include <cmath>

#include <fmt/format.h>
#include <omp.h>
#if defined(__AVX512F__)
#include <immintrin.h>
#endif

#include "emdem/model/hertz_mindlin.hpp"
#include "emdem/core/error.hpp"
#include "emdem/core/intrinsics.hpp"
#include "emdem/engine/pair_kernel.hpp"
#include "emdem/engine/wall_kernel.hpp"
#include "emdem/model/registry.hpp"

namespace emdem {

void Stepper::build_chunks() {
  const std::size_t n = w_.p.size();
  std::vector<std::uint64_t> work(n + 1, 0);
  for (std::size_t i = 0; i < n; ++i)
    work[i + 1] = work[i] + 2 + (pairs.row[i + 1] - pairs.row[i]) + 8 * (wc.row[i + 1] - wc.row[i]);
  // chunks of equal work, their count a function of n alone (never of the thread count), so
  // that the order in which forces are summed, and so every result, is the same for any
  // number of threads
  const std::size_t chunks =
      std::clamp<std::size_t>(std::max(n / kChunkParticles, std::min(kChunksToShare, n / kChunkMin)), 1, kChunks);
  chunk_.assign(chunks + 1, 0);
  for (std::size_t c = 1; c < chunks; ++c)
    chunk_[c] = static_cast<std::uint32_t>(std::lower_bound(work.begin(), work.end(), work[n] * c / chunks) -
                                           work.begin());
  chunk_[chunks] = static_cast<std::uint32_t>(n);
  chunk_selected_.assign(chunks, 0);
  spring_live_.assign(chunks, 0);
  chunk_load_.assign(chunks * w_.walls.size(), WallLoad{});
  select_ = true;  // a new pair list: no selection of it yet
  // pairs whose j lies in a later chunk than i: their j side is added after every chunk is done
  std::vector<std::uint32_t> end_of(n);
  for (std::size_t c = 0; c < chunks; ++c)
    for (std::uint32_t i = chunk_[c]; i < chunk_[c + 1]; ++i) end_of[i] = chunk_[c + 1];
  cross_row_.assign(n + 1, 0);
  for (std::size_t i = 0; i < n; ++i)
    for (std::uint32_t k = pairs.row[i]; k < pairs.row[i + 1]; ++k)
      if (pairs.j[k] >= end_of[i]) ++cross_row_[pairs.j[k] + 1];
  for (std::size_t i = 0; i < n; ++i) cross_row_[i + 1] += cross_row_[i];
  // each cross pair's j side goes to its slot in j order, read in sequence by the finishing pass
  cross_slot_.assign(pairs.size(), 0);
  std::vector<std::uint32_t> fill(cross_row_.begin(), cross_row_.end() - 1);
  for (std::size_t i = 0; i < n; ++i)
    for (std::uint32_t k = pairs.row[i]; k < pairs.row[i + 1]; ++k)
      if (pairs.j[k] >= end_of[i]) cross_slot_[k] = fill[pairs.j[k]]++;
  cross_side_.assign(cross_row_[n], CrossSide{});
  // the data one force evaluation walks through (particles about 180 B, listed pairs 44 B)
  // against half of a 32 MB last-level cache: below it, prefetching j only costs instructions
  // and the finishing pass in two loops (the second vectorised) is faster; above it, the
  // prefetch pays and one pass is faster (bench/RESULTS.md has the measurements)
  beyond_cache_ = force_beyond_cache_ >= 0 ? force_beyond_cache_ == 1 : n * 180 + pairs.size() * 44 > (16u << 20);
}

void Stepper::reset_pair_results() {
  touching_.resize(pairs.size());
  touching_i_.resize(pairs.size());
  touching_j_.resize(pairs.size());
  for (auto& a : sel_spring_) a.resize(pairs.size());
  pfn.assign(pairs.size(), 0.0);
  pforce.assign(pairs.size(), Vec3{});
}

void Stepper::find_models() {
  models_ = 0;
  hist_w_ = 0;
  const MaterialTable& mt = w_.materials;
  hist_vectors_.assign(mt.size() * mt.size(), 0);
  for (int a = 0; a < mt.size(); ++a)
    for (int b = 0; b < mt.size(); ++b)
      if (mt.pair_defined(a, b)) {
        const int m = mt.pair(a, b).model;
        models_ |= 1u << m;
        hist_w_ = std::max(hist_w_, kContactModelInfo[m].history);
        hist_vectors_[a * mt.size() + b] = static_cast<std::uint8_t>(kContactModelInfo[m].vectors);
      }
}

double* Stepper::wall_hist(std::size_t k) { return wc.hist.empty() ? nullptr : &wc.hist[k * hist_w_]; }
void Stepper::clear_wall_contact(std::size_t k) {
  wc.spring[k] = Vec3{};
  if (!wc.hist.empty()) std::fill_n(wc.hist.begin() + k * hist_w_, hist_w_, 0.0);
  wc.force[k] = Vec3{};
  wc.torque[k] = Vec3{};
  wc.fn[k] = 0;
}

void Stepper::compute_extent() {
  extent_ = 0;
  const Vec3 lo = w_.domain.lo, hi = w_.domain.hi;
  for (const Wall& wall : w_.walls)
    for (int c = 0; c < 8; ++c) {
      const Vec3 corner{(c & 1) ? hi.x : lo.x, (c & 2) ? hi.y : lo.y, (c & 4) ? hi.z : lo.z};
      extent_ = std::max(extent_, norm(corner - wall.motion.axis_point));
    }
}

double Stepper::largest_skin() const {
  double rmax = 0;
  for (double r : w_.p.r) rmax = std::max(rmax, r);
  // a diameter, and no more than a periodic box holds with one image of each neighbour
  double cap = 2 * rmax;
  const Vec3 L = w_.domain.length();
  for (int a = 0; a < 3; ++a)
    if (w_.domain.periodic[a]) cap = std::min(cap, 0.5 * L[a] - 2 * rmax);
  return std::max(w_.skin, cap);
}

// The case's skin while every particle moves less than a quarter of it per step; else eight
// times the largest step (the next enlargement is then due at twice this speed), up to
// largest_skin().
void Stepper::choose_skin() {
  double v2 = 0;
  for (const Vec3& v : w_.p.v) v2 = std::max(v2, norm2(v));
  const double step = std::sqrt(v2) * w_.dt;
  skin_ = 4 * step < w_.skin ? w_.skin : std::min(8 * step, largest_skin());
}

void Stepper::setup() {
  skin_ = w_.skin;
  compute_extent();
  find_models();
  for (Wall& wall : w_.walls)
    if (!wall.motion.servo) wall.vel = wall.motion.velocity;
  rebuild();
  compute_forces();
}

void Stepper::rebuild() {
  Particles& p = w_.p;
  const std::size_t old_n = p.size();
  std::vector<std::uint32_t> kept;
  kept.reserve(old_n);
  for (std::size_t i = 0; i < old_n; ++i) {
    w_.domain.wrap(p.x[i]);
    if (doomed_.size() == old_n && doomed_[i]) continue;  // engulfed (below)
    if (!w_.domain.lost(p.x[i])) {
      kept.push_back(static_cast<std::uint32_t>(i));
    } else if (!w_.remove_lost) {  // before anything changes: the state stays that of the last step
      throw Error(fmt::format("step {} (t = {:.6g} s)", w_.step, w_.time),
                  fmt::format("particle {} left the domain at ({:.6g}, {:.6g}, {:.6g}) m, moving at {:.3g} m/s", p.id[i],
                              p.x[i].x, p.x[i].y, p.x[i].z, norm(p.v[i])),
                  "enlarge [domain], or set [simulation] lost_particles = \"remove\" if particles may leave (they are "
                  "then removed and counted in series.csv; a restart takes --remove-lost); the outputs up to the last "
                  "row are kept");
    }
  }
  double rmax = 0;
  for (std::uint32_t i : kept) rmax = std::max(rmax, p.r[i]);
  choose_skin();
  list_reach_ = 2 * rmax + skin_;
  grid_.setup(w_.domain, list_reach_, kept.size());
  std::vector<Vec3> xs(kept.size());
  for (std::size_t k = 0; k < kept.size(); ++k) xs[k] = p.x[kept[k]];
  std::vector<std::uint32_t> perm = grid_.sort_order(xs);
  for (auto& q : perm) q = kept[q];
  p.permute(perm);
  lost_ += old_n - p.size();
  grid_.bin(p.x);

  PairList old = std::move(pairs);
  pairs = PairList{};
  build_pairs(grid_, p, w_.domain, skin_, pairs);
  pairs.history_width = hist_w_;
  pairs.hist.assign(pairs.size() * hist_w_, 0.0);
  const int nm = w_.materials.size();
  transfer_history(old, perm, old_n, pairs, [&](std::uint32_t a, std::uint32_t b) {
    return hist_vectors_[p.mat[a] * nm + p.mat[b]];
  });
  build_wall_contacts(perm, old_n);

  if (w_.bonds.size()) bond_index.build(w_.bonds, p);
  build_chunks();
  x_ref = p.x;
  disp_bound_ = 0;
  wall_travel = 0;
  cell_stretch = {1, 1, 1};
  cell_strain = 0;
  reset_pair_results();
  ++rebuilds_;
  // engulfed_particles = "remove": the smaller sphere of a listed pair whose centres are closer
  // than the difference of their radii lies wholly inside the other, beyond any contact law; it
  // goes as fines, and the rebuild is made again without it (decided from the state alone, so
  // a restart removes it at the same step)
  doomed_.clear();
  if (!w_.remove_engulfed) return;
  bool any = false;
  for (std::size_t i = 0; i < p.size(); ++i)
    for (std::uint32_t k = pairs.row[i]; k < pairs.row[i + 1]; ++k) {
      const std::uint32_t j = pairs.j[k];
      const double dr = p.r[i] - p.r[j];
      if (norm2(w_.domain.min_image(p.x[i] - p.x[j])) > dr * dr) continue;
      if (!any) doomed_.assign(p.size(), 0);
      any = true;
      doomed_[p.r[i] < p.r[j] ? i : j] = 1;
    }
  if (any) rebuild();
}

void Stepper::restore_derived() {
  find_models();
  pairs.history_width = hist_w_;
  if (pairs.hist.size() != pairs.size() * static_cast<std::size_t>(hist_w_) ||
      wc.hist.size() != wc.size() * static_cast<std::size_t>(hist_w_))
    throw Error("checkpoint", "its contact history does not fit the case's contact models",
                "restart with the case (and build) that wrote the checkpoint");
  pairs.fill_first(w_.p.size());
  double rmax = 0;
  for (double r : w_.p.r) rmax = std::max(rmax, r);
  list_reach_ = 2 * rmax + skin_;  // as the rebuild that made the stored list set it
  if (w_.bonds.size()) bond_index.build(w_.bonds, w_.p);
  build_chunks();
  reset_pair_results();
  wc.force.assign(wc.size(), Vec3{});
  wc.torque.assign(wc.size(), Vec3{});
  wc.point.assign(wc.size(), Vec3{});
  wc.fn.assign(wc.size(), 0.0);
  compute_extent();
  forces_known_ = false;
}

void Stepper::build_wall_contacts(const std::vector<std::uint32_t>& perm, std::size_t old_n) {
  const Particles& p = w_.p;
  const std::size_t n = p.size();
  struct Entry {
    std::uint16_t wall;
    std::int32_t tri;
  };
  std::vector<std::vector<Entry>> rows(n);
#pragma omp parallel for schedule(static)
  for (std::size_t i = 0; i < n; ++i) {
    const double reach = p.r[i] + skin_;
    WallHit hit;
    for (std::size_t wi = 0; wi < w_.walls.size(); ++wi) {
      const Wall& wall = w_.walls[wi];
      if (wall.type != WallType::Mesh) {
        if (wall.query(p.x[i], reach, hit)) rows[i].push_back({static_cast<std::uint16_t>(wi), -1});
        continue;
      }
      const Vec3 q = wall.to_ref(p.x[i]);
      for (std::size_t t = 0; t < wall.mesh.tris.size(); ++t) {
        const Triangle& tr = wall.mesh.tris[t];
        bool out = false;
        for (int a = 0; a < 3 && !out; ++a) {
          const double mn = std::min({tr.a[a], tr.b[a], tr.c[a]}), mx = std::max({tr.a[a], tr.b[a], tr.c[a]});
          out = q[a] < mn - reach || q[a] > mx + reach;
        }
        if (!out && wall.query_triangle(p.x[i], static_cast<int>(t), reach, hit))
          rows[i].push_back({static_cast<std::uint16_t>(wi), static_cast<std::int32_t>(t)});
      }
    }
  }
  WallContacts now;
  now.row.assign(n + 1, 0);
  for (std::size_t i = 0; i < n; ++i) now.row[i + 1] = now.row[i] + static_cast<std::uint32_t>(rows[i].size());
  const std::size_t m = now.row[n];
  now.wall.resize(m);
  now.tri.resize(m);
  now.spring.assign(m, Vec3{});
  const bool hist = hist_w_ > 0;
  now.hist.assign(m * hist_w_, 0.0);
  for (std::size_t i = 0; i < n; ++i) {
    std::uint32_t k = now.row[i];
    for (const Entry& e : rows[i]) {
      now.wall[k] = e.wall;
      now.tri[k] = e.tri;
      ++k;
    }
  }
  // carry the tangential history of entries that survive
  if (wc.row.size() == old_n + 1) {
    for (std::size_t i = 0; i < n; ++i) {
      const std::uint32_t o = perm[i];
      for (std::uint32_t k = now.row[i]; k < now.row[i + 1]; ++k)
        for (std::uint32_t q = wc.row[o]; q < wc.row[o + 1]; ++q)
          if (wc.wall[q] == now.wall[k] && wc.tri[q] == now.tri[k]) {
            now.spring[k] = wc.spring[q];
            if (hist && wc.hist.size() == wc.wall.size() * hist_w_)
              std::copy_n(wc.hist.begin() + q * hist_w_, hist_w_, now.hist.begin() + k * hist_w_);
            break;
          }
    }
  }
  now.force.assign(m, Vec3{});
  now.torque.assign(m, Vec3{});
  now.point.assign(m, Vec3{});
  now.fn.assign(m, 0.0);
  wc = std::move(now);
}

namespace {
// The geometry of particle i touching a wall at `hit`, and the contact point cp.
inline ContactGeom wall_contact_geometry(const Particles& p, std::uint32_t i, const Wall& wall, const WallHit& hit,
                                         Vec3& cp) {
  return sphere_wall_geometry(p.x[i], p.v[i], p.w[i], p.r[i], p.m[i], hit.normal, hit.gap, wall.vel,
                              wall.motion.axis * wall.motion.angular_velocity, wall.torque_point(), cp);
}

// One particle-wall contact through the composed contact law (the scalar path, for meshes).
inline void wall_contact(const World& w, std::uint32_t i, const Wall& wall, const WallHit& hit, Vec3& spring,
                         double* hist, Vec3& f_out, Vec3& t_out, Vec3& point_out, double& fn_out) {
  const ContactGeom g = wall_contact_geometry(w.p, i, wall, hit, point_out);
  const PairParams& pp = w.materials.pair(w.p.mat[i], wall.material);
  ContactOut out = contact_force(pp, g, w.dt, spring, false);
  if (pp.model != 0) extend_contact(pp, g, out.fn_elastic, w.dt, hist, out.force, out.torque_i, out.torque_j);
  f_out = out.force;
  t_out = out.torque_i;
  fn_out = out.fn_elastic;
}
}  // namespace

void Stepper::wall_forces_of(std::uint32_t i, Vec3& f, Vec3& t) {
  const Particles& p = w_.p;
  const double r = p.r[i];
  const std::uint32_t b = wc.row[i], e = wc.row[i + 1];
  std::uint32_t k = b;
  while (k < e) {
    const Wall& wall = w_.walls[wc.wall[k]];
    if (wall.type != WallType::Mesh) {
      WallHit hit;
      if (wall.query(p.x[i], r, hit) && hit.gap < r) {
        Vec3 tf;
        wall_contact(w_, i, wall, hit, wc.spring[k], wall_hist(k), wc.force[k], tf, wc.point[k], wc.fn[k]);
        wc.torque[k] = tf;
        f += wc.force[k];
        t += tf;
      } else {
        clear_wall_contact(k);
      }
      ++k;
      continue;
    }
    // A mesh: gather the touching triangles of this particle, drop edge/vertex hits that lie
    // on a triangle already touched on its face, and merge coincident edge/vertex hits.
    std::uint32_t g_end = k;
    while (g_end < e && wc.wall[g_end] == wc.wall[k]) ++g_end;
    constexpr int kMax = 64;
    std::array<WallHit, kMax> hits;
    std::array<Vec3, kMax> ref_pts;
    std::array<bool, kMax> valid{};
    const int count = static_cast<int>(std::min<std::uint32_t>(g_end - k, kMax));
    for (int h = 0; h < count; ++h) {
      valid[h] = wall.query_triangle(p.x[i], wc.tri[k + h], r, hits[h]) && hits[h].gap < r;
      if (valid[h]) ref_pts[h] = wall.to_ref(hits[h].point);
    }
    const double eps = 1e-9 * r;
    for (int h = 0; h < count; ++h) {
      if (!valid[h] || hits[h].feature == Feature::Face) continue;
      for (int m = 0; m < count && valid[h]; ++m) {
        if (m == h || !valid[m]) continue;
        if (hits[m].feature == Feature::Face) {
          Feature ff;
          const Vec3 c = closest_point_on_triangle(ref_pts[h], wall.mesh.tris[wc.tri[k + m]], ff);
          if (norm(c - ref_pts[h]) < eps) valid[h] = false;
        } else if (m < h && norm(ref_pts[m] - ref_pts[h]) < eps) {
          valid[h] = false;
        }
      }
    }
    for (int h = 0; h < static_cast<int>(g_end - k); ++h) {
      const std::uint32_t q = k + h;
      if (h < count && valid[h]) {
        Vec3 tf;
        wall_contact(w_, i, wall, hits[h], wc.spring[q], wall_hist(q), wc.force[q], tf, wc.point[q], wc.fn[q]);
        wc.torque[q] = tf;
        f += wc.force[q];
        t += tf;
      } else {
        clear_wall_contact(q);
      }
    }
    k = g_end;
  }
}

namespace {

// The listed pairs [k0, k1) (rows of the particles before p1) closer than `margin` (gap between
// the surfaces), in order, written to touching[k0...]; returns their end. A pair left out does
// not touch: it gets zero spring and elastic force here (it has separated, or has not met yet),
// and zero j-side record when j >= p1, and keeps them until the next selection, so the force
// kernel runs over the selected pairs only.
template <bool Periodic>
std::size_t select_near(const Vec3* __restrict x, const double* __restrict r, const std::uint32_t* __restrict pi,
                            const std::uint32_t* __restrict pj, Vec3* __restrict spring, double* __restrict hist, int hist_w,
                            const std::uint32_t* __restrict cross_slot, CrossSide* __restrict cross_side,
                            double* __restrict fn_out,
                            std::uint32_t* __restrict touching, std::uint32_t* __restrict ti,
                            std::uint32_t* __restrict tj, const Domain& dom, std::size_t k0, std::size_t k1,
                            std::uint32_t p1, double margin) {
  std::size_t c = k0;
  for (std::size_t k = k0; k < k1; ++k) {
    const std::uint32_t i = pi[k], j = pj[k];
    Vec3 dx = x[i] - x[j];
    if constexpr (Periodic) dx = dom.min_image(dx);
    const double rs = r[i] + r[j] + margin;
    const bool t = norm2(dx) < rs * rs;
    touching[c] = static_cast<std::uint32_t>(k);
    ti[c] = i;
    tj[c] = j;
    c += t;
    if (!t) {
      spring[k] = Vec3{};
      if (hist) std::fill_n(hist + k * hist_w, hist_w, 0.0);
      fn_out[k] = 0;
      if (j >= p1) cross_side[cross_slot[k]] = CrossSide{};
    }
  }
  return c;
}

}  // namespace

// One chunk of particles [p0, p1) and the pairs listed in their rows. Forces start from
// gravity; each pair adds to i and, when j is in this chunk too, to j, in pair order, so a
// chunk is summed the same way whichever thread takes it. A pair whose j lies in a later chunk
// leaves its j side in cross_side_ for the finishing pass. The pairs that may touch before the
// next selection (closer than the selection margin) are selected when `select` is set, and only
// they go through the force kernel; when nearly all are selected it runs over all listed pairs
// instead (those that do not touch get delta = 0 and zero output). Both give the same numbers.
template <bool Periodic>
void Stepper::chunk_forces(std::size_t c, bool select, bool record) {
  Particles& p = w_.p;
  const MaterialTable& mt = w_.materials;
  const std::uint32_t p0 = chunk_[c], p1 = chunk_[c + 1];
  const std::size_t k0 = pairs.row[p0], k1 = pairs.row[p1];
  Vec3* f = p.f.data();
  Vec3* t = p.t.data();
  for (std::uint32_t i = p0; i < p1; ++i) {
    f[i] = w_.gravity * p.m[i];
    t[i] = Vec3{};
  }
  const std::uint32_t* pi = pairs.i.data();
  const std::uint32_t* pj = pairs.j.data();
  if (select) {
    if (spring_live_[c]) put_back_springs(c);
    spring_live_[c] = 0;
    chunk_selected_[c] = select_near<Periodic>(p.x.data(), p.r.data(), pi, pj, pairs.spring.data(),
                                                   pairs.hist.empty() ? nullptr : pairs.hist.data(), hist_w_,
                                                   cross_slot_.data(), cross_side_.data(), pfn.data(), touching_.data(),
                                                   touching_i_.data(), touching_j_.data(), w_.domain, k0, k1, p1,
                                                   select_margin());
  }
  // the selected pairs, unless nearly all are selected: then all listed ones in place (the
  // kernel reads the pair data in sequence, not through the selection)
  const bool compact = compacted(c);
  const std::size_t end = compact ? chunk_selected_[c] : k1;
  if (compact) {
    pi = touching_i_.data();
    pj = touching_j_.data();
  }
  if (!spring_live_[c]) {  // the springs into arrays of their own, in the kernel's order
    for (std::size_t q = k0; q < end; ++q) {
      const Vec3& sp = pairs.spring[compact ? touching_[q] : q];
      sel_spring_[0][q] = sp.x;
      sel_spring_[1][q] = sp.y;
      sel_spring_[2][q] = sp.z;
    }
    spring_live_[c] = 1;
  }
  const bool rolling = mt.any_rolling();
  const bool extended = models_ > 1;  // a row other than Hertz-Mindlin's (bit 0)
  const PairSource src{p.x.data(), p.v.data(), p.w.data(), p.r.data(), p.m.data(), p.mat.data(), mt.size(), pi, pj};
  PairInputs in;
  PairOutputs out;
  using O = PairOutputs;
  for (std::size_t b0 = k0; b0 < end; b0 += kPairBlock) {
    const std::size_t b1 = std::min(end, b0 + kPairBlock);
    // beyond the last-level cache the j particles of the next block are fetched while this
    // one is computed: j runs ahead of the particles in order, so each first visit of a j
    // would wait for memory. So are the next block's springs, one line in eight pairs: the
    // kernel reads them in bursts of a block, faster than the hardware prefetcher runs ahead
    if (beyond_cache_) {
      const std::size_t e1 = std::min(end, b1 + kPairBlock);
      for (std::size_t q = b1; q < e1; q += 8)
        for (const auto& a : sel_spring_) __builtin_prefetch(&a[q], 1);
      for (std::size_t q = b1; q < e1; ++q) {
        const std::uint32_t j = pj[q];
        __builtin_prefetch(&p.x[j]);
        __builtin_prefetch(&p.v[j]);
        __builtin_prefetch(&p.w[j]);
        __builtin_prefetch(&p.r[j]);
        __builtin_prefetch(&p.m[j]);
        __builtin_prefetch(&p.mat[j]);
        if (j < p1) {
          __builtin_prefetch(&f[j], 1);
          __builtin_prefetch(&t[j], 1);
        } else {
          __builtin_prefetch(&cross_side_[cross_slot_[compact ? touching_[q] : q]], 1);
        }
      }
    }
    gather_pairs(src, b0, b1 - b0, in);
    double* const sp[3] = {&sel_spring_[0][b0], &sel_spring_[1][b0], &sel_spring_[2][b0]};
    if (rolling) compute_pairs<Periodic, true>(in, sp, &mt.pair(0, 0), w_.domain, w_.dt, b1 - b0, out);
    else compute_pairs<Periodic, false>(in, sp, &mt.pair(0, 0), w_.domain, w_.dt, b1 - b0, out);
    if (extended) extended_models<Periodic>(in, out, b0, b1, compact);
    for (std::size_t q = b0; q < b1; ++q) {
      const std::size_t o = q - b0;
      const std::size_t k = compact ? touching_[q] : q;
      const std::uint32_t i = pi[q], j = pj[q];
      const double fn = out.a[O::FN][o];
      const Vec3 fk{out.a[O::FX][o], out.a[O::FY][o], out.a[O::FZ][o]};
      if (record) {
        pfn[k] = fn;
        pforce[k] = fk;
      }
      Vec3 ti{out.a[O::TIX][o], out.a[O::TIY][o], out.a[O::TIZ][o]};
      Vec3 tj{out.a[O::TJX][o], out.a[O::TJY][o], out.a[O::TJZ][o]};
      f[i] += fk;
      t[i] += ti;
      if (j < p1) {
        f[j] -= fk;
        t[j] += tj;
      } else {
        cross_side_[cross_slot_[k]] = CrossSide{fk, tj};
      }
    }
  }
  wall_chunk(c, p0, p1, f, t, record);
}

// The wall contacts of chunk c's particles [p0, p1): those of each analytic wall gathered in
// blocks of that wall for the wall kernel (the geometry of a wall met unturned computed over
// the block, any other's by Wall::query), their results added to the particle's force and
// torque and summed into the chunk's load on that wall. A particle's contacts are in wall
// order, so it sums them in its contacts' order. A particle with mesh contacts goes through
// wall_forces_of. The springs are kept every step, the rest of each contact (force, torque,
// normal force, point: for outputs, the network and the watchdog) only when `record`.
void Stepper::wall_chunk(std::size_t c, std::uint32_t p0, std::uint32_t p1, Vec3* f, Vec3* t, bool record) {
  using In = WallInputs;
  using O = WallOutputs;
  using P = WallPoints;
  const Particles& p = w_.p;
  const PairParams* table = &w_.materials.pair(0, 0);
  const int nm = w_.materials.size();
  bool any_mesh = false;
  for (const Wall& wall : w_.walls) any_mesh |= wall.type == WallType::Mesh;
  auto has_mesh = [&](std::uint32_t i) {
    bool mesh = false;
    for (std::uint32_t q = wc.row[i]; q < wc.row[i + 1]; ++q) mesh |= wc.tri[q] >= 0;
    return mesh;
  };
  WallInputs in;
  WallOutputs out;
  WallPoints cp;
  std::uint32_t owner[kWallBlock], slot[kWallBlock];
  const std::size_t nw = w_.walls.size();
  WallLoad* load = chunk_load_.data() + c * nw;  // (no walls: an empty vector, no element to name)
  // the walls this chunk's particles may touch (the 64th and beyond always looked at): a wall
  // none of them is near costs no pass over the chunk
  std::uint64_t near = 0;
  for (std::uint32_t q = wc.row[p0]; q < wc.row[p1]; ++q) near |= std::uint64_t{1} << std::min<unsigned>(wc.wall[q], 63);
  for (std::size_t k = 0; k < nw; ++k) {
    const Wall& wall = w_.walls[k];
    load[k] = {};
    if (wall.type == WallType::Mesh || !(near >> std::min<std::size_t>(k, 63) & 1)) continue;
    const bool unturned = wall.met_unturned();
    const Vec3 tp = wall.torque_point();
    Vec3 load_f, load_t;
    std::size_t n = 0;
    auto flush = [&] {
      if (unturned) {
        switch (wall.type) {
          case WallType::Plane: wall_block_inputs<WallType::Plane>(wall, p, wc.spring.data(), owner, slot, n, in, cp); break;
          case WallType::Cylinder: wall_block_inputs<WallType::Cylinder>(wall, p, wc.spring.data(), owner, slot, n, in, cp); break;
          default: wall_block_inputs<WallType::Annulus>(wall, p, wc.spring.data(), owner, slot, n, in, cp); break;
        }
      } else {
        for (std::size_t o = 0; o < n; ++o) {
          const std::uint32_t i = owner[o];
          WallHit hit;
          const bool touches = wall.query(p.x[i], p.r[i], hit) && hit.gap < p.r[i];
          if (!touches) hit = {Vec3{}, wall.dir_to_world(wall.normal), p.r[i]};  // delta = 0: no force
          Vec3 at;
          put_wall_contact(in, o, wall_contact_geometry(p, i, wall, hit, at), wc.spring[slot[o]], 0);
          cp.a[P::X][o] = at.x; cp.a[P::Y][o] = at.y; cp.a[P::Z][o] = at.z;
          cp.a[P::HIT][o] = touches ? 1.0 : 0.0;
        }
      }
      for (std::size_t o = 0; o < n; ++o) in.pp[o] = static_cast<std::uint32_t>(p.mat[owner[o]] * nm + wall.material);
      compute_walls(in, table, w_.dt, n, out);
      if (models_ > 1)  // the contact models beyond Hertz-Mindlin, on the kernel's outputs in place
        for (std::size_t o = 0; o < n; ++o) {
          const PairParams& pp = table[in.pp[o]];
          if (cp.a[P::HIT][o] == 0 || pp.model == 0) continue;
          Vec3 force{out.a[O::FX][o], out.a[O::FY][o], out.a[O::FZ][o]};
          Vec3 ti{out.a[O::TX][o], out.a[O::TY][o], out.a[O::TZ][o]}, tj;
          extend_contact(pp, wall_geometry(in, o), out.a[O::FN][o], w_.dt, wall_hist(slot[o]), force, ti, tj);
          out.a[O::FX][o] = force.x; out.a[O::FY][o] = force.y; out.a[O::FZ][o] = force.z;
          out.a[O::TX][o] = ti.x; out.a[O::TY][o] = ti.y; out.a[O::TZ][o] = ti.z;
        }
      Vec3 sum_f, sum_t;  // this block's load on the wall
      for (std::size_t o = 0; o < n; ++o) {
        const std::uint32_t q = slot[o];
        if (cp.a[P::HIT][o] == 0) {
          clear_wall_contact(q);
          continue;
        }
        const Vec3 force{out.a[O::FX][o], out.a[O::FY][o], out.a[O::FZ][o]};
        const Vec3 torque{out.a[O::TX][o], out.a[O::TY][o], out.a[O::TZ][o]};
        const Vec3 at{cp.a[P::X][o], cp.a[P::Y][o], cp.a[P::Z][o]};
        wc.spring[q] = Vec3{in.a[In::SX][o], in.a[In::SY][o], in.a[In::SZ][o]};
        f[owner[o]] += force;
        t[owner[o]] += torque;
        if (record) {
          wc.force[q] = force;
          wc.torque[q] = torque;
          wc.fn[q] = out.a[O::FN][o];
          wc.point[q] = at;
        }
        sum_f -= force;
        sum_t -= cross(at - tp, force);
      }
      load_f += sum_f;
      load_t += sum_t;
      n = 0;
    };
    for (std::uint32_t i = p0; i < p1; ++i) {
      const std::uint32_t b = wc.row[i], e = wc.row[i + 1];
      if (b == e || (any_mesh && has_mesh(i))) continue;
      for (std::uint32_t q = b; q < e; ++q) {
        if (wc.wall[q] != k) continue;
        owner[n] = i;
        slot[n] = q;
        if (++n == kWallBlock) flush();
      }
    }
    if (n) flush();
    load[k] = {load_f, load_t};
  }
  if (!any_mesh) return;
  for (std::uint32_t i = p0; i < p1; ++i) {
    if (!has_mesh(i)) continue;
    wall_forces_of(i, f[i], t[i]);
    for (std::uint32_t q = wc.row[i]; q < wc.row[i + 1]; ++q) {
      const Wall& wall = w_.walls[wc.wall[q]];
      load[wc.wall[q]].force -= wc.force[q];
      load[wc.wall[q]].torque -= cross(wc.point[q] - wall.torque_point(), wc.force[q]);
    }
  }
}

// The contact models beyond Hertz-Mindlin on the pairs [b0, b1) of a block, after its
// Hertz-Mindlin stage: one pass per model present, over that model's pairs, which update the
// stage's outputs in place with the history in pairs.hist.
template <bool Periodic>
void Stepper::extended_models(const PairInputs& in, PairOutputs& out, std::size_t b0, std::size_t b1, bool compact) {
  using O = PairOutputs;
  const PairParams* table = &w_.materials.pair(0, 0);
  for_each_extended_model([&]<class M>(int row) {
    if (!(models_ & (1u << row))) return;
    for (std::size_t q = b0; q < b1; ++q) {
      const std::size_t o = q - b0;
      const PairParams& pp = table[in.pp[o]];
      if (pp.model != row) continue;
      const std::size_t k = compact ? touching_[q] : q;
      const ContactGeom g = pair_geometry<Periodic>(in, o, w_.domain);
      Vec3 f{out.a[O::FX][o], out.a[O::FY][o], out.a[O::FZ][o]};
      Vec3 ti{out.a[O::TIX][o], out.a[O::TIY][o], out.a[O::TIZ][o]};
      Vec3 tj{out.a[O::TJX][o], out.a[O::TJY][o], out.a[O::TJZ][o]};
      extend_contact<M>(pp, g, out.a[O::FN][o], w_.dt, &pairs.hist[k * hist_w_], f, ti, tj);
      out.a[O::FX][o] = f.x; out.a[O::FY][o] = f.y; out.a[O::FZ][o] = f.z;
      out.a[O::TIX][o] = ti.x; out.a[O::TIY][o] = ti.y; out.a[O::TIZ][o] = ti.z;
      out.a[O::TJX][o] = tj.x; out.a[O::TJY][o] = tj.y; out.a[O::TJZ][o] = tj.z;
    }
  });
}

bool Stepper::compacted(std::size_t c) const {
  const std::size_t k0 = pairs.row[chunk_[c]], k1 = pairs.row[chunk_[c + 1]];
  return 10 * (chunk_selected_[c] - k0) < 9 * (k1 - k0);
}

// Chunk c's springs from their own arrays back to the pair list.
void Stepper::put_back_springs(std::size_t c) {
  const bool compact = compacted(c);
  const std::size_t k0 = pairs.row[chunk_[c]], end = compact ? chunk_selected_[c] : pairs.row[chunk_[c + 1]];
  for (std::size_t q = k0; q < end; ++q)
    pairs.spring[compact ? touching_[q] : q] = Vec3{sel_spring_[0][q], sel_spring_[1][q], sel_spring_[2][q]};
}

void Stepper::sync_springs() {
  for (std::size_t c = 0; c + 1 < chunk_.size(); ++c)
    if (spring_live_[c]) put_back_springs(c);
}

void Stepper::compute_forces(double kick) { evaluate(kick, true); }

// Thread th's chunks: each thread takes a contiguous run of chunks, the particles it also
// integrates: their data stay in that core's cache (chunks taken by whichever thread is free
// move between the cores' caches every step). The runs follow the measured speed of the
// threads; who sums a chunk never changes the result.
void Stepper::chunk_pass(std::size_t th, bool select, bool record) {
  const double t0 = omp_get_wtime();
  const bool periodic = w_.domain.any_periodic();
  for (std::size_t c = chunk_split_.begin(th); c < chunk_split_.end(th); ++c)
    periodic ? chunk_forces<true>(c, select, record) : chunk_forces<false>(c, select, record);
  chunk_split_.add(th, omp_get_wtime() - t0);
}

// Thread th's particles once every chunk is done: the j sides of cross-chunk pairs, bonds,
// local damping, and with kick > 0 the second half kick of velocity Verlet (fused to save a
// pass); with `drift` also the next step's first half kick and drift (largest speed as
// drift_pass), the same operations in the same order as in two passes. Particle ranges apart from the
// chunks' (equal in work, not in particles: a pour's falling part).
void Stepper::finish_pass(std::size_t th, double kick, bool drift) {
  const double t0 = omp_get_wtime();
  Particles& p = w_.p;
  const bool bonded = w_.bonds.size() > 0;
  const double alpha = w_.local_damping;
  const std::size_t i0 = particle_split_.begin(th), i1 = particle_split_.end(th);
  // the forces of particle i completed: cross-chunk j sides, bonds, damping
  auto complete = [&](std::size_t i, Vec3& f_out, Vec3& t_out) {
    // the sums in locals: f_out may be p.f[i], which the compiler cannot tell from the arrays
    // read below, and would store and reload on every term
    Vec3 f = f_out, t = t_out;
    for (std::uint32_t q = cross_row_[i]; q < cross_row_[i + 1]; ++q) {
      f -= cross_side_[q].f;
      t += cross_side_[q].tj;
    }
    if (bonded) {
      // as a end: the sums the bond update left in the slot; as b end: each bond's -force and
      // torque on b
      if (bond_index.a_row[i] < bond_index.a_row[i + 1]) {
        f += bond_loads.sum_f[i];
        t += bond_loads.sum_t[i];
      }
      for (std::uint32_t q = bond_index.b_row[i]; q < bond_index.b_row[i + 1]; ++q) {
        const std::uint32_t k = bond_index.b_entry[q];
        f -= bond_loads.force[k];
        t += bond_loads.torque_b[k];
      }
    }
    if (alpha > 0) {
      // the signs from comparisons, not branches: a velocity's sign is as often one as the other
      for (int a = 0; a < 3; ++a) {
        const double sv = static_cast<double>((p.v[i][a] > 0) - (p.v[i][a] < 0));
        f[a] -= alpha * std::fabs(f[a]) * sv;
        const double sw = static_cast<double>((p.w[i][a] > 0) - (p.w[i][a] < 0));
        t[a] -= alpha * std::fabs(t[a]) * sw;
      }
    }
    f_out = f;
    t_out = t;
  };
  double v2 = 0;
  if (beyond_cache_) {
    // data beyond the cache: one pass, each particle completed, kicked and drifted in turn
    // (a second pass would read the arrays from memory again); f and t stored only when the
    // next chunk pass does not overwrite them unread
    for (std::size_t i = i0; i < i1; ++i) {
      Vec3 f = p.f[i], t = p.t[i];
      complete(i, f, t);
      if (!drift) {
        p.f[i] = f;
        p.t[i] = t;
      }
      kick_drift_one(i, f, t, kick, drift, v2);
    }
  } else {
    // the forces completed in place (only the particles that have something to add), then the
    // kicks and the drift in a loop of their own, with no inner loop and no branch (vectorised)
    for (std::size_t i = i0; i < i1; ++i) {
      if (cross_row_[i] == cross_row_[i + 1] && !bonded && alpha == 0) continue;
      complete(i, p.f[i], p.t[i]);
    }
    kick_drift(i0, i1, kick, drift, v2);
  }
  if (drift && w_.domain.deforming()) carry_with_cell(i0, i1);
  if (drift) drift_max_[th].v2 = v2;
  particle_split_.add(th, omp_get_wtime() - t0);
}

// Particles [i0, i1) under their f and t: with kick > 0 the second half kick of velocity
// Verlet, v += kick f / m (and w), then with `drift` the next step's first half kick and drift,
// v += (dt/2) f / m, x += v dt; the largest squared speed after them raises v2.
#if defined(__AVX512F__)
EMDEM_INTRINSICS_BEGIN
namespace {
// Eight particles at a time straight on the interleaved arrays (x, y, z of a particle side by
// side: 24 doubles, three registers); each particle's 1/m and 1/I spread over its three lanes
// by a permute; the tail through masked loads and stores. The same fused multiply-adds as the
// portable loop below (the pour's history agrees to the last digit); GCC does not vectorise
// that loop (three-way interleaved groups next to per-particle scalars, and a floating-point
// maximum).
template <bool Kick, bool Drift>
double kick_drift_range(Particles& p, std::size_t i0, std::size_t i1, double kick, double dt, double vmax) {
  const double h = 0.5 * dt;
  double* x = &p.x[0].x;
  double* v = &p.v[0].x;
  double* w = &p.w[0].x;
  const double* f = &p.f[0].x;
  const double* t = &p.t[0].x;
  const __m512i spread[3] = {_mm512_set_epi64(2, 2, 1, 1, 1, 0, 0, 0), _mm512_set_epi64(5, 4, 4, 4, 3, 3, 3, 2),
                             _mm512_set_epi64(7, 7, 7, 6, 6, 6, 5, 5)};
  const __m512d vdt = _mm512_set1_pd(dt), vk = _mm512_set1_pd(kick), vh = _mm512_set1_pd(h);
  __m512d vm = _mm512_setzero_pd();
  for (std::size_t i = i0; i < i1; i += 8) {
    const std::size_t m = std::min<std::size_t>(8, i1 - i);
    const __mmask8 pm = static_cast<__mmask8>((1u << m) - 1);
    __mmask8 fm[3];
    for (int c = 0; c < 3; ++c) {
      const int lanes = std::clamp(static_cast<int>(3 * m) - 8 * c, 0, 8);
      fm[c] = static_cast<__mmask8>((1u << lanes) - 1);
    }
    const __m512d im = _mm512_maskz_loadu_pd(pm, &p.inv_m[i]), ii = _mm512_maskz_loadu_pd(pm, &p.inv_i[i]);
    const __m512d km = _mm512_mul_pd(vk, im), ki = _mm512_mul_pd(vk, ii);
    const __m512d hm = _mm512_mul_pd(vh, im), hi = _mm512_mul_pd(vh, ii);
    __m512d sq[3];
    for (int c = 0; c < 3; ++c) {
      const std::size_t o = 3 * i + 8 * c;
      __m512d vv = _mm512_maskz_loadu_pd(fm[c], v + o), ww = _mm512_maskz_loadu_pd(fm[c], w + o);
      const __m512d ff = _mm512_maskz_loadu_pd(fm[c], f + o), tt = _mm512_maskz_loadu_pd(fm[c], t + o);
      if constexpr (Kick) {
        vv = _mm512_fmadd_pd(ff, _mm512_permutexvar_pd(spread[c], km), vv);
        ww = _mm512_fmadd_pd(tt, _mm512_permutexvar_pd(spread[c], ki), ww);
      }
      if constexpr (Drift) {
        vv = _mm512_fmadd_pd(ff, _mm512_permutexvar_pd(spread[c], hm), vv);
        ww = _mm512_fmadd_pd(tt, _mm512_permutexvar_pd(spread[c], hi), ww);
        _mm512_mask_storeu_pd(x + o, fm[c], _mm512_fmadd_pd(vv, vdt, _mm512_maskz_loadu_pd(fm[c], x + o)));
      }
      _mm512_mask_storeu_pd(v + o, fm[c], vv);
      _mm512_mask_storeu_pd(w + o, fm[c], ww);
      sq[c] = _mm512_mul_pd(vv, vv);
    }
    if constexpr (Drift) {
      // each particle's three squares into lanes of their own, then their sum
      const __m512d x01 = _mm512_permutex2var_pd(sq[0], _mm512_set_epi64(0, 0, 15, 12, 9, 6, 3, 0), sq[1]);
      const __m512d y01 = _mm512_permutex2var_pd(sq[0], _mm512_set_epi64(0, 0, 0, 13, 10, 7, 4, 1), sq[1]);
      const __m512d z01 = _mm512_permutex2var_pd(sq[0], _mm512_set_epi64(0, 0, 0, 14, 11, 8, 5, 2), sq[1]);
      const __m512d X = _mm512_permutex2var_pd(x01, _mm512_set_epi64(13, 10, 5, 4, 3, 2, 1, 0), sq[2]);
      const __m512d Y = _mm512_permutex2var_pd(y01, _mm512_set_epi64(14, 11, 8, 4, 3, 2, 1, 0), sq[2]);
      const __m512d Z = _mm512_permutex2var_pd(z01, _mm512_set_epi64(15, 12, 9, 4, 3, 2, 1, 0), sq[2]);
      vm = _mm512_max_pd(vm, _mm512_add_pd(_mm512_add_pd(X, Y), Z));
    }
  }
  return std::max(vmax, _mm512_reduce_max_pd(vm));
}
}  // namespace

void Stepper::kick_drift(std::size_t i0, std::size_t i1, double kick, bool drift, double& v2) {
  Particles& p = w_.p;
  if (i0 >= i1) return;  // (no particle left: the arrays may be empty)
  if (beyond_cache_) {  // beyond the cache the scalar loop: the vectorised one is slower there (bench/RESULTS.md)
    for (std::size_t i = i0; i < i1; ++i) kick_drift_one(i, p.f[i], p.t[i], kick, drift, v2);
    return;
  }
  if (kick > 0 && drift) v2 = kick_drift_range<true, true>(p, i0, i1, kick, w_.dt, v2);
  else if (kick > 0) v2 = kick_drift_range<true, false>(p, i0, i1, kick, w_.dt, v2);
  else if (drift) v2 = kick_drift_range<false, true>(p, i0, i1, kick, w_.dt, v2);
}
EMDEM_INTRINSICS_END
#else
void Stepper::kick_drift(std::size_t i0, std::size_t i1, double kick, bool drift, double& v2) {
  for (std::size_t i = i0; i < i1; ++i) kick_drift_one(i, w_.p.f[i], w_.p.t[i], kick, drift, v2);
}
#endif

// Particle i alone, under force f and torque t.
inline void Stepper::kick_drift_one(std::size_t i, const Vec3& f, const Vec3& t, double kick, bool drift,
                                    double& v2) {
  Particles& p = w_.p;
  const double dt = w_.dt, h = 0.5 * dt;
  // explicit fused multiply-adds, as the vectorised loop has them, whatever the compiler contracts
  auto fma3 = [](const Vec3& a, double b, const Vec3& c) {
    return Vec3{std::fma(a.x, b, c.x), std::fma(a.y, b, c.y), std::fma(a.z, b, c.z)};
  };
  if (kick > 0) {
    p.v[i] = fma3(f, kick * p.inv_m[i], p.v[i]);
    p.w[i] = fma3(t, kick * p.inv_i[i], p.w[i]);
  }
  if (drift) {
    p.v[i] = fma3(f, h * p.inv_m[i], p.v[i]);
    p.w[i] = fma3(t, h * p.inv_i[i], p.w[i]);
    p.x[i] = fma3(p.v[i], dt, p.x[i]);
    v2 = std::max(v2, norm2(p.v[i]));
  }
}

// Thread th's first half kick and drift; the largest speed goes to its slot of drift_max_.
void Stepper::drift_pass(std::size_t th) {
  const double t0 = omp_get_wtime();
  double v2 = 0;
  kick_drift(particle_split_.begin(th), particle_split_.end(th), 0, true, v2);
  if (w_.domain.deforming()) carry_with_cell(particle_split_.begin(th), particle_split_.end(th));
  drift_max_[th].v2 = v2;
  particle_split_.add(th, omp_get_wtime() - t0);
}

// Thread th's largest squared displacement since the rebuild, into its slot of drift_max_.
void Stepper::displacement_pass(std::size_t th) {
  drift_max_[th].m2 = max_displacement2(particle_split_.begin(th), particle_split_.end(th));
}

void Stepper::carry_with_cell(std::size_t i0, std::size_t i1) {
  const Vec3 c = w_.domain.centre(), f = w_.domain.stretch(w_.dt);
  Vec3* x = w_.p.x.data();
  for (std::size_t i = i0; i < i1; ++i) x[i] = c + Vec3{(x[i].x - c.x) * f.x, (x[i].y - c.y) * f.y, (x[i].z - c.z) * f.z};
}

double Stepper::max_displacement2(std::size_t i0, std::size_t i1) const {
  double m2 = 0;
  if (cell_stretch == Vec3{1, 1, 1}) {
    for (std::size_t i = i0; i < i1; ++i) m2 = std::max(m2, norm2(w_.p.x[i] - x_ref[i]));
    return m2;
  }
  // about the affine motion of a deforming cell
  const Vec3 c = w_.domain.centre(), S = cell_stretch;
  for (std::size_t i = i0; i < i1; ++i) {
    const Vec3 r = x_ref[i] - c;
    m2 = std::max(m2, norm2(w_.p.x[i] - (c + Vec3{r.x * S.x, r.y * S.y, r.z * S.z})));
  }
  return m2;
}

void Stepper::wall_loads() {
  // the work of the walls' last move on the particles (their load is the particles' on them),
  // with the mean of the loads before and after it: half with the old loads here, half with
  // the new ones below
  auto work_of_move = [&](std::size_t k) {
    if (k >= wall_move_.size()) return;
    const Wall& wall = w_.walls[k];
    wall_work_ -= 0.5 * (dot(wall.force, wall_move_[k].shift) + dot(wall.torque, wall.motion.axis) * wall_move_[k].turn);
  };
  for (std::size_t k = 0; k < w_.walls.size(); ++k) {
    Wall& wall = w_.walls[k];
    work_of_move(k);
    wall.force = Vec3{};
    wall.torque = Vec3{};
  }
  // the chunks' loads, in chunk order (never the threads')
  const std::size_t nw = w_.walls.size();
  for (std::size_t c = 0; c + 1 < chunk_.size(); ++c)
    for (std::size_t k = 0; k < nw; ++k) {
      w_.walls[k].force += chunk_load_[c * nw + k].force;
      w_.walls[k].torque += chunk_load_[c * nw + k].torque;
    }
  for (std::size_t k = 0; k < w_.walls.size(); ++k) {
    work_of_move(k);
    if (k < wall_move_.size()) wall_move_[k] = {};
  }
}

void Stepper::evaluate(double kick, bool select) {
  select_ = select || select_;
  if (select_) select_travel_ = 0;
  if (w_.bonds.size())
    update_bonds(w_.bonds, bond_index, w_.p, w_.domain, w_.dt, bond_loads);
  const int nt = omp_get_max_threads();
  chunk_split_.prepare(chunk_.size() - 1, nt);
  particle_split_.prepare(w_.p.size(), nt);
#pragma omp parallel num_threads(nt)
  {
    const std::size_t th = omp_get_thread_num();
    chunk_pass(th, select_, true);
    barrier_.wait(omp_get_num_threads());
    finish_pass(th, kick, false);
  }
  select_ = false;
  sync_springs();
  wall_loads();
  forces_known_ = true;
}

void Stepper::advance_walls() {
  const double dt = w_.dt;
  wall_move_.resize(w_.walls.size());
  for (std::size_t k = 0; k < w_.walls.size(); ++k) {
    Wall& wall = w_.walls[k];
    wall_move_[k] = {wall.vel * dt, wall.motion.angular_velocity * dt};
    wall.advance(dt);
    wall_travel += (norm(wall.vel) + std::fabs(wall.motion.angular_velocity) * extent_) * dt;
  }
  Domain& d = w_.domain;
  if (d.deforming()) {
    energy_untracked_ = true;  // the cell's work on the particles is not summed
    const Vec3 f = d.stretch(dt);
    cell_stretch = {cell_stretch.x * f.x, cell_stretch.y * f.y, cell_stretch.z * f.z};
    const double rate = std::max({std::fabs(d.strain_rate.x), std::fabs(d.strain_rate.y), std::fabs(d.strain_rate.z)});
    cell_strain += rate * dt;
    // the particles move with the cell, the walls do not: the most a particle moves towards one
    wall_travel += rate * 0.5 * norm(d.length()) * dt;
    d.deform(dt);
  }
  w_.time += dt;
  ++w_.step;
}

void Stepper::servo() {
  for (Wall& wall : w_.walls) {
    if (!wall.motion.servo) continue;
    const Vec3 d = wall.motion.servo_direction;
    wall.servo_load = -dot(wall.force, d);
    wall.vel = wall.motion.velocity + d * wall.motion.servo_speed(wall.servo_load, w_.time);
  }
}

void Stepper::step() { steps(1); }

void Stepper::steps(std::int64_t n) {
  while (n > 0) n -= segment(n);
}

// Up to n steps in one parallel region: drift, then per step the decisions (rebuild, new
// selection), each thread's share of the bonds and its chunks, and the finishing pass fused
// with the next step's drift; the master thread sums the wall loads, runs the servos and moves
// the walls while the others finish.
// Every thread takes the same decisions from the drift's maxima. Ends early when a rebuild is
// due (it runs serially); returns the steps done.
std::int64_t Stepper::segment(std::int64_t n) {
  const double dt = w_.dt, h = 0.5 * dt;
  advance_walls();
  const int nt = omp_get_max_threads();
  particle_split_.prepare(w_.p.size(), nt);
  chunk_split_.prepare(chunk_.size() - 1, nt);
  drift_max_.resize(nt);
  const std::size_t nb = w_.bonds.size();
  bond_loads.resize(nb, w_.p.size());
  std::int64_t done = 0;
  bool rebuild_due = false, select_due = false, blew_up = false;
  // a deforming cell closes a pair at distance up to the listing reach by at most this per step
  // (half to each side of it, as a particle's drift does)
  const Vec3 sr = w_.domain.strain_rate;
  const double cell_close = 0.5 * std::max({std::fabs(sr.x), std::fabs(sr.y), std::fabs(sr.z)}) * dt * list_reach_;
  double travel_out = 0, bound_out = 0;
  const double skin_cap = largest_skin();
  const bool cell_moves = w_.domain.deforming();
#pragma omp parallel num_threads(nt)
  {
    const std::size_t th = omp_get_thread_num();
    const int team = omp_get_num_threads();
    drift_pass(th);
    // this thread's bonds: those of the particles it integrates (BondIndex::build's order), read
    // from the split before anyone prepares it anew
    std::size_t bond0 = 0, bond1 = 0;
    auto bond_share = [&] {
      bond0 = bond_index.share_begin(particle_split_.begin(th));
      bond1 = bond_index.share_begin(particle_split_.end(th));
    };
    if (nb) bond_share();
    double travel = select_travel_, bound = disp_bound_;
    bool pending = select_;
    for (std::int64_t k = 0;; ++k) {
      barrier_.wait(team);
      double v2 = 0;
      for (int t = 0; t < team; ++t) v2 = std::max(v2, drift_max_[t].v2);
      // No particle moved farther than the sum of the steps' largest drifts: since the
      // selection (a pair left out, gap above the margin, cannot touch while twice that stays
      // below the margin) and since the rebuild (a bound on the displacement).
      const double drift = std::sqrt(v2) * dt;
      if (!(drift < 0.5 * skin_) && !(skin_ < skin_cap)) {  // the watchdog: a blow-up the list cannot follow
        if (th == 0) {
          blew_up = true;
          done = k;
        }
        break;
      }
      // a particle this fast (up to half the skin per step: no pair missed yet) gets a list with
      // a larger skin, built now
      const bool enlarge = drift >= 0.25 * skin_ && skin_ < skin_cap;
      travel += drift + cell_close;
      bound += drift;
      const bool select = pending || 2 * travel >= select_margin();
      // A pair can close by twice the largest displacement, a wall contact by displacement +
      // wall travel: rebuild when either passes the skin. The displacement itself (a pass
      // over x and x_ref) only when the bound comes within 0.1 % of that; it replaces the bound.
      const double cell_gap = cell_strain * list_reach_;  // how far the cell's deformation closed pairs
      if (enlarge || std::max(2 * bound + cell_gap, bound + wall_travel) >= 0.999 * skin_) {
        displacement_pass(th);
        barrier_.wait(team);
        double m2 = 0;
        for (int t = 0; t < team; ++t) m2 = std::max(m2, drift_max_[t].m2);
        bound = std::sqrt(m2);
        if (enlarge || 2 * bound + cell_gap > skin_ || bound + wall_travel > skin_) {
          if (th == 0) {
            rebuild_due = true;
            select_due = select;
            travel_out = travel;
            done = k;
          }
          break;
        }
      }
      if (select) travel = 0;
      pending = false;
      // a bond's update reads the drifted particles and no contact data; the finishing pass
      // after the barrier adds the bond forces. Its time counts as the chunks': the bonds follow
      // the particle split, and the chunk split then evens out the two together
      if (nb) {
        const double b0 = omp_get_wtime();
        update_bond_range(w_.bonds, bond_index, w_.p, w_.domain, dt, bond_loads, bond0, bond1);
        chunk_split_.add(th, omp_get_wtime() - b0);
      }
      const bool last = k + 1 == n;
      chunk_pass(th, select, last);
      if (th == 0) particle_split_.prepare(w_.p.size(), team);  // nobody uses it until the barrier
      barrier_.wait(team);
      finish_pass(th, h, !last);
      if (nb) bond_share();
      // a deforming cell: every thread's carry_with_cell in that pass reads the cell before the
      // master deforms it below
      if (cell_moves && !last) barrier_.wait(team);
      if (th == 0) {
        wall_loads();
        servo();
        if (!last) {
          advance_walls();
          chunk_split_.prepare(chunk_.size() - 1, team);  // nobody uses it until the barrier
        } else {
          done = n;
          travel_out = travel;
          bound_out = bound;
        }
      }
      if (last) break;
    }
  }
  if (blew_up) {
    const Particles& p = w_.p;
    std::size_t fast = 0;
    for (std::size_t i = 0; i < p.size(); ++i)
      if (!(norm2(p.v[i]) <= norm2(p.v[fast]))) fast = i;
    throw Error(fmt::format("step {} (t = {:.6g} s)", w_.step, w_.time),
                fmt::format("particle {} moves at {:.3g} m/s, {:.3g} of the skin (at its largest) in one "
                            "step: the run blew up", p.id[fast],
                            norm(p.v[fast]), norm(p.v[fast]) * dt / skin_),
                "lower dt, or look for the overlap or load that launched it; the outputs up to the last row are kept");
  }
  select_travel_ = travel_out;
  disp_bound_ = bound_out;  // 0 after a rebuild (below)
  if (!rebuild_due || done > 0) select_ = false;  // a chunk pass selected, if it was pending
  sync_springs();
  forces_known_ = forces_known_ || done > 0;
  if (!rebuild_due) return done;
  rebuild();
  evaluate(h, select_due);
  servo();
  return done + 1;
}

std::size_t Stepper::pair_contacts() const {
  std::size_t c = 0;
  for (double f : pfn) c += f > 0;
  return c;
}
std::size_t Stepper::wall_contacts() const {
  std::size_t c = 0;
  for (double f : wc.fn) c += f > 0;
  return c;
}

double Stepper::translational_energy() const {
  const Particles& p = w_.p;
  double e = 0;
  for (std::size_t i = 0; i < p.size(); ++i) e += 0.5 * p.m[i] * norm2(p.v[i]);
  return e;
}

void Stepper::watch() {
  const Particles& p = w_.p;
  const std::string at = fmt::format("step {} (t = {:.6g} s)", w_.step, w_.time);
  for (std::size_t i = 0; i < p.size(); ++i)
    if (!std::isfinite(norm2(p.x[i]) + norm2(p.v[i]) + norm2(p.w[i])))
      throw Error(at, fmt::format("particle {} has a non-finite position or velocity: the run blew up", p.id[i]),
                  "look for a non-finite input (gravity, a wall motion) or lower dt; the outputs up to the last row are kept");
  double worst = 0, stored = 0;  // stored: the sum of f_n delta over the contacts
  std::string who;
  for (std::size_t i = 0; i < p.size() && i + 1 < pairs.row.size(); ++i)
    for (std::uint32_t k = pairs.row[i]; k < pairs.row[i + 1]; ++k) {
      if (!(pfn[k] > 0)) continue;
      const std::uint32_t j = pairs.j[k];
      const double overlap = p.r[i] + p.r[j] - norm(w_.domain.min_image(p.x[i] - p.x[j]));
      stored += pfn[k] * overlap;
      const double f = overlap / std::min(p.r[i], p.r[j]);
      if (w_.remove_engulfed && f >= 2.0) continue;  // wholly inside: removed at the next rebuild
      if (f > worst) {
        worst = f;
        who = fmt::format("particles {} and {} overlap", p.id[i], p.id[j]);
      }
    }
  // a wall contact's overlap from its Hertz force: delta = r_c^2 / R* with R* = r (eq. 4.3)
  for (std::size_t i = 0; i < p.size() && i + 1 < wc.row.size(); ++i)
    for (std::uint32_t q = wc.row[i]; q < wc.row[i + 1]; ++q) {
      if (!(wc.fn[q] > 0)) continue;
      const Wall& wall = w_.walls[wc.wall[q]];
      const double rc = hertz_contact_radius(wc.fn[q], p.r[i], w_.materials.pair(p.mat[i], wall.material).e_star);
      const double f = rc * rc / (p.r[i] * p.r[i]);
      stored += wc.fn[q] * f * p.r[i];
      if (f > worst) {
        worst = f;
        who = fmt::format("particle {} overlaps wall '{}'", p.id[i], wall.name);
      }
    }
  if (worst > w_.max_overlap)
    throw Error(at, fmt::format("{} by {:.3g} of the smaller radius, above max_overlap = {:g}: the contact law does not hold there", who, worst, w_.max_overlap),
                "lower dt or the loads and speeds that press them together, or raise [simulation] max_overlap if such overlaps are meant");
  watch_energy(at, stored);
}

// The kinetic energy can only come from the energy the particles held at the last row
// (kinetic, potential above the domain's lowest corner, elastic) and the work the walls did
// since. The elastic energy of a contact is at most 2 f_n delta (Hertz normal 2/5 f_n delta;
// the tangential, twisting and rolling springs below f_n delta for mu up to 1, docs/
// design-notes.md), a bond's its stored energy. Kinetic energy above twice that budget, since
// the last row or since the first, is energy the integration made.
void Stepper::watch_energy(const std::string& at, double stored) {
  const Particles& p = w_.p;
  const Vec3 g = w_.gravity;
  Vec3 bottom;  // the domain corner farthest along gravity
  for (int a = 0; a < 3; ++a) {
    bottom[a] = g[a] > 0 ? w_.domain.hi[a] : w_.domain.lo[a];
    if (g[a] != 0 && w_.domain.periodic[a]) energy_untracked_ = true;  // gravity's work across the images is not bounded
  }
  const double ke = kinetic_energy();
  double pe = 0;
  if (!(g == Vec3{}))
    for (std::size_t i = 0; i < p.size(); ++i) pe += p.m[i] * dot(g, bottom - p.x[i]);
  const double held = ke + std::max(pe, 0.0) + 2 * stored + w_.bonds.stored_energy();
  if (energy_open_ && !energy_untracked_) {
    const double since_row = energy_row_ + std::max(wall_work_, 0.0);
    const double since_first = energy_first_ + std::max(work_first_ + wall_work_, 0.0);
    if (ke > 2 * std::min(since_row, since_first) && ke > 0) {
      std::size_t fast = 0;
      for (std::size_t i = 0; i < p.size(); ++i)
        if (p.m[i] * norm2(p.v[i]) > p.m[fast] * norm2(p.v[fast])) fast = i;
      throw Error(at, fmt::format("the kinetic energy, {:.4g} J, is more than twice what the particles held and the walls "
                                  "gave them ({:.4g} J since the last row, {:.4g} J since the first): the integration "
                                  "made energy (fastest: particle {} at {:.3g} m/s)",
                                  ke, since_row, since_first, p.id[fast], norm(p.v[fast])),
                  "lower dt ([simulation] dt_fraction) or the stiffest contact's or bond's stiffness, and look for "
                  "overlaps at the start; the outputs up to the last row are kept");
    }
  }
  if (energy_untracked_ || !energy_open_) {  // a new reference from this row on
    energy_first_ = held;
    work_first_ = 0;
  } else {
    work_first_ += wall_work_;
  }
  energy_open_ = !energy_untracked_;
  energy_untracked_ = false;
  energy_row_ = held;
  wall_work_ = 0;
}

double Stepper::kinetic_energy() const {
  const Particles& p = w_.p;
  double e = 0;
  for (std::size_t i = 0; i < p.size(); ++i) e += 0.5 * p.m[i] * norm2(p.v[i]) + 0.5 / p.inv_i[i] * norm2(p.w[i]);
  return e;
}

}  // namespace emdem
