#include "emdem/engine/wall_kernel.hpp"

#include <cmath>

namespace emdem {

namespace {
// rolling_cdt for a wall contact (no j side) with selects in place of its branches: the same
// operations, so the same bits
[[gnu::always_inline]] inline Vec3 rolling_on_wall(const PairParams& p, double fn, const ContactGeom& g, Vec3 ti) {
  constexpr double eps = 1e-14;
  const bool on = (p.rolling != RollingModel::None) & (p.rolling_friction > 0) & (fn > 0);
  const bool own = p.rolling == RollingModel::CdtOwn;
  const Vec3 rel = g.w_i - g.w_j;
  const Vec3 w = {own ? g.w_i.x : rel.x, own ? g.w_i.y : rel.y, own ? g.w_i.z : rel.z};
  const double wn = norm(w);
  const bool turns = on & (wn > eps);
  const double safe = turns ? wn : 1.0;
  const Vec3 own_t = ti - g.w_i * (p.rolling_friction * fn * g.arm_i / safe);
  const Vec3 rel_t = ti + w * (-p.rolling_friction * fn * g.r_star / safe);
  const Vec3 r = {own ? own_t.x : rel_t.x, own ? own_t.y : rel_t.y, own ? own_t.z : rel_t.z};
  return {turns ? r.x : ti.x, turns ? r.y : ti.y, turns ? r.z : ti.z};
}
}  // namespace

void compute_walls(WallInputs& in_ref, const PairParams* __restrict table, double dt, std::size_t n,
                   WallOutputs& out_ref) {
  WallInputs* __restrict in = &in_ref;
  WallOutputs* __restrict out = &out_ref;
  using In = WallInputs;
  using Out = WallOutputs;
#pragma GCC ivdep
  for (std::size_t o = 0; o < n; ++o) {
    const ContactGeom g = wall_geometry(*in, o);
    const PairParams& pp = table[in->pp[o]];
    Vec3 s{in->a[In::SX][o], in->a[In::SY][o], in->a[In::SZ][o]};
    const ContactOut r = hertz_mindlin(pp, g, dt, s);
    const Vec3 ti = rolling_on_wall(pp, r.fn_elastic, g, r.torque_i);
    in->a[In::SX][o] = s.x; in->a[In::SY][o] = s.y; in->a[In::SZ][o] = s.z;
    out->a[Out::FX][o] = r.force.x; out->a[Out::FY][o] = r.force.y; out->a[Out::FZ][o] = r.force.z;
    out->a[Out::TX][o] = ti.x; out->a[Out::TY][o] = ti.y; out->a[Out::TZ][o] = ti.z;
    out->a[Out::FN][o] = r.fn_elastic;
  }
}

}  // namespace emdem
