#include "emdem/io/case.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <fmt/format.h>
#include <fmt/ranges.h>
#include <limits>
#include <numbers>
#include <unordered_map>

#include "emdem/pack/cluster.hpp"
#include "emdem/core/rng.hpp"
#include "emdem/geometry/insertion.hpp"
#include "emdem/util/files.hpp"
#include "emdem/util/memory.hpp"
#include "emdem/util/particle_files.hpp"
#include "emdem/util/section.hpp"
#include "emdem/io/output.hpp"
#include "emdem/model/registry.hpp"
#include "emdem/pack/voropack.hpp"
#include "emdem/rigs/stages.hpp"

namespace emdem {

namespace {

using K = KeyKind;
namespace d = dims;

// The case file's own tables (the walls' motion, stages and rigs declare theirs with their
// readers in rigs/). docs/cases.md shows them between <!-- keys:NAME --> markers.
const KeyTable kCase{"case", nullptr, {
    {"simulation", K::Table, d::none, "", "", "time step, duration, gravity"},
    {"domain", K::Table, d::none, "", "", "the box and its periodic axes"},
    {"scaling", K::Table, d::none, "{}", "", "density and stiffness scaling (thesis Table 3.1)"},
    {"materials", K::Tables, d::none, "", "", "one per material"},
    {"interactions", K::Tables, d::none, "", "", "one per pair of materials that meet"},
    {"particles", K::Tables, d::none, "", "", "spheres: inserted, read from a file or listed"},
    {"clusters", K::Tables, d::none, "", "", "bonded grains"},
    {"walls", K::Tables, d::none, "", "", "planes, cylinders, annuli, meshes"},
    {"stages", K::Tables, d::none, "", "", "a test procedure in steps"},
    {"electric", K::Table, d::none, "", "", "the contact resistor network (absent: none)"},
    {"rig", K::Table, d::none, "", "", "a rig's own measurements (absent: none)"},
    {"probes", K::Tables, d::none, "", "", "series columns that follow a particle or average over a region"},
    {"output", K::Table, d::none, "{}", "", "output intervals and folder"},
}};
const KeyTable kSimulation{"simulation", nullptr, {
    {"name", K::String, d::none, "=file stem", "", "names the default output folder out/NAME"},
    {"duration", K::Quantity, d::time, "=(or steps)", "> 0", "simulated time"},
    {"steps", K::Integer, d::none, "=(or duration)", "> 0", "number of time steps (instead of duration)"},
    {"dt", K::Quantity, d::time, "=dt_fraction x T_R", "> 0", "time step; refused above the Rayleigh step T_R (eq. 2.3) of the smallest particle or the stability limit of the stiffest bond"},
    {"dt_fraction", K::Number, d::none, "0.2", "(0, 1]", "used when dt is absent: dt = fraction x T_R"},
    {"gravity", K::Vec3, d::acceleration, "[0, 0, -9.81]", "", "gravitational acceleration"},
    {"seed", K::Integer, d::none, "1", ">= 0", "random insertion and orientations"},
    {"skin", K::Quantity, d::length, "=0.2 x largest radius", "> 0", "Verlet skin; the list is rebuilt when a particle has moved half of it"},
    {"local_damping", K::Number, d::none, "0", "[0, 1)", "Cundall non-viscous damping coefficient (0.2 in thesis ch. 5)"},
    {"max_overlap", K::Number, d::none, "0.75", "(0, 2]", "the run stops when a contact overlaps more than this fraction of its smaller radius (a wall's: of the particle's)"},
    {"lost_particles", K::Choice, d::none, "\"stop\"", "stop | remove", "a particle leaving the domain (not across a periodic side) stops the run, naming it (\"stop\"), or is removed with its bonds and counted in series.csv's lost_particles (\"remove\": for cases that shed fragments)"},
    {"engulfed_particles", K::Choice, d::none, "\"stop\"", "stop | remove", "a particle pressed wholly inside another (overlap of twice its radius) stops the run through max_overlap (\"stop\"), or is removed as fines at the next neighbour rebuild and counted in lost_particles (\"remove\")"},
    {"stage_check_interval", K::Quantity, d::time, "=100 x dt", "> 0", "how often the [[stages]] end conditions are checked (rounded to whole steps)"},
    {"file_directory", K::String, d::none, "=the case file's folder", "", "where relative file names in the case start, itself relative to the case file (emdem sweep sets it to the base case's folder)"},
}};
const KeyTable kDomain{"domain", nullptr, {
    {"min", K::Vec3, d::length, "", "", "lower corner"},
    {"max", K::Vec3, d::length, "", "", "upper corner (above min on every axis)"},
    {"periodic", K::Strings, d::none, "[false, false, false]", "", "three booleans: which axes are periodic"},
}};
const KeyTable kScaling{"scaling", nullptr, {
    {"density", K::Number, d::none, "1", "> 0", "factor on every material's density (mass scaling)"},
    {"stiffness", K::Number, d::none, "1", "> 0", "factor on every material's Young's modulus (stiffness scaling)"},
}};
const KeyTable kMaterials{"materials", nullptr, {
    {"name", K::String, d::none, "", "", "unique; used by interactions, particles and walls"},
    {"youngs_modulus", K::Quantity, d::pressure, "", "> 0", "Young's modulus E (times scaling.stiffness)"},
    {"poisson_ratio", K::Number, d::none, "", "[0, 0.5)", "Poisson's ratio (0.5 is incompressible and breaks Hertz)"},
    {"density", K::Quantity, d::density, "", "> 0", "density (times scaling.density)"},
    {"resistivity", K::Quantity, d::resistivity, "\"1e20 ohm m\"", "> 0", "electrical resistivity (insulating by default)"},
}};
const std::string kModelNames = [] {
  std::string s;
  for (const ContactModelInfo& m : kContactModelInfo) s += (s.empty() ? "" : " | ") + std::string(m.name);
  return s;
}();
const std::string kModelDoc = [] {
  std::string s = "contact model of the pair (docs/theory.md):";
  for (const ContactModelInfo& m : kContactModelInfo) s += std::string(" ") + m.name + ", " + m.doc + ";";
  s.back() = '.';
  return s;
}();
const KeyTable kInteractions{"interactions", nullptr, {
    {"materials", K::Strings, d::none, "", "", "the two materials, e.g. [\"glass\", \"steel\"]"},
    {"restitution", K::Number, d::none, "", "(0, 1]", "coefficient of restitution e (Tsuji damping)"},
    {"friction", K::Number, d::none, "", ">= 0", "sliding friction mu"},
    {"rolling_friction", K::Number, d::none, "0", ">= 0", "rolling friction mu_r (constant directional torque)"},
    {"rolling_model", K::Choice, d::none, "\"edem\"", "edem | relative", "\"edem\": each sphere's own angular velocity (EDEM); \"relative\": the relative one (LIGGGHTS cdt)"},
    {"model", K::Choice, d::none, "\"hm\"", kModelNames.c_str(), kModelDoc.c_str()},
}};
const KeyTable kParticles{"particles", nullptr, {
    {"source", K::Choice, d::none, "", "insert | csv | lammps | list", "where the spheres come from"},
    {"count", K::Integer, d::none, "", "> 0", "insert: number of spheres"},
    {"material", K::String, d::none, "", "", "insert, list: their material; csv: for rows without a material column"},
    {"region", K::Table, d::none, "", "", "insert: where (a region table)"},
    {"diameter", K::Table, d::none, "", "", "insert: the size distribution"},
    {"velocity", K::Vec3, d::velocity, "[0, 0, 0]", "", "insert: initial velocity"},
    {"max_attempts", K::Integer, d::none, "1000", "> 0", "insert: placement tries per sphere"},
    {"file", K::String, d::none, "", "", "csv (x,y,z,radius[,material]), lammps (a data file); relative to the case file"},
    {"length_unit", K::Quantity, d::length, "1", "> 0", "csv: the length of one unit of the file"},
    {"materials", K::Strings, d::none, "", "", "lammps: one material per atom type"},
    {"positions", K::Vec3s, d::length, "", "", "list: centres"},
    {"radius", K::Quantity, d::length, "", "> 0", "list: one radius for all (or radii)"},
    {"radii", K::Quantities, d::length, "", "> 0", "list: one radius per position"},
    {"velocities", K::Vec3s, d::velocity, "=zero", "", "list: one velocity per position"},
    {"angular_velocities", K::Vec3s, d::angular_velocity, "=zero", "", "list: one angular velocity per position"},
}};
const KeyTable kRegion{"region", nullptr, {
    {"type", K::Choice, d::none, "", "box | cylinder", "shape"},
    {"min", K::Vec3, d::length, "", "", "box: lower corner"},
    {"max", K::Vec3, d::length, "", "", "box: upper corner"},
    {"base", K::Vec3, d::length, "", "", "cylinder: centre of the bottom face (axis +z)"},
    {"radius", K::Quantity, d::length, "", "> 0", "cylinder: radius"},
    {"height", K::Quantity, d::length, "", "> 0", "cylinder: height"},
    {"inner_radius", K::Quantity, d::length, "0", ">= 0", "cylinder: a cylindrical shell when > 0 (the HPT bin); below radius"},
}};
const KeyTable kDiameter{"diameter", nullptr, {
    {"type", K::Choice, d::none, "", "fixed | uniform | bins", "distribution"},
    {"value", K::Quantity, d::length, "", "> 0", "fixed: the diameter"},
    {"min", K::Quantity, d::length, "", "> 0", "uniform: smallest"},
    {"max", K::Quantity, d::length, "", "> 0", "uniform: largest"},
    {"diameters", K::Quantities, d::length, "", "> 0", "bins: diameter of each bin"},
    {"fractions", K::Quantities, d::none, "", ">= 0", "bins: fraction of each bin (normalised)"},
    {"basis", K::Choice, d::none, "\"number\"", "number | mass", "bins: fractions by number or by mass"},
}};
const KeyTable kClusters{"clusters", nullptr, {
    {"material", K::String, d::none, "", "", "the fragments' material"},
    {"template", K::Table, d::none, "", "", "the grain's fragments (clusters.template)"},
    {"bond", K::Table, d::none, "", "", "bond parameters (clusters.bond)"},
    {"positions", K::Vec3s, d::length, "", "", "grain centres (or count and region)"},
    {"count", K::Integer, d::none, "", ">= 0", "number of grains placed at random in region (0: none, for a sweep member without this kind)"},
    {"region", K::Table, d::none, "", "", "with count: where"},
    {"max_attempts", K::Integer, d::none, "1000", "> 0", "with count: placement tries per grain"},
    {"velocity", K::Vec3, d::velocity, "[0, 0, 0]", "", "initial velocity"},
    {"random_orientation", K::Bool, d::none, "=true with count, else false", "", "rotate each grain at random"},
}};
const KeyTable kTemplate{"clusters.template", nullptr, {
    {"type", K::Choice, d::none, "", "sphere | ellipsoid | stl | csv | voropack", "how the fragments are made"},
    {"diameter", K::Quantity, d::length, "", "> 0", "sphere: grain diameter"},
    {"axes", K::Vec3, d::length, "", "", "ellipsoid: the three axis lengths"},
    {"fragment_diameter", K::Quantity, d::length, "", "> 0", "sphere, ellipsoid, stl: lattice fragment diameter"},
    {"file", K::String, d::none, "", "", "stl: closed STL; csv: a cluster CSV (docs/pack.md)"},
    {"scale", K::Number, d::none, "1", "> 0", "stl, voropack: length of one file unit in m (0.001 for mm)"},
    {"length_unit", K::Quantity, d::length, "1", "> 0", "csv: the length of one unit of the file"},
    {"bonds_file", K::String, d::none, "", "", "csv: the fragment pairs to bond (else by distance)"},
    {"shape", K::String, d::none, "", "", "voropack: sphere:D, ellipsoid:A,B,C or stl:FILE"},
    {"psd", K::String, d::none, "", "", "voropack: fragment size distribution CSV"},
    {"trim", K::Choice, d::none, "\"centre\"", "centre | whole", "voropack: keep fragments whose centre (or whole sphere) is inside"},
    {"density", K::Number, d::none, "0.64", "(0, 1)", "voropack: solid fraction of the sampled spheres"},
    {"seed", K::Integer, d::none, "1", ">= 0", "voropack: random seed"},
    {"bonds", K::Choice, d::none, "\"cells\"", "cells | distance", "voropack: bond fragments whose cells share a face, or by distance"},
    {"band", K::Quantities, d::none, "[0, 100]", "[0, 100]", "voropack: [lo, hi] % passing: fill from the distribution's D_lo-D_hi part alone, renormalised (the thesis' D30-D70, ch. 3.6.4)"},
    {"min_diameter", K::Quantity, d::length, "0", ">= 0", "voropack: fragments smaller than this are left out (slivers far below the distribution that would set a tiny time step)"},
}};
const KeyTable kBond{"clusters.bond", nullptr, {
    {"normal_stiffness", K::Quantity, d::stiffness_per_area, "", "> 0", "k_n,b per unit area"},
    {"stiffness_ratio", K::Number, d::none, "1", "> 0", "k_n,b / k_t,b"},
    {"tensile_strength", K::Quantity, d::pressure, "", "> 0", "sigma_max (eq. 2.31)"},
    {"strength_ratio", K::Number, d::none, "1", "> 0", "sigma_max / tau_max"},
    {"disk_scale", K::Number, d::none, "1", "> 0", "lambda: R_B = lambda min(r_i, r_j) (1.25 in the thesis)"},
    {"contact_radius_factor", K::Number, d::none, "1.05", "[1, 1.5]", "fragments bond when |x_i - x_j| <= factor (r_i + r_j): neighbours that touch or nearly touch (at 1.5 a lattice fragment reaches its twelve diagonal neighbours, beyond that bonds would span pores)"},
}};
const KeyTable kWalls{"walls", nullptr, {
    {"name", K::String, d::none, "=wallN", "", "unique; used by electrodes, stages and rigs"},
    {"material", K::String, d::none, "", "", "its material"},
    {"type", K::Choice, d::none, "", "plane | cylinder | annulus | mesh", "shape"},
    {"point", K::Vec3, d::length, "", "", "plane: a point; cylinder: a point on the axis"},
    {"normal", K::Direction, d::none, "", "", "plane, annulus: normal into the domain (the annulus is the face of a solid body: a particle over it is pushed back out along the normal)"},
    {"axis", K::Direction, d::none, "[0, 0, 1]", "", "cylinder: axis"},
    {"radius", K::Quantity, d::length, "", "> 0", "cylinder: radius"},
    {"length", K::Quantity, d::length, "=infinite", "> 0", "cylinder: length from point along the axis"},
    {"side", K::Choice, d::none, "\"inside\"", "inside | outside", "cylinder: where the particles are"},
    {"center", K::Vec3, d::length, "", "", "annulus: centre"},
    {"inner_radius", K::Quantity, d::length, "0", ">= 0", "annulus: inner radius (below outer_radius)"},
    {"outer_radius", K::Quantity, d::length, "", "> 0", "annulus: outer radius"},
    {"file", K::String, d::none, "", "", "mesh: ASCII or binary STL"},
    {"scale", K::Number, d::none, "1", "> 0", "mesh: length of one file unit in m (0.001 for mm)"},
    {"translate", K::Vec3, d::length, "[0, 0, 0]", "", "mesh: shift"},
    {"motion", K::Table, d::none, "", "", "how it moves (walls.motion; absent: fixed)"},
}};
const KeyTable kElectric{"electric", nullptr, {
    {"source", K::String, d::none, "", "", "electrode the current enters: a wall or a particle set"},
    {"sink", K::String, d::none, "", "", "electrode it leaves (at 0 V)"},
    {"mode", K::Choice, d::none, "", "voltage | current", "what is imposed"},
    {"voltage", K::Quantity, d::voltage, "", "> 0", "mode voltage: source - sink"},
    {"current", K::Quantity, d::current, "", "> 0", "mode current: through the network"},
    {"solver", K::Choice, d::none, "\"direct\"", "direct | cg", "sparse LDL^T, or incomplete-Cholesky CG warm-started (faster above ~20k particles, bench/RESULTS.md)"},
    {"tolerance", K::Number, d::none, "1e-12", "(0, 1)", "CG relative residual"},
    {"interval", K::Quantity, d::time, "0", ">= 0", "solve this often (0: at every output)"},
    {"particle_sets", K::Tables, d::none, "", "", "electrodes made of particles: name and region or cell_face"},
    {"insulate_across", K::Strings, d::none, "[]", "\"x\", \"y\", \"z\"", "periodic axes no branch may cross (the faces between the electrodes of a periodic cell, thesis ch. 5)"},
}};
const KeyTable kParticleSets{"electric.particle_sets", nullptr, {
    {"name", K::String, d::none, "", "", "the electrode's name"},
    {"region", K::Table, d::none, "", "", "the particles whose centres lie in it"},
    {"cell_face", K::Choice, d::none, "", "+x | -x | +y | -y | +z | -z", "instead of region: the particles cut by this face of the cell (it moves with a deforming cell)"},
}};
const KeyTable kOutput{"output", nullptr, {
    {"directory", K::String, d::none, "=out/NAME", "", "overridden by --out"},
    {"series_interval", K::Quantity, d::time, "=duration / 200", "> 0", "rows of series.csv"},
    {"vtk_interval", K::Quantity, d::time, "=duration / 20", ">= 0", "VTK snapshots (0: none)"},
    {"vtk_format", K::Choice, d::none, "\"binary\"", "binary | ascii", "snapshots as zlib-compressed appended binary (Float32 values; ParaView reads both) or as text"},
    {"checkpoint_interval", K::Quantity, d::time, "=duration / 4", ">= 0", "checkpoints (0: only the final one; a case with stages has one where each stage begins as well, named stageK_NAME.bin too)"},
    {"final_csv", K::Bool, d::none, "false", "", "also write particles_final.csv (x,y,z,radius,material), a packing to start another case from"},
    {"snapshots_at", K::Table, d::none, "{}", "", "snapshots also where a series column reaches given values (e.g. an axial strain)"},
}};
const KeyTable kProbes{"probes", nullptr, {
    {"name", K::String, d::none, "", "", "the prefix of the probe's columns"},
    {"type", K::Choice, d::none, "", "particle | region", "one particle, or the averages over a region"},
    {"id", K::Integer, d::none, "", ">= 0", "particle: its id (the order the case creates particles in, from 1; the id column of the snapshots)"},
    {"region", K::Table, d::none, "", "", "region: a region table (box or cylinder)"},
}};
const KeyTable kSnapshotsAt{"output.snapshots_at", nullptr, {
    {"column", K::String, d::none, "", "", "a column of series.csv"},
    {"values", K::Quantities, d::none, "", "", "ascending: a snapshot at the first row whose column reaches each value"},
    {"stage", K::String, d::none, "\"\"", "", "only from the stage of this name on (any stage when empty)"},
}};
const KeyTableRegistrar kRegistered[] = {
    KeyTableRegistrar{kCase},      KeyTableRegistrar{kSimulation}, KeyTableRegistrar{kDomain},
    KeyTableRegistrar{kScaling},   KeyTableRegistrar{kMaterials},  KeyTableRegistrar{kInteractions},
    KeyTableRegistrar{kParticles}, KeyTableRegistrar{kRegion},     KeyTableRegistrar{kDiameter},
    KeyTableRegistrar{kClusters},  KeyTableRegistrar{kTemplate},   KeyTableRegistrar{kBond},
    KeyTableRegistrar{kWalls},     KeyTableRegistrar{kElectric},   KeyTableRegistrar{kParticleSets},
    KeyTableRegistrar{kSnapshotsAt}, KeyTableRegistrar{kProbes},
    KeyTableRegistrar{kOutput}};

// v rounded down to `digits` significant digits: a suggested limit that, printed, still holds.
double round_down(double v, int digits) {
  if (!(v > 0) || !std::isfinite(v)) return v;
  const double p = std::pow(10.0, std::floor(std::log10(v)) - (digits - 1));
  return std::floor(v / p * (1 + 1e-12)) * p * (1 - 1e-15);
}

// A file named in the case, relative to the folder `files` (absolute names stay as they are).
std::string resolve(const std::string& files, const std::string& file) {
  namespace fs = std::filesystem;
  fs::path p(file);
  if (p.is_absolute()) return file;
  return (fs::path(files) / p).lexically_normal().string();
}

void require(bool ok, const Section& s, const std::string& key, const std::string& what, const std::string& fix) {
  if (!ok) throw s.error(key, what, fix);
}

int material_of(const Section& s, const std::string& key, const MaterialTable& mt) {
  const std::string name = s.str(key);
  const int m = mt.index(name);
  if (m < 0) throw s.error(key, "unknown material '" + name + "'", "define it in a [[materials]] section first");
  return m;
}

void read_materials(const Section& top, World& w) {
  const Section sc = top.sub("scaling");
  const double dscale = sc.number("density"), sscale = sc.number("stiffness");
  sc.finish();
  const auto mats = top.tables("materials");
  if (mats.empty()) throw top.missing("materials", "add at least one [[materials]] section");
  for (const Section& s : mats) {
    Material m;
    m.name = s.str("name");
    m.youngs_modulus = s.quantity("youngs_modulus") * sscale;
    m.poisson_ratio = s.number("poisson_ratio");
    m.density = s.quantity("density") * dscale;
    m.resistivity = s.quantity("resistivity");
    s.finish();
    try {
      w.materials.add(m);
    } catch (const Error& e) {
      throw s.error("name", "material '" + m.name + "' is defined twice", "give each material a unique name");
    }
  }
  for (const Section& s : top.tables("interactions")) {
    const auto names = s.strings("materials");
    require(names.size() == 2, s, "materials", "must name exactly two materials", "write materials = [\"a\", \"b\"]");
    const int a = w.materials.index(names[0]), b = w.materials.index(names[1]);
    for (const auto& n : names)
      require(w.materials.index(n) >= 0, s, "materials", "names the unknown material '" + n + "'",
              "define it in a [[materials]] section");
    PairParams p;
    p.restitution = s.number("restitution");
    p.friction = s.number("friction");
    p.rolling_friction = s.number("rolling_friction");
    const std::string rm = s.choice("rolling_model");
    p.rolling = p.rolling_friction > 0 ? (rm == "edem" ? RollingModel::CdtOwn : RollingModel::CdtRelative)
                                       : RollingModel::None;
    const std::string model = s.choice("model");
    p.model = static_cast<int>(std::find_if(kContactModelInfo.begin(), kContactModelInfo.end(),
                                            [&](const ContactModelInfo& m) { return model == m.name; }) -
                               kContactModelInfo.begin());
    s.finish();
    w.materials.set_pair(a, b, p);
  }
  w.materials.finalize();
}

Region read_region(const Section& s) {
  Region r;
  const std::string type = s.choice("type");
  if (type == "box") {
    r.kind = Region::Kind::Box;
    r.lo = s.vec3("min");
    r.hi = s.vec3("max");
    for (int a = 0; a < 3; ++a) require(r.hi[a] > r.lo[a], s, "max", "must exceed min on every axis", "swap min and max");
  } else {
    r.kind = Region::Kind::Cylinder;
    r.base = s.vec3("base");
    r.radius = s.quantity("radius");
    r.height = s.quantity("height");
    r.inner_radius = s.quantity("inner_radius");
    require(r.inner_radius < r.radius, s, "inner_radius", "must be in [0, radius)",
            "give the inner radius of the shell, e.g. \"5.25 mm\"");
  }
  s.finish();
  return r;
}

SizeDistribution read_sizes(const Section& s) {
  SizeDistribution d;
  const std::string type = s.choice("type");
  if (type == "fixed") {
    d.kind = SizeDistribution::Kind::Fixed;
    d.d0 = s.quantity("value");
  } else if (type == "uniform") {
    d.kind = SizeDistribution::Kind::Uniform;
    d.d0 = s.quantity("min");
    d.d1 = s.quantity("max");
    require(d.d1 >= d.d0, s, "max", "must be >= min", "swap min and max");
  } else {
    d.kind = SizeDistribution::Kind::Bins;
    d.diameters = s.quantities("diameters");
    std::vector<double> f = s.quantities("fractions");
    const std::string basis = s.choice("basis");
    require(!d.diameters.empty() && f.size() == d.diameters.size(), s, "fractions",
            "needs one fraction per diameter", "give as many fractions as diameters");
    double sum = 0;
    for (std::size_t k = 0; k < f.size(); ++k) {
      if (basis == "mass") f[k] /= d.diameters[k] * d.diameters[k] * d.diameters[k];
      sum += f[k];
    }
    require(sum > 0, s, "fractions", "must not all be zero", "give positive fractions");
    for (auto& x : f) x /= sum;
    d.fractions = f;
  }
  s.finish();
  return d;
}

void read_particles(const Section& top, const std::string& files, World& w, Rng& rng) {
  std::int64_t next_id = 1;
  for (const Section& s : top.tables("particles")) {
    const std::string src = s.choice("source");
    if (src == "insert") {
      const long long count = s.integer("count");
      const int mat = material_of(s, "material", w.materials);
      Region region = read_region(s.sub("region"));
      SizeDistribution sizes = read_sizes(s.sub("diameter"));
      const Vec3 vel = s.vec3("velocity");
      const long long attempts = s.integer("max_attempts");
      s.finish();
      check_memory(s.where("count"), fmt::format("inserting {} spheres", count), count * kBytesPerParticle,
                   "insert fewer spheres, or run on a machine with more memory");
      std::vector<Vec3> pos;
      std::vector<double> rad;
      insert_random(region, sizes, static_cast<std::size_t>(count), rng, w.p, static_cast<std::size_t>(attempts),
                    s.where("count"), pos, rad);
      for (std::size_t k = 0; k < pos.size(); ++k) w.p.add(next_id++, pos[k], rad[k], w.materials[mat].density, mat, vel);
    } else if (src == "csv") {
      const std::string file = resolve(files, s.str("file"));
      const double scale = s.quantity("length_unit");
      const bool has_default = s.has("material");
      const int def = has_default ? material_of(s, "material", w.materials) : -1;
      s.finish();
      for (const auto& r : read_particle_csv(file, scale)) {
        int m = def;
        if (!r.material.empty()) {
          m = w.materials.index(r.material);
          if (m < 0) throw Error(file, "unknown material '" + r.material + "'", "define it in [[materials]]");
        }
        if (m < 0) throw s.error("material", "is missing and the CSV has no material column", "add material = \"...\"");
        w.p.add(next_id++, r.x, r.radius, w.materials[m].density, m);
      }
    } else if (src == "lammps") {
      const std::string file = resolve(files, s.str("file"));
      const auto names = s.strings("materials");
      std::vector<int> mats;
      for (const auto& n : names) {
        const int m = w.materials.index(n);
        if (m < 0) throw s.error("materials", "unknown material '" + n + "'", "define it in [[materials]]");
        mats.push_back(m);
      }
      s.finish();
      for (const auto& r : read_lammps_data(file)) {
        const int type = std::stoi(r.material);
        if (type < 1 || type > static_cast<int>(mats.size()))
          throw Error(file, "atom type " + r.material + " has no material", "list one material per atom type in materials = [...]");
        const int m = mats[type - 1];
        w.p.add(next_id++, r.x, r.radius, w.materials[m].density, m);
      }
    } else {
      const int mat = material_of(s, "material", w.materials);
      const auto pos = s.vec3s("positions");
      std::vector<double> radii;
      if (s.has("radii")) {
        radii = s.quantities("radii");
      } else {
        radii.assign(pos.size(), s.quantity("radius"));
      }
      require(radii.size() == pos.size(), s, "radii", "needs one radius per position", "match the array lengths");
      std::vector<Vec3> vel(pos.size()), omg(pos.size());
      if (s.has("velocities")) vel = s.vec3s("velocities");
      if (s.has("angular_velocities")) omg = s.vec3s("angular_velocities");
      require(vel.size() == pos.size(), s, "velocities", "needs one velocity per position", "match the array lengths");
      require(omg.size() == pos.size(), s, "angular_velocities", "needs one entry per position", "match the array lengths");
      s.finish();
      for (std::size_t k = 0; k < pos.size(); ++k)
        w.p.add(next_id++, pos[k], radii[k], w.materials[mat].density, mat, vel[k], omg[k]);
    }
  }
}

// An STL file scaled by the section's `scale` (0.001 for an STL in mm) and shifted; a read
// error names the case file and key.
Mesh read_mesh(const Section& s, const std::string& file, const Vec3& shift) {
  const double scale = s.number("scale");
  Mesh mesh;
  try {
    mesh = read_stl(file);
  } catch (const Error& e) {
    throw Error(s.where("file"), e.what());
  }
  mesh.transform(scale, shift);
  return mesh;
}

// A lattice fill of a shape of this volume with the template's fragment_diameter, refused
// before it is made when the fragments of one grain alone would not fit in memory.
void check_fill(const Section& t, double volume) {
  const double d = t.quantity("fragment_diameter");
  const double fragments = volume / (d * d * d);
  check_memory(t.where("fragment_diameter"), fmt::format("a grain of about {:.3g} fragments", fragments),
               fragments * kBytesPerFragment, "use larger fragments (fragment_diameter)");
}

void read_clusters(const Section& top, const std::string& files, World& w, Rng& rng) {
  std::int64_t next_id = 1;
  for (auto id : w.p.id) next_id = std::max(next_id, id + 1);
  std::int32_t next_cluster = 0;
  for (const Section& s : top.tables("clusters")) {
    const int mat = material_of(s, "material", w.materials);
    Section t = s.sub("template");
    const std::string type = t.choice("type");
    std::vector<Fragment> frags;
    FragmentPairs pairs;
    bool explicit_pairs = false;
    if (type == "voropack") {
      // a Voro-Pack cluster made here, exactly as `emdem pack` makes it (docs/pack.md)
      std::string shape = t.str("shape");
      if (shape.rfind("stl:", 0) == 0) shape = "stl:" + resolve(files, shape.substr(4));
      const std::string psd_file = resolve(files, t.str("psd"));
      VoroPackOptions opt;
      opt.trim = t.choice("trim") == "whole" ? VoroPackOptions::Trim::Whole : VoroPackOptions::Trim::Centre;
      opt.density = t.number("density");
      const long long seed = t.integer("seed");
      const double scale = t.number("scale");
      explicit_pairs = t.choice("bonds") == "cells";
      const std::vector<double> band = t.quantities("band");
      if (band.size() != 2) throw t.error("band", "must be two percentages", "write e.g. band = [30, 70]");
      const Psd psd = read_psd_band(psd_file, band[0], band[1], t.where("band"));
      try {
        VoroPackResult vp = voro_pack(Shell::parse(shape, scale), psd, static_cast<std::uint64_t>(seed), opt);
        frags = std::move(vp.fragments);
        pairs = std::move(vp.neighbours);
      } catch (const Error& e) {
        throw Error(t.where("shape"), e.what());
      }
      const double dmin = t.quantity("min_diameter");
      if (dmin > 0) {  // keep the fragments at least dmin across, and the cell pairs between them
        std::vector<std::uint32_t> keep_as(frags.size(), UINT32_MAX);
        std::vector<Fragment> kept;
        for (std::size_t k = 0; k < frags.size(); ++k)
          if (2 * frags[k].r >= dmin) {
            keep_as[k] = static_cast<std::uint32_t>(kept.size());
            kept.push_back(frags[k]);
          }
        FragmentPairs kept_pairs;
        for (const auto& [a, b] : pairs)
          if (keep_as[a] != UINT32_MAX && keep_as[b] != UINT32_MAX) kept_pairs.emplace_back(keep_as[a], keep_as[b]);
        frags = std::move(kept);
        pairs = std::move(kept_pairs);
      }
      if (frags.empty()) throw t.error("shape", "the Voro-Pack cluster has no fragments", "use a larger shape or smaller fragments");
    } else if (type == "stl") {
      const std::string file = resolve(files, t.str("file"));
      const Mesh mesh = read_mesh(t, file, Vec3{});
      Vec3 lo, hi;
      mesh.bounds(lo, hi);
      check_fill(t, (hi - lo).x * (hi - lo).y * (hi - lo).z);
      try {
        frags = fill_mesh(mesh, t.quantity("fragment_diameter"), file);
      } catch (const Error& e) {
        throw Error(t.where("file"), e.what());
      }
    } else if (type == "csv") {
      frags = read_cluster_csv(resolve(files, t.str("file")), t.quantity("length_unit"));
      if (t.has("bonds_file")) {
        pairs = read_fragment_pairs_csv(resolve(files, t.str("bonds_file")), frags.size());
        explicit_pairs = true;
      }
    } else {
      const Vec3 axes = type == "sphere" ? Vec3{1, 1, 1} * t.quantity("diameter") : t.vec3("axes");
      for (int a = 0; a < 3; ++a) require(axes[a] > 0, t, "axes", "must be positive", "give three lengths > 0");
      check_fill(t, std::numbers::pi / 6 * axes.x * axes.y * axes.z);
      frags = fill_ellipsoid(axes, t.quantity("fragment_diameter"));
    }
    t.finish();
    Section b = s.sub("bond");
    BondParams bp;
    bp.kn = b.quantity("normal_stiffness");
    bp.kt = bp.kn / b.number("stiffness_ratio");
    bp.sigma_max = b.quantity("tensile_strength");
    bp.tau_max = bp.sigma_max / b.number("strength_ratio");
    bp.lambda = b.number("disk_scale");
    bp.contact_factor = b.number("contact_radius_factor");
    b.finish();
    const Vec3 vel = s.vec3("velocity");
    std::vector<Vec3> centres;
    const bool random_orientation = s.boolean("random_orientation", s.has("count"));
    auto check_grains = [&](const char* key, double grains) {
      check_memory(s.where(key), fmt::format("{} grains of {} fragments", grains, frags.size()),
                   grains * static_cast<double>(frags.size()) * kBytesPerFragment,
                   "place fewer grains, or use larger fragments");
    };
    if (s.has("positions")) {
      centres = s.vec3s("positions");
      check_grains("positions", static_cast<double>(centres.size()));
    } else {
      const long long count = s.integer("count");
      check_grains("count", static_cast<double>(count));
      Region region = read_region(s.sub("region"));
      SizeDistribution sd;
      sd.d0 = 2 * bounding_radius(frags);
      std::vector<double> radii;
      insert_random(region, sd, static_cast<std::size_t>(count), rng, w.p, static_cast<std::size_t>(s.integer("max_attempts")),
                    s.where("count"), centres, radii);
    }
    s.finish();
    const std::uint16_t pi = static_cast<std::uint16_t>(w.bonds.params.size());
    w.bonds.params.push_back(bp);
    for (const Vec3& c : centres) {
      const Rotation rot = random_orientation ? Rotation::random(rng) : Rotation{{{1, 0, 0}, {0, 1, 0}, {0, 0, 1}}};
      const std::size_t first = w.p.size();
      for (const Fragment& f : frags)
        w.p.add(next_id++, c + rot(f.x), f.r, w.materials[mat].density, mat, vel, {}, next_cluster);
      form_cluster_bonds(w.p, first, frags.size(), pi, bp, w.bonds, explicit_pairs ? &pairs : nullptr);
      ++next_cluster;
    }
  }
}

void read_walls(const Section& top, const std::string& files, World& w) {
  int k = 0;
  for (const Section& s : top.tables("walls")) {
    Wall wall;
    wall.name = s.str("name", "wall" + std::to_string(k++));
    for (const Wall& o : w.walls)
      if (o.name == wall.name) throw s.error("name", "wall name '" + wall.name + "' is used twice", "give each wall a unique name");
    wall.material = material_of(s, "material", w.materials);
    const std::string type = s.choice("type");
    Vec3 default_axis{0, 0, 1};
    if (type == "plane") {
      wall.type = WallType::Plane;
      wall.point = s.vec3("point");
      wall.normal = s.direction("normal");
      default_axis = wall.normal;
    } else if (type == "cylinder") {
      wall.type = WallType::Cylinder;
      wall.point = s.vec3("point");
      wall.normal = s.direction("axis");
      wall.radius = s.quantity("radius");
      if (s.has("length")) {
        wall.lo = 0;
        wall.hi = s.quantity("length", 0.0);
      }
      wall.inside = s.choice("side") == "inside";
      default_axis = wall.normal;
    } else if (type == "annulus") {
      wall.type = WallType::Annulus;
      wall.point = s.vec3("center");
      wall.normal = s.direction("normal");
      wall.r_in = s.quantity("inner_radius");
      wall.r_out = s.quantity("outer_radius");
      require(wall.r_in < wall.r_out, s, "inner_radius", "must be in [0, outer_radius)", "fix the radii");
      default_axis = wall.normal;
    } else {
      wall.type = WallType::Mesh;
      const std::string file = resolve(files, s.str("file"));
      wall.mesh = read_mesh(s, file, s.vec3("translate"));
      wall.point = wall.mesh.tris[0].a;
    }
    wall.motion.axis_point = wall.point;
    wall.motion.axis = default_axis;
    if (s.has("motion")) wall.motion = read_wall_motion(s.sub("motion"), wall, default_axis);
    s.finish();
    w.walls.push_back(std::move(wall));
  }
}

void read_electric(const Section& top, Case& c) {
  if (!top.has("electric")) return;
  Section e = top.sub("electric");
  ElectricSettings& es = c.electric;
  es.enabled = true;
  std::vector<Electrode> sets;
  for (const Section& ps : e.tables("particle_sets")) {
    Electrode el;
    el.name = ps.str("name");
    if (ps.has("region") == ps.has("cell_face"))
      throw ps.error("region", "needs exactly one of region or cell_face", "e.g. cell_face = \"+z\" in a periodic cell");
    if (ps.has("region")) {
      el.region = read_region(ps.sub("region"));
    } else {
      const std::string f = ps.choice("cell_face");
      el.face_axis = f[1] - 'x';
      el.face_side = f[0] == '+' ? 1 : -1;
    }
    sets.push_back(el);
    ps.finish();
  }
  auto electrode = [&](const std::string& key) {
    Electrode el;
    el.name = e.str(key);
    for (std::size_t k = 0; k < c.world.walls.size(); ++k)
      if (c.world.walls[k].name == el.name) el.wall = static_cast<int>(k);
    if (el.wall < 0) {
      auto it = std::find_if(sets.begin(), sets.end(), [&](const Electrode& s2) { return s2.name == el.name; });
      if (it == sets.end())
        throw e.error(key, "'" + el.name + "' is neither a wall nor a particle set",
                      "name a [[walls]] entry or an [[electric.particle_sets]] entry");
      el = *it;
    }
    return el;
  };
  es.source = electrode("source");
  es.sink = electrode("sink");
  if (es.source.name == es.sink.name) throw e.error("sink", "is the same electrode as source", "name two different electrodes");
  const std::string mode = e.choice("mode");
  es.mode = mode == "voltage" ? ElectricSettings::Mode::Voltage : ElectricSettings::Mode::Current;
  es.value = mode == "voltage" ? e.quantity("voltage") : e.quantity("current");
  es.solver = e.choice("solver") == "direct" ? ElectricSettings::Solver::Direct : ElectricSettings::Solver::CG;
  es.tolerance = e.number("tolerance");
  const double iv = e.quantity("interval");
  es.every = iv > 0 ? std::max<std::int64_t>(1, std::llround(iv / c.world.dt)) : 0;
  for (const std::string& ax : e.strings("insulate_across")) {
    if (ax != "x" && ax != "y" && ax != "z") throw e.error("insulate_across", "'" + ax + "' is not an axis", "give \"x\", \"y\" or \"z\"");
    const int a = ax[0] - 'x';
    if (!c.world.domain.periodic[a])
      throw e.error("insulate_across", "axis " + ax + " is not periodic", "name periodic axes only (a wall insulates by itself)");
    es.insulate_across[a] = true;
  }
  e.finish();
}

std::int64_t every(const Section& s, const std::string& key, double dt, double def) {
  const double t = s.quantity(key, def);
  if (t <= 0) return 0;
  return std::max<std::int64_t>(1, static_cast<std::int64_t>(std::llround(t / dt)));
}

}  // namespace

namespace {

// The case of a parsed file (parse_case adds the spelling check on failure).
Case read_case(const std::string& text, const std::string& path, const toml::table& tbl) {
  Case c;
  c.path = path;
  c.text = text;
  Section top(&tbl, "", path, 1);
  World& w = c.world;
  Section sim = top.sub("simulation");
  c.name = sim.str("name", std::filesystem::path(path).stem().string());
  if (c.name.empty() || c.name.find_first_of("/\\") != std::string::npos || c.name == "." || c.name == "..")
    throw sim.error("name", "'" + c.name + "' cannot name the output folder out/NAME",
                    "use letters, digits, '.', '-' and '_' (set [output] directory for another place)");
  c.seed = static_cast<std::uint64_t>(sim.integer("seed"));
  const std::string files =
      resolve(std::filesystem::path(path).parent_path().string(), sim.str("file_directory", "."));
  w.gravity = sim.vec3("gravity");
  w.local_damping = sim.number("local_damping");
  w.max_overlap = sim.number("max_overlap");
  w.remove_lost = sim.choice("lost_particles") == "remove";
  w.remove_engulfed = sim.choice("engulfed_particles") == "remove";

  Section dom = top.sub("domain");
  w.domain.lo = dom.vec3("min");
  w.domain.hi = dom.vec3("max");
  for (int a = 0; a < 3; ++a)
    require(w.domain.hi[a] > w.domain.lo[a], dom, "max", "must exceed min on every axis", "swap min and max");
  if (dom.has("periodic")) {
    const toml::array* pa = tbl["domain"]["periodic"].as_array();
    require(pa && pa->size() == 3, dom, "periodic", "must be three booleans", "write periodic = [true, true, false]");
    for (int a = 0; a < 3; ++a) {
      require(pa->get(a)->is_boolean(), dom, "periodic", "must be three booleans", "write periodic = [true, true, false]");
      w.domain.periodic[a] = *pa->get(a)->value<bool>();
    }
  }
  dom.finish();

  read_materials(top, w);
  Rng rng(c.seed);
  read_particles(top, files, w, rng);
  read_clusters(top, files, w, rng);
  read_walls(top, files, w);

  w.initial_particles = w.p.size();
  // a particle outside the domain would be dropped at the first step, unseen
  for (std::size_t i = 0; i < w.p.size(); ++i)
    for (int a = 0; a < 3; ++a)
      if (!w.domain.periodic[a] && !(w.p.x[i][a] >= w.domain.lo[a] && w.p.x[i][a] <= w.domain.hi[a]))
        throw dom.error("min", fmt::format("particle {} (id {}) starts outside the domain, at ({:.6g}, {:.6g}, {:.6g}) m",
                                           i, w.p.id[i], w.p.x[i].x, w.p.x[i].y, w.p.x[i].z),
                        "move it inside [domain] min..max or enlarge the domain");

  // every material pair that can meet must be defined
  std::vector<bool> used(w.materials.size(), false), wall_used(w.materials.size(), false);
  for (int m : w.p.mat) used[m] = true;
  for (const Wall& wl : w.walls) wall_used[wl.material] = true;
  for (int a = 0; a < w.materials.size(); ++a)
    for (int b = 0; b < w.materials.size(); ++b)
      if (used[a] && (used[b] || wall_used[b]) && !w.materials.pair_defined(a, b))
        throw top.error("interactions", "no interaction defined for materials '" + w.materials[a].name + "' and '" +
                                            w.materials[b].name + "'",
                        "add an [[interactions]] section with materials = [\"" + w.materials[a].name + "\", \"" +
                            w.materials[b].name + "\"]");

  // time step against the Rayleigh step (eq. 2.3) of the smallest particle
  double rmax = 0;
  for (double r : w.p.r) rmax = std::max(rmax, r);
  const double tr = w.rayleigh_step();
  if (sim.has("dt")) {
    w.dt = sim.quantity("dt", 0.0);
    if (tr > 0 && w.dt > tr) {
      std::ostringstream os;
      os << "time step " << w.dt << " s exceeds the Rayleigh step " << tr << " s of the smallest particle";
      throw sim.error("dt", os.str(), fmt::format("use dt <= {:.3g} s (20 % of T_R) or dt_fraction = 0.2", round_down(0.2 * tr, 3)));
    }
  } else {
    const double frac = sim.number("dt_fraction");
    if (tr <= 0) throw sim.error("dt", "cannot derive dt without particles", "give dt = \"1e-6 s\"");
    w.dt = frac * tr;
  }
  // bonds: the stiffest bond on the lightest fragment sets a second stability limit
  if (w.bonds.size() > 0 && w.dt > 0) {
    const double limit = w.bond_step_limit();
    if (w.dt > limit)
      throw sim.error(sim.has("dt") ? "dt" : "dt_fraction",
                      fmt::format("time step {:.4g} s exceeds the stability limit {:.4g} s of the stiffest bond "
                                  "(sqrt(m / (k A)))", w.dt, limit),
                      fmt::format("use dt <= {:.3g} s", 0.5 * limit));
  }
  if (sim.has("steps")) {
    c.steps = sim.integer("steps");
  } else {
    if (!sim.has("duration")) throw sim.missing("duration", "give duration = \"0.1 s\" or steps = 1000");
    const double duration = sim.quantity("duration", 0.0);
    c.steps = static_cast<std::int64_t>(std::llround(duration / (w.dt > 0 ? w.dt : 1)));
    if (c.steps < 1)
      throw sim.error("duration", fmt::format("{:.4g} s is less than one time step ({:.4g} s): the run would do nothing", duration, w.dt),
                      fmt::format("give a duration of at least {:.4g} s", w.dt));
  }
  w.skin = sim.quantity("skin", 0.2 * rmax);
  require(w.skin > 0 || w.p.size() == 0, sim, "skin", "must be positive", "use e.g. 10 % of the largest diameter");
  const double check = sim.quantity("stage_check_interval", 100 * (w.dt > 0 ? w.dt : 1));
  sim.finish();

  read_electric(top, c);
  c.stages.read(top.tables("stages"), w, check);
  if (top.has("rig")) c.rig = make_rig(top.sub("rig"), w, c.electric.enabled);
  std::set<std::string> probe_names;
  for (const Section& ps : top.tables("probes")) {
    const Section s = ps.as(kProbes.name);
    SeriesProbe pr;
    pr.name = s.str("name");
    if (pr.name.empty() || pr.name.find_first_of(", \"\n") != std::string::npos || !probe_names.insert(pr.name).second)
      throw s.error("name", "'" + pr.name + "' cannot name a probe (empty, repeated, or with a comma, a space or a quote)",
                    "give each probe a name of its own, e.g. \"top_grain\"");
    if (s.choice("type") == "particle") {
      pr.id = s.integer("id");
      if (std::find(w.p.id.begin(), w.p.id.end(), pr.id) == w.p.id.end())
        throw s.error("id", fmt::format("no particle has id {} (the case makes ids {} to {})", pr.id,
                                        w.p.size() ? *std::min_element(w.p.id.begin(), w.p.id.end()) : 0,
                                        w.p.size() ? *std::max_element(w.p.id.begin(), w.p.id.end()) : 0),
                      "give the id of a particle the case creates");
    } else {
      pr.kind = SeriesProbe::Kind::Region;
      if (!s.has("region")) throw s.error("region", "a region probe needs a region", "add region = { type = \"box\", min = [...], max = [...] }");
      pr.region = read_region(s.sub("region"));
    }
    s.finish();
    c.probes.push_back(pr);
  }
  c.output.series_columns =
      series_columns(w, c.electric.enabled, !c.stages.empty(), c.rig ? c.rig->columns() : std::vector<std::string>{}, c.probes);
  const std::vector<std::string>& columns = c.output.series_columns;
  c.stages.check_columns(columns);
  Section out = top.sub("output");
  c.output.directory = out.str("directory", "out/" + c.name);
  const double dtt = w.dt > 0 ? w.dt : 1;
  const double total = c.steps * dtt;
  c.output.series_every = every(out, "series_interval", dtt, total / 200);
  c.output.vtk_every = every(out, "vtk_interval", dtt, total / 20);
  c.output.vtk_format = out.choice("vtk_format") == "ascii" ? vtk::Format::Ascii : vtk::Format::Binary;
  c.output.checkpoint_every = every(out, "checkpoint_interval", dtt, total / 4);
  c.output.final_csv = out.boolean("final_csv");
  if (out.has("snapshots_at")) {
    const Section sa = out.sub("snapshots_at").as(kSnapshotsAt.name);
    auto& at = c.output.snapshots_at;
    at.column = sa.str("column");
    at.values = sa.quantities("values");
    at.stage = sa.str("stage");
    sa.finish();
    if (std::find(columns.begin(), columns.end(), at.column) == columns.end())
      throw sa.error("column", "'" + at.column + "' is not a column of this case's series.csv",
                     "name one of " + fmt::format("{}", fmt::join(columns, ", ")));
    if (at.values.empty() || !std::is_sorted(at.values.begin(), at.values.end()))
      throw sa.error("values", "must be a non-empty list in ascending order", "sort the values, e.g. [0, 0.01, 0.05]");
    if (!at.stage.empty() && c.stages.index_of(at.stage) < 0)
      throw sa.error("stage", "no stage is named '" + at.stage + "'", "name one of the case's [[stages]]");
  }
  out.finish();
  top.finish();
  return c;
}

}  // namespace

Case parse_case(const std::string& text, const std::string& path) {
  const toml::table tbl = parse_toml(text, path);
  try {
    return read_case(text, path, tbl);
  } catch (const Error&) {
    // a misspelt key anywhere is the likelier cause of any error (a key the reader then missed,
    // or ignored): it is named first, with its nearest declared name
    if (auto m = Section(&tbl, "", path, 1).misspelling()) throw *m;
    throw;
  }
}

std::string refresh_case_keys(const std::string& text) {
  std::vector<std::string> missing;
  const std::string out = update_key_blocks(text, &missing);
  if (!missing.empty()) {
    std::string list;
    for (const auto& m : missing) list += (list.empty() ? "" : ", ") + m;
    throw Error("docs/cases.md", "has no key block for " + list, "add <!-- keys:NAME --> <!-- /keys:NAME --> where it belongs");
  }
  return out;
}

std::string case_keys_markdown() {
  std::string s;
  for (const KeyTable* t : key_tables()) s += fmt::format("## {}\n\n{}\n", t->name, keys_markdown(*t));
  return s;
}

Case load_case(const std::string& path) {
  std::string text;
  if (!read_file(path, text)) throw Error(path, "cannot open case file", "check the path");
  if (is_checkpoint(text))
    throw Error(path, "is an emdem checkpoint, not a case file",
                "continue its run with `emdem run --restart " + path + "`, or start a case from its state with `emdem run CASE --from " + path + "`");
  return parse_case(text, path);
}

}  // namespace emdem
