// Stages: a run as a sequence of steps of a test procedure (approach, load, hold, rotate,
// unload). Each stage sets the motions of the walls it names and ends on one condition: a time
// in the stage, a wall's load, displacement or rotation since the stage began, a load steady
// within a tolerance over a window, or any series column (a rig's included) reaching a value.
// Conditions are checked every `check_every` steps, so a run and its restart end stages at the
// same steps.
#pragma once
#include <cstdint>
#include <array>
#include <initializer_list>
#include <map>
#include <string>
#include <vector>

#include "emdem/engine/contacts.hpp"
#include "emdem/engine/world.hpp"
#include "emdem/util/section.hpp"

namespace emdem {

// Reads a wall motion table (the wall's `motion`, or a stage's `[[stages.walls]]` entry):
// `type` fixed | velocity | rotation | servo; a velocity or servo wall may also turn at
// `angular_velocity` about `axis` (a servo along an axis with a rotation about it).
WallMotion read_wall_motion(const Section& m, const Wall& wall, const Vec3& default_axis);

struct EndCondition {
  enum class Kind { Time, Force, Displacement, Rotation, Steady, Column, CellStress } kind = Kind::Time;
  int wall = -1;
  double value = 0;   // s, N, m, rad; Steady, CellStress: the relative tolerance
  double window = 0;  // Steady: s
  std::string column; // Column: a series column name
  std::string where;  // Column: the case file's place of the key, for messages
  bool below = false; // Column: ends when the value falls to `value` or below (else rises to it)
};

// How a stage drives one axis of a periodic cell: at a strain rate, or to a stress with a
// strain rate of at most max_rate that falls linearly to zero within slow_within x the target
// (ch. 5.2.2). Axes a stage does not name keep their length.
struct CellAxis {
  enum class Mode { Keep, Rate, Stress } mode = Mode::Keep;
  double rate = 0;          // 1/s (Rate), positive stretches
  double stress = 0;        // Pa, compression positive (Stress)
  double max_rate = 0;      // 1/s (Stress)
  double slow_within = 0;   // (Stress)
};

struct Stage {
  std::string name;
  std::vector<std::pair<int, WallMotion>> motions;  // wall index, its motion from the stage's start
  std::array<CellAxis, 3> cell{};                   // x, y, z
  bool drives_cell = false;
  double friction = -1;  // >= 0: every interaction's sliding friction from this stage on
  EndCondition until;
  double give_up = 0;  // s after the stage's start; 0: never
  std::string where;   // of give_up_after in the case file
};

class Stages {
 public:
  // Reads every [[stages]] table of the case (none: no stages).
  void read(const std::vector<Section>& tables, const World& w, double check_interval);
  bool empty() const { return stages_.empty(); }
  bool finished() const { return !empty() && current_ >= static_cast<int>(stages_.size()); }
  int current() const { return current_; }
  const std::string& name() const;  // of the current stage ("done" after the last)
  int index_of(const std::string& name) const;  // the first stage of that name, or -1
  std::int64_t check_every() const { return check_every_; }
  std::size_t size() const { return stages_.size(); }

  // Starts the first stage (a fresh run).
  void begin(World& w);
  // At a check step: ends the current stage when its condition holds and starts the next
  // (which is checked at the next check step). `columns` holds the series row's named values
  // when a row is written at this step, else null (a column condition then waits for a row).
  // Returns true when a stage ended.
  bool check(World& w, const std::map<std::string, double>* columns);

  // At a check step: the strain rates of the current stage's cell axes, the stress-held ones
  // from the packing's Love-Weber stress (a stage that names no cell axis leaves the cell alone).
  void control_cell(World& w, const ContactView& contacts);
  bool drives_cell() const { return !finished() && stages_[current_].drives_cell; }

  // Column conditions must name one of the series' columns: an error names the key otherwise.
  void check_columns(const std::vector<std::string>& columns) const;

  // The state that checkpoints carry; after load, resume() puts back in the world what the
  // stages so far set that the case alone does not give (a stage's friction).
  std::string save() const;
  void load(const std::string& bytes);
  // The loaded state fits the case: a stage index within its stages (or just past the last)
  // and a start position for each of its `walls` walls.
  bool fits(std::size_t walls) const;
  void resume(World& w) const;

 private:
  void start(World& w, int k);
  bool holds(const World& w, const std::map<std::string, double>* columns);
  std::vector<Stage> stages_;
  std::int64_t check_every_ = 1;
  int current_ = 0;
  double t0_ = 0;                 // time the current stage began, s
  std::vector<Vec3> disp0_;       // each wall's displacement then
  std::vector<double> angle0_;    // and its rotation
  struct Sample {
    double time, load;
  };
  std::vector<Sample> samples_;  // Steady: the loads over the window
  Vec3 cell_stress_{};           // the cell's normal stresses at the last control, Pa
};

// The index of the wall the key names, or an error naming the key; with `types`, the wall must
// be of one of them.
int wall_named(const Section& s, const std::string& key, const World& w, std::initializer_list<WallType> types = {});

// The compressive load of a wall: along its servo direction for a servo, else the magnitude
// of the force the particles exert on it.
double wall_load(const Wall& w);

}  // namespace emdem
