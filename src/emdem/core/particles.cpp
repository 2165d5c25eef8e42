#include "emdem/core/particles.hpp"

#include <numbers>

namespace emdem {

void Particles::add(std::int64_t pid, const Vec3& pos, double radius, double density, int material,
                    const Vec3& vel, const Vec3& omega, std::int32_t cluster_id) {
  const double mass = 4.0 / 3.0 * std::numbers::pi * radius * radius * radius * density;
  x.push_back(pos);
  v.push_back(vel);
  w.push_back(omega);
  f.push_back({});
  t.push_back({});
  r.push_back(radius);
  m.push_back(mass);
  inv_m.push_back(1.0 / mass);
  inv_i.push_back(1.0 / (0.4 * mass * radius * radius));
  mat.push_back(material);
  id.push_back(pid);
  cluster.push_back(cluster_id);
}

namespace {
template <class T>
void apply(std::vector<T>& a, const std::vector<std::uint32_t>& perm) {
  std::vector<T> b(perm.size());
  for (std::size_t k = 0; k < perm.size(); ++k) b[k] = a[perm[k]];
  a.swap(b);
}
}  // namespace

void Particles::permute(const std::vector<std::uint32_t>& perm) {
  apply(x, perm); apply(v, perm); apply(w, perm); apply(f, perm); apply(t, perm);
  apply(r, perm); apply(m, perm); apply(inv_m, perm); apply(inv_i, perm); apply(mat, perm); apply(id, perm); apply(cluster, perm);
}

void Particles::set_density(int material, double density) {
  for (std::size_t i = 0; i < size(); ++i) {
    if (mat[i] != material) continue;
    m[i] = 4.0 / 3.0 * std::numbers::pi * r[i] * r[i] * r[i] * density;
    inv_m[i] = 1.0 / m[i];
    inv_i[i] = 1.0 / (0.4 * m[i] * r[i] * r[i]);
  }
}

}  // namespace emdem
