#include "emdem/rigs/stages.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>

#include <fmt/format.h>

#include "emdem/engine/packing.hpp"

namespace emdem {

namespace {

using K = KeyKind;
namespace d = dims;

const KeyTable kMotion{"motion", nullptr, {
    {"type", K::Choice, d::none, "", "fixed | velocity | rotation | servo", "how the wall moves"},
    {"velocity", K::Vec3, d::velocity, "[0, 0, 0]", "", "velocity, servo: translation"},
    {"axis_point", K::Vec3, d::length, "=the wall's point", "", "rotation axis point; also the point torques are reported about"},
    {"axis", K::Direction, d::none, "=the wall's normal or axis", "", "rotation axis (and torque axis)"},
    {"angular_velocity", K::Quantity, d::angular_velocity, "=0 (required for rotation)", "", "rate about axis, e.g. \"1 deg/s\"; velocity and servo walls may turn too"},
    {"direction", K::Direction, d::none, "=the wall's normal", "", "servo: direction the wall moves to compress"},
    {"target_force", K::Quantity, d::force, "", ">= 0", "servo: compressive load to hold (or target_pressure and area)"},
    {"target_pressure", K::Quantity, d::pressure, "", ">= 0", "servo: instead of target_force, with area"},
    {"area", K::Quantity, d::area, "", "> 0", "servo: the area target_pressure acts on"},
    {"target_force_end", K::Quantity, d::force, "=target_force", ">= 0", "servo: the target ramps linearly to this over ramp_time"},
    {"ramp_time", K::Quantity, d::time, "0", ">= 0", "servo: length of the ramp"},
    {"ramp_start", K::Quantity, d::time, "0", ">= 0", "servo: the ramp begins here (in a stage: from the stage's start)"},
    {"gain", K::Quantity, d::servo_gain, "", "> 0", "servo: wall speed per newton of load error"},
    {"max_speed", K::Quantity, d::velocity, "", "> 0", "servo: speed limit"},
    {"approach_speed", K::Quantity, d::velocity, "0", ">= 0", "servo: speed towards the sample while the wall carries no load (0: the proportional law alone)"},
}};
const KeyTable kStages{"stages", nullptr, {
    {"name", K::String, d::none, "=stageN", "", "shown in progress lines"},
    {"walls", K::Tables, d::none, "", "", "the motions this stage sets: wall and the keys of walls.motion"},
    {"cell", K::Table, d::none, "", "", "a periodic cell's axes this stage drives: { x = {...}, y = {...}, z = {...} } (stages.cell.AXIS); the others keep their length"},
    {"until", K::Table, d::none, "", "", "the end condition: exactly one of time, force, pressure, displacement, rotation, steady, column"},
    {"give_up_after", K::Quantity, d::time, "0", ">= 0", "stop the run with an error (and a checkpoint) when the stage has not ended this long after it began (0: never)"},
    {"friction", K::Number, d::none, "=unchanged", ">= 0", "every interaction's sliding friction from this stage on (thesis ch. 5: 0.15 to prepare, 0.4 to shear)"},
}};
const KeyTable kCell{"stages.cell", nullptr, {
    {"x", K::Table, d::none, "", "", "the x axis (stages.cell.axis)"},
    {"y", K::Table, d::none, "", "", "the y axis (stages.cell.axis)"},
    {"z", K::Table, d::none, "", "", "the z axis (stages.cell.axis)"},
}};
const KeyTable kCellAxis{"stages.cell.axis", nullptr, {
    {"strain_rate", K::Quantity, d::strain_rate, "", "", "strain the axis at this rate (\"-0.05 1/s\": shortening)"},
    {"stress", K::Quantity, d::pressure, "", "> 0", "hold the axis' normal stress (Love-Weber, compression positive) at this"},
    {"max_rate", K::Quantity, d::strain_rate, "\"0.2 1/s\"", "> 0", "with stress: the largest strain rate (thesis ch. 5.2.2)"},
    {"slow_within", K::Number, d::none, "0.1", "(0, 1]", "with stress: the rate falls linearly to zero within this fraction of the target"},
}};
const KeyTable kStageWalls{"stages.walls", "motion", {
    {"wall", K::String, d::none, "", "", "the wall's name"},
}};
const KeyTable kUntil{"stages.until", nullptr, {
    {"time", K::Quantity, d::time, "", "> 0", "this long in the stage"},
    {"wall", K::String, d::none, "", "", "the wall of a force, pressure, displacement, rotation or steady condition"},
    {"force", K::Quantity, d::force, "", "> 0", "the wall's compressive load reaches this (servo: along its direction; plane: along its normal; else the magnitude)"},
    {"pressure", K::Quantity, d::pressure, "", "> 0", "the same with force = pressure x area"},
    {"area", K::Quantity, d::area, "", "> 0", "with pressure"},
    {"displacement", K::Quantity, d::length, "", "> 0", "the wall has moved this far since the stage began"},
    {"rotation", K::Quantity, d::none, "", "> 0", "the wall has turned this far since the stage began (\"deg\", \"rad\")"},
    {"steady", K::Number, d::none, "", "(0, 1)", "over the last window the load's spread stays within steady x its mean (a servo: the mean within steady x the target)"},
    {"window", K::Quantity, d::time, "", "> 0", "with steady; at least two checks long"},
    {"column", K::String, d::none, "", "", "a series column (a rig's included) reaching at_least or at_most; checked at series rows"},
    {"at_least", K::Number, d::none, "", "", "with column: ends when the value rises to this"},
    {"at_most", K::Number, d::none, "", "", "with column: ends when the value falls to this"},
    {"stress_within", K::Number, d::none, "", "(0, 1)", "every stress-held cell axis of the stage within this fraction of its target"},
}};
const KeyTableRegistrar kRegistered[] = {KeyTableRegistrar{kMotion}, KeyTableRegistrar{kStages},
                                         KeyTableRegistrar{kStageWalls}, KeyTableRegistrar{kUntil},
                                         KeyTableRegistrar{kCell}, KeyTableRegistrar{kCellAxis}};

}  // namespace

int wall_named(const Section& s, const std::string& key, const World& w, std::initializer_list<WallType> types) {
  const std::string name = s.str(key);
  for (std::size_t k = 0; k < w.walls.size(); ++k)
    if (w.walls[k].name == name) {
      if (types.size() && std::find(types.begin(), types.end(), w.walls[k].type) == types.end())
        throw s.error(key, "'" + name + "' is not a flat face of the right kind", "name a plane wall (or an annulus where allowed)");
      return static_cast<int>(k);
    }
  throw s.error(key, "names no wall ('" + name + "')", "name one of the [[walls]] entries");
}

WallMotion read_wall_motion(const Section& m, const Wall& wall, const Vec3& default_axis) {
  WallMotion mo;
  const std::string mt = m.choice("type");
  mo.axis_point = m.vec3("axis_point", wall.point);
  mo.axis = m.direction("axis", default_axis);
  if (mt == "velocity" || mt == "servo") mo.velocity = m.vec3("velocity");
  if (mt == "rotation" && !m.has("angular_velocity"))
    throw m.missing("angular_velocity", "a rotation needs angular_velocity, e.g. \"1 deg/s\"");
  if (mt != "fixed") mo.angular_velocity = m.quantity("angular_velocity", 0.0);
  if (mt == "servo") {
    mo.servo = true;
    mo.servo_direction = m.direction("direction", default_axis);  // planes: along the normal, into the domain
    if (m.has("target_pressure")) {
      mo.target_force = m.quantity("target_pressure") * m.quantity("area");
    } else {
      mo.target_force = m.quantity("target_force");
    }
    mo.target_force_end = m.quantity("target_force_end", mo.target_force);
    mo.ramp_time = m.quantity("ramp_time");
    mo.ramp_start = m.quantity("ramp_start");
    mo.gain = m.quantity("gain");
    mo.max_speed = m.quantity("max_speed");
    mo.approach_speed = m.quantity("approach_speed");
  }
  m.finish();
  return mo;
}

double wall_load(const Wall& w) {
  if (w.motion.servo) return -dot(w.force, w.motion.servo_direction);
  if (w.type == WallType::Plane) return -dot(w.force, w.dir_to_world(w.normal));
  return norm(w.force);
}

void Stages::read(const std::vector<Section>& tables, const World& w, double check_interval) {
  stages_.clear();
  check_every_ = std::max<std::int64_t>(1, std::llround(check_interval / w.dt));
  for (const Section& s : tables) {
    Stage st;
    st.name = s.str("name", fmt::format("stage{}", stages_.size() + 1));
    for (const Section& m : s.tables("walls")) {
      const int k = wall_named(m, "wall", w);
      const Wall& wall = w.walls[k];
      // the stage's motion replaces the wall's; its axis defaults to the wall's
      st.motions.emplace_back(k, read_wall_motion(m, wall, wall.motion.axis));
    }
    if (s.has("cell")) {
      const Section cs = s.sub("cell");
      const char* names[3] = {"x", "y", "z"};
      for (int a = 0; a < 3; ++a) {
        if (!cs.has(names[a])) continue;
        if (!w.domain.periodic[a])
          throw cs.error(names[a], "drives an axis that is not periodic", "set [domain] periodic = true on this axis");
        const Section ax = cs.sub(names[a]).as(kCellAxis.name);
        CellAxis& ca = st.cell[a];
        if (ax.has("strain_rate") == ax.has("stress"))
          throw ax.error("", "needs exactly one of strain_rate or stress", "e.g. { stress = \"100 kPa\" } or { strain_rate = \"-0.05 1/s\" }");
        if (ax.has("strain_rate")) {
          ca.mode = CellAxis::Mode::Rate;
          ca.rate = ax.quantity("strain_rate");
        } else {
          ca.mode = CellAxis::Mode::Stress;
          ca.stress = ax.quantity("stress");
          ca.max_rate = ax.quantity("max_rate");
          ca.slow_within = ax.number("slow_within");
        }
        ax.finish();
        st.drives_cell = true;
      }
      cs.finish();
    }
    Section u = s.sub("until");
    EndCondition& c = st.until;
    int given = 0;
    for (const char* key : {"time", "force", "pressure", "displacement", "rotation", "steady", "column", "stress_within"})
      given += u.has(key);
    if (given != 1)
      throw u.error("", "needs exactly one of time, force, pressure, displacement, rotation, steady, column, stress_within",
                    "e.g. until = { wall = \"piston\", force = \"100 N\" } or until = { time = \"1 ms\" }");
    if (u.has("stress_within")) {
      c.kind = EndCondition::Kind::CellStress;
      c.value = u.number("stress_within");
      bool any = false;
      for (const CellAxis& ca : st.cell) any = any || ca.mode == CellAxis::Mode::Stress;
      if (!any) throw u.error("stress_within", "the stage holds no cell axis at a stress", "add cell = { x = { stress = ... } } or use another condition");
    } else if (u.has("time")) {
      c.kind = EndCondition::Kind::Time;
      c.value = u.quantity("time");
    } else if (u.has("column")) {
      c.kind = EndCondition::Kind::Column;
      c.column = u.str("column");
      c.where = u.where("column");
      const bool above = u.has("at_least"), below = u.has("at_most");
      if (above == below) throw u.error("column", "needs one of at_least or at_most", "e.g. at_least = 4e-4 (in the column's unit)");
      c.below = below;
      c.value = u.number(below ? "at_most" : "at_least");
    } else {
      c.wall = wall_named(u, "wall", w);
      if (u.has("force")) {
        c.kind = EndCondition::Kind::Force;
        c.value = u.quantity("force");
      } else if (u.has("pressure")) {
        c.kind = EndCondition::Kind::Force;
        c.value = u.quantity("pressure") * u.quantity("area");
      } else if (u.has("displacement")) {
        c.kind = EndCondition::Kind::Displacement;
        c.value = u.quantity("displacement");
      } else if (u.has("rotation")) {
        c.kind = EndCondition::Kind::Rotation;
        c.value = u.quantity("rotation");
      } else {
        c.kind = EndCondition::Kind::Steady;
        c.value = u.number("steady");
        c.window = u.quantity("window");
        if (c.window < 2 * check_every_ * w.dt)
          throw u.error("window", "is shorter than two checks", fmt::format("use a window of at least {:.3g} s", 2 * check_every_ * w.dt));
      }
    }
    u.finish();
    if (s.has("friction")) st.friction = s.number("friction");
    st.give_up = s.quantity("give_up_after");
    st.where = s.where("give_up_after");
    s.finish();
    stages_.push_back(std::move(st));
  }
}

const std::string& Stages::name() const {
  static const std::string done = "done";
  return finished() ? done : stages_[current_].name;
}

int Stages::index_of(const std::string& name) const {
  for (std::size_t k = 0; k < stages_.size(); ++k)
    if (stages_[k].name == name) return static_cast<int>(k);
  return -1;
}

void Stages::start(World& w, int k) {
  current_ = k;
  t0_ = w.time;
  disp0_.clear();
  angle0_.clear();
  for (const Wall& wl : w.walls) {
    disp0_.push_back(wl.disp);
    angle0_.push_back(wl.angle);
  }
  samples_.clear();
  if (finished()) return;
  for (const auto& [wi, mo] : stages_[k].motions) {
    Wall& wl = w.walls[wi];
    wl.motion = mo;
    wl.motion.ramp_start += t0_;  // a stage's ramp is timed from the stage's start
    if (!mo.servo) wl.vel = mo.velocity;
  }
  if (stages_[k].friction >= 0) w.materials.set_friction(stages_[k].friction);
  // a stage that drives the cell sets every axis: its strain rates now, its stress-held axes
  // from the first control (at rest until then); any other stage leaves the cell at rest
  w.domain.strain_rate = Vec3{};
  for (int a = 0; a < 3; ++a)
    if (stages_[k].cell[a].mode == CellAxis::Mode::Rate) w.domain.strain_rate[a] = stages_[k].cell[a].rate;
}

void Stages::control_cell(World& w, const ContactView& contacts) {
  if (!drives_cell()) return;
  const Tensor stress = contact_stress(w, contacts);
  for (int a = 0; a < 3; ++a) {
    cell_stress_[a] = stress[a][a];
    const CellAxis& ca = stages_[current_].cell[a];
    if (ca.mode != CellAxis::Mode::Stress) continue;
    // below the target the axis shortens (a negative rate), above it lengthens
    const double err = (ca.stress - stress[a][a]) / (ca.slow_within * ca.stress);
    w.domain.strain_rate[a] = -ca.max_rate * std::clamp(err, -1.0, 1.0);
  }
}

void Stages::resume(World& w) const {
  for (int k = 0; k <= current_ && k < static_cast<int>(stages_.size()); ++k)
    if (stages_[k].friction >= 0) w.materials.set_friction(stages_[k].friction);
}

void Stages::begin(World& w) {
  if (!empty()) start(w, 0);
}

bool Stages::holds(const World& w, const std::map<std::string, double>* columns) {
  const EndCondition& c = stages_[current_].until;
  const double t = w.time - t0_;
  switch (c.kind) {
    case EndCondition::Kind::Time:
      return t >= c.value * (1 - 1e-12);
    case EndCondition::Kind::Force:
      return wall_load(w.walls[c.wall]) >= c.value;
    case EndCondition::Kind::Displacement:
      return norm(w.walls[c.wall].disp - disp0_[c.wall]) >= c.value;
    case EndCondition::Kind::Rotation:
      return std::fabs(w.walls[c.wall].angle - angle0_[c.wall]) >= c.value;
    case EndCondition::Kind::Steady: {
      const Wall& wl = w.walls[c.wall];
      samples_.push_back({w.time, wall_load(wl)});
      while (samples_.size() > 1 && samples_[1].time <= w.time - c.window) samples_.erase(samples_.begin());
      if (t < c.window || samples_.front().time > w.time - c.window) return false;
      double lo = samples_[0].load, hi = lo, sum = 0;
      for (const Sample& sm : samples_) {
        lo = std::min(lo, sm.load);
        hi = std::max(hi, sm.load);
        sum += sm.load;
      }
      const double mean = sum / samples_.size();
      if (!(mean > 0) || hi - lo > c.value * mean) return false;
      if (!wl.motion.servo) return true;
      const double target = wl.motion.target_at(w.time);
      return std::fabs(mean - target) <= c.value * target;
    }
    case EndCondition::Kind::CellStress: {
      if (t <= 0) return false;  // not before the first control of the stage
      for (int a = 0; a < 3; ++a) {
        const CellAxis& ca = stages_[current_].cell[a];
        if (ca.mode == CellAxis::Mode::Stress && std::fabs(cell_stress_[a] - ca.stress) > c.value * ca.stress) return false;
      }
      return true;
    }
    case EndCondition::Kind::Column: {
      if (!columns) return false;
      const auto it = columns->find(c.column);  // check_columns made sure it is there
      return it != columns->end() && (c.below ? it->second <= c.value : it->second >= c.value);
    }
  }
  return false;
}

void Stages::check_columns(const std::vector<std::string>& columns) const {
  for (const Stage& st : stages_) {
    const EndCondition& c = st.until;
    if (c.kind != EndCondition::Kind::Column || std::find(columns.begin(), columns.end(), c.column) != columns.end())
      continue;
    std::string some;
    for (std::size_t k = 0; k < columns.size(); ++k)
      if (columns[k].find(c.column.substr(0, 3)) != std::string::npos) some += (some.empty() ? "" : ", ") + columns[k];
    throw Error(c.where, "'" + c.column + "' is not a column of this case's series.csv",
                "name one of its columns" + (some.empty() ? std::string(" (emdem check lists the rig's)") : " such as " + some));
  }
}

bool Stages::check(World& w, const std::map<std::string, double>* columns) {
  if (empty() || finished()) return false;
  if (!holds(w, columns)) {
    const Stage& st = stages_[current_];
    if (st.give_up > 0 && w.time - t0_ >= st.give_up)
      throw Error(st.where, fmt::format("stage '{}' did not end within {:.4g} s of its start (t = {:.6g} s)", st.name,
                                        st.give_up, w.time),
                  "see the run's last series rows and snapshot for why (its checkpoint is written)");
    return false;
  }
  start(w, current_ + 1);
  return true;
}

namespace {
template <class T>
void put(std::string& s, const T& v) {
  s.append(reinterpret_cast<const char*>(&v), sizeof(T));
}
template <class T>
void get(const std::string& s, std::size_t& pos, T& v) {
  if (pos + sizeof(T) > s.size()) throw Error("checkpoint", "stage state is truncated", "restart from an earlier checkpoint");
  std::memcpy(&v, s.data() + pos, sizeof(T));
  pos += sizeof(T);
}
// A count read from s whose items of `item` bytes each must fit in what is left of it.
std::uint64_t get_count(const std::string& s, std::size_t& pos, std::size_t item) {
  std::uint64_t n = 0;
  get(s, pos, n);
  if (n > (s.size() - pos) / item) throw Error("checkpoint", "stage state is truncated or corrupt", "restart from an earlier checkpoint");
  return n;
}
}  // namespace

std::string Stages::save() const {
  std::string s;
  put(s, current_);
  put(s, t0_);
  put<std::uint64_t>(s, disp0_.size());
  for (std::size_t k = 0; k < disp0_.size(); ++k) {
    put(s, disp0_[k]);
    put(s, angle0_[k]);
  }
  put<std::uint64_t>(s, samples_.size());
  for (const auto& sm : samples_) put(s, sm);
  put(s, cell_stress_);
  return s;
}

void Stages::load(const std::string& bytes) {
  std::size_t pos = 0;
  get(bytes, pos, current_);
  get(bytes, pos, t0_);
  std::uint64_t n = get_count(bytes, pos, sizeof(Vec3) + sizeof(double));
  disp0_.assign(n, Vec3{});
  angle0_.assign(n, 0.0);
  for (std::size_t k = 0; k < n; ++k) {
    get(bytes, pos, disp0_[k]);
    get(bytes, pos, angle0_[k]);
  }
  n = get_count(bytes, pos, sizeof(decltype(samples_)::value_type));
  samples_.assign(n, {});
  for (auto& sm : samples_) get(bytes, pos, sm);
  if (pos < bytes.size()) get(bytes, pos, cell_stress_);  // absent in checkpoints of version 4
}

bool Stages::fits(std::size_t walls) const {
  if (empty()) return true;
  return current_ >= 0 && current_ <= static_cast<int>(stages_.size()) && disp0_.size() == walls && angle0_.size() == walls;
}

}  // namespace emdem
