#include "emdem/engine/pair_kernel.hpp"

#include <cmath>

#include "emdem/model/hertz_mindlin.hpp"
#include "emdem/core/intrinsics.hpp"

#if defined(__AVX512F__) && defined(__AVX512VL__)
#define EMDEM_GATHER_AVX512 1
#include <immintrin.h>
#else
#define EMDEM_GATHER_AVX512 0
#endif

namespace emdem {

using In = PairInputs;

namespace {
// block slots [o0, o1) from pairs q0 + o
void gather_scalar(const PairSource& s, std::size_t q0, std::size_t o0, std::size_t o1, PairInputs& in) {
  for (std::size_t o = o0; o < o1; ++o) {
    const std::size_t q = q0 + o;
    const std::uint32_t i = s.pi[q], j = s.pj[q];
    const Vec3 d = s.x[i] - s.x[j];
    const Vec3 vals[5] = {d, s.v[i], s.v[j], s.w[i], s.w[j]};
    for (int f = 0; f < 5; ++f) {
      in.a[In::DX + 3 * f][o] = vals[f].x;
      in.a[In::DX + 3 * f + 1][o] = vals[f].y;
      in.a[In::DX + 3 * f + 2][o] = vals[f].z;
    }
    in.a[In::RI][o] = s.r[i];
    in.a[In::RJ][o] = s.r[j];
    in.a[In::MI][o] = s.m[i];
    in.a[In::MJ][o] = s.m[j];
    in.pp[o] = static_cast<std::uint32_t>(s.mat[i] * s.materials + s.mat[j]);
  }
}
}  // namespace

void gather_pairs_portable(const PairSource& s, std::size_t q0, std::size_t n, PairInputs& in) {
  gather_scalar(s, q0, 0, n, in);
}

#if EMDEM_GATHER_AVX512
EMDEM_INTRINSICS_BEGIN
namespace {

// Rows row(0..7) of a Vec3 array as vectors of their x, y and z: each row a 3-element masked
// load (nothing read beyond the Vec3), two rows to a register, then two rounds of two-source
// permutes.
template <class Row>
inline void rows3(Row row, __m512d& X, __m512d& Y, __m512d& Z) {
  const __m512d a01 = _mm512_insertf64x4(_mm512_zextpd256_pd512(row(0)), row(1), 1);
  const __m512d a23 = _mm512_insertf64x4(_mm512_zextpd256_pd512(row(2)), row(3), 1);
  const __m512d a45 = _mm512_insertf64x4(_mm512_zextpd256_pd512(row(4)), row(5), 1);
  const __m512d a67 = _mm512_insertf64x4(_mm512_zextpd256_pd512(row(6)), row(7), 1);
  // a01 = x0 y0 z0 . x1 y1 z1 . (and so on): first x0..x3 y0..y3 and z0..z3 of four rows
  const __m512i xy = _mm512_set_epi64(13, 9, 5, 1, 12, 8, 4, 0);
  const __m512i zz = _mm512_set_epi64(14, 10, 6, 2, 14, 10, 6, 2);
  const __m512d b0 = _mm512_permutex2var_pd(a01, xy, a23), b1 = _mm512_permutex2var_pd(a45, xy, a67);
  const __m512d c0 = _mm512_permutex2var_pd(a01, zz, a23), c1 = _mm512_permutex2var_pd(a45, zz, a67);
  const __m512i lo = _mm512_set_epi64(11, 10, 9, 8, 3, 2, 1, 0), hi = _mm512_set_epi64(15, 14, 13, 12, 7, 6, 5, 4);
  X = _mm512_permutex2var_pd(b0, lo, b1);
  Y = _mm512_permutex2var_pd(b0, hi, b1);
  Z = _mm512_permutex2var_pd(c0, lo, c1);
}

inline __m256d load3(const Vec3& v) { return _mm256_maskz_loadu_pd(0x7, &v.x); }

template <class Row>
inline void put3(Row row, PairInputs& in, int field, std::size_t o) {
  __m512d X, Y, Z;
  rows3(row, X, Y, Z);
  _mm512_store_pd(&in.a[field][o], X);
  _mm512_store_pd(&in.a[field + 1][o], Y);
  _mm512_store_pd(&in.a[field + 2][o], Z);
}

}  // namespace

void gather_pairs(const PairSource& s, std::size_t q0, std::size_t n, PairInputs& in) {
  const std::size_t n8 = n & ~std::size_t{7};
  for (std::size_t o = 0; o < n8; o += 8) {
    const std::uint32_t* pi = s.pi + q0 + o;
    const std::uint32_t* pj = s.pj + q0 + o;
    __m512d xi, yi, zi, xj, yj, zj;
    rows3([&](int u) { return load3(s.x[pi[u]]); }, xi, yi, zi);
    rows3([&](int u) { return load3(s.x[pj[u]]); }, xj, yj, zj);
    _mm512_store_pd(&in.a[In::DX][o], _mm512_sub_pd(xi, xj));
    _mm512_store_pd(&in.a[In::DY][o], _mm512_sub_pd(yi, yj));
    _mm512_store_pd(&in.a[In::DZ][o], _mm512_sub_pd(zi, zj));
    put3([&](int u) { return load3(s.v[pi[u]]); }, in, In::VIX, o);
    put3([&](int u) { return load3(s.v[pj[u]]); }, in, In::VJX, o);
    put3([&](int u) { return load3(s.w[pi[u]]); }, in, In::WIX, o);
    put3([&](int u) { return load3(s.w[pj[u]]); }, in, In::WJX, o);
    // per-particle scalars: element loads (vgatherdpd ran no faster here)
    auto col = [&](const double* a, const std::uint32_t* ix) {
      return _mm512_set_pd(a[ix[7]], a[ix[6]], a[ix[5]], a[ix[4]], a[ix[3]], a[ix[2]], a[ix[1]], a[ix[0]]);
    };
    _mm512_store_pd(&in.a[In::RI][o], col(s.r, pi));
    _mm512_store_pd(&in.a[In::RJ][o], col(s.r, pj));
    _mm512_store_pd(&in.a[In::MI][o], col(s.m, pi));
    _mm512_store_pd(&in.a[In::MJ][o], col(s.m, pj));
    for (int u = 0; u < 8; ++u) in.pp[o + u] = static_cast<std::uint32_t>(s.mat[pi[u]] * s.materials + s.mat[pj[u]]);
  }
  gather_scalar(s, q0, n8, n, in);  // the last few pairs
}
bool gather_pairs_vectorised() { return true; }
EMDEM_INTRINSICS_END
#else
void gather_pairs(const PairSource& s, std::size_t q0, std::size_t n, PairInputs& in) {
  gather_pairs_portable(s, q0, n, in);
}
bool gather_pairs_vectorised() { return false; }
#endif

namespace {
// Flat over the block and free of branches; every array is read and written in sequence
// except the pair parameters (gathered through pp, or with One the row of slot 0 for every
// pair, read once as loop constants).
template <bool Periodic, bool Rolling, bool One>
void pair_law(const PairInputs& in_ref, double* const spring[3], const PairParams* __restrict table, const Domain& dom,
              double dt, std::size_t n, PairOutputs& out_ref) {
  const PairInputs* __restrict in = &in_ref;
  PairOutputs* __restrict out = &out_ref;
  double* __restrict sx = spring[0];
  double* __restrict sy = spring[1];
  double* __restrict sz = spring[2];
  using Out = PairOutputs;
  const Domain cell = dom;  // a local copy: the loop reads the cell without aliasing the outputs
  const PairParams first = table[in->pp[0]];
#pragma GCC ivdep
  for (std::size_t o = 0; o < n; ++o) {
    const ContactGeom g = pair_geometry<Periodic>(*in, o, cell);
    Vec3 s{sx[o], sy[o], sz[o]};
    const PairParams& pp = One ? first : table[in->pp[o]];
    ContactOut r = hertz_mindlin(pp, g, dt, s);
    if constexpr (Rolling) rolling_cdt(pp, r.fn_elastic, g, true, r.torque_i, r.torque_j);
    sx[o] = s.x; sy[o] = s.y; sz[o] = s.z;
    out->a[Out::FX][o] = r.force.x; out->a[Out::FY][o] = r.force.y; out->a[Out::FZ][o] = r.force.z;
    out->a[Out::TIX][o] = r.torque_i.x; out->a[Out::TIY][o] = r.torque_i.y; out->a[Out::TIZ][o] = r.torque_i.z;
    out->a[Out::TJX][o] = r.torque_j.x; out->a[Out::TJY][o] = r.torque_j.y; out->a[Out::TJZ][o] = r.torque_j.z;
    out->a[Out::FN][o] = r.fn_elastic;
  }
}
}  // namespace

template <bool Periodic, bool Rolling>
void compute_pairs(const PairInputs& in, double* const spring[3], const PairParams* table, const Domain& dom, double dt,
                   std::size_t n, PairOutputs& out) {
  if (n == 0) return;
  if (one_pair_row(in.pp, n)) pair_law<Periodic, Rolling, true>(in, spring, table, dom, dt, n, out);
  else pair_law<Periodic, Rolling, false>(in, spring, table, dom, dt, n, out);
}

#define EMDEM_COMPUTE_PAIRS(P, R)                                                                         \
  template void compute_pairs<P, R>(const PairInputs&, double* const[3], const PairParams*, const Domain&, double, \
                                    std::size_t, PairOutputs&);
EMDEM_COMPUTE_PAIRS(false, false)
EMDEM_COMPUTE_PAIRS(false, true)
EMDEM_COMPUTE_PAIRS(true, false)
EMDEM_COMPUTE_PAIRS(true, true)
#undef EMDEM_COMPUTE_PAIRS

}  // namespace emdem
