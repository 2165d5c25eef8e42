// emdem command line: emdem run CASE.toml [--out DIR] [--threads N] | emdem run --restart CKPT
//   | emdem check CASE | emdem network CASE|CKPT | emdem pack --shape S --psd F --out C
//   | emdem sweep FILE [--jobs N]
#include <malloc.h>

#include <cstdio>
#include <filesystem>
#include <new>
#include <iostream>

#include <CLI/CLI.hpp>
#include <fmt/format.h>
#include <fmt/ranges.h>

#include "emdem/core/error.hpp"
#include "emdem/io/case.hpp"
#include "emdem/scenario/pack.hpp"
#include "emdem/scenario/runner.hpp"
#include "emdem/scenario/sweep.hpp"
#include "emdem/util/files.hpp"

int main(int argc, char** argv) {
  // Large blocks (neighbour lists, network buffers) come from the heap and are reused, not
  // mapped afresh on each rebuild or solve: first-touch page faults are slow on virtual machines.
  mallopt(M_MMAP_THRESHOLD, 512 << 20);
  mallopt(M_TRIM_THRESHOLD, 1 << 30);
  CLI::App app{"emdem: discrete element simulation of particles under load, with contact electrics"};
  app.require_subcommand(0, 1);
  app.set_version_flag("--version",
                       std::string("emdem ") + EMDEM_VERSION + " (configured from commit " + EMDEM_GIT + ")\nbuild: " + EMDEM_FLAGS +
#if defined(__AVX512F__)
                           "\nAVX-512 paths: in"
#else
                           "\nAVX-512 paths: not in (the portable loops)"
#endif
  );
  auto* run = app.add_subcommand("run", "run a case file, or continue from a checkpoint");
  std::string case_file, restart, out;
  int threads = 0;
  bool quiet = false;
  run->add_option("case", case_file, "case file (TOML)");
  run->add_option("--restart", restart, "continue from DIR/checkpoint_*.bin");
  std::string from_state;
  run->add_option("--from", from_state,
                  "run the case from the state in this checkpoint_*.bin (its particles, contacts, bonds, walls and "
                  "cell) instead of its own particles: the case's stages begin at the state's time");
  run->add_option("--out", out, "output directory (default: the case's output.directory)");
  run->add_option("--threads", threads, "OpenMP threads (default: all cores)")->check(CLI::PositiveNumber);
  run->add_flag("--quiet", quiet, "no progress lines");
  bool remove_lost = false;
  run->add_flag("--remove-lost", remove_lost,
                "remove particles that leave the domain, as lost_particles = \"remove\" does: to continue a checkpoint "
                "written before the case could say so");
  double max_overlap = 0;
  run->add_option("--max-overlap", max_overlap,
                  "the watchdog's overlap bound (fraction of the smaller radius) instead of the case's: to continue a "
                  "checkpoint written before the case set one")
      ->check(CLI::PositiveNumber);
  std::int64_t max_steps = 0;
  run->add_option("--steps", max_steps,
                  "stop after this many steps (a checkpoint there; continue with --restart): a run cut into parts, "
                  "or a timing of a stretch of one")
      ->check(CLI::PositiveNumber);
  auto* check = app.add_subcommand("check", "read and validate a case file without running it");
  std::string check_file;
  check->add_option("case", check_file, "case file (TOML)")->required();

  auto* keyscmd = app.add_subcommand("keys", "print every case-file key (unit, default, range, doc), or refresh docs/cases.md");
  std::string keys_update;
  keyscmd->add_option("--update", keys_update, "rewrite the generated key tables of this file (docs/cases.md)");

  auto* netcmd = app.add_subcommand("network", "solve the resistor network of a case's initial state or of a checkpoint");
  std::string net_input, net_export;
  netcmd->add_option("input", net_input, "case file (TOML) or checkpoint_*.bin")->required();
  netcmd->add_option("--export", net_export, "write conductance.mtx, rhs.mtx, nodes.csv and potentials.csv here");
  std::string net_solver;
  int net_repeat = 1;
  netcmd->add_option("--repeat", net_repeat, "solve this many times and report the fastest (as in a run)")
      ->check(CLI::PositiveNumber);
  netcmd->add_option("--solver", net_solver, "override the case's solver")->check(CLI::IsMember({"direct", "cg"}));
  std::vector<std::string> net_resistivity;
  netcmd->add_option("--resistivity", net_resistivity,
                     "MATERIAL=VALUE: solve with this resistivity instead (repeatable), e.g. \"productD=1e-7 ohm m\"");

  auto* exportcmd = app.add_subcommand("export", "write the particles of a case's initial state or of a checkpoint for another code");
  std::string ex_input, ex_format = "lammps", ex_out;
  exportcmd->add_option("input", ex_input, "case file (TOML) or checkpoint_*.bin")->required();
  exportcmd->add_option("--format", ex_format, "lammps (a data file, atom_style sphere) or csv (x,y,z,radius,material)")
      ->check(CLI::IsMember({"lammps", "csv"}));
  exportcmd->add_option("--out", ex_out, "the file to write")->required();
  auto* sweepcmd = app.add_subcommand("sweep", "run a family of cases made from one base case, resuming where it stopped");
  emdem::SweepOptions sw;
  sweepcmd->add_option("file", sw.file, "sweep file (TOML, docs/cases.md: sweep files)")->required();
  sweepcmd->add_option("--jobs", sw.jobs, "members run at once (default: the file's jobs, else the cores)")
      ->check(CLI::PositiveNumber);
  sweepcmd->add_option("--out", sw.out, "folder of the runs and the summary (default: the file's out)");
  sweepcmd->add_flag("--summary-only", sw.summary_only, "write summary.csv and the plots of what has finished; run nothing");
  sweepcmd->add_option("--only", sw.only, "NAME[,NAME...]: run only these members (the others are summarised as they stand)")
      ->delimiter(',');

  auto* packcmd = app.add_subcommand("pack", "Voro-Pack: fill a grain with fragments of a given size distribution");
  emdem::PackArgs pk;
  std::string pk_trim = "centre";
  packcmd->add_option("--shape", pk.shape, "sphere:D, ellipsoid:A,B,C (full axis lengths, e.g. 1mm) or stl:FILE")->required();
  packcmd->add_option("--psd", pk.psd, "CSV: size_um or size_mm, cumulative % passing by volume")->required();
  std::vector<double> pk_band;
  packcmd->add_option("--band", pk_band, "LO,HI: fill from the distribution's D_LO-D_HI part alone, renormalised (the thesis' D30-D70)")
      ->delimiter(',')
      ->expected(2);
  packcmd->add_option("--seed", pk.seed, "random seed (same seed, same cluster)");
  packcmd->add_option("--out", pk.out, "cluster CSV x,y,z,radius (m), relative to the shape's centre")->required();
  packcmd->add_option("--format", pk.formats, "also write: edem, pfc3d, yade, lammps, lammps-mol (comma separated)")
      ->delimiter(',');
  packcmd->add_option("--stl-scale", pk.stl_scale, "multiply STL coordinates by this (0.001 for a mesh in mm)")
      ->check(CLI::PositiveNumber);
  packcmd->add_option("--trim", pk_trim, "keep fragments whose centre is inside (centre) or that lie wholly inside (whole)")
      ->check(CLI::IsMember({"centre", "whole"}));
  packcmd->add_option("--density", pk.opt.density, "solid fraction of the sampled fragments in the bounding box");
  packcmd->add_option("--grow", pk.opt.grow_iterations, "Lloyd steps over which the weights grow to full size");
  packcmd->add_option("--tolerance", pk.opt.tolerance, "stop when the mean centroid shift (eq. 3.5) / mean radius is below this");
  packcmd->add_option("--max-iterations", pk.opt.max_iterations, "Lloyd steps at most");
  bool pk_plain = false;
  packcmd->add_flag("--plain-lloyd", pk_plain, "the thesis' scheme: weights (s r)^2 grown, no volume matching");
  packcmd->add_option("--omega", pk.opt.over_relaxation, "over-relaxation of the Lloyd step (1: move to the centroid)");
  packcmd->add_option("--weight-step", pk.opt.weight_relaxation, "fraction of the volume-matching weight correction per step");
  packcmd->add_option("--max-generators", pk.opt.max_generators, "refuse distributions needing more fragments in the box");
  packcmd->add_option("--threads", pk.opt.threads, "OpenMP threads (default: all cores)")->check(CLI::PositiveNumber);
  packcmd->add_option("--material-density", pk.density_kg, "kg/m^3, for the masses in the LAMMPS files")
      ->check(CLI::PositiveNumber);

  try {
    app.parse(argc, argv);
    if (app.get_subcommands().empty()) throw CLI::RequiredError("a command (run, check, sweep, ...); see --help");
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  }
  try {
    if (*check) {
      emdem::Case c = emdem::load_case(check_file);
      fmt::print("{}: {} particles, {} bonds, {} walls, {} materials, dt = {:.4g} s ({:.3g} of the Rayleigh step), {} steps\n",
                 check_file, c.world.p.size(), c.world.bonds.size(), c.world.walls.size(), c.world.materials.size(),
                 c.world.dt, c.world.dt / c.world.rayleigh_step(), c.steps);
      if (!c.stages.empty())
        fmt::print("{} stages, end conditions checked every {} steps\n", c.stages.size(), c.stages.check_every());
      if (c.rig) fmt::print("rig columns: {}\n", fmt::join(c.rig->columns(), ", "));
      return 0;
    }
    if (*keyscmd) {
      if (keys_update.empty()) {
        fmt::print("{}", emdem::case_keys_markdown());
        return 0;
      }
      std::string text;
      if (!emdem::read_file(keys_update, text)) throw emdem::Error(keys_update, "cannot open", "give the path of docs/cases.md");
      const std::string fresh = emdem::refresh_case_keys(text);
      if (fresh != text) emdem::atomic_write(keys_update, fresh);
      fmt::print("{}: key tables {}\n", keys_update, fresh != text ? "refreshed" : "already fresh");
      return 0;
    }
    if (*sweepcmd) return emdem::sweep_command(sw);
    if (*exportcmd) return emdem::export_command(ex_input, ex_format, ex_out);
    if (*netcmd) return emdem::network_command(net_input, net_export, net_solver, net_repeat, net_resistivity);
    if (*packcmd) {
      pk.opt.trim = pk_trim == "whole" ? emdem::VoroPackOptions::Trim::Whole : emdem::VoroPackOptions::Trim::Centre;
      pk.opt.match_volumes = !pk_plain;
      if (pk_band.size() == 2) {
        pk.band_lo = pk_band[0];
        pk.band_hi = pk_band[1];
      }
      return emdem::pack_command(pk);
    }
    emdem::RunOptions opt;
    opt.out_dir = out;
    opt.threads = threads;
    opt.progress = !quiet;
    opt.max_overlap = max_overlap;
    opt.remove_lost = remove_lost;
    opt.max_steps = max_steps;
    emdem::RunSummary s;
    if (!restart.empty()) {
      if (!case_file.empty()) throw emdem::Error("command line", "give either a case file or --restart, not both", "drop one");
      if (!from_state.empty())
        throw emdem::Error("command line", "--from starts a case file from a checkpoint; --restart continues a checkpoint's own case",
                           "give a case file with --from, or --restart alone");
      s = emdem::restart_run(restart, opt);
    } else {
      if (case_file.empty()) throw emdem::Error("command line", "no case file given", "run: emdem run cases/settle_box.toml");
      emdem::Case c = emdem::load_case(case_file);
      if (!from_state.empty()) {
        s = emdem::run_from_state(c, from_state, opt, [&](const emdem::World& w) {
          fmt::print("emdem: {} from the state in {} ({} particles at step {}), dt = {:.4g} s, to step {}\n", c.name,
                     from_state, w.p.size(), w.step, w.dt, c.steps);
          std::fflush(stdout);
        });
      } else {
        fmt::print("emdem: {} — {} particles, {} walls, dt = {:.4g} s, {} steps\n", c.name, c.world.p.size(),
                   c.world.walls.size(), c.world.dt, c.steps);
        std::fflush(stdout);
        s = emdem::run_case(c, opt);
      }
    }
    const double rate = s.seconds > 0 ? s.steps * static_cast<double>(s.particles) / s.seconds : 0;
    fmt::print("done: {} steps in {:.3f} s on {} thread{} ({:.3g} particle-steps/s)\nstepping: {:.3f} s, outputs and checkpoints the rest\n"
               "outputs: {}/series.csv, {}/particles.pvd, {}\n",
               s.steps, s.seconds, s.threads, s.threads == 1 ? "" : "s", rate, s.step_seconds, s.out_dir, s.out_dir, s.last_checkpoint);
    if (s.whole.parts > 1)
      fmt::print("whole run: {:.3f} s over {} parts (stepping {:.3f} s)\n", s.whole.seconds, s.whole.parts, s.whole.step_seconds);
    if (s.cut) fmt::print("stopped by --steps before the case's end: continue with emdem run --restart {}\n", s.last_checkpoint);
    if (s.lost > 0) fmt::print("note: {} particles were removed (left the domain, or pressed wholly into another)\n", s.lost);
    return 0;
  } catch (const emdem::Error& e) {
    std::fprintf(stderr, "emdem: error: %s\n", e.what());
    return 2;
  } catch (const std::filesystem::filesystem_error& e) {  // a system error on a path: the user's to fix
    const std::string path = e.path1().empty() ? std::string("a file") : e.path1().string();
    std::fprintf(stderr, "emdem: error: %s: %s (fix: check that the path exists and that its folder is writable)\n",
                 path.c_str(), e.code().message().c_str());
    return 2;
  } catch (const std::bad_alloc&) {
    std::fprintf(stderr, "emdem: error: out of memory (fix: a smaller case, or a machine with more memory)\n");
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "emdem: internal error: %s (fix: report it with the case file)\n", e.what());
    return 3;
  }
}
