// Writers: atomic file replacement, the CSV time series, VTK XML snapshots (particles,
// walls) with ParaView .pvd collections, and binary checkpoints that restart a run exactly.
#pragma once
#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "emdem/io/case.hpp"
#include "emdem/util/files.hpp"
#include "emdem/util/vtk_xml.hpp"
#include "emdem/engine/stepper.hpp"

namespace emdem {

// The particles as CSV x,y,z,radius,material (m; material names), readable by [[particles]]
// source = "csv": a settled packing reused as the start of another case.
void write_particles_csv(const std::string& path, const World& w);
// The particles as a LAMMPS data file (atom_style sphere: one atom type per material, diameter,
// density, position inside the cell, velocity and angular velocity; the domain as the box), so a
// state can be continued in LAMMPS. Contact history (tangential springs) and bonds are not carried.
void write_particles_lammps(const std::string& path, const World& w, const std::string& comment);

// The columns of series.csv, in order, with their units.
std::vector<std::string> series_columns(const World& w, bool electric, bool stages,
                                        const std::vector<std::string>& rig_columns,
                                        const std::vector<SeriesProbe>& probes = {});

// series.csv: one row per output, appended with a single write per row so a killed run keeps
// every complete row. Columns are named with their units.
class SeriesWriter {
 public:
  // With electric = true the rows carry the network columns (resistance_ohm, current_A, ...);
  // with stages a `stage` column (the stage running, from 0); then the rig's own columns.
  SeriesWriter(std::string path, const World& w, bool electric = false, bool stages = false,
               const std::vector<std::string>& rig_columns = {}, std::vector<SeriesProbe> probes = {});
  // Starts a new file, or (restart) keeps the rows up to and including `up_to_step`.
  void open(bool resume, std::int64_t up_to_step);
  // Appends a row; with `named`, also gives its values by column name (what stage conditions
  // on a column read, as written).
  void write(const World& w, const Stepper& s, const NetworkResult* net = nullptr, int stage = 0,
             const std::vector<double>& rig_values = {}, std::map<std::string, double>* named = nullptr);
  const std::string& path() const { return path_; }

 private:
  std::string path_;
  bool electric_, stages_, bonded_;
  std::vector<SeriesProbe> probes_;
  std::vector<std::string> names_;
  std::string header_;
};

class VtkWriter {
 public:
  VtkWriter(std::string dir, vtk::Format format) : dir_(std::move(dir)), format_(format) {}
  // Particles and walls; with the contacts also each particle's compressive force (the sum of
  // its contacts' normal forces) and the touching pairs as branch lines between centres with
  // their normal force (contacts_*.vtp); with a network result also node potentials and
  // particle currents, the branches as lines (current, normal force) and the electroactivity CSV.
  void write(const World& w, std::int64_t index, const NetworkResult* net = nullptr,
             const ContactView* contacts = nullptr);
  // On restart: forget snapshots after `up_to_step`.
  void resume(const World& w, std::int64_t up_to_step);

 private:
  void write_collections();
  std::string dir_;
  vtk::Format format_;
  std::vector<std::pair<double, std::string>> particles_, walls_, branches_, contacts_, bonds_;
};

// The snapshots a case asks for where a series column reaches given values ([output]
// snapshots_at), and their record snapshots_at.csv: each value with the step, time and column
// value of its snapshot (values a single row passes share that row's snapshot).
class SnapshotsAt {
 public:
  SnapshotsAt(const std::string& dir, const OutputSettings::SnapshotsAt& s, int from_stage);
  bool active() const { return !s_.values.empty(); }
  // Starts a new record, or (restart) keeps the entries up to and including `up_to_step`.
  void open(bool resume, std::int64_t up_to_step);
  // Whether the row just written (its values by column name) calls for a snapshot; records it.
  bool due(const World& w, int stage, const std::map<std::string, double>& row);

 private:
  std::string path_;
  OutputSettings::SnapshotsAt s_;
  int from_stage_;
  std::size_t next_ = 0;
  std::string text_;
};

// Checkpoint: the case text, the full mechanical state and the neighbour data (with contact
// history), so a restarted run is bit-identical to an uninterrupted one.
void write_checkpoint(const std::string& path, const Case& c, const Stepper& s);
// Rebuilds the case from the stored text (a relative case name looked up from the working
// folder, then from the folders above the checkpoint) and restores the state into c.world / s.
// Returns the case; the stepper must be constructed on the returned case's world afterwards,
// so this is split in two calls.
Case read_checkpoint_case(const std::string& path);
// Whether a file's contents begin as an emdem checkpoint's (of any version).
bool is_checkpoint(const std::string& contents);
// DIR/checkpoint_STEP.bin, the one name a run gives its checkpoints.
std::string checkpoint_path(const std::string& dir, std::int64_t step);
// DIR/stageK_NAME.bin: the name the checkpoint where stage K (named NAME) begins has besides
// its step's (characters other than letters, digits, '-' and '_' in NAME become '_').
std::string stage_checkpoint_path(const std::string& dir, int stage, const std::string& name);
// The checkpoint of the latest step in dir, "" when there is none.
std::string latest_checkpoint(const std::string& dir);
void read_checkpoint_state(const std::string& path, Case& c, Stepper& s);
// The mechanical state of a checkpoint (particles, contacts with their history, bonds, the walls'
// positions and loads, the periodic cell, the time and step) into another case c, for a run of
// c's stages from it: c keeps its time step, rig and wall motions, and its first stage begins
// at the state's time. c must have the
// checkpoint's materials and walls (by name, in order) and periodic axes; its dt is checked
// against the loaded particles and bonds.
void read_checkpoint_mechanics(const std::string& path, Case& c, Stepper& s);

}  // namespace emdem
