// emdem sweep as a user meets it: members made from a base case by setting keys, their
// summary checked against the closed form of the run and against the members' own series,
// one run for members with the same case, resumption from the last checkpoint giving the
// same summary, and errors for keys the base case lacks or a folder holding another case.
#include <gtest/gtest.h>

#include <sys/wait.h>

#include <cmath>
#include <filesystem>
#include <numbers>

#include "emdem/scenario/sweep.hpp"
#include "emdem/util/files.hpp"
#include "emdem/util/csv.hpp"
#include "helpers.hpp"

namespace fs = std::filesystem;
using emdem::test::read_series;
using emdem::test::slurp;
using emdem::test::temp_file;

namespace {

using Result = emdem::test::CliResult;
using emdem::test::run;

// One glass sphere falling freely (nothing to hit) for 2 ms.
const std::string kBase = std::string(R"([simulation]
duration = "2 ms"
dt = "1 us"
gravity = [0, 0, "-9.81 m/s^2"]

[domain]
min = [-1, -1, -1]
max = [1, 1, 1]

)") + emdem::test::kGlass + R"([[particles]]
source = "list"
material = "glass"
radius = "1 mm"
positions = [[0, 0, 0]]

[output]
series_interval = "0.1 ms"
checkpoint_interval = "0.5 ms"
)";

// A sweep over gravity; g2 repeats g1's case and must share its run.
std::string sweep_text(const std::string& out) {
  return "[sweep]\nbase = \"base.toml\"\nout = \"" + out +
         "\"\njobs = 2\ncolumns = [\"kinetic_energy_J\"]\nwindow_column = \"time_s\"\nwindow_from = 1e-3\n"
         "plot_y = \"kinetic_energy_J\"\n\n[[sweep.families]]\nname = \"g\"\nkey = \"simulation.gravity\"\n"
         "members = [\n"
         "  { name = \"g1\", value = [0, 0, \"-9.81 m/s^2\"], thesis = { kinetic_energy_J = 1e-6 } },\n"
         "  { name = \"g2\", value = [0, 0, \"-19.62 m/s^2\"] },\n"
         "  { name = \"g1-again\", value = [0, 0, \"-9.81 m/s^2\"] },\n"
         "]\n";
}

std::vector<std::map<std::string, std::string>> read_csv(const std::string& path) {
  std::ifstream f(path);
  std::string line;
  std::getline(f, line);
  const auto head = emdem::split_fields(line);
  std::vector<std::map<std::string, std::string>> rows;
  while (std::getline(f, line)) {
    const auto v = emdem::split_fields(line);
    std::map<std::string, std::string> r;
    for (std::size_t k = 0; k < head.size() && k < v.size(); ++k) r[head[k]] = v[k];
    rows.push_back(r);
  }
  return rows;
}

struct SweepDir {
  std::string file, out;
};

SweepDir make_sweep(const std::string& tag) {
  SweepDir s;
  const std::string base = temp_file(tag + "/base.toml", "");
  fs::create_directories(fs::path(base).parent_path());
  std::ofstream(base) << kBase;
  s.out = (fs::path(base).parent_path() / "runs").string();
  fs::remove_all(s.out);
  s.file = (fs::path(base).parent_path() / "sweep.toml").string();
  std::ofstream(s.file) << sweep_text(s.out);
  return s;
}

}  // namespace

TEST(Sweep, SetCaseKeyWalksTablesAndArrays) {
  const std::string text = "[a]\nx = 1\n[[w]]\nv = 1\n[[w]]\nv = { q = [1, 2] }\n";
  const toml::table t = toml::parse(emdem::set_case_key(text, "w[1].v.q[0]", "\"5 mm\""));
  EXPECT_EQ(t["w"][1]["v"]["q"][0].value<std::string>().value_or(""), "5 mm");
  EXPECT_EQ(t["w"][1]["v"]["q"][1].value<long long>().value_or(0), 2);
  const toml::table u = toml::parse(emdem::set_case_key(text, "b.c", "3"));  // a new table
  EXPECT_EQ(u["b"]["c"].value<long long>().value_or(0), 3);
  EXPECT_EQ(u["a"]["x"].value<long long>().value_or(0), 1);
  EXPECT_THROW(emdem::set_case_key(text, "w[2].v", "1"), emdem::Error);    // no such entry
  EXPECT_THROW(emdem::set_case_key(text, "a.x.y", "1"), emdem::Error);     // x is not a table
  EXPECT_THROW(emdem::set_case_key(text, "w[x].v", "1"), emdem::Error);    // not an index
}

TEST(Sweep, SummaryMatchesFreeFallAndTheMembersSeries) {
  const SweepDir s = make_sweep("sweep_fall");
  const Result r = run("sweep " + s.file);
  ASSERT_EQ(r.code, 0) << r.out;
  const auto rows = read_csv(s.out + "/summary.csv");
  ASSERT_EQ(rows.size(), 3u);
  EXPECT_EQ(rows[2].at("run"), "g1");  // the repeated case ran once
  EXPECT_FALSE(fs::exists(s.out + "/g1-again"));
  const double m = 2500 * 4.0 / 3.0 * std::numbers::pi * 1e-9, T = 2e-3;
  for (int k = 0; k < 2; ++k) {
    const double g = k == 0 ? 9.81 : 19.62;
    EXPECT_EQ(rows[k].at("status"), "finished");
    // free fall: KE = m (g t)^2 / 2 exactly for velocity Verlet under constant gravity
    const double ke_final = std::stod(rows[k].at("kinetic_energy_J_final"));
    EXPECT_NEAR(ke_final, 0.5 * m * g * g * T * T, 1e-8 * ke_final);  // 9 digits written
    // mean and max over the window rows (t >= 1 ms) of the member's own series
    const auto series = read_series(s.out + "/" + rows[k].at("run") + "/series.csv");
    double sum = 0, mx = 0;
    int n = 0;
    for (const auto& row : series)
      if (row.at("time_s") >= 1e-3) sum += row.at("kinetic_energy_J"), mx = std::max(mx, row.at("kinetic_energy_J")), ++n;
    EXPECT_EQ(std::stoi(rows[k].at("rows")), n);
    EXPECT_NEAR(std::stod(rows[k].at("kinetic_energy_J_mean")), sum / n, 1e-8 * sum / n);
    EXPECT_NEAR(std::stod(rows[k].at("kinetic_energy_J_max")), mx, 1e-8 * mx);
  }
  EXPECT_EQ(rows[0].at("thesis_kinetic_energy_J"), "1e-06");
  EXPECT_EQ(rows[1].at("value"), "[0 0 -19.62 m/s^2]");
  const std::string svg = slurp(s.out + "/g.svg");
  EXPECT_NE(svg.find("<polyline"), std::string::npos);
  EXPECT_NE(svg.find("g1 thesis"), std::string::npos);
  // the repeated member first: the shared run keeps the folder that holds it, nothing reruns
  std::string text = slurp(s.file);
  const std::string again = "  { name = \"g1-again\", value = [0, 0, \"-9.81 m/s^2\"] },\n";
  text.erase(text.find(again), again.size());
  text.insert(text.find("  { name = \"g1\""), again);
  std::ofstream(s.file) << text;
  const Result re = run("sweep " + s.file);
  ASSERT_EQ(re.code, 0) << re.out;
  EXPECT_EQ(re.out.find("start"), std::string::npos) << re.out;
  EXPECT_EQ(read_csv(s.out + "/summary.csv")[0].at("run"), "g1");
}

TEST(Sweep, ResumesFromTheLastCheckpointWithTheSameSummary) {
  const SweepDir s = make_sweep("sweep_resume");
  ASSERT_EQ(run("sweep " + s.file).code, 0);
  const std::string first = slurp(s.out + "/summary.csv");
  // as if the sweep had been killed during g2 after its checkpoint at 1 ms
  fs::remove(s.out + "/g2/finished");
  for (const auto& e : fs::directory_iterator(s.out + "/g2")) {
    const std::string n = e.path().filename().string();
    if (n.rfind("checkpoint_", 0) == 0 && n > "checkpoint_000001000.bin") fs::remove(e.path());
  }
  const std::string g1_series = slurp(s.out + "/g1/series.csv");
  const Result r = run("sweep " + s.file);
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("resume g2"), std::string::npos) << r.out;
  EXPECT_EQ(r.out.find("g1 "), std::string::npos) << r.out;  // finished members are not run again
  EXPECT_EQ(slurp(s.out + "/g1/series.csv"), g1_series);
  EXPECT_EQ(slurp(s.out + "/summary.csv"), first);
}

// A member whose run fails is reported failed, by the sweep that ran it (and its exit status)
// and by any later reading of the folders (--summary-only, another sweep process); it is tried
// again by the next sweep.
TEST(Sweep, AFailedMemberStaysFailedUntilTriedAgain) {
  const SweepDir s = make_sweep("sweep_failed");
  std::string text = slurp(s.file);
  // falls out of the domain within its 2 ms: a lost particle stops the run
  text.insert(text.find("]\n", text.find("g1-again")), "  { name = \"g3\", value = [0, 0, \"-1e7 m/s^2\"] },\n");
  std::ofstream(s.file) << text;
  Result r = run("sweep " + s.file);
  EXPECT_NE(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("failed g3"), std::string::npos) << r.out;
  EXPECT_EQ(read_csv(s.out + "/summary.csv")[3].at("status"), "failed");
  EXPECT_TRUE(fs::exists(s.out + "/g3/failed"));
  r = run("sweep " + s.file + " --summary-only");
  EXPECT_EQ(read_csv(s.out + "/summary.csv")[3].at("status"), "failed") << r.out;
  EXPECT_EQ(read_csv(s.out + "/summary.csv")[0].at("status"), "finished");
  r = run("sweep " + s.file);  // tried again (and failing again), the finished ones not
  EXPECT_NE(r.out.find("start  g3"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("failed g3"), std::string::npos) << r.out;
  EXPECT_EQ(r.out.find("g1"), std::string::npos) << r.out;
}

// --only runs the named members' runs and leaves the others pending in the summary; a name no
// member has is an error that lists the members.
TEST(Sweep, OnlyRunsTheNamedMembers) {
  const SweepDir s = make_sweep("sweep_only");
  Result r = run("sweep " + s.file + " --only g2");
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("start  g2"), std::string::npos) << r.out;
  EXPECT_EQ(r.out.find("g1"), std::string::npos) << r.out;
  EXPECT_TRUE(fs::exists(s.out + "/g2/finished"));
  EXPECT_FALSE(fs::exists(s.out + "/g1/series.csv"));
  const auto rows = read_csv(s.out + "/summary.csv");
  ASSERT_EQ(rows.size(), 3u);
  EXPECT_EQ(rows[0].at("status"), "pending");
  EXPECT_EQ(rows[1].at("status"), "finished");
  // g1-again shares g1's run, so naming it runs g1's
  r = run("sweep " + s.file + " --only g1-again,g2");
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("start  g1"), std::string::npos) << r.out;
  EXPECT_EQ(r.out.find("g2 "), std::string::npos) << r.out;  // finished: not run again
  r = run("sweep " + s.file + " --only g3");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.out.find("--only g3: names no member"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("give one of g1, g2, g1-again"), std::string::npos) << r.out;
}

TEST(Sweep, RefusesAFolderOfAnotherCaseAndAKeyTheBaseLacks) {
  const SweepDir s = make_sweep("sweep_errors");
  ASSERT_EQ(run("sweep " + s.file + " --summary-only").code, 0);
  fs::create_directories(s.out + "/g1");
  std::ofstream(s.out + "/g1/case.toml") << "# another case\n";
  Result r = run("sweep " + s.file);
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.out.find("holds the run of another case"), std::string::npos) << r.out;
  std::string text = slurp(s.file);
  text.replace(text.find("simulation.gravity"), 18, "particles[3].radius");
  std::ofstream(s.file) << text;
  r = run("sweep " + s.file);
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.out.find("sweep.toml:"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("no entry 3 of 'particles'"), std::string::npos) << r.out;
}

// A member folder another process writes (held here by this test's claim on it): `emdem run`
// into it stops with an error naming the holder, and a sweep leaves that member to it, runs the

// A value the sweep file sets that the member's case does not accept (a wrong unit, a misspelt
// key) is reported at the line of the sweep file that sets it, with the case's own error.
TEST(Sweep, AnInvalidValueIsNamedAtTheSweepLineThatSetsIt) {
  const SweepDir s = make_sweep("sweep_bad_value");
  const std::string text = slurp(s.file);
  std::string unit = text;
  unit.replace(unit.find("\"-19.62 m/s^2\""), 14, "\"-19.62 m/s\"");  // g2's gravity in the wrong unit
  std::ofstream(s.file) << unit;
  Result r = run("sweep " + s.file + " --summary-only");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.out.find("sweep.toml:15: key 'sweep.families[0].members[1].value': sets simulation.gravity of member g2's case"),
            std::string::npos) << r.out;
  EXPECT_NE(r.out.find("but m s^-2 is expected"), std::string::npos) << r.out;  // the case's own error
  std::string key = text;
  key.replace(key.find("simulation.gravity"), 18, "simulation.gravty");
  std::ofstream(s.file) << key;
  r = run("sweep " + s.file + " --summary-only");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.out.find("sweep.toml:14: key 'sweep.families[0].members[0].value': sets simulation.gravty of member g1's case"),
            std::string::npos) << r.out;
  EXPECT_NE(r.out.find("did you mean 'gravity'"), std::string::npos) << r.out;
}

// A summary or plot column the members' series lack is refused before anything runs, at its
// line of the sweep file, with the columns there are.
TEST(Sweep, RefusesAColumnTheSeriesLacksBeforeRunning) {
  for (const std::string key : {"columns = [\"kinetic_energy_J\"]", "plot_y = \"kinetic_energy_J\"", "window_column = \"time_s\""}) {
    const SweepDir s = make_sweep("sweep_column");
    std::string text = slurp(s.file);
    const std::string bad = key.substr(0, key.find('=') + 1) + (key[0] == 'c' ? " [\"kinetic_energy\"]" : " \"time\"");
    text.replace(text.find(key), key.size(), bad);
    std::ofstream(s.file) << text;
    const Result r = run("sweep " + s.file);
    EXPECT_EQ(r.code, 2) << key;
    const std::string name = key.substr(0, key.find(' '));
    EXPECT_NE(r.out.find("sweep.toml:"), std::string::npos) << r.out;
    EXPECT_NE(r.out.find("'sweep." + name + "'"), std::string::npos) << r.out;
    EXPECT_NE(r.out.find("is not a column of member g1's series.csv"), std::string::npos) << r.out;
    EXPECT_NE(r.out.find("name one of time_s, step, kinetic_energy_J"), std::string::npos) << r.out;
    EXPECT_FALSE(fs::exists(s.out + "/g1/series.csv")) << key;  // nothing ran
  }
}
// rest and says so; once the folder is free the next sweep runs the member.
TEST(Sweep, LeavesAMemberAnotherProcessRunsAndRunRefusesItsFolder) {
  const SweepDir s = make_sweep("sweep_busy");
  const std::string g2 = s.out + "/g2";
  fs::create_directories(g2);
  {
    const emdem::FolderLock held(g2);
    const std::string pid = std::to_string(::getpid());
    const Result by_hand = run("run " + (fs::path(s.file).parent_path() / "base.toml").string() + " --out " + g2);
    EXPECT_NE(by_hand.code, 0);
    EXPECT_NE(by_hand.out.find("another emdem process (pid " + pid + ") writes this folder"), std::string::npos)
        << by_hand.out;
    EXPECT_FALSE(fs::exists(g2 + "/series.csv"));
    const Result r = run("sweep " + s.file);
    ASSERT_EQ(r.code, 0) << r.out;
    EXPECT_NE(r.out.find("busy   g2: process " + pid + " runs it"), std::string::npos) << r.out;
    const auto rows = read_csv(s.out + "/summary.csv");
    ASSERT_EQ(rows.size(), 3u);
    EXPECT_EQ(rows[0].at("status"), "finished");
    EXPECT_EQ(rows[1].at("status"), "running elsewhere");
    EXPECT_FALSE(fs::exists(g2 + "/series.csv"));
  }
  const Result r = run("sweep " + s.file);
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("start  g2"), std::string::npos) << r.out;
  EXPECT_EQ(read_csv(s.out + "/summary.csv")[1].at("status"), "finished");
}

// A member value that is a TOML float reads in the summary as written (0.99, not the 17-digit
// 0.98999999999999999 that names the same double).
TEST(Sweep, AFloatValueReadsAsWritten) {
  const SweepDir s = make_sweep("sweep_float");
  std::ofstream(s.file) << "[sweep]\nbase = \"base.toml\"\nout = \"" + s.out +
                               "\"\ncolumns = [\"kinetic_energy_J\"]\n\n[[sweep.families]]\nname = \"o\"\n"
                               "key = \"simulation.max_overlap\"\nmembers = [ { name = \"o1\", value = 0.99 } ]\n";
  const Result r = run("sweep " + s.file);
  ASSERT_EQ(r.code, 0) << r.out;
  const auto rows = read_csv(s.out + "/summary.csv");
  ASSERT_EQ(rows.size(), 1u);
  EXPECT_EQ(rows[0].at("value"), "0.99");
}

// `threads` gives every member that many OpenMP threads (a full-size member on the machine's
// cores), and the member's log says how many it ran on; without it each member runs on one.
// --jobs on the command line overrides a file's jobs without the file's key counting as unused.
TEST(Sweep, AMemberRunsOnTheThreadsTheFileGives) {
  const SweepDir s = make_sweep("sweep_threads");
  const std::string head = "[sweep]\nbase = \"base.toml\"\nout = \"" + s.out + "\"\ncolumns = [\"kinetic_energy_J\"]\n";
  const std::string family = "\n[[sweep.families]]\nname = \"t\"\nkey = \"simulation.seed\"\nmembers = [ { name = \"t1\", value = 5 } ]\n";
  std::ofstream(s.file) << head + "jobs = 1\nthreads = 2\n" + family;
  const Result r = run("sweep " + s.file + " --jobs 1");  // the file's jobs read, the command line's taken
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_NE(slurp(s.out + "/t1/log.txt").find(" s on 2 threads ("), std::string::npos) << slurp(s.out + "/t1/log.txt");
  fs::remove_all(s.out);
  std::ofstream(s.file) << head + family;
  ASSERT_EQ(run("sweep " + s.file).code, 0);
  EXPECT_NE(slurp(s.out + "/t1/log.txt").find(" s on 1 thread ("), std::string::npos) << slurp(s.out + "/t1/log.txt");
  std::ofstream(s.file) << head + "threads = 0\n" + family;
  const Result bad = run("sweep " + s.file);
  EXPECT_NE(bad.code, 0);
  EXPECT_NE(bad.out.find("threads"), std::string::npos) << bad.out;
}

// With from, every member starts from that state: a member of g1's case from g1's checkpoint at
// 1 ms goes on as g1 did (its rows from there on are g1's), and a from naming no file is an
// error naming the key.
TEST(Sweep, MembersStartFromTheStateFromNames) {
  const SweepDir s = make_sweep("sweep_from");
  ASSERT_EQ(run("sweep " + s.file + " --only g1").code, 0);
  const std::string state = s.out + "/g1/checkpoint_000001000.bin";
  ASSERT_TRUE(fs::exists(state));
  const std::string file = (fs::path(s.file).parent_path() / "from.toml").string();
  const std::string out = s.out + "_from";
  fs::remove_all(out);
  std::ofstream(file) << "[sweep]\nbase = \"base.toml\"\nout = \"" << out << "\"\nfrom = \"" << state
                      << "\"\ncolumns = [\"kinetic_energy_J\"]\n\n[[sweep.families]]\nname = \"g\"\n"
                         "key = \"simulation.gravity\"\nmembers = [{ name = \"g1\", value = [0, 0, \"-9.81 m/s^2\"] }]\n";
  const Result r = run("sweep " + file);
  ASSERT_EQ(r.code, 0) << r.out;
  const auto from = read_series(out + "/g1/series.csv"), whole = read_series(s.out + "/g1/series.csv");
  ASSERT_EQ(from.size(), 10u);  // the rows after 1 ms: 1.1 ms to 2 ms
  for (std::size_t k = 0; k < from.size(); ++k) EXPECT_EQ(from[k], whole[whole.size() - from.size() + k]) << "row " << k;
  // the same folder with another starting state is another run: refused, not resumed
  const std::string other = s.out + "/g1/checkpoint_000000500.bin";
  ASSERT_TRUE(fs::exists(other));
  std::ofstream(file) << "[sweep]\nbase = \"base.toml\"\nout = \"" << out << "\"\nfrom = \"" << other
                      << "\"\ncolumns = [\"kinetic_energy_J\"]\n\n[[sweep.families]]\nname = \"g\"\n"
                         "key = \"simulation.gravity\"\nmembers = [{ name = \"g1\", value = [0, 0, \"-9.81 m/s^2\"] }]\n";
  const Result moved = run("sweep " + file);
  EXPECT_EQ(moved.code, 2) << moved.out;
  EXPECT_NE(moved.out.find("from another starting state"), std::string::npos) << moved.out;
  EXPECT_NE(moved.out.find("checkpoint_000001000.bin"), std::string::npos) << moved.out;
  std::ofstream(file) << "[sweep]\nbase = \"base.toml\"\nout = \"" << out << "_none\"\nfrom = \"" << s.out
                      << "/nope.bin\"\ncolumns = [\"kinetic_energy_J\"]\n\n[[sweep.families]]\nname = \"g\"\n"
                         "key = \"simulation.gravity\"\nmembers = [{ name = \"g1\", value = [0, 0, \"-9.81 m/s^2\"] }]\n";
  const Result bad = run("sweep " + file);
  EXPECT_EQ(bad.code, 2);
  EXPECT_NE(bad.out.find("sweep.from"), std::string::npos) << bad.out;
  EXPECT_NE(bad.out.find("no checkpoint"), std::string::npos) << bad.out;
}
