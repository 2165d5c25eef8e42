#include "emdem/scenario/runner.hpp"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>

#include <fmt/format.h>
#include <fmt/ranges.h>
#include <omp.h>
#include <unistd.h>

#include "emdem/core/error.hpp"
#include "emdem/core/units.hpp"
#include "emdem/electric/network.hpp"
#include "emdem/io/output.hpp"
#include "emdem/engine/stepper.hpp"
#include "emdem/util/csv.hpp"
#include "emdem/util/files.hpp"

namespace emdem {

namespace fs = std::filesystem;

namespace {

class Progress {
 public:
  Progress(bool on, std::int64_t first, std::int64_t last)
      : on_(on), tty_(isatty(fileno(stderr))), last_(last), step_l_(first), tl_(clock::now()) {}
  void update(std::int64_t step, double sim_time, bool force = false) {
    if (!on_) return;
    const auto now = clock::now();
    const double since = std::chrono::duration<double>(now - tl_).count();
    if (!force && since < (tty_ ? 0.5 : 10.0)) return;
    // the rate over the last half minute or so (an exponential average of the intervals'
    // rates), so that the ETA follows a run whose speed changes between its stages
    const double inst = since > 0 ? (step - step_l_) / since : 0;
    const double keep = std::exp(-since / 30.0);
    rate_ = rate_ > 0 ? keep * rate_ + (1 - keep) * inst : inst;
    tl_ = now;
    step_l_ = step;
    const double rate = rate_;
    const double eta = rate > 0 ? (last_ - step) / rate : 0;
    std::fprintf(stderr, "%sstep %lld/%lld  t = %.6g s  %.0f steps/s  ETA %.0f s%s", tty_ ? "\r" : "",
                 static_cast<long long>(step), static_cast<long long>(last_), sim_time, rate, eta, tty_ ? "   " : "\n");
    if (force && tty_) std::fprintf(stderr, "\n");
    std::fflush(stderr);
  }

 private:
  using clock = std::chrono::steady_clock;
  bool on_, tty_;
  std::int64_t last_, step_l_ = 0;
  double rate_ = 0;  // steps per second, recent
  clock::time_point tl_;
};

const char* const kClockFile = "run_time.csv";

// Appends the run's time at the checkpoint of `step` to DIR/run_time.csv.
void record_clock(const std::string& dir, std::int64_t step, const RunClock& k) {
  const std::string path = (fs::path(dir) / kClockFile).string();
  if (!fs::exists(path)) atomic_write(path, "step,run_seconds,step_seconds,parts\n");
  append_row(path, fmt::format("{},{:.6f},{:.6f},{}\n", step, k.seconds, k.step_seconds, k.parts));
}

// The run's time at the checkpoint of `step` in DIR (its last row for that step), parts 0 where
// DIR has no such row (a checkpoint of a build before run_time.csv, or a kill between the two).
RunClock clock_at(const std::string& dir, std::int64_t step) {
  RunClock k;
  const std::string path = (fs::path(dir) / kClockFile).string();
  std::ifstream f(path);
  std::string line;
  std::getline(f, line);  // the header
  for (int n = 2; std::getline(f, line); ++n) {
    const auto v = split_fields(line);
    const std::string where = path + ":" + std::to_string(n);
    if (v.size() != 4) throw Error(where, "is not a row of step, run_seconds, step_seconds, parts", "delete the file (the earlier parts' time is then unknown)");
    if (static_cast<std::int64_t>(parse_number(v[0], where)) == step)
      k = {parse_number(v[1], where), parse_number(v[2], where), static_cast<std::int32_t>(parse_number(v[3], where))};
  }
  return k;
}

// `before`: the earlier parts' time (zero for a fresh run, as read from run_time.csv on a resume).
// resumed: the series and snapshots go on from the folder's; else they begin afresh, with a
// row of the present state where its contact forces are known (a loaded state's are not until
// it steps: its series begins with the first row after it)
RunSummary loop(Case& c, Stepper& s, const std::string& dir, bool resumed, const RunClock& before, const RunOptions& opt) {
  const FolderLock claim(dir);  // no second run writes this folder while this one does
  // DIR/finished marks a run that reached its case's end: gone while this one runs
  const fs::path finished = fs::path(dir) / kFinishedFile;
  fs::remove(finished);
  World& w = c.world;
  SeriesWriter series((fs::path(dir) / "series.csv").string(), w, c.electric.enabled, !c.stages.empty(),
                      c.rig ? c.rig->columns() : std::vector<std::string>{}, c.probes);
  Network network(c.electric);
  NetworkResult net;
  // the network is solved every `every` steps, or at output times when that is 0
  auto solve_if = [&](bool output_now) {
    if (!c.electric.enabled) return;
    const bool due = c.electric.every > 0 ? w.step % c.electric.every == 0 : output_now;
    if (due) net = network.solve(w, s.contacts());
  };
  const NetworkResult* netp = c.electric.enabled ? &net : nullptr;
  // a series row, with the rig's columns (and by column name, for the stages' conditions)
  const std::size_t rig_columns = c.rig ? c.rig->columns().size() : 0;
  std::map<std::string, double> named;
  const auto& at = c.output.snapshots_at;
  SnapshotsAt snaps_at(dir, at, at.stage.empty() ? 0 : c.stages.index_of(at.stage));
  auto write_row = [&]() {
    s.watch();  // a state gone wrong stops the run here, before a row of it is written
    std::vector<double> rig;
    if (c.rig) rig = c.rig->values({w, s.contacts(), netp && net.solved ? netp : nullptr, c.stages.empty() ? -1 : c.stages.current()});
    if (rig.size() != rig_columns)
      throw Error("rig", fmt::format("gave {} values for its {} columns", rig.size(), rig_columns), "report this bug");
    series.write(w, s, netp, c.stages.current(), rig, c.stages.empty() && !snaps_at.active() ? nullptr : &named);
  };
  VtkWriter vtk(dir, c.output.vtk_format);
  const ContactView contacts = s.contacts();
  series.open(resumed, w.step);
  snaps_at.open(resumed, w.step);
  if (resumed) {
    vtk.resume(w, w.step);
  } else if (s.forces_known()) {
    solve_if(true);
    write_row();
    const bool at_due = snaps_at.active() && snaps_at.due(w, c.stages.current(), named);
    if (c.output.vtk_every > 0 || at_due) vtk.write(w, w.step, netp, &contacts);
  }
  RunSummary sum;
  sum.out_dir = dir;
  const std::int64_t first = w.step;
  // where this call stops: the case's end, or earlier by --steps (a checkpoint there)
  const std::int64_t stop = opt.max_steps > 0 ? std::min(c.steps, first + opt.max_steps) : c.steps;
  Progress prog(opt.progress, first, c.steps);
  const auto t0 = std::chrono::steady_clock::now();
  const bool timed = before.parts > 0 || !resumed;  // the earlier parts' time is known
  auto checkpoint = [&]() {
    sum.last_checkpoint = checkpoint_path(dir, w.step);
    write_checkpoint(sum.last_checkpoint, c, s);
    record_clock(dir, w.step, {before.seconds + std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(),
                               before.step_seconds + sum.step_seconds, timed ? before.parts + 1 : 0});
  };
  // the steps up to the next output (or at most kBatch) go to the stepper in one call
  constexpr std::int64_t kBatch = 1000;
  auto next_stop = [&](std::int64_t st) {
    std::int64_t next = std::min(stop, st + kBatch);
    for (std::int64_t every : {c.output.series_every, c.output.vtk_every, c.output.checkpoint_every,
                               c.electric.enabled ? c.electric.every : std::int64_t{0},
                               c.stages.empty() ? std::int64_t{0} : c.stages.check_every()})
      if (every > 0) next = std::min(next, (st / every + 1) * every);
    return next;
  };
  // the run ends at the case's duration, or earlier when its last stage ends
  while (w.step < stop && !c.stages.finished()) {
    const auto ts = std::chrono::steady_clock::now();
    s.steps(next_stop(w.step) - w.step);
    sum.step_seconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - ts).count();
    const auto st = w.step;
    const bool check = !c.stages.empty() && st % c.stages.check_every() == 0;
    const bool row = st % c.output.series_every == 0 || st == c.steps;
    bool snap = c.output.vtk_every > 0 && (st % c.output.vtk_every == 0 || st == c.steps);
    solve_if(row || snap);
    if (row) write_row();
    if (row && snaps_at.active() && snaps_at.due(w, c.stages.current(), named)) snap = true;
    if (snap) vtk.write(w, st, netp, &contacts);
    bool next_stage = false;
    if (check) c.stages.control_cell(w, contacts);  // a stage's stress-held cell axes
    try {
      next_stage = check && c.stages.check(w, row ? &named : nullptr);
    } catch (const Error&) {  // a stage gave up: keep what the run has computed
      if (!row) write_row();
      checkpoint();
      throw;
    }
    if (next_stage) {
      if (c.stages.finished()) {  // the last row and snapshot of the run
        if (!row) write_row();
        if (!snap && c.output.vtk_every > 0) vtk.write(w, st, netp, &contacts);
      }
      if (opt.progress) std::fprintf(stderr, "stage '%s' from t = %.6g s\n", c.stages.name().c_str(), w.time);
    }
    // a checkpoint also where a stage begins: the state a stage starts from (to continue it
    // otherwise, or to hand it to another code)
    if ((c.output.checkpoint_every > 0 && st % c.output.checkpoint_every == 0) || st == stop || next_stage)
      checkpoint();
    if (next_stage && !c.stages.finished())  // the same checkpoint by the stage's name, for --from
      atomic_link(sum.last_checkpoint, stage_checkpoint_path(dir, c.stages.current(), c.stages.name()));
    prog.update(st, w.time);
  }
  if (w.step == first) checkpoint();
  if (c.output.final_csv) write_particles_csv((fs::path(dir) / "particles_final.csv").string(), w);
  prog.update(w.step, w.time, true);
  sum.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  sum.steps = w.step - first;
  sum.particles = w.p.size();
  sum.lost = s.lost_particles();
  sum.cut = w.step < c.steps && !c.stages.finished();
  sum.threads = omp_get_max_threads();
  if (timed)
    sum.whole = {before.seconds + sum.seconds, before.step_seconds + sum.step_seconds, before.parts + 1};
  if (!sum.cut) atomic_write(finished.string(), fmt::format("{:.1f} s\n", timed ? sum.whole.seconds : sum.seconds));
  return sum;
}

std::string prepare_dir(const std::string& d) {
  fs::create_directories(d);
  return d;
}

// What the options change in the world (the watchdog's bound, lost particles) and the threads.
void apply_options(World& w, const RunOptions& opt) {
  if (opt.threads > 0) omp_set_num_threads(opt.threads);
  if (opt.max_overlap > 0) w.max_overlap = opt.max_overlap;
  if (opt.remove_lost) w.remove_lost = true;
}

std::string out_dir(const RunOptions& opt, const std::string& by_default) {
  return prepare_dir(opt.out_dir.empty() ? by_default : opt.out_dir);
}

}  // namespace

RunSummary run_case(Case& c, const RunOptions& opt) {
  apply_options(c.world, opt);
  c.stages.begin(c.world);  // the first stage's wall motions, before the stepper reads them
  Stepper s(c.world);
  s.setup();
  return loop(c, s, out_dir(opt, c.output.directory), false, RunClock{}, opt);
}

RunSummary run_stepper(Case& c, Stepper& s, const RunOptions& opt) {
  apply_options(c.world, opt);
  return loop(c, s, out_dir(opt, c.output.directory), false, RunClock{}, opt);
}

RunSummary restart_run(const std::string& checkpoint, const RunOptions& opt) {
  Case c = read_checkpoint_case(checkpoint);
  apply_options(c.world, opt);
  Stepper s(c.world);
  read_checkpoint_state(checkpoint, c, s);
  const fs::path folder = fs::path(checkpoint).parent_path();
  const std::string from = folder.empty() ? "." : folder.string();  // a checkpoint named in its own folder
  return loop(c, s, out_dir(opt, from), true, clock_at(from, c.world.step), opt);
}

RunSummary run_from_state(Case& c, const std::string& checkpoint, const RunOptions& opt,
                          const std::function<void(const World&)>& loaded) {
  apply_options(c.world, opt);
  Stepper s(c.world);
  read_checkpoint_mechanics(checkpoint, c, s);
  if (loaded) loaded(c.world);
  return loop(c, s, out_dir(opt, c.output.directory), false, RunClock{}, opt);
}

int export_command(const std::string& input, const std::string& format, const std::string& out) {
  const bool ckpt = fs::path(input).extension() == ".bin";
  Case c = ckpt ? read_checkpoint_case(input) : load_case(input);
  if (ckpt) {
    Stepper s(c.world);
    read_checkpoint_state(input, c, s);
  }
  const std::string what = fmt::format("{} at step {} (t = {:.9g} s)", input, c.world.step, c.world.time);
  if (format == "lammps") write_particles_lammps(out, c.world, what);
  else write_particles_csv(out, c.world);
  fmt::print("{}: {} particles of {}\n", out, c.world.p.size(), what);
  return 0;
}

int network_command(const std::string& input, const std::string& export_dir, const std::string& solver, int repeat,
                    const std::vector<std::string>& resistivity) {
  const bool ckpt = fs::path(input).extension() == ".bin";
  Case c = ckpt ? read_checkpoint_case(input) : load_case(input);
  if (!c.electric.enabled)
    throw Error(input, "the case has no [electric] section", "add one naming source and sink electrodes (docs/cases.md)");
  for (const std::string& kv : resistivity) {
    const std::string where = "--resistivity " + kv;
    const auto eq = kv.find('=');
    if (eq == std::string::npos) throw Error(where, "expected MATERIAL=VALUE", "e.g. --resistivity \"productD=1e-7 ohm m\"");
    c.world.materials.set_resistivity(kv.substr(0, eq), parse_in(kv.substr(eq + 1), dims::resistivity, where), where);
  }
  Stepper s(c.world);
  if (ckpt) {
    read_checkpoint_state(input, c, s);
    s.compute_forces();  // contact forces of the stored state (the state itself is not continued)
  } else {
    s.setup();
  }
  if (solver == "direct") c.electric.solver = ElectricSettings::Solver::Direct;
  if (solver == "cg") c.electric.solver = ElectricSettings::Solver::CG;
  Network net(c.electric);
  NetworkResult r;
  double secs = 0, first = 0;
  for (int k = 0; k < repeat; ++k) {  // later solves reuse memory, as repeated solves in a run do
    const auto t0 = std::chrono::steady_clock::now();
    r = net.solve(c.world, s.contacts());
    const double t = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    secs = k == 0 ? t : std::min(secs, t);
    if (k == 0) first = t;
  }
  fmt::print("open_circuit = {}\n", r.open);
  fmt::print("resistance_ohm = {:.15g}\ncurrent_A = {:.12g}\nvoltage_V = {:.12g}\nparticles = {}\n"
             "conducting_particles = {}\nbranches = {}\nkirchhoff_error = {:.3g}\nresidual = {:.3g}\n"
             "cg_iterations = {}\nsolve_seconds = {:.4f}\nfirst_solve_seconds = {:.4f}\n",
             r.resistance, r.current, r.voltage, c.world.p.size(), r.active, r.branches.size(), r.kirchhoff_error,
             r.residual, r.iterations, secs, first);
  if (!export_dir.empty()) {
    net.export_system(export_dir);
    std::string pot = "particle_id,potential_V,current_A\n";
    for (std::size_t i = 0; i < c.world.p.size(); ++i)
      pot += fmt::format("{},{:.17g},{:.17g}\n", c.world.p.id[i], r.potential[i], r.particle_current[i]);
    atomic_write((fs::path(export_dir) / "potentials.csv").string(), pot);
    fmt::print("exported: {}/conductance.mtx, rhs.mtx, nodes.csv, potentials.csv\n", export_dir);
  }
  return 0;
}

}  // namespace emdem
