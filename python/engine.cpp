// The engine as a Python module, emdem._engine (python/emdem re-exports it): a case loaded
// and stepped from Python, its particle and contact arrays as NumPy views of the engine's
// own memory, wall motions changed between runs, the network solved, outputs written; so a
// parameter study is a Python loop. docs/python.md shows it at work.
#include <omp.h>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <cmath>
#include <memory>
#include <optional>
#include <string>

#include "emdem/core/error.hpp"
#include "emdem/electric/network.hpp"
#include "emdem/engine/stepper.hpp"
#include "emdem/io/case.hpp"
#include "emdem/io/output.hpp"
#include "emdem/scenario/runner.hpp"

namespace py = pybind11;
using namespace emdem;

namespace {

// A case, its world's stepper and its network, kept at fixed addresses (the stepper refers to
// the world).
struct Simulation {
  std::unique_ptr<Case> c;
  std::unique_ptr<Stepper> s;
  std::unique_ptr<Network> net;
  NetworkResult last;

  // checkpoint: continue its state (from_state false) or start the case's stages from it (true)
  Simulation(Case&& loaded, int threads, const std::string* checkpoint, bool from_state = false)
      : c(std::make_unique<Case>(std::move(loaded))) {
    if (threads > 0) omp_set_num_threads(threads);
    s = std::make_unique<Stepper>(c->world);
    if (checkpoint && from_state) {
      read_checkpoint_mechanics(*checkpoint, *c, *s);
    } else if (checkpoint) {
      read_checkpoint_state(*checkpoint, *c, *s);
    } else {
      c->stages.begin(c->world);  // the first stage's wall motions, as emdem run starts them
      s->setup();
    }
    net = std::make_unique<Network>(c->electric);
  }
  World& w() { return c->world; }
  std::size_t wall_index(const std::string& name) {
    for (std::size_t k = 0; k < w().walls.size(); ++k)
      if (w().walls[k].name == name) return k;
    throw Error("wall '" + name + "'", "the case has no wall of that name", "give one of the names in its [[walls]]");
  }
};

// n rows of `cols` values of type T at `data` (cols 0: a one-dimensional array), viewing the
// engine's memory while `owner` (the Simulation's Python object) lives.
template <class T>
py::array view(T* data, std::size_t n, std::size_t cols, const py::object& owner, bool writeable) {
  py::array a = cols == 0 ? py::array_t<T>({n}, {sizeof(T)}, data, owner)
                          : py::array_t<T>({n, cols}, {cols * sizeof(T), sizeof(T)}, data, owner);
  if (!writeable) a.attr("flags").attr("writeable") = false;
  return a;
}
py::array vec3s(std::vector<Vec3>& v, const py::object& owner, bool writeable) {
  static_assert(sizeof(Vec3) == 3 * sizeof(double));
  return view(v.empty() ? nullptr : &v[0].x, v.size(), 3, owner, writeable);
}
template <class T>
py::array values(std::vector<T>& v, const py::object& owner, bool writeable = false) {
  return view(v.data(), v.size(), 0, owner, writeable);
}
py::array_t<double> triple(const Vec3& v) {
  py::array_t<double> a(3);
  auto m = a.mutable_unchecked<1>();
  m(0) = v.x, m(1) = v.y, m(2) = v.z;
  return a;
}
Vec3 to_vec3(const std::vector<double>& v, const std::string& what) {
  if (v.size() != 3) throw Error(what, "needs three components", "give (x, y, z)");
  return {v[0], v[1], v[2]};
}

Simulation& sim(const py::object& o) { return o.cast<Simulation&>(); }

// The contact forces a call reads: known after setup and after every step, not for a state just
// read from a checkpoint (it holds the springs, not the forces they give).
void need_forces(Simulation& S, const std::string& what) {
  if (!S.s->forces_known())
    throw Error(what, "the contact forces of a state read from a checkpoint are not known before its first step",
                "step() first, or evaluate_forces() to compute them for this state as emdem network does (a run "
                "continued after that no longer repeats the uninterrupted run bit for bit)");
}

// The touching contacts of the last force evaluation (copies: the pair list holds candidates
// too): particle pairs by slot and id with their normal and whole force on i, and the
// particle-wall contacts.
py::dict contacts(Simulation& S) {
  const Particles& p = S.w().p;
  const ContactView cv = S.s->contacts();
  std::vector<std::int64_t> i, j, id_i, id_j;
  std::vector<double> fn, f;
  for (std::size_t a = 0; a + 1 < cv.pairs.row.size(); ++a)
    for (std::uint32_t k = cv.pairs.row[a]; k < cv.pairs.row[a + 1]; ++k) {
      if (!(cv.pair_fn[k] > 0)) continue;
      const std::uint32_t b = cv.pairs.j[k];
      i.push_back(a), j.push_back(b), id_i.push_back(p.id[a]), id_j.push_back(p.id[b]);
      fn.push_back(cv.pair_fn[k]);
      f.insert(f.end(), {cv.pair_force[k].x, cv.pair_force[k].y, cv.pair_force[k].z});
    }
  std::vector<std::int64_t> wi, wwall;
  std::vector<double> wfn, wf, wpt;
  const WallContacts& wc = cv.walls;
  for (std::size_t a = 0; a + 1 < wc.row.size(); ++a)
    for (std::uint32_t q = wc.row[a]; q < wc.row[a + 1]; ++q) {
      if (!(wc.fn[q] > 0)) continue;
      wi.push_back(a), wwall.push_back(wc.wall[q]), wfn.push_back(wc.fn[q]);
      wf.insert(wf.end(), {wc.force[q].x, wc.force[q].y, wc.force[q].z});
      wpt.insert(wpt.end(), {wc.point[q].x, wc.point[q].y, wc.point[q].z});
    }
  auto rows3 = [](std::vector<double>& v) {
    py::array_t<double> a({v.size() / 3, std::size_t{3}});
    std::copy(v.begin(), v.end(), a.mutable_data());
    return a;
  };
  py::dict d;
  d["i"] = py::array_t<std::int64_t>(i.size(), i.data());
  d["j"] = py::array_t<std::int64_t>(j.size(), j.data());
  d["id_i"] = py::array_t<std::int64_t>(id_i.size(), id_i.data());
  d["id_j"] = py::array_t<std::int64_t>(id_j.size(), id_j.data());
  d["normal_force_N"] = py::array_t<double>(fn.size(), fn.data());
  d["force_N"] = rows3(f);
  d["wall_particle"] = py::array_t<std::int64_t>(wi.size(), wi.data());
  d["wall"] = py::array_t<std::int64_t>(wwall.size(), wwall.data());
  d["wall_normal_force_N"] = py::array_t<double>(wfn.size(), wfn.data());
  d["wall_force_N"] = rows3(wf);
  d["wall_point_m"] = rows3(wpt);
  return d;
}

// A run with these options, outside the interpreter's lock (outputs and progress go on while
// Python waits), and its summary as a dict.
template <class Run>
py::dict run_summary(const std::string& out, int threads, bool progress, std::int64_t steps, Run&& run) {
  if (steps < 0) throw Error("run", "steps must be >= 0 (0: to the case's end)");
  RunOptions opt;
  opt.out_dir = out;
  opt.threads = threads;
  opt.progress = progress;
  opt.max_steps = steps;
  RunSummary r;
  {
    py::gil_scoped_release free;
    r = run(opt);
  }
  py::dict d;
  d["out_dir"] = r.out_dir;
  d["steps"] = r.steps;
  d["seconds"] = r.seconds;
  d["step_seconds"] = r.step_seconds;
  d["particles"] = r.particles;
  d["last_checkpoint"] = r.last_checkpoint;
  d["lost"] = r.lost;
  d["cut"] = r.cut;
  return d;
}

// A wall of a Simulation by index: its load and motion, the motion settable between runs.
struct WallRef {
  py::object owner;
  std::size_t k;
  Wall& wall() const { return sim(owner).w().walls[k]; }
};

}  // namespace

PYBIND11_MODULE(_engine, m) {
  m.doc() = "The emdem engine: load a case, step or run it, read its arrays (docs/python.md).";
  py::register_exception<Error>(m, "Error", PyExc_ValueError);

  py::class_<WallRef>(m, "Wall", "A wall of a simulation: its load, its motion (settable between steps).")
      .def_property_readonly("name", [](const WallRef& r) { return r.wall().name; })
      .def_property_readonly("force_N", [](const WallRef& r) { return triple(r.wall().force); },
                             "load of the particles on the wall at the last step")
      .def_property_readonly("torque_Nm", [](const WallRef& r) { return triple(r.wall().torque); },
                             "their torque about the wall's (moved) axis point")
      .def_property_readonly("displacement_m", [](const WallRef& r) { return triple(r.wall().disp); })
      .def_property_readonly("angle_rad", [](const WallRef& r) { return r.wall().angle; })
      .def_property(
          "velocity", [](const WallRef& r) { return triple(r.wall().vel); },
          [](const WallRef& r, const std::vector<double>& v) {
            Wall& w = r.wall();
            w.motion.servo = false;  // a prescribed translation replaces a servo
            w.motion.velocity = to_vec3(v, "wall '" + w.name + "' velocity");
            w.vel = w.motion.velocity;
          },
          "translation velocity, m/s (setting it ends a servo)")
      .def_property(
          "angular_velocity", [](const WallRef& r) { return r.wall().motion.angular_velocity; },
          [](const WallRef& r, double om) {
            if (!std::isfinite(om)) throw Error("wall '" + r.wall().name + "' angular_velocity", "must be finite");
            r.wall().motion.angular_velocity = om;
          },
          "rad/s about the wall's axis")
      .def(
          "servo",
          [](const WallRef& r, double target_force, double gain, double max_speed) {
            Wall& w = r.wall();
            if (!(norm(w.motion.servo_direction) > 0))
              throw Error("wall '" + w.name + "'", "has no servo direction", "give it a servo motion in the case file first");
            if (!(gain > 0) || !(max_speed > 0) || !std::isfinite(target_force))
              throw Error("wall '" + w.name + "' servo", "needs a finite target, a positive gain and a positive max_speed");
            w.motion.servo = true;
            w.motion.target_force = w.motion.target_force_end = target_force;
            w.motion.ramp_time = 0;
            w.motion.gain = gain;
            w.motion.max_speed = max_speed;
          },
          py::arg("target_force"), py::arg("gain"), py::arg("max_speed"),
          "hold the particles' load on the wall at target_force (N) along its servo direction");

  py::class_<Simulation>(m, "Simulation",
                         "A case loaded into the engine. Arrays are views of the engine's memory: valid until the "
                         "next step (a neighbour rebuild reorders the slots; `id` follows the particles).")
      .def(py::init([](const std::string& path, int threads, const std::optional<std::string>& from_state) {
             return new Simulation(load_case(path), threads, from_state ? &*from_state : nullptr, true);
           }),
           py::arg("path"), py::arg("threads") = 0, py::arg("from_state") = py::none(),
           "load and check a case file (TOML); with from_state (a checkpoint_*.bin), its stages start from that "
           "state instead of its own particles, as emdem run --from")
      .def_static(
          "from_text",
          [](const std::string& text, const std::string& path, int threads) {
            return new Simulation(parse_case(text, path), threads, nullptr);
          },
          py::arg("text"), py::arg("path") = "case.toml", py::arg("threads") = 0,
          "a case from its TOML text (files it names are looked up beside `path`)")
      .def_static(
          "from_checkpoint",
          [](const std::string& path, int threads) {
            return new Simulation(read_checkpoint_case(path), threads, &path);
          },
          py::arg("path"), py::arg("threads") = 0, "the state of a checkpoint_*.bin, to continue or inspect")
      .def(
          "step",
          [](Simulation& S, std::int64_t n) {
            if (n < 0) throw Error("step", "the number of steps must be >= 0");
            {
              py::gil_scoped_release free;
              S.s->steps(n);
            }
            S.s->watch();  // the run's watchdog, as at a series row
          },
          py::arg("n") = 1, "advance n steps (stages are not checked; run() checks them)")
      .def(
          "run",
          [](Simulation& S, const std::string& out, int threads, bool progress, std::int64_t steps) {
            return run_summary(out, threads, progress, steps,
                               [&](const RunOptions& opt) { return run_stepper(*S.c, *S.s, opt); });
          },
          py::arg("out") = "", py::arg("threads") = 0, py::arg("progress") = false, py::arg("steps") = 0,
          "run on to the case's end (or its last stage's) with its outputs, as emdem run (series from now on); "
          "steps > 0: stop after that many, with a checkpoint, as emdem run --steps")
      .def("solve_network",
           [](const py::object& self) {
             Simulation& S = sim(self);
             if (!S.c->electric.enabled)
               throw Error(S.c->path, "the case has no [electric] section", "add one naming source and sink electrodes");
             need_forces(S, "solve_network");
             S.last = S.net->solve(S.w(), S.s->contacts());
             py::dict d;
             d["solved"] = S.last.solved;
             d["open"] = S.last.open;
             d["resistance_ohm"] = S.last.resistance;
             d["current_A"] = S.last.current;
             d["voltage_V"] = S.last.voltage;
             d["active"] = S.last.active;
             d["potential_V"] = values(S.last.potential, self);
             d["particle_current_A"] = values(S.last.particle_current, self);
             return d;
           },
           "the resistor network of the present contacts (the case's [electric]); arrays per particle slot")
      .def(
          "set_resistivity",
          [](Simulation& S, const std::string& material, double rho) {
            S.w().materials.set_resistivity(material, rho, "set_resistivity");
          },
          py::arg("material"), py::arg("ohm_m"),
          "a material's electrical resistivity (ohm m) from now on; the network alone uses it (the electrical "
          "model does not act on the mechanics), so one saved state serves every resistivity")
      .def(
          "evaluate_forces", [](Simulation& S) { S.s->compute_forces(); },
          "the contact forces of the present state, for contacts() and solve_network() on a state read from a "
          "checkpoint before its first step, as emdem network computes them (the springs advance by that "
          "evaluation: a run continued after it no longer repeats the uninterrupted run bit for bit)")
      .def(
          "write_vtk",
          [](Simulation& S, const std::string& dir) {
            VtkWriter vtk(dir, S.c->output.vtk_format);
            const ContactView cv = S.s->contacts();
            vtk.write(S.w(), S.w().step, S.last.solved ? &S.last : nullptr, &cv);
          },
          py::arg("dir"), "snapshot of the present state (particles, walls, contacts, the last network) in dir")
      .def("write_checkpoint", [](Simulation& S, const std::string& path) { write_checkpoint(path, *S.c, *S.s); },
           py::arg("path"), "the whole state, for emdem run --restart or Simulation.from_checkpoint")
      .def("wall", [](const py::object& self, const std::string& name) { return WallRef{self, sim(self).wall_index(name)}; },
           py::arg("name"))
      .def_property_readonly("walls",
                             [](const py::object& self) {
                               std::vector<WallRef> v;
                               for (std::size_t k = 0; k < sim(self).w().walls.size(); ++k) v.push_back({self, k});
                               return v;
                             })
      .def("contacts",
           [](Simulation& S) {
             need_forces(S, "contacts");
             return contacts(S);
           },
           "the touching contacts of the last step (copies): i, j, id_i, id_j, normal_force_N, force_N (on i), and "
           "wall_particle, wall, wall_normal_force_N, wall_force_N, wall_point_m")
      .def_property_readonly("name", [](Simulation& S) { return S.c->name; })
      .def_property_readonly("time", [](Simulation& S) { return S.w().time; })
      .def_property_readonly("step_count", [](Simulation& S) { return S.w().step; })
      .def_property_readonly("steps", [](Simulation& S) { return S.c->steps; }, "the case's total steps")
      .def_property_readonly("dt", [](Simulation& S) { return S.w().dt; })
      .def_property_readonly("kinetic_energy", [](Simulation& S) { return S.s->kinetic_energy(); })
      .def_property_readonly("bonds_intact",
                             [](Simulation& S) {
                               const Bonds& b = S.w().bonds;
                               return b.size() - b.broken_count() - b.lost_count();
                             })
      .def_property_readonly("bonds_broken", [](Simulation& S) { return S.w().bonds.broken_count(); })
      // particle arrays (views; velocities writable)
      .def_property_readonly("x", [](const py::object& o) { return vec3s(sim(o).w().p.x, o, false); }, "positions, m (n, 3)")
      .def_property_readonly("v", [](const py::object& o) { return vec3s(sim(o).w().p.v, o, true); },
                             "velocities, m/s (n, 3), writable")
      .def_property_readonly("omega", [](const py::object& o) { return vec3s(sim(o).w().p.w, o, true); },
                             "angular velocities, rad/s (n, 3), writable")
      .def_property_readonly("f", [](const py::object& o) { return vec3s(sim(o).w().p.f, o, false); }, "forces, N (n, 3)")
      .def_property_readonly("torque", [](const py::object& o) { return vec3s(sim(o).w().p.t, o, false); }, "torques, N m")
      .def_property_readonly("radius", [](const py::object& o) { return values(sim(o).w().p.r, o); }, "m")
      .def_property_readonly("mass", [](const py::object& o) { return values(sim(o).w().p.m, o); }, "kg")
      .def_property_readonly("id", [](const py::object& o) { return values(sim(o).w().p.id, o); })
      .def_property_readonly("material", [](const py::object& o) { return values(sim(o).w().p.mat, o); },
                             "material index (materials() gives the names)")
      .def_property_readonly("cluster", [](const py::object& o) { return values(sim(o).w().p.cluster, o); },
                             "bonded grain of each fragment, -1 for none")
      .def("materials",
           [](Simulation& S) {
             std::vector<std::string> v;
             for (int k = 0; k < S.w().materials.size(); ++k) v.push_back(S.w().materials[k].name);
             return v;
           })
      // the neighbour list as the force loop holds it (views): row (CSR per slot), j, and each
      // listed pair's elastic normal force (0 where not touching) and whole force on i
      .def_property_readonly("pair_row", [](const py::object& o) { return values(sim(o).s->pairs.row, o); })
      .def_property_readonly("pair_j", [](const py::object& o) { return values(sim(o).s->pairs.j, o); })
      .def_property_readonly("pair_normal_force", [](const py::object& o) { return values(sim(o).s->pfn, o); })
      .def_property_readonly("pair_force", [](const py::object& o) { return vec3s(sim(o).s->pforce, o, false); });

  m.def(
      "run",
      [](const std::string& path, const std::string& out, int threads, bool progress, std::int64_t steps) {
        Case c = load_case(path);
        return run_summary(out, threads, progress, steps, [&](const RunOptions& opt) { return run_case(c, opt); });
      },
      py::arg("path"), py::arg("out") = "", py::arg("threads") = 0, py::arg("progress") = false, py::arg("steps") = 0,
      "run a case file as `emdem run` does (steps > 0: as emdem run --steps); returns the run's summary");
}
