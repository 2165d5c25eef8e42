// The contact-model registry: one row per model, chosen per material pair in the case file
// (`model = "hm" | "hmd" | "hmt" | "hmdt" | "hml"` in [[interactions]]). A pair's PairParams::model is
// its row. Row 0, Hertz-Mindlin, is the force kernel's own stage; the others run after it on
// the pairs of their model, block by block (for_each_extended_model), with the history of
// model/contact_history.hpp.
#pragma once
#include <array>
#include <string>
#include <tuple>
#include <utility>

#include "emdem/model/hertz_mindlin.hpp"
#include "emdem/model/hmd.hpp"
#include "emdem/model/hmdt.hpp"
#include "emdem/model/hml.hpp"
#include "emdem/model/hmt.hpp"

namespace emdem {

struct Hm {
  static constexpr const char* name = "hm";
  static constexpr int history = 0, vectors = 0;
  static constexpr const char* doc = "Hertz-Mindlin no slip (eqs. 2.11, 2.19), EDEM's default";
};

using ContactModels = std::tuple<Hm, Hmd, Hmt, Hmdt, Hml>;
constexpr int kContactModels = std::tuple_size_v<ContactModels>;

// What the rest of the code needs to know of each row.
struct ContactModelInfo {
  const char* name;
  const char* doc;
  int history;  // doubles of history per contact
  int vectors;  // how many of them are plane vectors (negated when a pair's ends swap)
};

inline constexpr std::array<ContactModelInfo, kContactModels> kContactModelInfo =
    []<std::size_t... I>(std::index_sequence<I...>) {
      return std::array<ContactModelInfo, kContactModels>{
          ContactModelInfo{std::tuple_element_t<I, ContactModels>::name, std::tuple_element_t<I, ContactModels>::doc,
                           std::tuple_element_t<I, ContactModels>::history,
                           std::tuple_element_t<I, ContactModels>::vectors}...};
    }(std::make_index_sequence<kContactModels>{});

// The largest history of any row: the most a run stores per contact.
inline constexpr int kMaxHistory = [] {
  int m = 0;
  for (const ContactModelInfo& i : kContactModelInfo) m = i.history > m ? i.history : m;
  return m;
}();

// Calls f.template operator()<Model>(row) for every row but Hertz-Mindlin's.
template <class F>
void for_each_extended_model(F&& f) {
  [&]<std::size_t... I>(std::index_sequence<I...>) {
    (f.template operator()<std::tuple_element_t<I + 1, ContactModels>>(static_cast<int>(I + 1)), ...);
  }(std::make_index_sequence<kContactModels - 1>{});
}

// Model M on a touching contact g after the Hertz-Mindlin stage: from that stage's force on i
// and torques, it replaces the tangential force (and the torques it gives) when M has its own
// and adds the twisting couple (on i about n, the opposite on j). A contact that does not touch
// (fn <= 0) clears its history.
template <class M>
inline void extend_contact(const PairParams& p, const ContactGeom& g, double fn, double dt, double* h, Vec3& force,
                           Vec3& ti, Vec3& tj) {
  if (!(fn > 0)) {
    std::fill_n(h, M::history, 0.0);
    return;
  }
  ContactKinematics k;
  k.n = g.n;
  k.a = std::sqrt(g.r_star * g.delta);
  k.fn = fn;
  k.vt = g.v_rel - g.n * dot(g.v_rel, g.n);
  k.spin = dot(g.w_i - g.w_j, g.n);
  const double cn = p.damp * std::sqrt(2.0 * p.e_star * k.a * g.m_star);  // Hertz-Mindlin's normal damping
  k.fn_total = fn + cn * dot(g.v_rel, g.n);
  k.ct = cn * p.st_over_sn_sqrt;
  k.dt = dt;
  const Vec3 ft_hm = force - g.n * dot(force, g.n);
  Vec3 ft = ft_hm;
  double twist = 0;
  M::apply(p, k, h, ft, twist);
  const Vec3 d = ft - ft_hm;
  const Vec3 nxd = cross(g.n, d);
  force += d;
  ti += nxd * (-g.arm_i) + g.n * twist;
  tj += nxd * (-g.arm_j) - g.n * twist;
}

// The same with the model of row p.model, chosen by a switch over the rows (for the scalar
// paths, such as wall contacts).
inline void extend_contact(const PairParams& p, const ContactGeom& g, double fn, double dt, double* h, Vec3& force,
                           Vec3& ti, Vec3& tj) {
  for_each_extended_model([&]<class M>(int row) {
    if (p.model == row) extend_contact<M>(p, g, fn, dt, h, force, ti, tj);
  });
}

}  // namespace emdem
