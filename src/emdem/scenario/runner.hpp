// Runs a case: the stepping loop, outputs at their intervals, progress, checkpoints.
#pragma once
#include <functional>
#include <string>

#include "emdem/engine/stepper.hpp"
#include "emdem/io/case.hpp"

namespace emdem {

struct RunOptions {
  std::string out_dir;   // overrides the case's output.directory when not empty
  int threads = 0;       // 0 = OpenMP default
  bool progress = true;  // progress lines on stderr
  double max_overlap = 0;  // > 0: the watchdog's bound instead of the case's (a restart of a run from before the bound)
  bool remove_lost = false;  // particles leaving the domain are removed whatever the case says (likewise)
  std::int64_t max_steps = 0;  // > 0: stop after this many steps of this call, with a checkpoint to continue from
};

// The file in a run folder that says its run reached its case's end (its text: the run's wall
// time); a run removes it when it starts and writes it when it ends, not when cut by max_steps.
inline constexpr const char* kFinishedFile = "finished";

// The wall time a run has taken over all its parts (a start and every resume) up to a checkpoint.
// The run folder's run_time.csv holds it for every checkpoint (step, run_seconds, step_seconds,
// parts), beside the checkpoints, which hold the state alone; a resume reads it there.
struct RunClock {
  double seconds = 0;       // the stepping loop, outputs and checkpoints included
  double step_seconds = 0;  // of which in the stepper alone
  std::int32_t parts = 0;   // starts and resumes so far (0: unknown, no row for the checkpoint)
};

struct RunSummary {
  std::string out_dir;
  std::int64_t steps = 0;      // steps taken in this call
  double seconds = 0;          // wall time of the stepping loop, outputs and checkpoints included
  double step_seconds = 0;     // of which in the stepper alone (what benchmarks compare)
  std::size_t particles = 0;
  int threads = 1;             // OpenMP threads the stepper ran on
  RunClock whole;              // the whole run over all its parts (parts 0: unknown, resumed from an older checkpoint)
  std::string last_checkpoint;
  std::size_t lost = 0;        // particles removed: left the domain, or engulfed (engulfed_particles = "remove")
  bool cut = false;            // stopped by RunOptions::max_steps before the case's end
};

// A fresh run of a loaded case.
RunSummary run_case(Case& c, const RunOptions& opt);
// The run loop of run_case on a case whose stepper is set up (or restored): from the world's
// step to the case's end (or its last stage's), with a fresh series in the output folder (the
// Python module's Simulation.run, after steps taken from Python); a restored stepper that has
// not stepped yet has no row of its own state (its contact forces are not known).
RunSummary run_stepper(Case& c, Stepper& s, const RunOptions& opt);
// Continues from a checkpoint written by run_case, bit-identically.
RunSummary restart_run(const std::string& checkpoint, const RunOptions& opt);
// Runs case c from the mechanical state saved in a checkpoint (read_checkpoint_mechanics)
// instead of c's own particles: c's stages from its first, at the state's time and step, with
// a fresh series in c's output folder whose first row is the first after the state (the state
// holds no contact forces: they are computed by its first step). A sample prepared once is
// loaded in other ways so. `loaded`, when given, is called once the state is read, before the
// first step (the command line's banner, which then names the state's particles and step).
RunSummary run_from_state(Case& c, const std::string& checkpoint, const RunOptions& opt,
                          const std::function<void(const World&)>& loaded = {});
// `emdem network`: solves the network of a case's initial state (or a checkpoint's state),
// prints the result and optionally exports the reduced system. `resistivity` entries
// "MATERIAL=VALUE" (VALUE with its unit) replace that material's resistivity first: the
// electrical model is one-way coupled, so a saved state can be re-solved for other
// resistivities without re-running its mechanics. Returns the exit code.
// `emdem export`: the particles of a case's initial state or of a checkpoint as a LAMMPS data
// file ("lammps") or as particles CSV ("csv").
int export_command(const std::string& input, const std::string& format, const std::string& out);
int network_command(const std::string& input, const std::string& export_dir, const std::string& solver = "",
                    int repeat = 1, const std::vector<std::string>& resistivity = {});

}  // namespace emdem
