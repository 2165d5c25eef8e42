// The wall contact kernel, in the pair kernel's stages: the stepper gathers each touching
// contact of an analytic wall (plane, cylinder, annulus) into one array per quantity, the
// compute stage evaluates the composed contact law over those arrays without branches
// (vectorised by the compiler), and the stepper adds the results to the particles and walls.
// It gives the numbers of contact_force() on one contact (a test compares them).
#pragma once
#include <cstddef>
#include <cstdint>

#include "emdem/core/materials.hpp"
#include "emdem/core/particles.hpp"
#include "emdem/geometry/wall.hpp"
#include "emdem/model/hertz_mindlin.hpp"

namespace emdem {

constexpr std::size_t kWallBlock = 64;  // contacts per block

// Stage inputs of one block, at slot o.
struct WallInputs {
  enum : int { NX, NY, NZ, DELTA, R, M, ARM, VX, VY, VZ, WIX, WIY, WIZ, WJX, WJY, WJZ, SX, SY, SZ, kCount };
  alignas(64) double a[kCount][kWallBlock];  // normal, overlap, radius, mass, arm, v_rel, w_i, w_wall, spring
  alignas(64) std::uint32_t pp[kWallBlock];  // pair-parameter index mat_i * materials + mat_wall
};

// Stage outputs: force and torque on the particle, elastic normal force; the springs are
// updated in place (in.a[SX..SZ]).
struct WallOutputs {
  enum : int { FX, FY, FZ, TX, TY, TZ, FN, kCount };
  alignas(64) double a[kCount][kWallBlock];
};

// Per slot, the contact point (world) and whether the particle touches (1) or not (0).
struct WallPoints {
  enum : int { X, Y, Z, HIT, kCount };
  alignas(64) double a[kCount][kWallBlock];
};

// The contact geometry of slot o.
[[gnu::always_inline]] inline ContactGeom wall_geometry(const WallInputs& in, std::size_t o) {
  using In = WallInputs;
  ContactGeom g;
  g.n = {in.a[In::NX][o], in.a[In::NY][o], in.a[In::NZ][o]};
  g.delta = in.a[In::DELTA][o];
  g.r_star = in.a[In::R][o];
  g.m_star = in.a[In::M][o];
  g.arm_i = in.a[In::ARM][o];
  g.arm_j = 0;
  g.v_rel = {in.a[In::VX][o], in.a[In::VY][o], in.a[In::VZ][o]};
  g.w_i = {in.a[In::WIX][o], in.a[In::WIY][o], in.a[In::WIZ][o]};
  g.w_j = {in.a[In::WJX][o], in.a[In::WJY][o], in.a[In::WJZ][o]};
  return g;
}

// The geometry of a sphere (centre x, velocity v, spin w, radius r, mass m) against a wall
// surface at distance gap along the unit normal n (from the wall to the centre; gap = r: no
// overlap), the wall translating at vel and spinning at `spin` about the point tp (as
// Wall::velocity_at); cp: the contact point. The scalar paths and the block loop share it.
[[gnu::always_inline]] inline ContactGeom sphere_wall_geometry(const Vec3& x, const Vec3& v, const Vec3& w, double r,
                                                               double m, const Vec3& n, double gap, const Vec3& vel,
                                                               const Vec3& spin, const Vec3& tp, Vec3& cp) {
  ContactGeom g;
  g.n = n;
  g.delta = r - gap;
  g.r_star = r;
  g.m_star = m;
  g.arm_i = r - 0.5 * g.delta;
  g.arm_j = 0;
  cp = x - n * g.arm_i;
  g.v_rel = v + cross(w, n * (-g.arm_i)) - (vel + cross(spin, cp - tp));
  g.w_i = w;
  g.w_j = spin;
  return g;
}

// Slot o from a contact's geometry (a wall as j: arm_j = 0), its spring and pair parameters;
// wall_geometry(in, o) gives the geometry back.
[[gnu::always_inline]] inline void put_wall_contact(WallInputs& in, std::size_t o, const ContactGeom& g,
                                                    const Vec3& spring, std::uint32_t pp) {
  using In = WallInputs;
  const Vec3* vals[5] = {&g.n, &g.v_rel, &g.w_i, &g.w_j, &spring};
  const int field[5] = {In::NX, In::VX, In::WIX, In::WJX, In::SX};
  for (int c = 0; c < 5; ++c) {
    in.a[field[c]][o] = vals[c]->x;
    in.a[field[c] + 1][o] = vals[c]->y;
    in.a[field[c] + 2][o] = vals[c]->z;
  }
  in.a[In::DELTA][o] = g.delta;
  in.a[In::R][o] = g.r_star;
  in.a[In::M][o] = g.m_star;
  in.a[In::ARM][o] = g.arm_i;
  in.pp[o] = pp;
}

// The inputs of slots [0, n): particle owner[o] against one wall met unturned
// (Wall::met_unturned), whose shape type is T, with the spring spring[slot[o]]. The particles'
// data are gathered first, then their geometry and kinematics computed in one loop over the
// block (vectorised), the numbers of Wall::query and of one contact's geometry. A slot whose
// particle does not touch gets delta = 0 and the wall's normal (the kernel then gives it no force
// and clears its spring).
template <WallType T>
void wall_block_inputs(const Wall& wall, const Particles& p, const Vec3* spring, const std::uint32_t* owner,
                       const std::uint32_t* slot, std::size_t n, WallInputs& in, WallPoints& cp);

// Hertz-Mindlin with rolling friction (contact_force with a wall as j) of the n contacts of a
// block; contact models beyond Hertz-Mindlin are the caller's (extend_contact) afterwards.
void compute_walls(WallInputs& in, const PairParams* table, double dt, std::size_t n, WallOutputs& out);

}  // namespace emdem
