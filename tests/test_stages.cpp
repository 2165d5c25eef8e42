// Stages: a sphere between a fixed base and a top plate that approaches at a set speed, is
// servo-loaded to a force until the load is steady, turns about the vertical axis while the
// servo holds the load, and lifts off until the load is gone. Each stage must end at the
// first check at which its condition holds, the run must end with the last stage, and a
// restart from a checkpoint in the middle of a stage must end bit-identically.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include <fmt/format.h>

#include "emdem/io/output.hpp"
#include "emdem/scenario/runner.hpp"
#include "helpers.hpp"

using namespace emdem;
namespace fs = std::filesystem;

namespace {

const char* kCase = R"(
[simulation]
duration = "20 ms"
dt = "2e-7 s"
gravity = [0, 0, 0]
stage_check_interval = "20 us"

[domain]
min = ["-5 mm", "-5 mm", "-1 mm"]
max = ["5 mm", "5 mm", "5 mm"]

[[materials]]
name = "steel"
youngs_modulus = "2e11 Pa"
poisson_ratio = 0.3
density = "7850 kg/m^3"

[[interactions]]
materials = ["steel", "steel"]
restitution = 0.5
friction = 0.5

[[particles]]
source = "list"
material = "steel"
positions = [[0, 0, "1 mm"]]
radius = "1 mm"

[[walls]]
name = "base"
type = "plane"
material = "steel"
point = [0, 0, 0]
normal = [0, 0, 1]

[[walls]]
name = "top"
type = "plane"
material = "steel"
point = [0, 0, "2.5 mm"]
normal = [0, 0, -1]

[[stages]]
name = "approach"
walls = [{ wall = "top", type = "velocity", velocity = [0, 0, "-0.5 m/s"] }]
until = { wall = "top", force = "1 N" }

[[stages]]
name = "load"
walls = [{ wall = "top", type = "servo", target_force = "10 N", gain = 0.002, max_speed = "0.05 m/s" }]
until = { wall = "top", steady = 0.01, window = "0.2 ms" }

[[stages]]
name = "turn"
walls = [{ wall = "top", type = "servo", target_force = "10 N", gain = 0.002, max_speed = "0.05 m/s", angular_velocity = "10 rad/s" }]
until = { wall = "top", rotation = "0.01 rad" }

[[stages]]
name = "lift"
walls = [{ wall = "top", type = "velocity", velocity = [0, 0, "0.1 m/s"] }]
until = { column = "top_fz_N", at_most = 0.0 }

[output]
series_interval = "20 us"
vtk_interval = 0
checkpoint_interval = "0.5 ms"
)";


struct StagedRun {
  RunSummary sum;
  Case c;
  std::vector<std::map<std::string, double>> rows;
};

StagedRun run_fresh(const std::string& dir) {
  StagedRun r{{}, test::make_case(kCase, "stages.toml"), {}};
  fs::remove_all(dir);
  RunOptions opt;
  opt.out_dir = dir;
  opt.progress = false;
  opt.threads = 1;
  r.sum = run_case(r.c, opt);
  r.rows = test::read_series(dir + "/series.csv");
  return r;
}

}  // namespace

TEST(Stages, EachStageEndsAtTheFirstCheckItsConditionHolds) {
  const StagedRun r = run_fresh((fs::temp_directory_path() / "emdem_tests" / "stages_full").string());
  const auto& rows = r.rows;
  ASSERT_GT(rows.size(), 20u);
  // the run ended with the last stage, before the case's duration
  EXPECT_TRUE(r.c.stages.finished());
  EXPECT_LT(r.sum.steps, r.c.steps);
  // rows are the checks: the last row of a stage is the one its condition first held on
  std::map<int, std::vector<std::size_t>> by_stage;
  for (std::size_t k = 0; k < rows.size(); ++k) by_stage[static_cast<int>(rows[k].at("stage"))].push_back(k);
  ASSERT_EQ(by_stage.size(), 4u);
  auto load = [&](std::size_t k) { return rows[k].at("top_fz_N"); };
  // approach: the plate moves at 0.5 m/s and touches the sphere after 0.5 mm (1 ms); it ends
  // on the first row with a load of 1 N or more
  const auto& a = by_stage[0];
  for (std::size_t k = 0; k + 1 < a.size(); ++k) EXPECT_LT(load(a[k]), 1.0) << "row " << a[k];
  EXPECT_GE(load(a.back()), 1.0);
  EXPECT_GE(rows[a.back()].at("time_s"), 1e-3 - 1e-12);
  EXPECT_NEAR(rows[a.back()].at("top_dz_m"), -0.5 * rows[a.back()].at("time_s"), 1e-12);
  // load: ends when the load has stayed within 1 % over 0.2 ms (11 checks) and is at 10 N
  const auto& l = by_stage[1];
  ASSERT_GE(l.size(), 11u);
  for (std::size_t k = l.size() - 11; k < l.size(); ++k) EXPECT_NEAR(load(l[k]), 10.0, 0.1) << "row " << l[k];
  // turn: the servo holds 10 N while the plate turns at 10 rad/s; 0.01 rad takes 1 ms (50 checks)
  const auto& t = by_stage[2];
  EXPECT_EQ(t.size(), 50u);
  for (std::size_t k : t) EXPECT_NEAR(load(k), 10.0, 0.2) << "row " << k;
  const Wall& top = r.c.world.walls[1];
  EXPECT_NEAR(top.angle, 10.0 * (rows[t.back()].at("time_s") - rows[l.back()].at("time_s")), 1e-12);
  EXPECT_GE(top.angle, 0.01 - 1e-12);
  // lift: ends on the first row without load, the run's last
  const auto& u = by_stage[3];
  for (std::size_t k = 0; k + 1 < u.size(); ++k) EXPECT_GT(load(u[k]), 0.0) << "row " << u[k];
  EXPECT_EQ(load(u.back()), 0.0);
  EXPECT_EQ(u.back(), rows.size() - 1);
}

TEST(Stages, RestartInsideAStageIsBitIdentical) {
  const std::string base = (fs::temp_directory_path() / "emdem_tests").string();
  const StagedRun full = run_fresh(base + "/stages_ref");
  std::vector<fs::path> cks;
  for (const auto& e : fs::directory_iterator(base + "/stages_ref"))
    if (e.path().extension() == ".bin" && e.path().filename().string().rfind("checkpoint_", 0) == 0) cks.push_back(e.path());
  std::sort(cks.begin(), cks.end());
  ASSERT_GE(cks.size(), 4u);
  const fs::path last = cks.back();
  // every checkpoint but the last lies inside a stage (the load stage's window holds samples)
  for (std::size_t k = 0; k + 1 < cks.size(); ++k) {
    const std::string dir = base + "/stages_restart";
    fs::remove_all(dir);
    fs::create_directories(dir);
    for (const auto& e : fs::directory_iterator(base + "/stages_ref"))
      if (e.path().filename() == "series.csv") fs::copy_file(e.path(), dir + "/series.csv");
    RunOptions opt;
    opt.out_dir = dir;
    opt.progress = false;
    opt.threads = 1;
    restart_run(cks[k].string(), opt);
    EXPECT_TRUE(test::slurp(dir + "/series.csv") == test::slurp(base + "/stages_ref/series.csv")) << "from " << cks[k];
    EXPECT_TRUE(test::slurp(dir + "/" + last.filename().string()) == test::slurp(last.string())) << "from " << cks[k];
  }
}

// A case run from the checkpoint where the turn begins, with the turn and the lift as its own
// stages, continues the run that wrote the checkpoint: every series row from there on is the
// full run's, bit for bit, but for the stage index (two stages fewer before it).
TEST(Stages, ACaseRunFromAStageCheckpointContinuesTheRunThatWroteIt) {
  const std::string base = (fs::temp_directory_path() / "emdem_tests").string();
  const StagedRun full = run_fresh(base + "/stages_from_ref");
  std::int64_t turn_begins = -1;  // the step of the load stage's last row: the turn's checkpoint
  for (const auto& r : full.rows)
    if (r.at("stage") == 1) turn_begins = static_cast<std::int64_t>(r.at("step"));
  // the checkpoint there has the stage's name as well
  const std::string ckpt = stage_checkpoint_path(base + "/stages_from_ref", 2, "turn");
  ASSERT_TRUE(fs::exists(ckpt)) << ckpt;
  EXPECT_EQ(ckpt, base + "/stages_from_ref/stage2_turn.bin");
  EXPECT_TRUE(test::slurp(ckpt) == test::slurp(checkpoint_path(base + "/stages_from_ref", turn_begins)));
  for (const char* other : {"stage1_load.bin", "stage3_lift.bin"}) EXPECT_TRUE(fs::exists(base + "/stages_from_ref/" + other)) << other;
  std::string text = kCase;
  text.erase(text.find("[[stages]]\nname = \"approach\""), text.find("[[stages]]\nname = \"turn\"") - text.find("[[stages]]\nname = \"approach\""));
  Case c = test::make_case(text, "stages_from.toml");
  ASSERT_EQ(c.stages.size(), 2u);
  const std::string dir = base + "/stages_from";
  fs::remove_all(dir);
  RunOptions opt;
  opt.out_dir = dir;
  opt.progress = false;
  opt.threads = 1;
  run_from_state(c, ckpt, opt);
  const auto rows = test::read_series(dir + "/series.csv");
  std::map<double, const std::map<std::string, double>*> by_step;
  for (const auto& r : full.rows) by_step[r.at("step")] = &r;
  ASSERT_GT(rows.size(), 50u);
  EXPECT_GT(rows.front().at("step"), static_cast<double>(turn_begins));  // the first row after the state
  EXPECT_LE(rows.front().at("step"), turn_begins + 100.0);               // a series interval on
  EXPECT_EQ(rows.back().at("step"), full.rows.back().at("step"));
  for (std::size_t k = 0; k < rows.size(); ++k) {
    ASSERT_TRUE(by_step.count(rows[k].at("step"))) << "row " << k;
    const auto& f = *by_step[rows[k].at("step")];
    for (const auto& [name, v] : rows[k]) {
      if (name == "stage") {
        EXPECT_EQ(v, f.at("stage") - 2) << "row " << k;
      } else {
        EXPECT_EQ(v, f.at(name)) << name << " at row " << k;
      }
    }
  }
}

// A state is refused by a case whose materials or walls are not the ones it was written with,
// or whose time step is above the Rayleigh step of the state's particles.
TEST(Stages, AStateIsRefusedByACaseItDoesNotFit) {
  const std::string base = (fs::temp_directory_path() / "emdem_tests").string();
  run_fresh(base + "/stages_fit_ref");
  const std::string ckpt = latest_checkpoint(base + "/stages_fit_ref");
  auto error_of = [&](const std::string& text) {
    Case c = test::make_case(text, "stages_fit.toml");
    RunOptions opt;
    opt.out_dir = base + "/stages_fit";
    opt.progress = false;
    opt.threads = 1;
    try {
      run_from_state(c, ckpt, opt);
    } catch (const Error& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  const auto with = [&](const std::string& from, const std::string& to) {
    std::string s = kCase;
    s.replace(s.find(from), from.size(), to);
    return s;
  };
  std::string e = error_of([&] {
    std::string s = kCase;
    for (std::size_t at; (at = s.find("\"steel\"")) != std::string::npos;) s.replace(at, 7, "\"iron\"");
    return s;
  }());
  EXPECT_NE(e.find("materials (steel) are not"), std::string::npos) << e;
  EXPECT_NE(e.find("same [[materials]]"), std::string::npos) << e;
  e = error_of([&] {
    std::string s = kCase;
    for (std::size_t at; (at = s.find("\"top\"")) != std::string::npos;) s.replace(at, 5, "\"lid\"");
    s.replace(s.find("top_fz_N"), 8, "lid_fz_N");
    return s;
  }());
  EXPECT_NE(e.find("walls (base, top) are not"), std::string::npos) << e;
  // no particles of its own (so its dt passes when it is read), a dt above the state's sphere's
  std::string s = with("dt = \"2e-7 s\"", "dt = \"5e-5 s\"");
  s.erase(s.find("[[particles]]"), s.find("[[walls]]") - s.find("[[particles]]"));
  e = error_of(s);
  // a case of two spheres runs the state's one, and counts none lost
  {
    std::string ok = kCase;
    ok.replace(ok.find("positions = [[0, 0, \"1 mm\"]]"), 28, "positions = [[0, 0, \"1 mm\"], [\"3 mm\", 0, \"1 mm\"]]");
    Case c = test::make_case(ok, "stages_fit_ok.toml");
    ASSERT_EQ(c.world.p.size(), 2u);
    RunOptions opt;
    opt.out_dir = base + "/stages_fit_ok";
    fs::remove_all(opt.out_dir);
    opt.progress = false;
    opt.threads = 1;
    run_from_state(c, checkpoint_path(base + "/stages_fit_ref", 2500), opt);
    EXPECT_EQ(c.world.p.size(), 1u);
    for (const auto& r : test::read_series(opt.out_dir + "/series.csv")) EXPECT_EQ(r.at("lost_particles"), 0.0);
  }
  EXPECT_NE(e.find("simulation.dt"), std::string::npos) << e;
  EXPECT_NE(e.find("Rayleigh step"), std::string::npos) << e;
}

TEST(Stages, BadStagesAreErrorsNamingTheKey) {
  auto error_of = [](const std::string& text) {
    try {
      test::make_case(text, "bad_stages.toml");
    } catch (const Error& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  std::string c = kCase;
  const auto with = [&](const std::string& from, const std::string& to) {
    std::string s = c;
    s.replace(s.find(from), from.size(), to);
    return s;
  };
  std::string e = error_of(with("until = { wall = \"top\", force = \"1 N\" }", "until = { wall = \"lid\", force = \"1 N\" }"));
  EXPECT_NE(e.find("stages[0].until.wall"), std::string::npos) << e;
  EXPECT_NE(e.find("names no wall"), std::string::npos) << e;
  e = error_of(with("until = { wall = \"top\", force = \"1 N\" }", "until = { wall = \"top\", force = \"1 m\" }"));
  EXPECT_NE(e.find("stages[0].until.force"), std::string::npos) << e;
  e = error_of(with("until = { wall = \"top\", force = \"1 N\" }", "until = { wall = \"top\", force = \"1 N\", time = \"1 ms\" }"));
  EXPECT_NE(e.find("exactly one of"), std::string::npos) << e;
  e = error_of(with("window = \"0.2 ms\"", "window = \"20 us\""));
  EXPECT_NE(e.find("shorter than two checks"), std::string::npos) << e;
  e = error_of(with("velocity = [0, 0, \"0.1 m/s\"] }", "velocity = [0, 0, \"0.1 m/s\"], speed = 1 }"));
  EXPECT_NE(e.find("stages[3].walls[0].speed"), std::string::npos) << e;
  // a column condition on a column the series does not have fails when the case is read
  e = error_of(with("column = \"top_fz_N\"", "column = \"top_fz\""));
  EXPECT_NE(e.find("stages[3].until.column"), std::string::npos) << e;
  EXPECT_NE(e.find("is not a column"), std::string::npos) << e;
}

// A snapshot due at the step a stage ends is written like any other (every row has one here).
TEST(Stages, SnapshotsAtStageEnds) {
  std::string c = kCase;
  c.replace(c.find("vtk_interval = 0"), 16, "vtk_interval = \"20 us\"");
  Case cs = test::make_case(c, "stages_vtk.toml");
  RunOptions opt = test::quiet_run("stages_vtk");
  const std::string dir = opt.out_dir;
  run_case(cs, opt);
  const auto rows = test::read_series(dir + "/series.csv");
  ASSERT_GT(rows.size(), 20u);
  int ends = 0;
  for (std::size_t k = 0; k < rows.size(); ++k) {
    char name[64];
    std::snprintf(name, sizeof name, "/particles_%09lld.vtp", static_cast<long long>(rows[k].at("step")));
    EXPECT_TRUE(fs::exists(dir + name)) << name;
    if (k + 1 < rows.size() && rows[k + 1].at("stage") != rows[k].at("stage")) ++ends;
  }
  EXPECT_EQ(ends, 3);
}

// A stage that cannot end (an unreachable load) and gives up after 0.2 ms stops the run with an
// error naming it, and leaves the series and a checkpoint at the step it gave up.
TEST(Stages, AStageThatGivesUpStopsTheRunKeepingItsState) {
  std::string c = kCase;
  c.replace(c.find("until = { wall = \"top\", force = \"1 N\" }"), 39,
            "until = { wall = \"top\", force = \"1e9 N\" }\ngive_up_after = \"0.2 ms\"");
  Case cs = test::make_case(c, "stages_give_up.toml");
  RunOptions opt = test::quiet_run("stages_give_up");
  const std::string dir = opt.out_dir;
  try {
    run_case(cs, opt);
    FAIL() << "the run should have stopped";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("stage 'approach' did not end within 0.0002 s"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("stages[0].give_up_after"), std::string::npos) << e.what();
  }
  const auto rows = test::read_series(dir + "/series.csv");
  ASSERT_FALSE(rows.empty());
  EXPECT_GE(rows.back().at("time_s"), 2e-4 - 1e-12);
  EXPECT_LT(rows.back().at("time_s"), 2e-4 + 2 * cs.stages.check_every() * cs.world.dt);
  char name[64];
  std::snprintf(name, sizeof name, "/checkpoint_%09lld.bin", static_cast<long long>(rows.back().at("step")));
  EXPECT_TRUE(fs::exists(dir + name)) << name;
}

// [output] snapshots_at: a snapshot at the first row of the turn stage (its first value, time 0,
// is passed at once) and at the first rows whose time reaches the later values
// (two of them within one row share its snapshot; one is never reached); the record lists
// each value with its row, and a restart from inside the turn gives the same record.
TEST(Stages, SnapshotsAtValuesOfAColumn) {
  const std::string base = (fs::temp_directory_path() / "emdem_tests").string();
  const StagedRun full = run_fresh(base + "/stages_at_probe");  // where the turn begins
  std::size_t turn0 = 0;
  while (full.rows[turn0].at("stage") < 2) ++turn0;
  const double t0 = full.rows[turn0].at("time_s");
  const double t1 = t0 + 0.31e-3, t2 = t1 + 1e-6;  // rows every 20 us: t1 and t2 fall between the same two
  std::string c = kCase;
  c.replace(c.find("checkpoint_interval"), 0,
            fmt::format("snapshots_at = {{ column = \"time_s\", values = [0, {:.9g}, {:.9g}, 9], stage = \"turn\" }}\n", t1, t2));
  const std::string dir = base + "/stages_at";
  fs::remove_all(dir);
  Case cs = test::make_case(c, "stages_at.toml");
  RunOptions opt;
  opt.out_dir = dir;
  opt.progress = false;
  opt.threads = 1;
  run_case(cs, opt);
  const auto rows = test::read_series(dir + "/series.csv");
  const auto at = test::read_series(dir + "/snapshots_at.csv");
  ASSERT_EQ(at.size(), 3u);
  std::size_t k1 = turn0;
  while (rows[k1].at("time_s") < t1) ++k1;
  const double want[3] = {rows[turn0].at("step"), rows[k1].at("step"), rows[k1].at("step")};
  for (int k = 0; k < 3; ++k) {
    EXPECT_EQ(at[k].at("step"), want[k]) << "value " << k;
    char name[64];
    std::snprintf(name, sizeof name, "/particles_%09lld.vtp", static_cast<long long>(want[k]));
    EXPECT_TRUE(fs::exists(dir + name)) << name;
  }
  EXPECT_EQ(at[1].at("value"), t1);
  EXPECT_GE(at[1].at("time_s"), t1);
  // restarted from the checkpoint after the first snapshot and before the second
  std::vector<fs::path> cks;
  for (const auto& e : fs::directory_iterator(dir))
    if (e.path().extension() == ".bin" && e.path().filename().string().rfind("checkpoint_", 0) == 0) cks.push_back(e.path());
  std::sort(cks.begin(), cks.end());
  fs::path mid;
  for (const auto& p : cks) {
    const double st = std::atof(p.stem().string().substr(11).c_str());
    if (st >= want[0] && st < want[1]) mid = p;
  }
  ASSERT_FALSE(mid.empty()) << "no checkpoint between the snapshots";
  const std::string dir2 = base + "/stages_at_restart";
  fs::remove_all(dir2);
  fs::create_directories(dir2);
  for (const char* f : {"series.csv", "snapshots_at.csv"}) fs::copy_file(dir + "/" + f, dir2 + "/" + f);
  opt.out_dir = dir2;
  restart_run(mid.string(), opt);
  EXPECT_EQ(test::slurp(dir2 + "/snapshots_at.csv"), test::slurp(dir + "/snapshots_at.csv"));
  // a column the series does not have, values out of order, an unknown stage: errors naming the key
  auto error_of = [&](const std::string& from, const std::string& to) {
    std::string s = c;
    s.replace(s.find(from), from.size(), to);
    try {
      test::make_case(s, "bad_at.toml");
    } catch (const Error& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  std::string e = error_of("column = \"time_s\"", "column = \"time\"");
  EXPECT_NE(e.find("output.snapshots_at.column"), std::string::npos) << e;
  e = error_of("values = [0,", "values = [1, 0,");
  EXPECT_NE(e.find("ascending"), std::string::npos) << e;
  e = error_of("stage = \"turn\"", "stage = \"twist\"");
  EXPECT_NE(e.find("no stage is named"), std::string::npos) << e;
}

// A checkpoint whose checksum is right but whose state does not fit together (a file made by
// hand, or by another build) is refused before the stepper uses it: a listed pair that names a
// particle slot beyond the particles, a wall contact naming a wall the case does not have.
TEST(Stages, InconsistentCheckpointStateIsRefused) {
  const std::string base = (fs::temp_directory_path() / "emdem_tests").string();
  const StagedRun full = run_fresh(base + "/stages_inconsistent");
  std::vector<fs::path> cks;
  for (const auto& e : fs::directory_iterator(base + "/stages_inconsistent"))
    if (e.path().extension() == ".bin" && e.path().filename().string().rfind("checkpoint_", 0) == 0) cks.push_back(e.path());
  std::sort(cks.begin(), cks.end());
  ASSERT_FALSE(cks.empty());
  auto refused = [&](auto spoil, const std::string& needle) {
    Case c = read_checkpoint_case(cks.front().string());
    Stepper s(c.world);
    read_checkpoint_state(cks.front().string(), c, s);
    spoil(s);
    const std::string bad = base + "/stages_inconsistent.bin";
    write_checkpoint(bad, c, s);
    try {
      Case c2 = read_checkpoint_case(bad);
      Stepper s2(c2.world);
      read_checkpoint_state(bad, c2, s2);
      ADD_FAILURE() << "read without an error (" << needle << ")";
    } catch (const Error& e) {
      EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
    }
  };
  refused([](Stepper& s) { s.pairs.j.push_back(1000000), s.pairs.spring.push_back({}), ++s.pairs.row.back(); },
          "names particle slot 1000000");
  refused([](Stepper& s) { s.wc.wall.push_back(7), s.wc.tri.push_back(-1), s.wc.spring.push_back({}), ++s.wc.row.back(); },
          "names wall 7");
}
