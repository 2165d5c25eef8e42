#include "config.hpp"

#include <cmath>

#include "emdem/core/error.hpp"
#include "emdem/util/files.hpp"
#include "emdem/util/keys.hpp"
#include "emdem/util/section.hpp"

namespace emdem::lmp {

namespace {

using K = KeyKind;
namespace d = dims;

const KeyTable kTop{"lammps", nullptr, {
    {"run", K::Table, d::none, "{}", "", "the run emdem-lammps makes after the LAMMPS input"},
    {"network", K::Table, d::none, "", "", "electrodes, supply, solver and outputs"},
    {"materials", K::Tables, d::none, "", "", "materials of the LAMMPS atom types and of the electrode walls"},
    {"electrodes", K::Tables, d::none, "", "", "the source and sink: a group, region, atom-style variable or plane"},
    {"servo", K::Table, d::none, "=none", "", "a wall of the input driven to a target load as emdem's servo walls are"},
}};
const KeyTable kRun{"lammps.run", nullptr, {
    {"steps", K::Integer, d::none, "0", ">= 0", "steps run after the input, in chunks of interval (0: the input's last state solved once)"},
    {"interval", K::Integer, d::none, "1000", "> 0", "steps between network solves"},
}};
const KeyTable kNetwork{"lammps.network", nullptr, {
    {"source", K::String, d::none, "", "", "electrode the current enters (an [[electrodes]] name)"},
    {"sink", K::String, d::none, "", "", "electrode it leaves (at 0 V)"},
    {"mode", K::Choice, d::none, "", "voltage | current", "what is imposed"},
    {"voltage", K::Quantity, d::voltage, "", "> 0", "mode voltage: source - sink"},
    {"current", K::Quantity, d::current, "", "> 0", "mode current: through the network"},
    {"tolerance", K::Number, d::none, "1e-12", "(0, 1)", "relative residual of the preconditioned CG (hypre PCG with BoomerAMG)"},
    {"max_iterations", K::Integer, d::none, "2000", "> 0", "CG iterations before the solve is an error"},
    {"insulate_across", K::Strings, d::none, "[]", "\"x\", \"y\", \"z\"", "periodic axes no branch may cross"},
    {"series", K::String, d::none, "\"electric.csv\"", "", "one row per solve, written by rank 0"},
    {"dump", K::String, d::none, "\"\"", "", "a LAMMPS dump of every solve with each atom's potential and current ('*' becomes the step); \"\" none"},
}};
const KeyTable kMaterials{"lammps.materials", nullptr, {
    {"name", K::String, d::none, "", "", "unique name (an electrode plane's material names it)"},
    {"types", K::Quantities, d::none, "[]", "", "the LAMMPS atom types of this material"},
    {"youngs_modulus", K::Quantity, d::pressure, "", "> 0", "for the contact radius from the overlap (eq. 4.3)"},
    {"poisson_ratio", K::Number, d::none, "", "[0, 0.5)", ""},
    {"resistivity", K::Quantity, d::resistivity, "", "> 0", ""},
}};
const KeyTable kElectrodes{"lammps.electrodes", nullptr, {
    {"name", K::String, d::none, "", "", "the name [network] source and sink use"},
    {"group", K::String, d::none, "=one of group, region, variable, cell_face or plane", "", "the atoms of this LAMMPS group"},
    {"region", K::String, d::none, "=one of group, region, variable, cell_face or plane", "", "the atoms whose centres lie in this LAMMPS region"},
    {"variable", K::String, d::none, "=one of group, region, variable, cell_face or plane", "", "the atoms where this atom-style variable is non-zero"},
    {"cell_face", K::Choice, d::none, "=one of group, region, variable, cell_face or plane", "+x | -x | +y | -y | +z | -z", "the atoms cut by this face of the box (x + r above the upper face, x - r below the lower), as emdem's particle sets"},
    {"plane", K::Table, d::none, "=one of group, region, variable, cell_face or plane", "", "a flat conducting wall: branches to the atoms that overlap it (point, normal)"},
    {"offset", K::String, d::none, "\"\"", "", "plane: an equal-style variable (v_name) that moves it along its normal, in m"},
    {"material", K::String, d::none, "=required for a plane", "", "plane: the wall's material"},
}};
const KeyTable kPlane{"lammps.electrodes.plane", nullptr, {
    {"point", K::Vec3, d::length, "", "", "a point of the plane"},
    {"normal", K::Direction, d::none, "", "", "towards the atoms"},
}};
const KeyTable kServo{"lammps.servo", nullptr, {
    {"force", K::String, d::none, "", "", "a global scalar compute of the input (c_ID): the wall's force on the atoms along compress's axis, N (compute reduce sum f_WALL[4] of a z wall/gran/region fix with contacts)"},
    {"position", K::String, d::none, "", "", "an equal-style variable of the input that the wall's region moves by (move ... v_NAME ...); the driver redefines it as the wall's displacement along its axis, m"},
    {"compress", K::Choice, d::none, "", "+x | -x | +y | -y | +z | -z", "the way the wall moves to compress the atoms"},
    {"target_force", K::Quantity, d::force, "", ">= 0", "compressive load to hold"},
    {"target_force_end", K::Quantity, d::force, "=target_force", ">= 0", "the target ramps linearly to this over ramp_time"},
    {"ramp_time", K::Quantity, d::time, "0", ">= 0", "length of the ramp"},
    {"ramp_start", K::Quantity, d::time, "0", ">= 0", "the ramp begins here, from the start of the driver's run"},
    {"gain", K::Quantity, d::servo_gain, "", "> 0", "wall speed per newton of load error"},
    {"max_speed", K::Quantity, d::velocity, "", "> 0", "speed limit"},
    {"approach_speed", K::Quantity, d::velocity, "0", ">= 0", "speed towards the atoms while the wall carries no load (0: the proportional law alone)"},
    {"interval", K::Integer, d::none, "10", "> 0", "steps between the servo's updates ([run] interval is a multiple of it)"},
}};
const KeyTableRegistrar kRegistered[] = {KeyTableRegistrar{kTop}, KeyTableRegistrar{kRun}, KeyTableRegistrar{kNetwork},
                                         KeyTableRegistrar{kMaterials}, KeyTableRegistrar{kElectrodes},
                                         KeyTableRegistrar{kPlane}, KeyTableRegistrar{kServo}};

}  // namespace

Config read_config(const std::string& path) {
  std::string text;
  if (!read_file(path, text)) throw Error(path, "cannot read the network file", "check the path");
  const toml::table root = parse_toml(text, path);
  const Section top = Section(&root, "", path).as("lammps");
  Config c;
  c.file = path;

  const Section run = top.sub("run").as("lammps.run");
  c.steps = run.integer("steps");
  c.interval = run.integer("interval");
  run.finish();

  const auto mats = top.tables("materials");
  if (mats.empty()) throw top.missing("materials", "add a [[materials]] entry for each atom type");
  int max_type = 0;
  std::vector<std::pair<int, int>> typed;  // (type, material)
  for (const Section& raw : mats) {
    const Section s = raw.as("lammps.materials");
    Material m;
    m.name = s.str("name");
    m.youngs_modulus = s.quantity("youngs_modulus");
    m.poisson_ratio = s.number("poisson_ratio");
    m.resistivity = s.quantity("resistivity");
    m.density = 1;
    if (c.materials.index(m.name) >= 0) throw s.error("name", "'" + m.name + "' is defined twice", "give each material its own name");
    const int mi = c.materials.add(m);
    for (double t : s.quantities("types")) {
      if (!(t >= 1) || t != std::floor(t)) throw s.error("types", "atom types are whole numbers from 1", "e.g. types = [1, 2]");
      const int ti = static_cast<int>(t);
      for (const auto& [t2, m2] : typed)
        if (t2 == ti) throw s.error("types", "type " + std::to_string(ti) + " already belongs to material '" + c.materials[m2].name + "'", "list each type once");
      typed.emplace_back(ti, mi);
      max_type = std::max(max_type, ti);
    }
    s.finish();
  }
  for (int a = 0; a < c.materials.size(); ++a)
    for (int b = 0; b < c.materials.size(); ++b) {
      PairParams p;
      p.defined = true;
      c.materials.set_pair(a, b, p);
    }
  c.materials.finalize();
  c.type_material.assign(static_cast<std::size_t>(max_type) + 1, -1);
  for (const auto& [t, m] : typed) c.type_material[static_cast<std::size_t>(t)] = m;

  std::vector<ElectrodeConfig> electrodes;
  for (const Section& raw : top.tables("electrodes")) {
    const Section s = raw.as("lammps.electrodes");
    ElectrodeConfig e;
    e.name = s.str("name");
    e.where = s.where("");
    int kinds = 0;
    for (const char* k : {"group", "region", "variable", "cell_face", "plane"}) kinds += s.has(k);
    if (kinds != 1) throw s.error("name", "needs exactly one of group, region, variable, cell_face or plane", "e.g. group = \"top\"");
    if (s.has("group")) {
      e.kind = ElectrodeConfig::Kind::Group;
      e.ref = s.str("group");
    } else if (s.has("region")) {
      e.kind = ElectrodeConfig::Kind::Region;
      e.ref = s.str("region");
    } else if (s.has("variable")) {
      e.kind = ElectrodeConfig::Kind::Variable;
      e.ref = s.str("variable");
      if (e.ref.rfind("v_", 0) == 0) e.ref = e.ref.substr(2);
    } else if (s.has("cell_face")) {
      e.kind = ElectrodeConfig::Kind::CellFace;
      const std::string f = s.choice("cell_face");
      e.face_side = f[0] == '+' ? 1 : -1;
      e.face_axis = f[1] - 'x';
    } else {
      e.kind = ElectrodeConfig::Kind::Plane;
      const Section p = s.sub("plane").as("lammps.electrodes.plane");
      e.point = p.vec3("point");
      e.normal = p.direction("normal");
      p.finish();
      e.offset_variable = s.str("offset");
      if (e.offset_variable.rfind("v_", 0) == 0) e.offset_variable = e.offset_variable.substr(2);
      if (!s.has("material")) throw s.missing("material", "a plane electrode needs the wall's material, e.g. material = \"steel\"");
      const std::string mat = s.str("material");
      e.material = c.materials.index(mat);
      if (e.material < 0) throw s.error("material", "unknown material '" + mat + "'", "define it in a [[materials]] entry");
    }
    if (e.kind != ElectrodeConfig::Kind::Plane && (s.has("offset") || s.has("material")))
      throw s.error(s.has("offset") ? "offset" : "material", "belongs to a plane electrode only", "remove it");
    for (const auto& o : electrodes)
      if (o.name == e.name) throw s.error("name", "'" + e.name + "' is defined twice", "give each electrode its own name");
    s.finish();
    electrodes.push_back(e);
  }

  const Section n = top.sub("network").as("lammps.network");
  auto electrode = [&](const std::string& key) {
    const std::string name = n.str(key);
    for (const auto& e : electrodes)
      if (e.name == name) return e;
    throw n.error(key, "'" + name + "' is not an electrode", "name an [[electrodes]] entry");
  };
  c.source = electrode("source");
  c.sink = electrode("sink");
  if (c.source.name == c.sink.name) throw n.error("sink", "is the same electrode as source", "name two different electrodes");
  const std::string mode = n.choice("mode");
  c.current_mode = mode == "current";
  c.value = c.current_mode ? n.quantity("current") : n.quantity("voltage");
  c.tolerance = n.number("tolerance");
  c.max_iterations = static_cast<int>(n.integer("max_iterations"));
  for (const std::string& ax : n.strings("insulate_across")) {
    if (ax != "x" && ax != "y" && ax != "z") throw n.error("insulate_across", "'" + ax + "' is not an axis", "give \"x\", \"y\" or \"z\"");
    c.insulate_across[ax[0] - 'x'] = true;
  }
  c.series = n.str("series");
  c.dump = n.str("dump");
  n.finish();

  if (top.has("servo")) {
    const Section s = top.sub("servo").as("lammps.servo");
    ServoConfig& sv = c.servo;
    sv.on = true;
    sv.force = s.str("force");
    if (sv.force.rfind("c_", 0) != 0) throw s.error("force", "'" + sv.force + "' is not a compute", "write c_ID for the compute ID");
    sv.force = sv.force.substr(2);
    sv.position = s.str("position");
    if (sv.position.rfind("v_", 0) == 0) sv.position = sv.position.substr(2);
    const std::string f = s.choice("compress");
    sv.sense = f[0] == '+' ? 1 : -1;
    sv.axis = f[1] - 'x';
    WallMotion& m = sv.motion;
    m.servo = true;
    m.target_force = s.quantity("target_force");
    m.target_force_end = s.has("target_force_end") ? s.quantity("target_force_end") : m.target_force;
    m.ramp_time = s.quantity("ramp_time");
    m.ramp_start = s.quantity("ramp_start");
    m.gain = s.quantity("gain");
    m.max_speed = s.quantity("max_speed");
    m.approach_speed = s.quantity("approach_speed");
    sv.interval = s.integer("interval");
    if (c.interval % sv.interval != 0)
      throw s.error("interval", "[run] interval " + std::to_string(c.interval) + " is not a multiple of it", "make the network's interval a multiple of the servo's");
    s.finish();
  }
  top.finish();
  return c;
}

}  // namespace emdem::lmp
