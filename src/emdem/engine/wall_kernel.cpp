#include "emdem/engine/wall_kernel.hpp"

#include <cmath>

namespace emdem {

namespace {
// The contact law over a block; with One every contact has the pair parameters of slot 0 (one
// material against the wall, the common case), read once as loop constants.
template <bool One>
void wall_law(WallInputs& in_ref, const PairParams* __restrict table, double dt, std::size_t n, WallOutputs& out_ref) {
  WallInputs* __restrict in = &in_ref;
  WallOutputs* __restrict out = &out_ref;
  using In = WallInputs;
  using Out = WallOutputs;
  const PairParams first = table[in->pp[0]];
#pragma GCC ivdep
  for (std::size_t o = 0; o < n; ++o) {
    const ContactGeom g = wall_geometry(*in, o);
    const PairParams& pp = One ? first : table[in->pp[o]];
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
}  // namespace

void compute_walls(WallInputs& in, const PairParams* table, double dt, std::size_t n, WallOutputs& out) {
  if (n == 0) return;
  if (one_pair_row(in.pp, n)) wall_law<true>(in, table, dt, n, out);
  else wall_law<false>(in, table, dt, n, out);
}

namespace {
// The geometry of contacts [0, n) of a block whose particle states are staged (the centres in
// the contact point's rows), against shape s met unturned, written over the staged values.
template <WallType T>
void block_geometry(const WallShape& shape, const Wall& wall, std::size_t n, WallInputs& in_ref, WallPoints& cp_ref) {
  using In = WallInputs;
  using P = WallPoints;
  WallInputs* __restrict in = &in_ref;
  WallPoints* __restrict cp = &cp_ref;
  // the wall's frame and motion as loop constants
  const Vec3 disp = wall.disp, ap = wall.motion.axis_point, vel = wall.vel, tp = wall.torque_point();
  const Vec3 spin = wall.motion.axis * wall.motion.angular_velocity;
#pragma GCC ivdep
  for (std::size_t o = 0; o < n; ++o) {
    const Vec3 x{cp->a[P::X][o], cp->a[P::Y][o], cp->a[P::Z][o]};
    const double r = in->a[In::R][o];
    const Vec3 q = x - disp - ap + ap;  // to_ref(x, 0)
    double gap;
    Vec3 nq, at;
    bool face;
    const bool hit = shape_gap<T>(shape, q, gap, nq, at, face) & (gap < r);
    const Vec3 v{in->a[In::VX][o], in->a[In::VY][o], in->a[In::VZ][o]};
    const Vec3 w{in->a[In::WIX][o], in->a[In::WIY][o], in->a[In::WIZ][o]};
    Vec3 c;
    const ContactGeom g = sphere_wall_geometry(x, v, w, r, in->a[In::M][o], select(hit, nq, shape.normal),
                                               hit ? gap : r, vel, spin, tp, c);
    in->a[In::NX][o] = g.n.x; in->a[In::NY][o] = g.n.y; in->a[In::NZ][o] = g.n.z;
    in->a[In::DELTA][o] = g.delta;
    in->a[In::ARM][o] = g.arm_i;
    in->a[In::VX][o] = g.v_rel.x; in->a[In::VY][o] = g.v_rel.y; in->a[In::VZ][o] = g.v_rel.z;
    in->a[In::WJX][o] = spin.x; in->a[In::WJY][o] = spin.y; in->a[In::WJZ][o] = spin.z;
    cp->a[P::X][o] = c.x; cp->a[P::Y][o] = c.y; cp->a[P::Z][o] = c.z;
    cp->a[P::HIT][o] = hit ? 1.0 : 0.0;
  }
}

// Whether every staged centre of the block lies in front of the annulus' face and over it
// (between its rims): the annulus is then met as its plane, whose closest point, normal and
// gap are the face's (no rim or side can be nearer).
bool all_over_face(const WallShape& s, const Wall& wall, std::size_t n, const WallPoints& cp) {
  using P = WallPoints;
  const Vec3 origin = s.point + wall.disp;
  const double in2 = s.r_in * s.r_in, out2 = s.r_out * s.r_out;
  int over = 1;
  for (std::size_t o = 0; o < n; ++o) {
    const Vec3 d = Vec3{cp.a[P::X][o], cp.a[P::Y][o], cp.a[P::Z][o]} - origin;
    const double h = dot(d, s.normal), rho2 = norm2(d - s.normal * h);
    over &= (h >= 0) & (rho2 >= in2) & (rho2 <= out2);
  }
  return over != 0;
}
}  // namespace

template <WallType T>
void wall_block_inputs(const Wall& wall, const Particles& p, const Vec3* spring, const std::uint32_t* owner,
                       const std::uint32_t* slot, std::size_t n, WallInputs& in_ref, WallPoints& cp_ref) {
  using In = WallInputs;
  using P = WallPoints;
  WallInputs* __restrict in = &in_ref;
  WallPoints* __restrict cp = &cp_ref;
  // the particles' position (into the contact point's rows), speed, spin, radius, mass; the springs
  for (std::size_t o = 0; o < n; ++o) {
    const std::uint32_t i = owner[o];
    const Vec3 &x = p.x[i], &v = p.v[i], &w = p.w[i], &s = spring[slot[o]];
    cp->a[P::X][o] = x.x; cp->a[P::Y][o] = x.y; cp->a[P::Z][o] = x.z;
    in->a[In::VX][o] = v.x; in->a[In::VY][o] = v.y; in->a[In::VZ][o] = v.z;
    in->a[In::WIX][o] = w.x; in->a[In::WIY][o] = w.y; in->a[In::WIZ][o] = w.z;
    in->a[In::SX][o] = s.x; in->a[In::SY][o] = s.y; in->a[In::SZ][o] = s.z;
    in->a[In::R][o] = p.r[i];
    in->a[In::M][o] = p.m[i];
  }
  const WallShape shape = wall.shape();
  if constexpr (T == WallType::Annulus)
    if (all_over_face(shape, wall, n, *cp)) return block_geometry<WallType::Plane>(shape, wall, n, *in, *cp);
  block_geometry<T>(shape, wall, n, *in, *cp);
}

template void wall_block_inputs<WallType::Plane>(const Wall&, const Particles&, const Vec3*, const std::uint32_t*,
                                                 const std::uint32_t*, std::size_t, WallInputs&, WallPoints&);
template void wall_block_inputs<WallType::Cylinder>(const Wall&, const Particles&, const Vec3*, const std::uint32_t*,
                                                    const std::uint32_t*, std::size_t, WallInputs&, WallPoints&);
template void wall_block_inputs<WallType::Annulus>(const Wall&, const Particles&, const Vec3*, const std::uint32_t*,
                                                   const std::uint32_t*, std::size_t, WallInputs&, WallPoints&);

}  // namespace emdem
