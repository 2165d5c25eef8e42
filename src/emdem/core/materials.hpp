// Materials and the per-pair interaction table, with the constants the contact laws need
// resolved once (E*, G*, Tsuji beta), so the force loop never recomputes them.
#pragma once
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace emdem {

struct Material {
  std::string name;
  double youngs_modulus = 0;  // Pa (after stiffness scaling)
  double poisson_ratio = 0;
  double density = 0;         // kg/m^3 (after density scaling)
  double resistivity = 1e20;  // Ohm m (electrical network; insulating by default)
};

enum class RollingModel { None, CdtOwn, CdtRelative };  // EDEM CDT (own w), LIGGGHTS cdt (relative w)

struct PairParams {
  double restitution = 0.5;
  double friction = 0.5;
  double rolling_friction = 0.0;
  RollingModel rolling = RollingModel::None;
  int model = 0;  // row of the contact-model registry (model/registry.hpp); 0 = "hm"
  bool defined = false;
  // derived (finalize)
  double e_star = 0;  // effective Young's modulus, eq. 2.9
  double g_star = 0;  // effective shear modulus, eq. 2.15
  double beta = 0;    // Tsuji damping ratio from e
  double damp = 0;    // 2 sqrt(5/6) beta: damping force = damp sqrt(S m*) v
  double st_over_sn_sqrt = 0;  // sqrt(S_t / S_n) = sqrt(4 G* / E*)
};

// Whether the n contacts of a kernel's block (n > 0) all have the pair-parameter row of the
// first: the kernels then read that row once, as loop constants, instead of per contact.
inline bool one_pair_row(const std::uint32_t* row, std::size_t n) {
  std::uint32_t differ = 0;
  for (std::size_t o = 1; o < n; ++o) differ |= row[o] ^ row[0];
  return differ == 0;
}

class MaterialTable {
 public:
  int add(const Material& m);  // returns index; name must be unique
  int index(const std::string& name) const;  // -1 if unknown
  // The material's electrical resistivity (ohm m, positive and finite), which the network alone
  // uses: a saved state re-solved for another resistivity. `where` names the setting in errors.
  void set_resistivity(const std::string& name, double rho, const std::string& where);
  int size() const { return static_cast<int>(mats_.size()); }
  const Material& operator[](int i) const { return mats_[i]; }
  Material& operator[](int i) { return mats_[i]; }
  void set_pair(int a, int b, const PairParams& p);
  // Every defined pair's sliding friction (a stage that changes it: thesis ch. 5's mu_pre, mu).
  void set_friction(double mu) {
    for (PairParams& p : pairs_)
      if (p.defined) p.friction = mu;
  }
  const PairParams& pair(int a, int b) const { return pairs_[a * size() + b]; }
  bool pair_defined(int a, int b) const { return pairs_[a * size() + b].defined; }
  // Computes the derived constants of every defined pair. Call after all materials and pairs.
  void finalize();
  bool any_rolling() const { return any_rolling_; }

 private:
  std::vector<Material> mats_;
  std::vector<PairParams> pairs_;
  bool any_rolling_ = false;
};

double tsuji_beta(double restitution);
// Rayleigh time step, eq. 2.3, for a sphere of radius r of the material.
double rayleigh_time_step(const Material& m, double r);

}  // namespace emdem
