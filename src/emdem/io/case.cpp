#include "emdem/io/case.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <fmt/format.h>
#include <limits>
#include <numbers>
#include <unordered_map>

#include "emdem/pack/cluster.hpp"
#include "emdem/core/rng.hpp"
#include "emdem/geometry/insertion.hpp"
#include "emdem/util/particle_files.hpp"
#include "emdem/util/section.hpp"
#include "emdem/model/registry.hpp"
#include "emdem/pack/voropack.hpp"
#include "emdem/rigs/stages.hpp"

namespace emdem {

namespace {

std::string resolve(const std::string& case_path, const std::string& file) {
  namespace fs = std::filesystem;
  fs::path p(file);
  if (p.is_absolute()) return file;
  return (fs::path(case_path).parent_path() / p).string();
}

void require(bool ok, const Section& s, const std::string& key, const std::string& what, const std::string& fix) {
  if (!ok) throw s.error(key, what, fix);
}

int material_of(const Section& s, const std::string& key, const MaterialTable& mt, std::optional<std::string> def = {}) {
  const std::string name = s.str(key, def);
  const int m = mt.index(name);
  if (m < 0) throw s.error(key, "unknown material '" + name + "'", "define it in a [[materials]] section first");
  return m;
}

void read_materials(const Section& top, World& w) {
  double dscale = 1, sscale = 1;
  if (top.has("scaling")) {
    Section sc = top.sub("scaling");
    dscale = sc.number("density", 1.0);
    sscale = sc.number("stiffness", 1.0);
    require(dscale > 0, sc, "density", "must be positive", "give a factor > 0 (1 = unscaled)");
    require(sscale > 0, sc, "stiffness", "must be positive", "give a factor > 0 (1 = unscaled)");
    sc.finish();
  }
  const auto mats = top.tables("materials");
  if (mats.empty()) throw top.error("materials", "is missing", "add at least one [[materials]] section");
  for (const Section& s : mats) {
    Material m;
    m.name = s.str("name");
    m.youngs_modulus = s.positive("youngs_modulus", dims::pressure) * sscale;
    m.poisson_ratio = s.number("poisson_ratio");
    require(m.poisson_ratio >= 0 && m.poisson_ratio < 0.5, s, "poisson_ratio",
            "must be in [0, 0.5) for a stable elastic solid", "use e.g. 0.25 (0.5 is incompressible and breaks Hertz)");
    m.density = s.positive("density", dims::density) * dscale;
    m.resistivity = s.positive("resistivity", dims::resistivity, 1e20);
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
    require(p.restitution > 0 && p.restitution <= 1, s, "restitution", "must be in (0, 1]", "use e.g. 0.5");
    p.friction = s.number("friction");
    require(p.friction >= 0, s, "friction", "must be >= 0", "use e.g. 0.5");
    p.rolling_friction = s.number("rolling_friction", 0.0);
    require(p.rolling_friction >= 0, s, "rolling_friction", "must be >= 0", "use e.g. 0.01");
    const std::string rm = s.choice("rolling_model", {"edem", "relative"}, "edem");
    p.rolling = p.rolling_friction > 0 ? (rm == "edem" ? RollingModel::CdtOwn : RollingModel::CdtRelative)
                                       : RollingModel::None;
    const auto models = contact_model_names();
    const std::string model = s.choice("model", std::vector<std::string>(models.begin(), models.end()), "hm");
    p.model = static_cast<int>(std::find(models.begin(), models.end(), model) - models.begin());
    s.finish();
    w.materials.set_pair(a, b, p);
  }
  w.materials.finalize();
}

Region read_region(const Section& s) {
  Region r;
  const std::string type = s.choice("type", {"box", "cylinder"});
  if (type == "box") {
    r.kind = Region::Kind::Box;
    r.lo = s.vec3("min", dims::length);
    r.hi = s.vec3("max", dims::length);
    for (int a = 0; a < 3; ++a) require(r.hi[a] > r.lo[a], s, "max", "must exceed min on every axis", "swap min and max");
  } else {
    r.kind = Region::Kind::Cylinder;
    r.base = s.vec3("base", dims::length);
    r.radius = s.positive("radius", dims::length);
    r.height = s.positive("height", dims::length);
    r.inner_radius = s.quantity("inner_radius", dims::length, 0.0);
    require(r.inner_radius >= 0 && r.inner_radius < r.radius, s, "inner_radius", "must be in [0, radius)",
            "give the inner radius of the shell, e.g. \"5.25 mm\"");
  }
  s.finish();
  return r;
}

SizeDistribution read_sizes(const Section& s) {
  SizeDistribution d;
  const std::string type = s.choice("type", {"fixed", "uniform", "bins"});
  if (type == "fixed") {
    d.kind = SizeDistribution::Kind::Fixed;
    d.d0 = s.positive("value", dims::length);
  } else if (type == "uniform") {
    d.kind = SizeDistribution::Kind::Uniform;
    d.d0 = s.positive("min", dims::length);
    d.d1 = s.positive("max", dims::length);
    require(d.d1 >= d.d0, s, "max", "must be >= min", "swap min and max");
  } else {
    d.kind = SizeDistribution::Kind::Bins;
    d.diameters = s.quantities("diameters", dims::length);
    std::vector<double> f = s.quantities("fractions", dims::none);
    const std::string basis = s.choice("basis", {"number", "mass"}, "number");
    require(!d.diameters.empty() && f.size() == d.diameters.size(), s, "fractions",
            "needs one fraction per diameter", "give as many fractions as diameters");
    double sum = 0;
    for (std::size_t k = 0; k < f.size(); ++k) {
      require(d.diameters[k] > 0, s, "diameters", "must be positive", "fix the diameters");
      require(f[k] >= 0, s, "fractions", "must be >= 0", "fix the fractions");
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

void read_particles(const Section& top, const std::string& path, World& w, Rng& rng) {
  std::int64_t next_id = 1;
  for (const Section& s : top.tables("particles")) {
    const std::string src = s.choice("source", {"insert", "csv", "lammps", "list"});
    if (src == "insert") {
      const long long count = s.integer("count");
      require(count > 0, s, "count", "must be positive", "give the number of particles");
      const int mat = material_of(s, "material", w.materials);
      Region region = read_region(s.sub("region"));
      SizeDistribution sizes = read_sizes(s.sub("diameter"));
      const Vec3 vel = s.vec3("velocity", dims::velocity, Vec3{});
      const long long attempts = s.integer("max_attempts", 1000);
      s.finish();
      std::vector<Vec3> pos;
      std::vector<double> rad;
      insert_random(region, sizes, static_cast<std::size_t>(count), rng, w.p, static_cast<std::size_t>(attempts),
                    s.where("count"), pos, rad);
      for (std::size_t k = 0; k < pos.size(); ++k) w.p.add(next_id++, pos[k], rad[k], w.materials[mat].density, mat, vel);
    } else if (src == "csv") {
      const std::string file = resolve(path, s.str("file"));
      const double scale = s.quantity("length_unit", dims::length, 1.0);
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
      const std::string file = resolve(path, s.str("file"));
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
      const auto pos = s.vec3s("positions", dims::length);
      std::vector<double> radii;
      if (s.has("radii")) {
        radii = s.quantities("radii", dims::length);
        for (double r : radii) require(r > 0, s, "radii", "must be positive", "give every radius > 0");
      } else {
        radii.assign(pos.size(), s.positive("radius", dims::length));
      }
      require(radii.size() == pos.size(), s, "radii", "needs one radius per position", "match the array lengths");
      std::vector<Vec3> vel(pos.size()), omg(pos.size());
      if (s.has("velocities")) vel = s.vec3s("velocities", dims::velocity);
      if (s.has("angular_velocities")) omg = s.vec3s("angular_velocities", dims::angular_velocity);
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
  const double scale = s.number("scale", 1.0);
  require(scale > 0, s, "scale", "must be positive", "e.g. 0.001 for an STL in mm");
  Mesh mesh;
  try {
    mesh = read_stl(file);
  } catch (const Error& e) {
    throw Error(s.where("file"), e.what());
  }
  mesh.transform(scale, shift);
  return mesh;
}

void read_clusters(const Section& top, const std::string& path, World& w, Rng& rng) {
  std::int64_t next_id = 1;
  for (auto id : w.p.id) next_id = std::max(next_id, id + 1);
  std::int32_t next_cluster = 0;
  for (const Section& s : top.tables("clusters")) {
    const int mat = material_of(s, "material", w.materials);
    Section t = s.sub("template");
    const std::string type = t.choice("type", {"sphere", "ellipsoid", "stl", "csv", "voropack"});
    std::vector<Fragment> frags;
    FragmentPairs pairs;
    bool explicit_pairs = false;
    if (type == "voropack") {
      // a Voro-Pack cluster made here, exactly as `emdem pack` makes it (docs/pack.md)
      std::string shape = t.str("shape");
      if (shape.rfind("stl:", 0) == 0) shape = "stl:" + resolve(path, shape.substr(4));
      const std::string psd_file = resolve(path, t.str("psd"));
      VoroPackOptions opt;
      opt.trim = t.choice("trim", {"centre", "whole"}, "centre") == "whole" ? VoroPackOptions::Trim::Whole
                                                                         : VoroPackOptions::Trim::Centre;
      opt.density = t.number("density", opt.density);
      const long long seed = t.integer("seed", 1);
      const double scale = t.number("scale", 1.0);
      require(scale > 0, t, "scale", "must be positive", "e.g. 0.001 for an STL in mm");
      explicit_pairs = t.choice("bonds", {"cells", "distance"}, "cells") == "cells";
      try {
        VoroPackResult vp = voro_pack(Shell::parse(shape, scale), read_psd_csv(psd_file), static_cast<std::uint64_t>(seed), opt);
        frags = std::move(vp.fragments);
        pairs = std::move(vp.neighbours);
      } catch (const Error& e) {
        throw Error(t.where("shape"), e.what());
      }
      if (frags.empty()) throw t.error("shape", "the Voro-Pack cluster has no fragments", "use a larger shape or smaller fragments");
    } else if (type == "stl") {
      const std::string file = resolve(path, t.str("file"));
      const Mesh mesh = read_mesh(t, file, Vec3{});
      try {
        frags = fill_mesh(mesh, t.positive("fragment_diameter", dims::length), file);
      } catch (const Error& e) {
        throw Error(t.where("file"), e.what());
      }
    } else if (type == "csv") {
      frags = read_cluster_csv(resolve(path, t.str("file")), t.quantity("length_unit", dims::length, 1.0));
      if (t.has("bonds_file")) {
        pairs = read_fragment_pairs_csv(resolve(path, t.str("bonds_file")), frags.size());
        explicit_pairs = true;
      }
    } else {
      const Vec3 axes = type == "sphere" ? Vec3{1, 1, 1} * t.positive("diameter", dims::length)
                                         : t.vec3("axes", dims::length);
      for (int a = 0; a < 3; ++a) require(axes[a] > 0, t, "axes", "must be positive", "give three lengths > 0");
      frags = fill_ellipsoid(axes, t.positive("fragment_diameter", dims::length));
    }
    t.finish();
    Section b = s.sub("bond");
    BondParams bp;
    bp.kn = b.positive("normal_stiffness", dims::stiffness_per_area);
    const double kratio = b.number("stiffness_ratio", 1.0);  // k_n / k_t
    require(kratio > 0, b, "stiffness_ratio", "must be positive", "k_n / k_t, e.g. 1.0");
    bp.kt = bp.kn / kratio;
    bp.sigma_max = b.positive("tensile_strength", dims::pressure);
    const double sratio = b.number("strength_ratio", 1.0);  // sigma_max / tau_max
    require(sratio > 0, b, "strength_ratio", "must be positive", "sigma_max / tau_max, e.g. 1.0");
    bp.tau_max = bp.sigma_max / sratio;
    bp.lambda = b.number("disk_scale", 1.0);
    require(bp.lambda > 0, b, "disk_scale", "must be positive", "R_B = disk_scale x min(r_i, r_j), e.g. 1.25");
    bp.contact_factor = b.number("contact_radius_factor", 1.05);
    require(bp.contact_factor >= 1, b, "contact_radius_factor", "must be >= 1", "e.g. 1.05");
    b.finish();
    const Vec3 vel = s.vec3("velocity", dims::velocity, Vec3{});
    std::vector<Vec3> centres;
    const bool random_orientation = s.boolean("random_orientation", s.has("count"));
    if (s.has("positions")) {
      centres = s.vec3s("positions", dims::length);
    } else {
      const long long count = s.integer("count");
      require(count > 0, s, "count", "must be positive", "give the number of clusters");
      Region region = read_region(s.sub("region"));
      SizeDistribution sd;
      sd.d0 = 2 * bounding_radius(frags);
      std::vector<double> radii;
      insert_random(region, sd, static_cast<std::size_t>(count), rng, w.p, static_cast<std::size_t>(s.integer("max_attempts", 1000)),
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

void read_walls(const Section& top, const std::string& path, World& w) {
  int k = 0;
  for (const Section& s : top.tables("walls")) {
    Wall wall;
    wall.name = s.str("name", "wall" + std::to_string(k++));
    for (const Wall& o : w.walls)
      if (o.name == wall.name) throw s.error("name", "wall name '" + wall.name + "' is used twice", "give each wall a unique name");
    wall.material = material_of(s, "material", w.materials);
    const std::string type = s.choice("type", {"plane", "cylinder", "annulus", "mesh"});
    Vec3 default_axis{0, 0, 1};
    if (type == "plane") {
      wall.type = WallType::Plane;
      wall.point = s.vec3("point", dims::length);
      wall.normal = s.direction("normal");
      default_axis = wall.normal;
    } else if (type == "cylinder") {
      wall.type = WallType::Cylinder;
      wall.point = s.vec3("point", dims::length);
      wall.normal = s.direction("axis", Vec3{0, 0, 1});
      wall.radius = s.positive("radius", dims::length);
      if (s.has("length")) {
        wall.lo = 0;
        wall.hi = s.positive("length", dims::length);
      }
      wall.inside = s.choice("side", {"inside", "outside"}, "inside") == "inside";
      default_axis = wall.normal;
    } else if (type == "annulus") {
      wall.type = WallType::Annulus;
      wall.point = s.vec3("center", dims::length);
      wall.normal = s.direction("normal");
      wall.r_in = s.quantity("inner_radius", dims::length, 0.0);
      wall.r_out = s.positive("outer_radius", dims::length);
      require(wall.r_in >= 0 && wall.r_in < wall.r_out, s, "inner_radius", "must be in [0, outer_radius)", "fix the radii");
      default_axis = wall.normal;
    } else {
      wall.type = WallType::Mesh;
      const std::string file = resolve(path, s.str("file"));
      wall.mesh = read_mesh(s, file, s.vec3("translate", dims::length, Vec3{}));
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
  std::vector<std::pair<std::string, Region>> sets;
  for (const Section& ps : e.tables("particle_sets")) {
    const std::string name = ps.str("name");
    sets.emplace_back(name, read_region(ps.sub("region")));
    ps.finish();
  }
  auto electrode = [&](const std::string& key) {
    Electrode el;
    el.name = e.str(key);
    for (std::size_t k = 0; k < c.world.walls.size(); ++k)
      if (c.world.walls[k].name == el.name) el.wall = static_cast<int>(k);
    if (el.wall < 0) {
      auto it = std::find_if(sets.begin(), sets.end(), [&](const auto& s2) { return s2.first == el.name; });
      if (it == sets.end())
        throw e.error(key, "'" + el.name + "' is neither a wall nor a particle set",
                      "name a [[walls]] entry or an [[electric.particle_sets]] entry");
      el.region = it->second;
    }
    return el;
  };
  es.source = electrode("source");
  es.sink = electrode("sink");
  if (es.source.name == es.sink.name) throw e.error("sink", "is the same electrode as source", "name two different electrodes");
  const std::string mode = e.choice("mode", {"voltage", "current"});
  es.mode = mode == "voltage" ? ElectricSettings::Mode::Voltage : ElectricSettings::Mode::Current;
  es.value = mode == "voltage" ? e.positive("voltage", dims::voltage) : e.positive("current", dims::current);
  es.solver = e.choice("solver", {"direct", "cg"}, "direct") == "direct" ? ElectricSettings::Solver::Direct
                                                                         : ElectricSettings::Solver::CG;
  es.tolerance = e.number("tolerance", 1e-12);
  require(es.tolerance > 0 && es.tolerance < 1, e, "tolerance", "must be in (0, 1)", "use e.g. 1e-12");
  const double iv = e.quantity("interval", dims::time, 0.0);
  require(iv >= 0, e, "interval", "must be >= 0", "give a time, or leave it out to solve at output times");
  es.every = iv > 0 ? std::max<std::int64_t>(1, std::llround(iv / c.world.dt)) : 0;
  e.finish();
}

std::int64_t every(const Section& s, const std::string& key, double dt, std::optional<double> def) {
  const double t = s.quantity(key, dims::time, def);
  if (t <= 0) return 0;
  return std::max<std::int64_t>(1, static_cast<std::int64_t>(std::llround(t / dt)));
}

}  // namespace

Case parse_case(const std::string& text, const std::string& path) {
  Case c;
  c.path = path;
  c.text = text;
  toml::table tbl;
  try {
    tbl = toml::parse(text, path);
  } catch (const toml::parse_error& e) {
    throw Error(path + ":" + std::to_string(e.source().begin.line), std::string(e.description()),
                "fix the TOML syntax");
  }
  Section top(&tbl, "", path, 1);
  World& w = c.world;
  Section sim = top.sub("simulation");
  c.name = sim.str("name", std::filesystem::path(path).stem().string());
  c.seed = static_cast<std::uint64_t>(sim.integer("seed", 1));
  w.gravity = sim.vec3("gravity", dims::acceleration, Vec3{0, 0, -9.81});
  w.local_damping = sim.number("local_damping", 0.0);
  require(w.local_damping >= 0 && w.local_damping < 1, sim, "local_damping", "must be in [0, 1)", "use e.g. 0.2 or 0");

  Section dom = top.sub("domain");
  w.domain.lo = dom.vec3("min", dims::length);
  w.domain.hi = dom.vec3("max", dims::length);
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
  read_particles(top, path, w, rng);
  read_clusters(top, path, w, rng);
  read_walls(top, path, w);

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
    w.dt = sim.positive("dt", dims::time);
    if (tr > 0 && w.dt > tr) {
      std::ostringstream os;
      os << "time step " << w.dt << " s exceeds the Rayleigh step " << tr << " s of the smallest particle";
      throw sim.error("dt", os.str(), "use dt <= " + std::to_string(0.2 * tr) + " s (20 % of T_R) or dt_fraction = 0.2");
    }
  } else {
    const double frac = sim.number("dt_fraction", 0.2);
    require(frac > 0 && frac <= 1, sim, "dt_fraction", "must be in (0, 1]", "use e.g. 0.2");
    if (tr <= 0) throw sim.error("dt", "cannot derive dt without particles", "give dt = \"1e-6 s\"");
    w.dt = frac * tr;
  }
  // bonds: the stiffest bond on the lightest fragment sets a second stability limit
  if (w.bonds.size() > 0 && w.dt > 0) {
    std::unordered_map<std::int64_t, double> mass;
    for (std::size_t i = 0; i < w.p.size(); ++i) mass[w.p.id[i]] = w.p.m[i];
    double limit = std::numeric_limits<double>::infinity();
    for (std::size_t k = 0; k < w.bonds.size(); ++k) {
      const BondParams& bp = w.bonds.params[w.bonds.param[k]];
      const double A = std::numbers::pi * w.bonds.rb[k] * w.bonds.rb[k];
      const double m = std::min(mass[w.bonds.a[k]], mass[w.bonds.b[k]]);
      limit = std::min(limit, std::sqrt(m / (std::max(bp.kn, bp.kt) * A)));
    }
    if (w.dt > limit)
      throw sim.error(sim.has("dt") ? "dt" : "dt_fraction",
                      fmt::format("time step {:.4g} s exceeds the stability limit {:.4g} s of the stiffest bond "
                                  "(sqrt(m / (k A)))", w.dt, limit),
                      fmt::format("use dt <= {:.3g} s", 0.5 * limit));
  }
  if (sim.has("steps")) {
    c.steps = sim.integer("steps");
  } else {
    c.steps = static_cast<std::int64_t>(std::llround(sim.positive("duration", dims::time) / (w.dt > 0 ? w.dt : 1)));
  }
  require(c.steps >= 0, sim, "steps", "must be >= 0", "give a number of steps");
  w.skin = sim.quantity("skin", dims::length, 0.2 * rmax);
  require(w.skin > 0 || w.p.size() == 0, sim, "skin", "must be positive", "use e.g. 10 % of the largest diameter");
  const double check = sim.quantity("stage_check_interval", dims::time, 100 * (w.dt > 0 ? w.dt : 1));
  require(check > 0, sim, "stage_check_interval", "must be positive", "e.g. \"1e-5 s\" (stage end conditions are checked this often)");
  sim.finish();

  read_electric(top, c);
  c.stages.read(top.tables("stages"), w, check);
  if (top.has("rig")) c.rig = make_rig(top.sub("rig"), w, c.electric.enabled);
  Section out = top.has("output") ? top.sub("output") : Section(nullptr, "output", path, 1);
  c.output.directory = out.str("directory", "out/" + c.name);
  const double dtt = w.dt > 0 ? w.dt : 1;
  const double total = c.steps * dtt;
  c.output.series_every = every(out, "series_interval", dtt, total / 200);
  c.output.vtk_every = every(out, "vtk_interval", dtt, total / 20);
  c.output.checkpoint_every = every(out, "checkpoint_interval", dtt, total / 4);
  c.output.final_csv = out.boolean("final_csv", false);
  out.finish();
  top.finish();
  return c;
}

Case load_case(const std::string& path) {
  std::ifstream f(path);
  if (!f) throw Error(path, "cannot open case file", "check the path");
  std::stringstream ss;
  ss << f.rdbuf();
  return parse_case(ss.str(), path);
}

}  // namespace emdem
