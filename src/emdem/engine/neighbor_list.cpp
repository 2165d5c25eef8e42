#include "emdem/engine/neighbor_list.hpp"

#include <omp.h>

#include <algorithm>
#include <cmath>
#include <string>

#include "emdem/core/error.hpp"

namespace emdem {

void PairList::fill_first(std::size_t n) {
  i.resize(j.size());
  for (std::size_t a = 0; a < n; ++a)
    for (std::uint32_t k = row[a]; k < row[a + 1]; ++k) i[k] = static_cast<std::uint32_t>(a);
}

void CellGrid::setup(const Domain& d, double cell, std::size_t n_particles) {
  dom_ = d;
  const Vec3 L = d.length();
  // keep the cell count bounded for sparse systems
  const double max_cells = 8.0 * static_cast<double>(n_particles) + 1e5;
  for (;;) {
    double total = 1;
    for (int a = 0; a < 3; ++a) {
      nc_[a] = std::max(1, static_cast<int>(std::floor(L[a] / cell)));
      total *= nc_[a];
    }
    if (total <= max_cells) break;
    cell *= 1.25;
  }
  for (int a = 0; a < 3; ++a) {
    inv_[a] = nc_[a] / L[a];
    if (d.periodic[a] && L[a] < 2 * cell * 0.999999 && L[a] < cell)
      throw Error("domain", "periodic length along axis " + std::to_string(a) + " (" + std::to_string(L[a]) +
                                " m) is shorter than the interaction range " + std::to_string(cell) + " m",
                  "make the periodic box at least two particle diameters plus the skin long");
  }
  const std::size_t nc = static_cast<std::size_t>(count());
  if (rank_.size() != nc || order_.size() != nc) {  // Morton order of the cells, when the grid changed
    auto spread = [](std::uint64_t v) {  // 21 bits -> every third bit
      v &= 0x1fffff;
      v = (v | v << 32) & 0x1f00000000ffffULL;
      v = (v | v << 16) & 0x1f0000ff0000ffULL;
      v = (v | v << 8) & 0x100f00f00f00f00fULL;
      v = (v | v << 4) & 0x10c30c30c30c30c3ULL;
      v = (v | v << 2) & 0x1249249249249249ULL;
      return v;
    };
    std::vector<std::pair<std::uint64_t, std::uint32_t>> keys(nc);
    for (std::size_t c = 0; c < nc; ++c) {
      const std::uint64_t x = c % nc_[0], y = (c / nc_[0]) % nc_[1], z = c / (static_cast<std::size_t>(nc_[0]) * nc_[1]);
      keys[c] = {spread(x) | spread(y) << 1 | spread(z) << 2, static_cast<std::uint32_t>(c)};
    }
    std::sort(keys.begin(), keys.end());
    rank_.resize(nc);
    order_.resize(nc);
    for (std::size_t k = 0; k < nc; ++k) {
      order_[k] = keys[k].second;
      rank_[keys[k].second] = static_cast<std::uint32_t>(k);
    }
  }
  start_.assign(nc, 0);
  end_.assign(nc, 0);
  int k = 0;
  for (int dz = -1; dz <= 1; ++dz)
    for (int dy = -1; dy <= 1; ++dy)
      for (int dx = -1; dx <= 1; ++dx) stencil_[k++] = (dz * nc_[1] + dy) * nc_[0] + dx;
}

int CellGrid::cell_of(const Vec3& x, int c[3]) const {
  for (int a = 0; a < 3; ++a) {
    c[a] = static_cast<int>(std::floor((x[a] - dom_.lo[a]) * inv_[a]));
    c[a] = std::clamp(c[a], 0, nc_[a] - 1);
  }
  return (c[2] * nc_[1] + c[1]) * nc_[0] + c[0];
}

int CellGrid::cell_of(const Vec3& x) const {
  int c[3];
  return cell_of(x, c);
}

std::vector<std::uint32_t> CellGrid::sort_order(const std::vector<Vec3>& x) const {
  std::vector<std::uint32_t> cnt(count() + 1, 0), key(x.size());
  for (std::size_t i = 0; i < x.size(); ++i) {
    key[i] = rank_[cell_of(x[i])];
    ++cnt[key[i] + 1];
  }
  for (int c = 0; c < count(); ++c) cnt[c + 1] += cnt[c];
  std::vector<std::uint32_t> perm(x.size());
  for (std::size_t i = 0; i < x.size(); ++i) perm[cnt[key[i]]++] = static_cast<std::uint32_t>(i);
  return perm;
}

void CellGrid::bin(const std::vector<Vec3>& x) {
  // particles are in Morton order of their cells: each cell's particles are contiguous
  std::vector<std::uint32_t> cnt(count(), 0);
  for (const Vec3& p : x) ++cnt[cell_of(p)];
  std::uint32_t acc = 0;
  for (std::size_t k = 0; k < order_.size(); ++k) {
    const std::uint32_t c = order_[k];
    start_[c] = acc;
    acc += cnt[c];
    end_[c] = acc;
  }
}

void CellGrid::neighbours(int c, const int cc[3], std::vector<int>& out) const {
  out.clear();
  // the particles of a cell of lower Morton rank all come before those of c
  const std::uint32_t own = rank_[c];
  if (cc[0] > 0 && cc[1] > 0 && cc[2] > 0 && cc[0] < nc_[0] - 1 && cc[1] < nc_[1] - 1 && cc[2] < nc_[2] - 1) {
    for (int k = 0; k < 27; ++k)  // inner cell: its 27 cells are distinct and need no wrap
      if (rank_[c + stencil_[k]] >= own) out.push_back(c + stencil_[k]);
    return;
  }
  int lo[3], hi[3];
  for (int a = 0; a < 3; ++a) {
    lo[a] = -1; hi[a] = 1;
    if (dom_.periodic[a]) {
      if (nc_[a] == 1) lo[a] = hi[a] = 0;
      else if (nc_[a] == 2) { lo[a] = 0; hi[a] = 1; }
    }
  }
  for (int dz = lo[2]; dz <= hi[2]; ++dz)
    for (int dy = lo[1]; dy <= hi[1]; ++dy)
      for (int dx = lo[0]; dx <= hi[0]; ++dx) {
        int n[3] = {cc[0] + dx, cc[1] + dy, cc[2] + dz};
        bool ok = true;
        for (int a = 0; a < 3; ++a) {
          if (n[a] < 0 || n[a] >= nc_[a]) {
            if (!dom_.periodic[a]) { ok = false; break; }
            n[a] = (n[a] + nc_[a]) % nc_[a];
          }
        }
        if (!ok) continue;
        const int nb = (n[2] * nc_[1] + n[1]) * nc_[0] + n[0];
        if (rank_[nb] >= own) out.push_back(nb);
      }
}

void build_pairs(const CellGrid& grid, const Particles& p, const Domain& d, double skin, PairList& out) {
  const std::size_t n = p.size();
  const bool per = d.any_periodic();
  out.row.assign(n + 1, 0);
  // blocks of particles handed to whichever thread is free, each into its own buffer, joined
  // after the count: a pour's settled part has many times the pairs per particle of its
  // falling part, and equal particle counts per thread left one thread waiting
  constexpr std::size_t kBlock = 256;
  const std::size_t nb_blocks = (n + kBlock - 1) / kBlock;
  std::vector<std::vector<std::uint32_t>> bufs(nb_blocks);
#pragma omp parallel
  {
    std::vector<int> nb;
#pragma omp for schedule(dynamic, 1)
    for (std::size_t b = 0; b < nb_blocks; ++b) {
      auto& buf = bufs[b];
      buf.reserve(8 * kBlock);
      int last = -1;
      for (std::size_t i = b * kBlock, e = std::min(n, i + kBlock); i < e; ++i) {
        int cc[3];
        const int c = grid.cell_of(p.x[i], cc);
        if (c != last) {
          grid.neighbours(c, cc, nb);
          last = c;
        }
        const std::size_t before = buf.size();
        for (int c2 : nb)
          for (std::uint32_t j = std::max<std::uint32_t>(grid.start(c2), static_cast<std::uint32_t>(i) + 1); j < grid.end(c2); ++j) {
            Vec3 dx = p.x[i] - p.x[j];
            if (per) dx = d.min_image(dx);
            const double cut = p.r[i] + p.r[j] + skin;
            if (norm2(dx) < cut * cut) buf.push_back(j);
          }
        std::sort(buf.begin() + before, buf.end());  // rows increasing in j (a few entries)
        out.row[i + 1] = static_cast<std::uint32_t>(buf.size() - before);
      }
    }
  }
  for (std::size_t i = 0; i < n; ++i) out.row[i + 1] += out.row[i];
  out.j.resize(out.row[n]);
#pragma omp parallel for schedule(static)
  for (std::size_t b = 0; b < nb_blocks; ++b)
    std::copy(bufs[b].begin(), bufs[b].end(), out.j.begin() + out.row[b * kBlock]);
  out.spring.assign(out.j.size(), Vec3{});
  out.fill_first(n);
}

void transfer_history(const PairList& old, const std::vector<std::uint32_t>& perm, std::size_t old_n,
                      PairList& now, const std::function<int(std::uint32_t, std::uint32_t)>& vectors) {
  if (old.j.empty()) return;
  const std::size_t n = now.row.size() - 1;
  if (old.row.size() != old_n + 1) return;
#pragma omp parallel for schedule(static)
  for (std::size_t a = 0; a < n; ++a) {
    const std::uint32_t oa = perm[a];
    for (std::uint32_t k = now.row[a]; k < now.row[a + 1]; ++k) {
      const std::uint32_t ob = perm[now.j[k]];
      const std::uint32_t lo = std::min(oa, ob), hi = std::max(oa, ob);
      auto b = old.j.begin() + old.row[lo], e = old.j.begin() + old.row[lo + 1];
      auto it = std::lower_bound(b, e, hi);
      if (it != e && *it == hi) {
        const std::size_t ko = it - old.j.begin();
        const Vec3 s = old.spring[ko];
        now.spring[k] = oa < ob ? s : -s;
        const int hw = now.history_width;
        if (hw > 0 && old.history_width == hw) {
          const double sign = oa < ob ? 1.0 : -1.0;
          const int nv = sign < 0 && vectors ? vectors(a, now.j[k]) : 0;
          for (int h = 0; h < hw; ++h) now.hist[k * hw + h] = old.hist[ko * hw + h] * (h < nv ? sign : 1.0);
        }
      }
    }
  }
}

}  // namespace emdem
