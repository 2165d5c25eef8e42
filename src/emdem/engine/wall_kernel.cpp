#include "emdem/engine/wall_kernel.hpp"

#include <cmath>

namespace emdem {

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
    Vec3 ti = r.torque_i, tj;
    rolling_cdt(pp, r.fn_elastic, g, false, ti, tj);
    in->a[In::SX][o] = s.x; in->a[In::SY][o] = s.y; in->a[In::SZ][o] = s.z;
    out->a[Out::FX][o] = r.force.x; out->a[Out::FY][o] = r.force.y; out->a[Out::FZ][o] = r.force.z;
    out->a[Out::TX][o] = ti.x; out->a[Out::TY][o] = ti.y; out->a[Out::TZ][o] = ti.z;
    out->a[Out::FN][o] = r.fn_elastic;
  }
}

}  // namespace emdem
