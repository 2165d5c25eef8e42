#include "emdem/rigs/stages.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>

#include <fmt/format.h>

namespace emdem {

int wall_named(const Section& s, const std::string& key, const World& w) {
  const std::string name = s.str(key);
  for (std::size_t k = 0; k < w.walls.size(); ++k)
    if (w.walls[k].name == name) return static_cast<int>(k);
  throw s.error(key, "names no wall ('" + name + "')", "name one of the [[walls]] entries");
}

WallMotion read_wall_motion(const Section& m, const Wall& wall, const Vec3& default_axis) {
  WallMotion mo;
  const std::string mt = m.choice("type", {"fixed", "velocity", "rotation", "servo"});
  mo.axis_point = m.vec3("axis_point", dims::length, wall.point);
  mo.axis = m.direction("axis", default_axis);
  if (mt == "velocity" || mt == "servo") mo.velocity = m.vec3("velocity", dims::velocity, Vec3{});
  if (mt == "rotation") mo.angular_velocity = m.quantity("angular_velocity", dims::angular_velocity);
  if (mt == "velocity" || mt == "servo") mo.angular_velocity = m.quantity("angular_velocity", dims::angular_velocity, 0.0);
  if (mt == "servo") {
    mo.servo = true;
    mo.servo_direction = m.direction("direction", default_axis);  // planes: along the normal, into the domain
    if (m.has("target_pressure")) {
      mo.target_force = m.quantity("target_pressure", dims::pressure) * m.positive("area", {{2, 0, 0, 0}});
    } else {
      mo.target_force = m.quantity("target_force", dims::force);
    }
    if (!(mo.target_force >= 0)) throw m.error("target_force", "must be >= 0 (a compressive load)", "give a positive force");
    mo.target_force_end = m.quantity("target_force_end", dims::force, mo.target_force);
    mo.ramp_time = m.quantity("ramp_time", dims::time, 0.0);
    mo.ramp_start = m.quantity("ramp_start", dims::time, 0.0);
    if (mo.ramp_time < 0 || mo.ramp_start < 0)
      throw m.error("ramp_time", "ramp_time and ramp_start must be >= 0", "give times >= 0");
    mo.gain = m.positive("gain", {{-1, -1, 1, 0}});
    mo.max_speed = m.positive("max_speed", dims::velocity);
    mo.approach_speed = m.quantity("approach_speed", dims::velocity, 0.0);
    if (mo.approach_speed < 0) throw m.error("approach_speed", "must be >= 0", "give a speed, or 0 for none");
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
    Section u = s.sub("until");
    EndCondition& c = st.until;
    int given = 0;
    for (const char* key : {"time", "force", "pressure", "displacement", "rotation", "steady", "column"}) given += u.has(key);
    if (given != 1)
      throw u.error("", "needs exactly one of time, force, pressure, displacement, rotation, steady, column",
                    "e.g. until = { wall = \"piston\", force = \"100 N\" } or until = { time = \"1 ms\" }");
    if (u.has("time")) {
      c.kind = EndCondition::Kind::Time;
      c.value = u.positive("time", dims::time);
    } else if (u.has("column")) {
      c.kind = EndCondition::Kind::Column;
      c.column = u.str("column");
      const bool above = u.has("at_least"), below = u.has("at_most");
      if (above == below) throw u.error("column", "needs one of at_least or at_most", "e.g. at_least = 4e-4 (in the column's unit)");
      c.below = below;
      c.value = u.number(below ? "at_most" : "at_least");
    } else {
      c.wall = wall_named(u, "wall", w);
      if (u.has("force")) {
        c.kind = EndCondition::Kind::Force;
        c.value = u.positive("force", dims::force);
      } else if (u.has("pressure")) {
        c.kind = EndCondition::Kind::Force;
        c.value = u.positive("pressure", dims::pressure) * u.positive("area", {{2, 0, 0, 0}});
      } else if (u.has("displacement")) {
        c.kind = EndCondition::Kind::Displacement;
        c.value = u.positive("displacement", dims::length);
      } else if (u.has("rotation")) {
        c.kind = EndCondition::Kind::Rotation;
        c.value = u.positive("rotation", dims::none);
      } else {
        c.kind = EndCondition::Kind::Steady;
        c.value = u.number("steady");
        if (!(c.value > 0 && c.value < 1)) throw u.error("steady", "must be in (0, 1)", "a relative tolerance, e.g. 0.02");
        c.window = u.positive("window", dims::time);
        if (c.window < 2 * check_every_ * w.dt)
          throw u.error("window", "is shorter than two checks", fmt::format("use a window of at least {:.3g} s", 2 * check_every_ * w.dt));
      }
    }
    u.finish();
    s.finish();
    stages_.push_back(std::move(st));
  }
}

const std::string& Stages::name() const {
  static const std::string done = "done";
  return finished() ? done : stages_[current_].name;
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
      const double target = wl.target_at(w.time);
      return std::fabs(mean - target) <= c.value * target;
    }
    case EndCondition::Kind::Column: {
      if (!columns) return false;
      const auto it = columns->find(c.column);
      if (it == columns->end())
        throw Error("stage '" + stages_[current_].name + "'", "ends on the column '" + c.column + "', which the series does not have",
                    "name a column of series.csv (the rig's columns included)");
      return c.below ? it->second <= c.value : it->second >= c.value;
    }
  }
  return false;
}

bool Stages::check(World& w, const std::map<std::string, double>* columns) {
  if (empty() || finished()) return false;
  if (!holds(w, columns)) return false;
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
  return s;
}

void Stages::load(const std::string& bytes) {
  std::size_t pos = 0;
  get(bytes, pos, current_);
  get(bytes, pos, t0_);
  std::uint64_t n = 0;
  get(bytes, pos, n);
  disp0_.assign(n, Vec3{});
  angle0_.assign(n, 0.0);
  for (std::size_t k = 0; k < n; ++k) {
    get(bytes, pos, disp0_[k]);
    get(bytes, pos, angle0_[k]);
  }
  get(bytes, pos, n);
  samples_.assign(n, {});
  for (auto& sm : samples_) get(bytes, pos, sm);
}

}  // namespace emdem
