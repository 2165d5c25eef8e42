#include "emdem/scenario/pack.hpp"

#include <chrono>
#include <cstdio>

#include <fmt/format.h>

#include "emdem/util/files.hpp"
#include "emdem/util/vtk_xml.hpp"
#include "emdem/pack/export.hpp"

namespace emdem {

int pack_command(const PackArgs& a) {
  const auto t0 = std::chrono::steady_clock::now();
  const Shell shell = Shell::parse(a.shape, a.stl_scale);
  const Psd psd = read_psd_band(a.psd, a.band_lo, a.band_hi, "--band");
  for (const auto& f : a.formats) cluster_file_for(a.out, f);  // unknown formats fail before the work
  const VoroPackResult r = voro_pack(shell, psd, a.seed, a.opt);
  const double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();

  std::string what = fmt::format("{}, seed {}, {}", shell.description(), a.seed, a.psd);
  if (a.band_lo > 0 || a.band_hi < 100) what += fmt::format(" (D{:g}-D{:g})", a.band_lo, a.band_hi);
  const std::string stem = cluster_stem(a.out);
  write_cluster(a.out, "emdem", r.fragments, a.density_kg, what);
  for (const auto& f : a.formats)
    if (f != "emdem") write_cluster(cluster_file_for(a.out, f), f, r.fragments, a.density_kg, what);
  std::string bonds = "i,j\n";
  for (const auto& [i, j] : r.neighbours) bonds += fmt::format("{},{}\n", i, j);
  atomic_write(stem + "_bonds.csv", bonds);
  {  // for ParaView: the fragments (Glyph by radius) and the face-sharing pairs as lines
    std::vector<Vec3> x, ends;
    std::vector<double> rad, gap;
    for (const auto& f : r.fragments) {
      x.push_back(f.x);
      rad.push_back(f.r);
    }
    for (const auto& [i, j] : r.neighbours) {
      ends.push_back(r.fragments[i].x);
      ends.push_back(r.fragments[j].x);
      gap.push_back(norm(r.fragments[i].x - r.fragments[j].x) - r.fragments[i].r - r.fragments[j].r);
    }
    atomic_write(stem + ".vtp", spheres_vtp(x, rad));
    atomic_write(stem + "_bonds.vtp", lines_vtp(ends, {{"gap_m", gap}}));
  }
  std::string fsd = "size_um,target_percent_passing,produced_percent_passing\n";
  for (std::size_t k = 0; k < psd.size.size(); ++k)
    fsd += fmt::format("{:.6g},{:.4f},{:.4f}\n", psd.size[k] * 1e6, r.target[k], r.produced[k]);
  atomic_write(stem + "_fsd.csv", fsd);
  std::string conv = "iteration,weight_scale,gamma_m,empty_cells,volume_error\n";
  for (const auto& s : r.convergence)
    conv += fmt::format("{},{:.6g},{:.6e},{},{:.6e}\n", s.iteration, s.weight_scale, s.gamma, s.empty_cells, s.volume_error);
  atomic_write(stem + "_convergence.csv", conv);

  double vol = 0;
  for (const auto& f : r.fragments) vol += 4.0 / 3.0 * 3.141592653589793 * f.r * f.r * f.r;
  fmt::print("emdem pack: {}\n", what);
  fmt::print("{} fragments ({} generators in the box, {} swallowed), {} Lloyd steps, {}\n", r.fragments.size(),
             r.sampled, r.empty_cells, r.convergence.size(),
             r.converged ? "converged" : "NOT converged within --max-iterations (the cluster is written all the same)");
  fmt::print("solid fraction of the grain {:.3f}, {} face-sharing pairs ({:.2f} per fragment), {:.2f} s\n",
             vol / shell.volume(), r.neighbours.size(),
             r.fragments.empty() ? 0.0 : 2.0 * r.neighbours.size() / r.fragments.size(), secs);
  fmt::print("{:>10} {:>10} {:>10}\n", "size_um", "target_%", "emdem_%");
  for (std::size_t k = 0; k < psd.size.size(); ++k)
    fmt::print("{:>10.4g} {:>10.2f} {:>10.2f}\n", psd.size[k] * 1e6, r.target[k], r.produced[k]);
  fmt::print("R^2 = {:.4f} (eq. 3.6), RMSE = {:.2f} % (eq. 3.7)\n", r.r2, r.rmse);
  fmt::print("wrote {}", a.out);
  for (const auto& f : a.formats)
    if (f != "emdem") fmt::print(", {}", cluster_file_for(a.out, f));
  fmt::print(", {}_bonds.csv, {}_fsd.csv, {}_convergence.csv, {}.vtp, {}_bonds.vtp\n", stem, stem, stem, stem, stem);
  return 0;
}

}  // namespace emdem
