// emdem-lammps: emdem's electro-mechanical network on a LAMMPS run (docs/lammps.md).
//   mpirun -np N emdem-lammps in.lammps network.toml
// LAMMPS runs the input (the user's system: atoms, granular pair style, walls, fixes), then
// emdem-lammps runs [run] steps in chunks of interval (LAMMPS' run ... start/stop, so ramps and
// fix deform see one run) and after each chunk gathers every rank's contacts, builds the
// branch resistances with emdem's code and solves the network over the ranks with hypre. Each
// atom's potential and current go back to LAMMPS as per-atom properties
// (d_emdem_potential, d_emdem_current) that its dumps can write.
#define LAMMPS_LIB_MPI
#include <lammps/library.h>
#include <mpi.h>
#include <HYPRE_utilities.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "config.hpp"
#include "emdem/core/error.hpp"
#include "emdem/util/files.hpp"
#include "emdem/util/keys.hpp"
#include "gather.hpp"
#include "par_network.hpp"

using namespace emdem;
using namespace emdem::lmp;

namespace {

double now() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

void check_lammps(void* lmp, const std::string& what) {
  if (!lammps_has_error(lmp)) return;
  char buf[2048];
  lammps_get_last_error_message(lmp, buf, sizeof buf);
  throw Error("LAMMPS", what + ": " + buf, "see log.lammps for the command it stopped at");
}

void command(void* lmp, const std::string& cmd) {
  lammps_command(lmp, cmd.c_str());
  check_lammps(lmp, "'" + cmd + "'");
}

// The atom-style variable marking an electrode set's atoms ("" for a plane).
std::string electrode_variable(void* lmp, const ElectrodeConfig& e, const std::string& id) {
  switch (e.kind) {
    case ElectrodeConfig::Kind::Group:
      if (!lammps_has_id(lmp, "group", e.ref.c_str())) throw Error(e.where, "LAMMPS has no group '" + e.ref + "'", "define it in the input (group ...)");
      command(lmp, "variable " + id + " atom gmask(" + e.ref + ")");
      return id;
    case ElectrodeConfig::Kind::Region:
      if (!lammps_has_id(lmp, "region", e.ref.c_str())) throw Error(e.where, "LAMMPS has no region '" + e.ref + "'", "define it in the input (region ...)");
      command(lmp, "variable " + id + " atom rmask(" + e.ref + ")");
      return id;
    case ElectrodeConfig::Kind::Variable:
      if (!lammps_has_id(lmp, "variable", e.ref.c_str())) throw Error(e.where, "LAMMPS has no variable '" + e.ref + "'", "define it in the input (variable NAME atom ...)");
      return e.ref;
    case ElectrodeConfig::Kind::CellFace:
    case ElectrodeConfig::Kind::Plane:
      return "";
  }
  return "";
}

// The simulation time of the last step LAMMPS ran.
double sim_time(void* lmp) {
  const auto step = *static_cast<std::int64_t*>(lammps_extract_global(lmp, "ntimestep"));
  return *static_cast<double*>(lammps_extract_global(lmp, "atime")) +
         (step - *static_cast<std::int64_t*>(lammps_extract_global(lmp, "atimestep"))) *
             *static_cast<double*>(lammps_extract_global(lmp, "dt"));
}

// An equal-style variable's value (every rank evaluates it: it may reduce over them).
double equal_variable(void* lmp, const std::string& name) {
  void* p = lammps_extract_variable(lmp, name.c_str(), nullptr);
  if (!p) throw Error("LAMMPS", "variable '" + name + "' is not an equal-style variable", "define it with variable NAME equal ...");
  const double v = *static_cast<double*>(p);
  lammps_free(p);
  return v;
}

// The servo wall ([servo]): between chunks it reads the wall's load and redefines the
// position variable so that the wall moves on at the servo's speed until the next update.
struct Servo {
  void* lmp;
  const ServoConfig& c;
  double load = 0, target = 0, displacement = 0;

  void check() const {
    if (!lammps_has_id(lmp, "compute", c.force.c_str()))
      throw Error("[servo] force", "LAMMPS has no compute '" + c.force + "'",
                  "define it in the input (e.g. compute ID all reduce sum f_WALL[4] of a wall/gran/region fix with contacts)");
    if (!lammps_has_id(lmp, "variable", c.position.c_str()))
      throw Error("[servo] position", "LAMMPS has no variable '" + c.position + "'",
                  "define it in the input (variable " + c.position + " equal 0) and move the wall's region by it");
  }
  // the compressive load: the force on the atoms along the way the wall compresses them
  double read_load() const {
    auto* p = static_cast<double*>(lammps_extract_compute(lmp, c.force.c_str(), LMP_STYLE_GLOBAL, LMP_TYPE_SCALAR));
    if (!p) throw Error("[servo] force", "compute '" + c.force + "' has no global scalar", "use a compute that gives one (compute reduce)");
    return c.sense * *p;
  }
  // t: time since the driver's run began (the ramp's clock)
  void update(double t) {
    load = read_load();
    target = c.motion.target_at(t);
    displacement = equal_variable(lmp, c.position);
    const double v = c.sense * c.motion.servo_speed(load, t);
    command(lmp, fmt::format("variable {} equal {:.17g}+({:.17g})*(time-{:.17g})", c.position, displacement, v, sim_time(lmp)));
  }
};

// The series' columns; rows go on with util's append_row (one write each: a killed run keeps
// every row it finished).
const char* const kSeriesHeader =
    "step,time_s,resistance_ohm,current_A,voltage_V,open_circuit,conducting_particles,branches,component_links,iterations,"
    "residual,kirchhoff_error,source_plane_force_N,sink_plane_force_N,gather_seconds,components_seconds,assembly_seconds,"
    "hypre_seconds,currents_seconds,network_seconds,lammps_seconds";  // the servo's columns follow when there is one

int run(int argc, char** argv) {
  int me = 0;
  MPI_Comm_rank(MPI_COMM_WORLD, &me);
  if (argc == 2 && (std::string(argv[1]) == "-h" || std::string(argv[1]) == "--help")) {
    if (me == 0)
      std::printf("emdem-lammps: emdem's contact-resistance network on a LAMMPS run\n"
                  "Usage: mpirun -np N emdem-lammps IN.lammps NETWORK.toml [--log FILE] [-var NAME VALUE ...]\n"
                  "  IN.lammps     the LAMMPS input: the system (atom_style sphere, a granular pair style, walls, fixes)\n"
                  "  NETWORK.toml  the run, electrodes, supply and materials (docs/lammps.md)\n"
                  "  --log FILE    LAMMPS' log (default log.lammps; none for none)\n"
                  "  -var N V      a LAMMPS index variable, as lmp -var N V\n"
                  "emdem-lammps --keys [--update|--check docs/lammps.md]   the network file's keys\n");
    return 0;
  }
  if (argc >= 2 && std::string(argv[1]) == "--keys") {
    // the network file's keys as Markdown, or docs/lammps.md's key blocks refreshed (--update)
    // or compared (--check: exit 1 when stale)
    if (argc == 4 && (std::string(argv[2]) == "--update" || std::string(argv[2]) == "--check")) {
      std::string text;
      if (!read_file(argv[3], text)) throw Error(argv[3], "cannot read", "check the path");
      const std::string fresh = update_key_blocks(text);
      if (std::string(argv[2]) == "--check") {
        if (fresh != text && me == 0) std::fprintf(stderr, "%s: key tables are stale (fix: emdem-lammps --keys --update %s)\n", argv[3], argv[3]);
        return fresh == text ? 0 : 1;
      }
      if (me == 0 && fresh != text) atomic_write(argv[3], fresh);
      return 0;
    }
    if (me == 0)
      for (const KeyTable* kt : key_tables())
        if (std::string(kt->name).rfind("lammps", 0) == 0) std::printf("### %s\n\n%s\n", kt->name, keys_markdown(*kt).c_str());
    return 0;
  }
  std::string input, netfile, log = "log.lammps";
  std::vector<std::string> vars;  // -var NAME VALUE, handed to LAMMPS
  for (int a = 1; a < argc; ++a) {
    const std::string s = argv[a];
    if (s == "--log" && a + 1 < argc) log = argv[++a];
    else if ((s == "-var" || s == "--var") && a + 2 < argc) {
      vars.insert(vars.end(), {"-var", argv[a + 1], argv[a + 2]});
      a += 2;
    } else if (input.empty()) input = s;
    else if (netfile.empty()) netfile = s;
    else throw Error("command line", "unexpected argument '" + s + "'", "emdem-lammps IN.lammps NETWORK.toml [--log FILE] [-var NAME VALUE]");
  }
  if (netfile.empty()) throw Error("command line", "needs the LAMMPS input and the network file", "emdem-lammps IN.lammps NETWORK.toml");
  const Config c = read_config(netfile);
  open_input(input, "the LAMMPS input", "check the path");

  // LAMMPS' screen output off (its log keeps it): a servo's chunks would print a thermo block each
  std::vector<std::string> args{"emdem-lammps", "-screen", "none", "-log", log};
  args.insert(args.end(), vars.begin(), vars.end());
  std::vector<char*> av;
  for (auto& s : args) av.push_back(s.data());
  void* lmp = lammps_open(static_cast<int>(av.size()), av.data(), MPI_COMM_WORLD, nullptr);
  if (!lmp) throw Error("LAMMPS", "could not start", "check the LAMMPS installation");
  struct Closer {
    void* h;
    ~Closer() { lammps_close(h); }
  } closer{lmp};
  lammps_file(lmp, input.c_str());
  check_lammps(lmp, "the input " + input);
  if (!lammps_extract_atom(lmp, "radius")) throw Error(input, "its atoms have no radius", "use atom_style sphere");
  const std::string sv = electrode_variable(lmp, c.source, "emdem_source"), kv = electrode_variable(lmp, c.sink, "emdem_sink");
  command(lmp, "fix emdem_electric all property/atom d_emdem_potential d_emdem_current ghost no");

  Servo servo{lmp, c.servo};
  if (c.servo.on) servo.check();
  if (me == 0)
    atomic_write(c.series, std::string(kSeriesHeader) + (c.servo.on ? ",servo_load_N,servo_target_N,servo_displacement_m\n" : "\n"));
  ParNetwork net(MPI_COMM_WORLD);
  ParSettings ps;
  ps.current_mode = c.current_mode;
  ps.value = c.value;
  ps.tolerance = c.tolerance;
  ps.max_iterations = c.max_iterations;
  double lammps_seconds = 0;

  auto solve = [&]() {
    const double t0 = now();
    Gathered g;
    std::string err;
    try {
      g = gather(lmp, MPI_COMM_WORLD, c, sv, kv);
    } catch (const Error& e) {
      err = e.what();
    }
    agree(MPI_COMM_WORLD, err);
    const double t1 = now();
    double gather_seconds = t1 - t0;  // the slowest rank's
    MPI_Allreduce(MPI_IN_PLACE, &gather_seconds, 1, MPI_DOUBLE, MPI_MAX, MPI_COMM_WORLD);
    double plane_force[2];  // the Hertz load on each electrode plane (a piston's, seen by the network)
    MPI_Allreduce(g.plane_force, plane_force, 2, MPI_DOUBLE, MPI_SUM, MPI_COMM_WORLD);
    const ParResult r = net.solve(g.nodes, g.branches, ps);
    const double t2 = now();
    auto* pot = static_cast<double*>(lammps_extract_atom(lmp, "d_emdem_potential"));
    auto* cur = static_cast<double*>(lammps_extract_atom(lmp, "d_emdem_current"));
    for (std::size_t i = 0; i < g.nodes.size(); ++i) {
      pot[i] = r.potential[i];
      cur[i] = r.particle_current[i];
    }
    const auto step = *static_cast<std::int64_t*>(lammps_extract_global(lmp, "ntimestep"));
    const double time = sim_time(lmp);
    if (!c.dump.empty())
      command(lmp, "write_dump all custom " + c.dump + " id type x y z radius d_emdem_potential d_emdem_current modify format float %.15g");
    if (me == 0) {
      append_row(c.series, fmt::format("{},{:.10g},{},{:.15g},{:.15g},{},{},{},{},{},{:.3g},{:.3g},{:.10g},{:.10g},{:.4g},{:.4g},{:.4g},{:.4g},{:.4g},{:.4g},{:.4g}",
                              step, time, r.open ? std::string("inf") : fmt::format("{:.15g}", r.resistance), r.current,
                              r.voltage, r.open ? 1 : 0, r.active, r.branches, r.links, r.iterations, r.residual, r.kirchhoff_error, plane_force[0], plane_force[1],
                              gather_seconds, r.components_seconds, r.assembly_seconds, r.solve_seconds, r.currents_seconds,
                              t2 - t0, lammps_seconds) +
                              (c.servo.on ? fmt::format(",{:.10g},{:.10g},{:.10g}\n", servo.load, servo.target, servo.displacement) : "\n"));
      std::printf("emdem-lammps: step %lld  R = %s  (%lld particles, %lld branches, %d iterations)\n",
                  static_cast<long long>(step), r.open ? "open circuit" : fmt::format("{:.6g} ohm", r.resistance).c_str(),
                  static_cast<long long>(r.active), static_cast<long long>(r.branches), r.iterations);
      std::fflush(stdout);
    }
  };

  double t = now();
  command(lmp, "run 0 post no");
  lammps_seconds += now() - t;
  const double run_start_time = sim_time(lmp);
  if (c.servo.on) servo.update(0.0);
  solve();
  const auto start = *static_cast<std::int64_t*>(lammps_extract_global(lmp, "ntimestep"));
  const long long stop = start + c.steps;
  const long long step_chunk = c.servo.on ? c.servo.interval : c.interval;
  for (long long at = start; at < stop;) {
    const long long chunk = std::min<long long>(step_chunk, stop - at);
    t = now();
    command(lmp, fmt::format("run {} start {} stop {} pre no post no", chunk, start, stop));
    lammps_seconds += now() - t;
    at += chunk;
    if (c.servo.on) servo.update(sim_time(lmp) - run_start_time);
    if ((at - start) % c.interval == 0 || at == stop) solve();
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  MPI_Init(&argc, &argv);
  HYPRE_Init();
  int me = 0, rc = 0;
  MPI_Comm_rank(MPI_COMM_WORLD, &me);
  try {
    rc = run(argc, argv);
  } catch (const std::exception& e) {
    // the errors of the network file and of the network are the same on every rank; a LAMMPS
    // error may be one rank's, so that rank ends the job
    if (me == 0) std::fprintf(stderr, "emdem-lammps: error: %s\n", e.what());
    std::fflush(stderr);
    rc = 1;
  }
  HYPRE_Finalize();
  MPI_Finalize();
  return rc;
}
