// The command line as a user meets it: shipped cases run, restarts continue exactly, and bad
// input gives a one-line error naming the file, line and key, with a non-zero exit.
#include <gtest/gtest.h>
#include <sys/stat.h>

#include <sys/wait.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <sstream>

#include "emdem/io/output.hpp"
#include "helpers.hpp"

namespace fs = std::filesystem;
using emdem::test::temp_file;

namespace {

using Result = emdem::test::CliResult;
using emdem::test::replace;
using emdem::test::run;

const std::string kGood = std::string(R"([simulation]
duration = "20 us"
dt_fraction = 0.1
gravity = [0, 0, 0]

[domain]
min = [-0.01, -0.01, -0.01]
max = [0.01, 0.01, 0.01]

)") + emdem::test::kGlass + R"([[particles]]
source = "list"
material = "glass"
radius = "1 mm"
positions = [["-1.01 mm", 0, 0], ["1.01 mm", 0, 0]]
)";

void expect_error(const std::string& name, const std::string& text, const std::vector<std::string>& needles) {
  const std::string path = temp_file(name + ".toml", text);
  const Result r = run("run " + path + " --quiet --out " + (fs::temp_directory_path() / "emdem_tests" / name).string());
  EXPECT_NE(r.code, 0) << r.out;
  EXPECT_NE(r.out.find(name + ".toml"), std::string::npos) << "error must name the file: " << r.out;
  for (const auto& n : needles) EXPECT_NE(r.out.find(n), std::string::npos) << "missing '" << n << "' in: " << r.out;
  // one line (plus the trailing newline)
  EXPECT_LE(std::count(r.out.begin(), r.out.end(), '\n'), 1) << r.out;
}

// `text` with `line` added to its [simulation] table, run as NAME.toml into emdem_tests/NAME
// with `args`: the result and, when it ran, its series rows.
struct RunRows {
  Result result;
  std::vector<std::map<std::string, double>> rows;
};
RunRows run_with_sim_line(const std::string& name, const std::string& text, const std::string& line,
                          const std::string& args = "") {
  const std::string dir = (fs::temp_directory_path() / "emdem_tests" / name).string();
  RunRows r{run("run " + temp_file(name + ".toml", replace(text, "[simulation]\n", "[simulation]\n" + line + "\n")) + args +
                " --quiet --out " + dir),
            {}};
  if (r.result.code == 0) r.rows = emdem::test::read_series(dir + "/series.csv");
  return r;
}

// A command run in `dir`: its exit status and output.
Result run_in(const fs::path& dir, const std::string& command) {
  FILE* p = popen(("cd " + dir.string() + " && " + command + " 2>&1").c_str(), "r");
  std::string out;
  char buf[4096];
  while (std::size_t k = fread(buf, 1, sizeof buf, p)) out.append(buf, k);
  const int st = pclose(p);
  return {WIFEXITED(st) ? WEXITSTATUS(st) : -1, out};
}

// LAMMPS (/usr/bin/lmp) on an input file, run in `dir`: its exit status and output.
Result run_lammps(const fs::path& dir, const std::string& input) {
  return run_in(dir, "/usr/bin/lmp -in " + input + " -log none");
}

std::string last_line(const std::string& file) {
  std::ifstream f(file);
  std::string line, last;
  while (std::getline(f, line))
    if (!line.empty()) last = line;
  return last;
}

}  // namespace

TEST(Cli, GoodCaseRuns) {
  const std::string path = temp_file("good.toml", kGood);
  const Result r = run("check " + path);
  EXPECT_EQ(r.code, 0) << r.out;
}

TEST(Cli, MissingKey) {
  expect_error("missing_key", replace(kGood, "density = \"2500 kg/m^3\"\n", ""),
               {"materials[0].density", "is missing", ":10:"});
}

TEST(Cli, UnknownKey) {
  expect_error("unknown_key", replace(kGood, "restitution = 0.5", "restitution = 0.5\nfrictoin = 0.2"),
               {"interactions[0].frictoin", "unknown key", ":19:"});
}

// A misspelt required key is named as unknown, with the declared key it is nearest to, rather
// than reported as the required key missing.
TEST(Cli, MisspeltKeyNamesTheNearestOne) {
  expect_error("misspelt_key", replace(kGood, "poisson_ratio = 0.23", "poisson_raito = 0.23"),
               {"materials[0].poisson_raito", "unknown key", "did you mean 'poisson_ratio'"});
  const Result r = run("check " + temp_file("misspelt2.toml", replace(kGood, "poisson_ratio = 0.23", "poisson_raito = 0.23")));
  EXPECT_EQ(r.out.find("is missing"), std::string::npos) << r.out;
  expect_error("far_key", replace(kGood, "restitution = 0.5", "restitution = 0.5\nstickiness = 0.2"),
               {"interactions[0].stickiness", "unknown key", "check its spelling"});
  // the misspelling of a required key, or of a required table's name, comes before its absence
  expect_error("misspelt_required", replace(kGood, "duration = \"20 us\"", "duraton = \"20 us\""),
               {"simulation.duraton", "unknown key", "did you mean 'duration'"});
  expect_error("misspelt_table", replace(kGood, "[domain]", "[domian]"), {"'domian'", "unknown key", "did you mean 'domain'"});
  // and before any other error of the file: a misspelling in one table while another is missing
  const std::string no_domain = replace(replace(kGood, "[domain]\nmin = [-0.01, -0.01, -0.01]\nmax = [0.01, 0.01, 0.01]\n", ""),
                                        "dt_fraction = 0.1", "dt_fractoin = 0.1");
  ASSERT_EQ(no_domain.find("[domain]"), std::string::npos);
  expect_error("misspelt_elsewhere", no_domain, {"simulation.dt_fractoin", "did you mean 'dt_fraction'"});
  // a rig's keys are checked against its type's declaration
  std::string hpt;
  ASSERT_TRUE(emdem::read_file(std::string(EMDEM_SOURCE_DIR) + "/cases/hpt_c2.toml", hpt));
  expect_error("misspelt_rig", replace(hpt, "[rig]\n", "[rig]\nwheell = \"wheel\"\n"), {"rig.wheell", "did you mean 'wheel'"});
}

// An insert that would fill more of its region than random close packing cannot be placed
// sphere by sphere: refused at once (a fuzz find: it used to try every sphere max_attempts times).
TEST(Cli, ImpossiblyDenseInsertIsRefused) {
  expect_error("dense_insert", std::string(kGood) + "[[particles]]\nsource = \"insert\"\nmaterial = \"glass\"\ncount = 2000\n"
                                                   "region = { type = \"box\", min = [\"-5 mm\", \"-5 mm\", \"-5 mm\"], max = [\"5 mm\", \"5 mm\", \"5 mm\"] }\n"
                                                   "diameter = { type = \"fixed\", value = \"1 mm\" }\n",
               {"particles[1].count", "would fill 105 % of the region's volume", "random close packing"});
}

// Bonds reaching past a fragment's near neighbours (hundreds a fragment, spanning pores; a fuzz
// find that took minutes to bond) are refused at the key.
TEST(Cli, BondReachBeyondNeighboursIsRefused) {
  expect_error("far_bonds", kGood + "[[clusters]]\nmaterial = \"glass\"\ntemplate = { type = \"sphere\", diameter = \"1 mm\", "
                                    "fragment_diameter = \"0.25 mm\" }\nbond = { normal_stiffness = \"1e10 N/m^3\", tensile_strength = "
                                    "\"1e8 Pa\", contact_radius_factor = 2.5 }\npositions = [[0, 0, \"5 mm\"]]\n",
               {"bond.contact_radius_factor", "[1, 1.5]"});
}

// series_interval = 0 would leave the run loop dividing by zero: refused at read.
TEST(Cli, ZeroSeriesInterval) {
  expect_error("zero_series", std::string(kGood) + "[output]\nseries_interval = 0\n", {"output.series_interval", "> 0"});
}

// A run that would do no step is refused, not run and reported as done.
TEST(Cli, RunOfNoSteps) {
  expect_error("no_steps", replace(kGood, "duration = \"20 us\"", "duration = \"1e-12 s\""), {"simulation.duration", "would do nothing"});
  expect_error("zero_steps", replace(kGood, "duration = \"20 us\"", "steps = 0"), {"simulation.steps", "> 0"});
}

// Work that cannot fit in memory is refused before it starts, naming the key and the sizes:
// a billion inserted spheres, a 1 mm grain of 1 um lattice fragments (about 5e8 of them), and
// a million grains of a cluster that fits on its own.
TEST(Cli, WorkBeyondTheMemoryIsRefusedFirst) {
  const std::string insert = "[[particles]]\nsource = \"insert\"\nmaterial = \"glass\"\ncount = 1000000000\n"
                             "region = { type = \"box\", min = [\"-4 mm\", \"-4 mm\", \"-4 mm\"], max = [\"4 mm\", \"4 mm\", \"4 mm\"] }\n"
                             "diameter = { type = \"fixed\", value = \"1 um\" }\n";
  expect_error("huge_insert", kGood + insert, {"particles[1].count", "inserting 1000000000 spheres needs about", "GB"});
  auto grain = [](const std::string& frag, const std::string& count) {
    return "[[clusters]]\nmaterial = \"glass\"\ntemplate = { type = \"sphere\", diameter = \"1 mm\", fragment_diameter = \"" +
           frag + "\" }\nbond = { normal_stiffness = \"1e10 N/m^3\", tensile_strength = \"1e8 Pa\" }\ncount = " + count +
           "\nregion = { type = \"box\", min = [\"-4 mm\", \"-4 mm\", \"-4 mm\"], max = [\"4 mm\", \"4 mm\", \"4 mm\"] }\n";
  };
  expect_error("tiny_fragments", kGood + grain("1 um", "1"), {"template.fragment_diameter", "a grain of about 5.24e+08 fragments"});
  expect_error("many_grains", kGood + grain("0.25 mm", "1000000"), {"clusters[0].count", "1000000 grains of"});
  // EMDEM_MEMORY_LIMIT lowers what the checks allow (a job's share of a shared machine): a grain
  // of about 4,200 fragments (about 10 MB) passes on its own and is refused within 5 MB
  const std::string fine = temp_file("fine_grain.toml", kGood + grain("0.05 mm", "1"));
  EXPECT_EQ(run("check " + fine).code, 0);
  setenv("EMDEM_MEMORY_LIMIT", "5M", 1);
  const Result limited = run("check " + fine);
  unsetenv("EMDEM_MEMORY_LIMIT");
  EXPECT_EQ(limited.code, 2) << limited.out;
  EXPECT_NE(limited.out.find("this machine has 0.005 GB free"), std::string::npos) << limited.out;
}

// A name that would put out/NAME outside out/ is refused.
TEST(Cli, NameOutsideTheOutputFolder) {
  expect_error("bad_name", replace(kGood, "[simulation]\n", "[simulation]\nname = \"../../escape\"\n"),
               {"simulation.name", "cannot name the output folder"});
}

// A particle placed outside the domain is an error at load that names it.
TEST(Cli, ParticleOutsideTheDomain) {
  expect_error("outside", replace(kGood, "[\"1.01 mm\", 0, 0]]", "[\"11 mm\", 0, 0]]"),
               {"domain.min", "particle 1", "starts outside the domain", "(0.011, 0, 0)"});
}

TEST(Cli, NegativeRadius) {
  expect_error("negative_radius", replace(kGood, "radius = \"1 mm\"", "radius = \"-1 mm\""),
               {"particles[0].radius", "positive"});
}

// Bare TOML inf and nan, and a quantity beyond the range of a double, are refused where they are
// read (a quantity, a plain number, a vector component), naming the key.
TEST(Cli, NonFiniteNumbers) {
  expect_error("inf_radius", replace(kGood, "radius = \"1 mm\"", "radius = inf"), {"particles[0].radius", "not a finite number"});
  expect_error("nan_poisson", replace(kGood, "poisson_ratio = 0.23", "poisson_ratio = nan"),
               {"materials[0].poisson_ratio", "not a finite number"});
  expect_error("nan_gravity", replace(kGood, "gravity = [0, 0, 0]", "gravity = [0, nan, 0]"), {"simulation.gravity", "not a finite number"});
  expect_error("huge_density", replace(kGood, "density = \"2500 kg/m^3\"", "density = \"1e300 kg/mm^3\""),
               {"materials[0].density", "not a finite number"});
}

TEST(Cli, PoissonRatioAtHalf) {
  expect_error("poisson", replace(kGood, "poisson_ratio = 0.23", "poisson_ratio = 0.5"),
               {"materials[0].poisson_ratio", "0.5"});
}

TEST(Cli, UnreadableStl) {
  expect_error("bad_stl", std::string(kGood) + "[[walls]]\ntype = \"mesh\"\nmaterial = \"glass\"\nfile = \"no_such_mesh.stl\"\n",
               {"no_such_mesh.stl", "cannot open"});
}

// A folder given as a mesh, and a FIFO given as a particle file, are refused before anything
// reads them (a FIFO would block the read for ever), naming the path.
TEST(Cli, FolderAndPipeAsInputFiles) {
  const fs::path dir = fs::path(temp_file("probe.txt", "")).parent_path();  // where the cases go
  fs::create_directories(dir / "a_folder.stl");
  expect_error("folder_stl", std::string(kGood) + "[[walls]]\ntype = \"mesh\"\nmaterial = \"glass\"\nfile = \"a_folder.stl\"\n",
               {"a_folder.stl", "not a regular file"});
  const fs::path fifo = dir / "a_pipe.csv";
  fs::remove(fifo);
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  std::string c = replace(kGood, "source = \"list\"", "source = \"csv\"\nfile = \"a_pipe.csv\"");
  c = replace(c, "radius = \"1 mm\"\npositions = [[\"-1.01 mm\", 0, 0], [\"1.01 mm\", 0, 0]]\n", "");
  const Result r = run("check " + temp_file("pipe_csv.toml", c));  // would block on the read without the check
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_NE(r.out.find("a_pipe.csv"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("not a regular file"), std::string::npos) << r.out;
  fs::remove(fifo);
}

TEST(Cli, TimeStepAboveRayleigh) {
  expect_error("big_dt", replace(kGood, "dt_fraction = 0.1", "dt = \"1 ms\""), {"simulation.dt", "Rayleigh"});
  // the fix names a time step that passes the check when it is used as printed
  const Result r = run("check " + temp_file("big_dt2.toml", replace(kGood, "dt_fraction = 0.1", "dt = \"1 ms\"")));
  const auto at = r.out.find("use dt <= ");
  ASSERT_NE(at, std::string::npos) << r.out;
  const std::string dt = r.out.substr(at + 10, r.out.find(" s ", at + 10) - at - 10);
  EXPECT_GT(std::stod(dt), 0.0) << r.out;
  const Result ok = run("check " + temp_file("fixed_dt.toml", replace(kGood, "dt_fraction = 0.1", "dt = " + dt)));
  EXPECT_EQ(ok.code, 0) << dt << ": " << ok.out;
}

TEST(Cli, WrongUnit) {
  expect_error("wrong_unit", replace(kGood, "density = \"2500 kg/m^3\"", "density = \"2500 kg/m^2\""),
               {"materials[0].density", "dimension"});
}

TEST(Cli, MalformedToml) {
  expect_error("malformed", replace(kGood, "friction = 0.3", "friction = = 0.3"), {":19:"});
}

TEST(Cli, MissingInteraction) {
  expect_error("no_pair", replace(kGood, "materials = [\"glass\", \"glass\"]\n", "materials = [\"glass\", \"steel\"]\n"),
               {"steel"});
}

// A restart from any checkpoint of a servo-driven shipped case ends on the uninterrupted run's
// final checkpoint, byte for byte: the restored displacement bound is the one the run had (a
// bound recomputed on restoring differed in its last digits and moved a later rebuild).
TEST(Cli, RestartFromEveryCheckpointOfAServoRunIsByteIdentical) {
  const fs::path base = fs::temp_directory_path() / "emdem_tests";
  const std::string a = (base / "rpp_full").string();
  fs::remove_all(a);
  const std::string kase = std::string(EMDEM_SOURCE_DIR) + "/cases/rig_particle_pair.toml";
  ASSERT_EQ(run("run " + kase + " --quiet --threads 1 --out " + a).code, 0);
  std::vector<fs::path> cks;
  for (const auto& e : fs::directory_iterator(a))
    if (e.path().filename().string().rfind("checkpoint_", 0) == 0) cks.push_back(e.path());
  std::sort(cks.begin(), cks.end());
  ASSERT_GE(cks.size(), 3u);
  for (std::size_t k = 0; k + 1 < cks.size(); ++k) {
    const std::string b = (base / "rpp_restart").string();
    fs::remove_all(b);
    ASSERT_EQ(run("run --restart " + cks[k].string() + " --quiet --threads 1 --out " + b).code, 0);
    EXPECT_TRUE(emdem::test::slurp(b + "/" + cks.back().filename().string()) == emdem::test::slurp(cks.back().string())) << "from " << cks[k];
  }
}

// The shipped case runs; a restart from its mid-run checkpoint ends on the same final state and
// reports the time of the whole run over its two parts.
TEST(Cli, ShippedCaseAndRestart) {
  const fs::path base = fs::temp_directory_path() / "emdem_tests";
  const std::string a = (base / "cp_full").string(), b = (base / "cp_restart").string();
  fs::remove_all(a);
  fs::remove_all(b);
  const std::string kase = std::string(EMDEM_SOURCE_DIR) + "/cases/collision_pair.toml";
  Result r = run("run " + kase + " --quiet --out " + a);
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("series.csv"), std::string::npos);
  std::vector<fs::path> cks;
  for (const auto& e : fs::directory_iterator(a))
    if (e.path().filename().string().rfind("checkpoint_", 0) == 0) cks.push_back(e.path());
  std::sort(cks.begin(), cks.end());
  ASSERT_GE(cks.size(), 2u);
  fs::create_directories(b);
  fs::copy_file(a + "/series.csv", b + "/series.csv");
  r = run("run --restart " + cks[1].string() + " --quiet --out " + b);
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_EQ(last_line(a + "/series.csv"), last_line(b + "/series.csv"));
  // the restart reports the whole run: its own time and the first part's up to the checkpoint
  const auto seconds_after = [&](const std::string& mark) {
    const auto at = r.out.find(mark);
    return at == std::string::npos ? -1.0 : std::stod(r.out.substr(at + mark.size()));
  };
  const double part = seconds_after(" steps in "), whole = seconds_after("whole run: ");
  EXPECT_NE(r.out.find(" s over 2 parts (stepping "), std::string::npos) << r.out;
  EXPECT_GT(part, 0) << r.out;
  EXPECT_GT(whole, part) << r.out;
  // the restarted series has no duplicated or missing rows
  std::ifstream fa(a + "/series.csv"), fb(b + "/series.csv");
  std::stringstream sa, sb;
  sa << fa.rdbuf();
  sb << fb.rdbuf();
  EXPECT_EQ(sa.str(), sb.str());
}

// A run cut into parts by --steps (each part stops at a step of its own, between output rows,
// with a checkpoint there) and continued by --restart ends on the series of the run in one go;
// only a run at its case's end leaves the folder's `finished` mark, and a run begun in the folder
// takes it away.
TEST(Cli, RunCutByStepsContinuesToTheSameSeries) {
  const fs::path base = fs::temp_directory_path() / "emdem_tests";
  const std::string whole = (base / "steps_whole").string(), parts = (base / "steps_parts").string();
  fs::remove_all(whole);
  fs::remove_all(parts);
  const std::string kase = std::string(EMDEM_SOURCE_DIR) + "/cases/collision_pair.toml";
  ASSERT_EQ(run("run " + kase + " --quiet --out " + whole).code, 0);
  EXPECT_TRUE(fs::exists(whole + "/finished"));
  Result r = run("run " + kase + " --quiet --steps 401 --out " + parts);
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_FALSE(fs::exists(parts + "/finished"));
  const std::string first = parts + "/checkpoint_000000401.bin";
  EXPECT_TRUE(fs::exists(first)) << r.out;
  EXPECT_NE(r.out.find("done: 401 steps"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("stopped by --steps before the case's end: continue with emdem run --restart " + first),
            std::string::npos) << r.out;
  for (const auto& row : emdem::test::read_series(parts + "/series.csv")) EXPECT_LE(row.at("step"), 401) << r.out;
  r = run("run --restart " + first + " --quiet --steps 300 --out " + parts);
  ASSERT_EQ(r.code, 0) << r.out;
  const std::string second = parts + "/checkpoint_000000701.bin";
  ASSERT_TRUE(fs::exists(second)) << r.out;
  // more steps than are left: the case's end, and no note
  r = run("run --restart " + second + " --quiet --steps 100000 --out " + parts);
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_EQ(r.out.find("stopped by --steps"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find(" s over 3 parts"), std::string::npos) << r.out;
  EXPECT_TRUE(fs::exists(parts + "/finished"));
  std::ifstream fa(whole + "/series.csv"), fb(parts + "/series.csv");
  std::stringstream sa, sb;
  sa << fa.rdbuf();
  sb << fb.rdbuf();
  EXPECT_EQ(sa.str(), sb.str());
  EXPECT_NE(run("run " + kase + " --quiet --steps 0 --out " + parts).code, 0);
  ASSERT_EQ(run("run " + kase + " --quiet --steps 100 --out " + parts).code, 0);
  EXPECT_FALSE(fs::exists(parts + "/finished"));
}

TEST(Cli, NonClosedStlTemplate) {
  const std::string stl = temp_file("open_shell.stl",
                                    "solid s\n facet normal 0 0 1\n  outer loop\n   vertex 0 0 0\n   vertex 1 0 0\n   vertex 0 1 0\n"
                                    "  endloop\n endfacet\nendsolid s\n");
  expect_error("open_template", std::string(kGood) + "[[clusters]]\nmaterial = \"glass\"\ntemplate = { type = \"stl\", file = \"" + stl +
                                    "\", fragment_diameter = 0.1 }\nbond = { normal_stiffness = 1e10, tensile_strength = 1e8 }\n"
                                    "positions = [[0, 0, 0]]\n",
               {"clusters[0].template.file", "not closed"});
}

// emdem pack end to end: the cluster and its side files are written, the report names R^2, and
// the cluster CSV is a [[clusters]] template as it stands (emdem check counts its fragments).
TEST(Cli, PackWritesAClusterACaseCanUse) {
  const fs::path dir = fs::temp_directory_path() / "emdem_tests" / "pack";
  fs::create_directories(dir);
  const std::string out = (dir / "grain.csv").string();
  const std::string psd = std::string(EMDEM_SOURCE_DIR) + "/cases/pack/lognormal_50_500um.csv";
  const Result r = run("pack --shape sphere:0.8mm --psd " + psd + " --seed 3 --out " + out +
                       " --format edem,pfc3d,yade,lammps,lammps-mol --threads 1");
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("R^2 = "), std::string::npos) << r.out;
  for (const char* f : {"grain.csv", "grain_edem.csv", "grain_pfc3d.p3dat", "grain_yade.py", "grain.data", "grain.mol",
                        "grain_fsd.csv", "grain_convergence.csv", "grain.vtp", "grain_bonds.vtp"})
    EXPECT_TRUE(fs::exists(dir / f)) << f;
  std::ifstream in(out);
  std::string line;
  int n = 0;
  while (std::getline(in, line)) n += !line.empty() && line[0] != '#' && line[0] != 'x';
  ASSERT_GT(n, 100);
  const std::string c = std::string(kGood) + "[[clusters]]\nmaterial = \"glass\"\ntemplate = { type = \"csv\", file = \"" + out +
                        "\" }\nbond = { normal_stiffness = 1e13, tensile_strength = 1e8 }\npositions = [[0, 0, \"5 mm\"]]\n";
  const Result chk = run("check " + temp_file("pack_case.toml", replace(c, "dt_fraction = 0.1", "dt_fraction = 0.01")));
  ASSERT_EQ(chk.code, 0) << chk.out;
  EXPECT_NE(chk.out.find(std::to_string(n + 2) + " particles"), std::string::npos) << chk.out;  // + the two listed
  // the face-sharing pairs as bonds: the CSV template with bonds_file, and the voropack
  // template made inside the case (same shape, distribution and seed) give the same bonds
  std::ifstream bf(dir / "grain_bonds.csv");
  int nb = -1;  // not the header
  while (std::getline(bf, line)) nb += !line.empty();
  ASSERT_GT(nb, 3 * n);
  const std::string with_pairs = replace(c, "\" }\nbond", "\", bonds_file = \"" + (dir / "grain_bonds.csv").string() + "\" }\nbond");
  const Result chk2 = run("check " + temp_file("pack_case2.toml", replace(with_pairs, "dt_fraction = 0.1", "dt_fraction = 0.01")));
  ASSERT_EQ(chk2.code, 0) << chk2.out;
  EXPECT_NE(chk2.out.find(std::to_string(nb) + " bonds"), std::string::npos) << chk2.out;
  const std::string vp = replace(c, "{ type = \"csv\", file = \"" + out + "\" }",
                                 "{ type = \"voropack\", shape = \"sphere:0.8mm\", psd = \"" + psd + "\", seed = 3 }");
  const Result chk3 = run("check " + temp_file("pack_case3.toml", replace(vp, "dt_fraction = 0.1", "dt_fraction = 0.01")));
  ASSERT_EQ(chk3.code, 0) << chk3.out;
  EXPECT_NE(chk3.out.find(std::to_string(n + 2) + " particles, " + std::to_string(nb) + " bonds"), std::string::npos)
      << chk3.out;
  // a band of the distribution (the thesis' D30-D70): the same cluster from the CLI and from the case's template
  const std::string band_out = (dir / "band.csv").string();
  const Result rb = run("pack --shape sphere:0.8mm --psd " + psd + " --band 30,70 --seed 3 --out " + band_out + " --threads 1");
  ASSERT_EQ(rb.code, 0) << rb.out;
  EXPECT_NE(rb.out.find("(D30-D70)"), std::string::npos) << rb.out;
  std::ifstream bin(band_out);
  int nband = 0;
  while (std::getline(bin, line)) nband += !line.empty() && line[0] != '#' && line[0] != 'x';
  ASSERT_GT(nband, 10);
  ASSERT_LT(nband, n);  // no fragment below D30: fewer, larger ones
  const std::string vpb = replace(vp, "seed = 3 }", "seed = 3, band = [30, 70] }");
  const Result chk4 = run("check " + temp_file("pack_case4.toml", replace(vpb, "dt_fraction = 0.1", "dt_fraction = 0.01")));
  ASSERT_EQ(chk4.code, 0) << chk4.out;
  EXPECT_NE(chk4.out.find(std::to_string(nband + 2) + " particles"), std::string::npos) << chk4.out;
}

TEST(Cli, PackRejectsBadInput) {
  const std::string psd = std::string(EMDEM_SOURCE_DIR) + "/cases/pack/lognormal_50_500um.csv";
  const std::string out = (fs::temp_directory_path() / "emdem_tests" / "bad_pack.csv").string();
  struct Bad {
    std::string args, needle;
  } bad[] = {
      {"--shape cube:1mm --psd " + psd, "use sphere:D, ellipsoid:A,B,C or stl:FILE"},
      {"--shape sphere:1kg --psd " + psd, "--shape sphere:1kg"},
      {"--shape sphere:1mm --psd " + temp_file("nounit.csv", "size,p\n1,50\n2,100\n"), "size_um or size_mm"},
      {"--shape stl:" + temp_file("open_pack.stl", "solid s\n facet normal 0 0 1\n  outer loop\n   vertex 0 0 0\n   vertex 1 0 0\n"
                                                   "   vertex 0 1 0\n  endloop\n endfacet\nendsolid s\n") + " --psd " + psd,
       "not closed"},
      {"--shape sphere:1mm --psd " + psd + " --format abaqus", "unknown format"},
      {"--shape sphere:1mm --psd " + psd + " --density 1.5", "--density"},
      {"--shape sphere:1mm --psd " + psd + " --band 70,30", "--band: the band [70, 30] is not a range"},
      {"--shape sphere:1mm --psd " + temp_file("tiny.csv", "size_um,p\n0.1,50\n0.2,100\n"), "--max-generators"},
      // allowed by --max-generators, but beyond the memory: about 5e8 fragments of 10-20 um in 10 mm
      {"--shape sphere:10mm --psd " + temp_file("fine.csv", "size_um,p\n10,50\n20,100\n") +
           " --max-generators 1000000000000", "GB, and this machine has"},
  };
  for (const auto& b : bad) {
    const Result r = run("pack " + b.args + " --out " + out);
    EXPECT_EQ(r.code, 2) << b.args << "\n" << r.out;
    EXPECT_NE(r.out.find(b.needle), std::string::npos) << b.args << "\n" << r.out;
  }
  // in a case file: the error names the file and the key
  expect_error("bad_voropack", std::string(kGood) + "[[clusters]]\nmaterial = \"glass\"\ntemplate = { type = \"voropack\", shape = "
               "\"cube:1mm\", psd = \"" + psd + "\" }\nbond = { normal_stiffness = 1e13, tensile_strength = 1e8 }\n"
               "positions = [[0, 0, \"5 mm\"]]\n", {"clusters[0].template.shape", "sphere:D"});
  expect_error("bad_band", std::string(kGood) + "[[clusters]]\nmaterial = \"glass\"\ntemplate = { type = \"voropack\", shape = "
               "\"sphere:1mm\", psd = \"" + psd + "\", band = [70, 30] }\nbond = { normal_stiffness = 1e13, tensile_strength = 1e8 }\n"
               "positions = [[0, 0, \"5 mm\"]]\n", {"clusters[0].template.band", "lower first"});
}

// Every shipped case reads and validates (a broken case or a renamed data file fails here).
TEST(Cli, EveryShippedCaseChecks) {
  int n = 0;
  for (const auto& e : fs::directory_iterator(fs::path(EMDEM_SOURCE_DIR) / "cases")) {
    if (e.path().extension() != ".toml") continue;
    const Result r = run("check " + e.path().string());
    EXPECT_EQ(r.code, 0) << e.path() << "\n" << r.out;
    ++n;
  }
  EXPECT_GE(n, 11);
}

// The LAMMPS exports read by LAMMPS itself (when Debian's lmp is installed, as bench/peers.sh
// installs it): the data file and the molecule file give the cluster's atom count and mass.
TEST(Cli, PackLammpsFilesReadByLammps) {
  if (!fs::exists("/usr/bin/lmp")) GTEST_SKIP() << "LAMMPS (lmp) not installed";
  const fs::path dir = fs::temp_directory_path() / "emdem_tests" / "pack_lmp";
  fs::create_directories(dir);
  const std::string psd = std::string(EMDEM_SOURCE_DIR) + "/cases/pack/lognormal_50_500um.csv";
  const Result r = run("pack --shape sphere:0.6mm --psd " + psd + " --out " + (dir / "g.csv").string() +
                       " --format lammps,lammps-mol --threads 1");
  ASSERT_EQ(r.code, 0) << r.out;
  double mass = 0;
  int n = 0;
  {
    std::ifstream in(dir / "g.csv");
    std::string line;
    std::getline(in, line);
    while (std::getline(in, line)) {
      if (line.empty() || line[0] == '#') continue;
      const double rad = std::stod(line.substr(line.rfind(',') + 1));
      mass += 2650 * 4.0 / 3.0 * 3.141592653589793 * rad * rad * rad;
      ++n;
    }
  }
  const std::string in = temp_file("pack_lmp.in", "units si\natom_style sphere\nboundary f f f\nread_data " + (dir / "g.data").string() +
                                                      "\nmolecule grain " + (dir / "g.mol").string() +
                                                      "\nprint \"ATOMS $(atoms) MASS $(mass(all):%.9e)\"\n");
  const Result lmp = run_lammps(dir, in);
  const std::string& out = lmp.out;
  ASSERT_EQ(lmp.code, 0) << out;
  const auto at = out.find("ATOMS ");
  ASSERT_NE(at, std::string::npos) << out;
  EXPECT_EQ(std::stoi(out.substr(at + 6)), n);
  EXPECT_NEAR(std::stod(out.substr(out.find("MASS ", at) + 5)) / mass, 1.0, 1e-6);
  EXPECT_NE(out.find(std::to_string(n) + " atoms with max type 1"), std::string::npos) << out;  // the molecule file
}

// final_csv: the end state as a particle CSV that another case reads back as it stands.
TEST(Cli, FinalCsvStartsAnotherCase) {
  const fs::path dir = fs::temp_directory_path() / "emdem_tests" / "final_csv";
  const std::string c = std::string(kGood) + "[output]\nfinal_csv = true\n";
  const Result r = run("run " + temp_file("final_csv.toml", c) + " --quiet --out " + dir.string());
  ASSERT_EQ(r.code, 0) << r.out;
  const std::string csv = (dir / "particles_final.csv").string();
  ASSERT_TRUE(fs::exists(csv));
  std::ifstream in(csv);
  std::string head, first;
  std::getline(in, head);
  std::getline(in, first);
  EXPECT_EQ(head, "x,y,z,radius,material");
  EXPECT_NE(first.find(",0.001,glass"), std::string::npos) << first;
  EXPECT_NEAR(std::stod(first), -1.01e-3, 1e-12);  // at rest 0.02 mm apart: where they started
  const std::string again = replace(std::string(kGood), "source = \"list\"\nmaterial = \"glass\"\nradius = \"1 mm\"\npositions = [[\"-1.01 mm\", 0, 0], [\"1.01 mm\", 0, 0]]\n",
                                    "source = \"csv\"\nfile = \"" + csv + "\"\n");
  const Result chk = run("check " + temp_file("from_final.toml", again));
  ASSERT_EQ(chk.code, 0) << chk.out;
  EXPECT_NE(chk.out.find("2 particles"), std::string::npos) << chk.out;
}


// A run started in a project folder, its case reading a file by a relative name: its checkpoint
// is read (exported, restarted) from the output folder too, where that relative name does not
// lead to the file.
TEST(Cli, ACheckpointIsReadFromItsOwnFolder) {
  const fs::path dir = fs::temp_directory_path() / "emdem_tests" / "moved_cwd";
  fs::remove_all(dir);
  fs::create_directories(dir / "cases");
  std::ofstream(dir / "cases" / "pair.csv") << "x,y,z,radius\n-0.00101,0,0,0.001\n0.00101,0,0,0.001\n";
  std::ofstream(dir / "cases" / "pair.toml")
      << replace(std::string(kGood), "source = \"list\"\nmaterial = \"glass\"\nradius = \"1 mm\"\npositions = [[\"-1.01 mm\", 0, 0], [\"1.01 mm\", 0, 0]]\n",
                 "source = \"csv\"\nmaterial = \"glass\"\nfile = \"pair.csv\"\n");
  const auto in = [](const fs::path& cwd, const std::string& args) {
    return run_in(cwd, std::string(EMDEM_BIN) + " " + args);
  };
  const Result r = in(dir, "run cases/pair.toml --quiet --out out/pair");
  ASSERT_EQ(r.code, 0) << r.out;
  const fs::path out = dir / "out" / "pair";
  const std::string ckpt = fs::path(emdem::latest_checkpoint(out.string())).filename().string();
  ASSERT_FALSE(ckpt.empty());
  const Result ex = in(out, "export " + ckpt + " --format csv --out here.csv");
  ASSERT_EQ(ex.code, 0) << ex.out;
  EXPECT_NE(ex.out.find("2 particles"), std::string::npos) << ex.out;
  const Result again = in(out, "run --restart " + ckpt + " --quiet");
  EXPECT_EQ(again.code, 0) << again.out;
  // a checkpoint given as a case file is named as such, with the commands that take it
  const Result wrong = in(out, "run " + ckpt + " --quiet");
  EXPECT_NE(wrong.code, 0);
  EXPECT_NE(wrong.out.find("is an emdem checkpoint"), std::string::npos) << wrong.out;
  EXPECT_NE(wrong.out.find("--restart"), std::string::npos) << wrong.out;
  // and a case file given as a checkpoint
  const Result reversed = in(dir, "run --restart cases/pair.toml --quiet");
  EXPECT_NE(reversed.code, 0);
  EXPECT_NE(reversed.out.find("cases/pair.toml: not an emdem checkpoint"), std::string::npos) << reversed.out;
  EXPECT_NE(reversed.out.find("emdem run CASE"), std::string::npos) << reversed.out;
}

// Two glass spheres stacked on a floor, settled: the contact snapshot holds the one pair
// branch, carrying the top sphere's weight m g; each sphere's compressive force is the sum of
// its contacts' normal forces, m g on top and m g + 2 m g (floor) below.
TEST(Cli, ContactSnapshotsCarryNormalAndCompressiveForces) {
  const fs::path dir = fs::temp_directory_path() / "emdem_tests" / "contact_snapshots";
  fs::remove_all(dir);
  std::string c = replace(std::string(kGood), "duration = \"20 us\"", "duration = \"20 ms\"");
  c = replace(c, "gravity = [0, 0, 0]", "gravity = [0, 0, \"-9.81 m/s^2\"]\nlocal_damping = 0.5");
  c = replace(c, "restitution = 0.5", "restitution = 0.1");
  c = replace(c, "positions = [[\"-1.01 mm\", 0, 0], [\"1.01 mm\", 0, 0]]",
              "positions = [[0, 0, \"1 mm\"], [0, 0, \"3 mm\"]]");
  c += "\n[[walls]]\nname = \"floor\"\ntype = \"plane\"\nmaterial = \"glass\"\npoint = [0, 0, 0]\nnormal = [0, 0, 1]\n"
       "\n[output]\nvtk_interval = \"20 ms\"\n";
  const Result r = run("run " + temp_file("contact_snapshots.toml", c) + " --quiet --out " + dir.string());
  ASSERT_EQ(r.code, 0) << r.out;
  const double mg = 2500 * 4.0 / 3.0 * std::numbers::pi * 1e-9 * 9.81;
  const std::string last = (dir / "contacts_000000000.vtp").string();
  ASSERT_TRUE(fs::exists(last));
  EXPECT_TRUE(emdem::test::vtk_array(last, "normal_force_N").empty());  // apart at the start
  std::string snap;
  for (const auto& e : fs::directory_iterator(dir))
    if (e.path().filename().string().rfind("contacts_", 0) == 0 && e.path().string() > snap) snap = e.path().string();
  const std::vector<double> fn = emdem::test::vtk_array(snap, "normal_force_N");
  ASSERT_EQ(fn.size(), 1u);
  EXPECT_NEAR(fn[0], mg, 1e-3 * mg);
  const std::string parts = replace(snap, "contacts_", "particles_");
  const std::vector<double> z = emdem::test::vtk_array(parts, "Points"),
                            comp = emdem::test::vtk_array(parts, "compressive_force_N");
  ASSERT_EQ(comp.size(), 2u);
  const bool first_low = z[2] < z[5];
  EXPECT_NEAR(comp[first_low ? 0 : 1], 3 * mg, 1e-3 * mg);
  EXPECT_NEAR(comp[first_low ? 1 : 0], mg, 1e-3 * mg);
  EXPECT_NE(emdem::test::slurp((dir / "contacts.pvd").string()).find(fs::path(snap).filename().string()), std::string::npos);
}

// The same run written with vtk_format = "binary" and "ascii": every array of the particle,
// wall and contact snapshots decodes to the same values (to Float32 rounding), and the binary
// particle file is several times smaller.
TEST(Cli, BinarySnapshotsHoldWhatAsciiOnesHold) {
  std::string c = replace(std::string(kGood), "duration = \"20 us\"", "duration = \"0.2 ms\"");
  c = replace(c, "positions = [[\"-1.01 mm\", 0, 0], [\"1.01 mm\", 0, 0]]",
              "positions = [[\"-0.999 mm\", 0, 0], [\"0.999 mm\", 0, 0], [0, \"2.5 mm\", 0]]");
  c += "\n[[walls]]\nname = \"floor\"\ntype = \"plane\"\nmaterial = \"glass\"\npoint = [0, 0, \"-0.999 mm\"]\nnormal = [0, 0, 1]\n";
  std::string files[2];
  for (int k = 0; k < 2; ++k) {
    const fs::path dir = fs::temp_directory_path() / "emdem_tests" / (k ? "vtk_ascii" : "vtk_binary");
    fs::remove_all(dir);
    const std::string ck = c + "\n[output]\nvtk_interval = \"0.1 ms\"\nvtk_format = \"" + (k ? "ascii" : "binary") + "\"\n";
    const Result r = run("run " + temp_file(k ? "vtk_ascii.toml" : "vtk_binary.toml", ck) + " --quiet --out " + dir.string());
    ASSERT_EQ(r.code, 0) << r.out;
    files[k] = dir.string();
  }
  std::string last;  // the last snapshot's step, as in its name
  for (const auto& e : fs::directory_iterator(files[0]))
    if (e.path().filename().string().rfind("particles_", 0) == 0) last = std::max(last, e.path().filename().string().substr(10, 9));
  for (const std::string& step : {std::string("000000000"), last}) {
    const std::vector<std::pair<std::string, std::vector<std::string>>> checks = {
        {"particles_" + step + ".vtp", {"Points", "radius", "id", "material", "cluster", "velocity", "angular_velocity",
                                        "force", "compressive_force_N", "connectivity", "offsets"}},
        {"walls_" + step + ".vtp", {"Points", "wall", "connectivity", "offsets"}},
        {"contacts_" + step + ".vtp", {"Points", "normal_force_N", "connectivity", "offsets"}}};
    for (const auto& [file, arrays] : checks)
      for (const std::string& name : arrays) {
        const auto b = emdem::test::vtk_array(files[0] + "/" + file, name), a = emdem::test::vtk_array(files[1] + "/" + file, name);
        ASSERT_EQ(b.size(), a.size()) << file << " " << name;
        if (step != last) {
          EXPECT_FALSE(a.empty()) << file << " " << name;  // the pair touches at the start
        }
        for (std::size_t k = 0; k < a.size(); ++k) EXPECT_NEAR(b[k], a[k], 1e-6 * std::fabs(a[k]) + 1e-30) << file << " " << name;
      }
  }
  EXPECT_EQ(emdem::test::vtk_array(files[0] + "/contacts_000000000.vtp", "normal_force_N").size(), 1u);  // the pair
}

// A snapshot of 4000 beads: the binary particle file is at least four times smaller than the
// text one (random positions and radii in Float32 do not compress), and decodes to the same radii.
TEST(Cli, BinarySnapshotsAreSmall) {
  std::string sizes[2];
  std::uintmax_t bytes[2];
  for (int k = 0; k < 2; ++k) {
    const fs::path dir = fs::temp_directory_path() / "emdem_tests" / (k ? "vtk_size_ascii" : "vtk_size_binary");
    fs::remove_all(dir);
    const std::string c =
        "[simulation]\nsteps = 1\ndt_fraction = 0.1\n[domain]\nmin = [0, 0, 0]\nmax = [0.04, 0.04, 0.12]\n"
        "[[materials]]\nname = \"glass\"\nyoungs_modulus = \"63 GPa\"\npoisson_ratio = 0.23\ndensity = \"2500 kg/m^3\"\n"
        "[[interactions]]\nmaterials = [\"glass\", \"glass\"]\nrestitution = 0.5\nfriction = 0.3\n"
        "[[particles]]\nsource = \"insert\"\ncount = 4000\nmaterial = \"glass\"\n"
        "region = { type = \"box\", min = [\"1 mm\", \"1 mm\", \"5 mm\"], max = [\"39 mm\", \"39 mm\", \"115 mm\"] }\n"
        "diameter = { type = \"uniform\", min = \"1.6 mm\", max = \"2.4 mm\" }\nvelocity = [0, 0, \"-0.5 m/s\"]\n"
        "[output]\nvtk_interval = \"1 s\"\nvtk_format = \"" + std::string(k ? "ascii" : "binary") + "\"\n";
    const Result r = run("run " + temp_file(k ? "vtk_size_a.toml" : "vtk_size_b.toml", c) + " --quiet --out " + dir.string());
    ASSERT_EQ(r.code, 0) << r.out;
    sizes[k] = (dir / "particles_000000000.vtp").string();
    bytes[k] = fs::file_size(sizes[k]);
  }
  EXPECT_LT(4 * bytes[0], bytes[1]) << bytes[0] << " vs " << bytes[1];
  const auto b = emdem::test::vtk_array(sizes[0], "radius"), a = emdem::test::vtk_array(sizes[1], "radius");
  ASSERT_EQ(a.size(), 4000u);
  ASSERT_EQ(b.size(), a.size());
  for (std::size_t k = 0; k < a.size(); ++k) EXPECT_NEAR(b[k], a[k], 1e-6 * a[k]);
}

// emdem export --format lammps: two overlapping glass spheres at rest in a periodic cell, read
// by LAMMPS, give its atoms, their mass and the virial stress of one Hertz contact in closed
// form, sigma_xx = F d / V with F = 4/3 E* sqrt(R*) delta^1.5 (eq. 2.11): the box, positions,
// radii and densities went over exactly.
TEST(Cli, ExportToLammpsKeepsTheState) {
  const fs::path dir = fs::temp_directory_path() / "emdem_tests" / "export_lmp";
  fs::create_directories(dir);
  std::string c = replace(kGood, "positions = [[\"-1.01 mm\", 0, 0], [\"1.01 mm\", 0, 0]]", "positions = [[\"-0.999 mm\", 0, 0], [\"0.999 mm\", 0, 0]]");
  c = replace(c, "max = [0.01, 0.01, 0.01]", "max = [0.01, 0.01, 0.01]\nperiodic = [true, true, true]");
  const Result r = run("export " + temp_file("export_lmp.toml", c) + " --out " + (dir / "p.data").string());
  ASSERT_EQ(r.code, 0) << r.out;
  {
    std::ifstream f(dir / "p.data");
    std::stringstream ss;
    ss << f.rdbuf();
    EXPECT_NE(ss.str().find("2 atoms"), std::string::npos) << ss.str();
    EXPECT_NE(ss.str().find("-0.01 0.01 xlo xhi"), std::string::npos) << ss.str();
  }
  if (!fs::exists("/usr/bin/lmp")) GTEST_SKIP() << "LAMMPS (lmp) not installed: the file's contents checked only";
  const std::string in = temp_file("export_lmp.in",
      "units si\natom_style sphere\nboundary p p p\ncomm_modify vel yes\nread_data " + (dir / "p.data").string() +
      "\npair_style granular\npair_coeff * * hertz/material 63e9 0.5 0.23 tangential linear_nohistory 1.0 0.3\n"
      "compute pv all pressure NULL virial\nthermo_style custom step c_pv[1]\nrun 0\n"
      "print \"ATOMS $(atoms) MASS $(mass(all):%.12e) PXX $(c_pv[1]:%.12e)\"\n");
  const Result lmp = run_lammps(dir, in);
  const std::string& out = lmp.out;
  ASSERT_EQ(lmp.code, 0) << out;
  const auto at = out.find("ATOMS ");
  ASSERT_NE(at, std::string::npos) << out;
  EXPECT_EQ(std::stoi(out.substr(at + 6)), 2);
  const double r0 = 1e-3, m = 2500 * 4.0 / 3.0 * std::numbers::pi * r0 * r0 * r0;
  EXPECT_NEAR(std::stod(out.substr(out.find("MASS ", at) + 5)) / (2 * m), 1.0, 1e-12);
  const double e_star = 63e9 / (2 * (1 - 0.23 * 0.23)), d = 1.998e-3, delta = 2 * r0 - d;
  const double f = 4.0 / 3.0 * e_star * std::sqrt(0.5 * r0) * std::pow(delta, 1.5);
  // LAMMPS' pressure is compressive-positive: a repulsive contact gives a positive p_xx
  EXPECT_NEAR(std::stod(out.substr(out.find("PXX ", at) + 4)) / (f * d / 8e-6), 1.0, 1e-9);
}

// The watchdog: a state gone wrong stops the run with a one-line error naming the step and the
// particles, and a non-zero exit, instead of running on (or writing rows of it).
TEST(Cli, WatchdogStopsABlowUp) {
  auto expect_stop = [](const std::string& name, const std::string& text, const std::vector<std::string>& needles) {
    const std::string out = (fs::temp_directory_path() / "emdem_tests" / name).string();
    const Result r = run("run " + temp_file(name + ".toml", text) + " --quiet --out " + out);
    EXPECT_NE(r.code, 0) << r.out;
    for (const auto& n : needles) EXPECT_NE(r.out.find(n), std::string::npos) << "missing '" << n << "' in: " << r.out;
    EXPECT_EQ(r.out.find("error"), r.out.rfind("error")) << "one error line: " << r.out;
  };
  // two spheres placed 90 % into each other: stopped at the first row, before any is written
  expect_stop("overlap_90", replace(kGood, "positions = [[\"-1.01 mm\", 0, 0], [\"1.01 mm\", 0, 0]]", "positions = [[\"-0.55 mm\", 0, 0], [\"0.55 mm\", 0, 0]]"),
              {"step 0", "overlap by 0.9 of the smaller radius", "max_overlap = 0.75"});
  // a sphere thrown at 1e4 m/s crosses the skin many times over in one step
  expect_stop("too_fast", std::string(kGood) + "[[particles]]\nsource = \"insert\"\nmaterial = \"glass\"\ncount = 1\n"
                                               "region = { type = \"box\", min = [\"-3 mm\", \"3 mm\", \"-3 mm\"], max = [\"3 mm\", \"8 mm\", \"3 mm\"] }\n"
                                               "diameter = { type = \"fixed\", value = \"2 mm\" }\nvelocity = [\"1e4 m/s\", 0, 0]\n",
              {"moves at 1e+04 m/s", "of the skin (at its largest) in one step", "blew up"});
  // --max-overlap raises the bound for one run (a checkpoint's case cannot be edited)
  const std::string c80 = replace(kGood, "positions = [[\"-1.01 mm\", 0, 0], [\"1.01 mm\", 0, 0]]", "positions = [[\"-0.6 mm\", 0, 0], [\"0.6 mm\", 0, 0]]");
  expect_stop("overlap_80", c80, {"overlap by 0.8 of the smaller radius"});
  // with it raised they fly apart at 570 m/s and leave the domain: by default that stops the run,
  // naming the particle; with lost_particles = "remove" they are removed and counted
  const Result raised = run("run " + temp_file("overlap_80.toml", c80) + " --max-overlap 0.9 --quiet --out " +
                            (fs::temp_directory_path() / "emdem_tests" / "overlap_80_raised").string());
  EXPECT_EQ(raised.code, 2) << raised.out;
  EXPECT_NE(raised.out.find("particle 1 left the domain at (-0.01"), std::string::npos) << raised.out;
  EXPECT_NE(raised.out.find("lost_particles = \"remove\""), std::string::npos) << raised.out;
  const auto [removed, rows] = run_with_sim_line("overlap_80_removed", c80, "lost_particles = \"remove\"", " --max-overlap 0.9");
  ASSERT_EQ(removed.code, 0) << removed.out;
  EXPECT_EQ(rows.front().at("lost_particles"), 0);
  EXPECT_EQ(rows.back().at("lost_particles"), 2);
  EXPECT_EQ(rows.back().at("particles"), 0);
  // what the contact law is meant to take runs as before
  const Result ok = run("run " + temp_file("overlap_ok.toml", kGood) + " --quiet --out " +
                        (fs::temp_directory_path() / "emdem_tests" / "overlap_ok").string());
  EXPECT_EQ(ok.code, 0) << ok.out;
}

// A small sphere wholly inside a large one: the contact law cannot hold, so by default the
// watchdog stops the run; with engulfed_particles = "remove" it goes as fines before any force
// acts, counted in lost_particles, and the large sphere stays at rest where it was.
TEST(Cli, EngulfedParticlesStopOrAreRemoved) {
  const std::string two = replace(kGood, "radius = \"1 mm\"\npositions = [[\"-1.01 mm\", 0, 0], [\"1.01 mm\", 0, 0]]",
                                  "radius = \"1 mm\"\npositions = [[0, 0, 0]]\n\n[[particles]]\nsource = \"list\"\nmaterial = \"glass\"\n"
                                  "radius = \"0.2 mm\"\npositions = [[\"0.3 mm\", 0, 0]]");
  ASSERT_NE(two, kGood);
  const fs::path base = fs::temp_directory_path() / "emdem_tests";
  const Result stopped = run("run " + temp_file("engulfed_stop.toml", two) + " --quiet --out " + (base / "engulfed_stop").string());
  EXPECT_NE(stopped.code, 0) << stopped.out;
  EXPECT_NE(stopped.out.find("overlap by 4.5 of the smaller radius"), std::string::npos) << stopped.out;
  const auto [removed, rows] = run_with_sim_line("engulfed_remove", two, "engulfed_particles = \"remove\"");
  ASSERT_EQ(removed.code, 0) << removed.out;
  EXPECT_EQ(rows.front().at("particles"), 1);
  EXPECT_EQ(rows.front().at("lost_particles"), 1);
  EXPECT_EQ(rows.back().at("particles"), 1);
  EXPECT_EQ(rows.back().at("kinetic_energy_J"), 0.0);
}

// A restart does not append rows of other columns to a series written by another version (or
// case): refused, naming the file; into a new folder (--out) it runs, and --remove-lost lets it
// shed particles where the checkpoint's case could not say so.
TEST(Cli, RestartIntoASeriesOfOtherColumnsIsRefused) {
  const fs::path base = fs::temp_directory_path() / "emdem_tests";
  const std::string a = (base / "ck_columns").string();
  fs::remove_all(a);
  ASSERT_EQ(run("run " + std::string(EMDEM_SOURCE_DIR) + "/cases/collision_pair.toml --quiet --out " + a).code, 0);
  std::string text;
  ASSERT_TRUE(emdem::read_file(a + "/series.csv", text));
  emdem::atomic_write(a + "/series.csv", replace(text, ",lost_particles", ""));  // as an older emdem wrote it
  const std::string ck = emdem::latest_checkpoint(a);
  const Result r = run("run --restart " + ck + " --quiet");
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_NE(r.out.find("series.csv: was written with other columns"), std::string::npos) << r.out;
  const Result moved = run("run --restart " + ck + " --remove-lost --quiet --out " + (base / "ck_columns_new").string());
  EXPECT_EQ(moved.code, 0) << moved.out;
}

// A damaged checkpoint is refused with a clear error, never read on: a single bit flipped
// anywhere (40 places spread over the file), a byte appended, the end cut off.
TEST(Cli, DamagedCheckpointsAreRefused) {
  const fs::path base = fs::temp_directory_path() / "emdem_tests";
  const std::string a = (base / "ck_damage").string();
  fs::remove_all(a);
  Result r = run("run " + std::string(EMDEM_SOURCE_DIR) + "/cases/collision_pair.toml --quiet --out " + a);
  ASSERT_EQ(r.code, 0) << r.out;
  fs::path ck;
  for (const auto& e : fs::directory_iterator(a))
    if (e.path().extension() == ".bin" && e.path().filename().string().rfind("checkpoint_", 0) == 0) ck = e.path();
  std::string bytes;
  {
    std::ifstream f(ck, std::ios::binary);
    std::stringstream ss;
    ss << f.rdbuf();
    bytes = ss.str();
  }
  ASSERT_GT(bytes.size(), 100u);
  auto refused = [&](const std::string& content, const std::string& what) {
    const std::string path = (base / "ck_damaged.bin").string();
    std::ofstream(path, std::ios::binary) << content;
    const Result rr = run("run --restart " + path + " --quiet --out " + (base / "ck_damaged_out").string());
    EXPECT_NE(rr.code, 0) << what << ": " << rr.out;
    EXPECT_NE(rr.out.find("ck_damaged.bin"), std::string::npos) << what << ": " << rr.out;
    EXPECT_NE(rr.out.find("checkpoint"), std::string::npos) << what << ": " << rr.out;
  };
  for (int k = 0; k < 40; ++k) {
    std::string d = bytes;
    const std::size_t at = k * (bytes.size() - 1) / 39;
    d[at] = static_cast<char>(d[at] ^ (1 << (k % 8)));
    refused(d, "bit " + std::to_string(k % 8) + " of byte " + std::to_string(at));
  }
  refused(bytes + "x", "a byte appended");
  refused(bytes.substr(0, bytes.size() - 7), "the end cut off");
}

// A system error on a path (an output folder that cannot be made) is a one-line error naming the
// path, exit 2, like any other bad input.
TEST(Cli, UnwritableOutputFolder) {
  const Result r = run("run " + temp_file("unwritable.toml", kGood) + " --quiet --out /proc/emdem_no_such_folder");
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_NE(r.out.find("/proc/emdem_no_such_folder"), std::string::npos) << r.out;
  EXPECT_EQ(r.out.find("error"), r.out.rfind("error")) << "one error line: " << r.out;
}
