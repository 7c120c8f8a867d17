// SPDX-License-Identifier: GPL-2.0-or-later
// Copyright (C) 2026 the sawtooth authors; see LICENSE
// The measurement's protocol on a hand-built sequence of states: which steps count, when the
// levels are taken, what each block and the summary say, worked out by hand.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "sawtooth_ref/json.h"
#include "sawtooth_ref/measurement.h"

using namespace sawtooth_ref;
using Eigen::Vector2d;

namespace {

// An empty directory of its own for each test.
std::string freshDirectory(const std::string &name)
{
  const std::filesystem::path dir =
      std::filesystem::path(::testing::TempDir()) / ("sawtooth_ref_measurement_" + name);
  std::filesystem::remove_all(dir);
  return dir.string();
}

// N = round(1/(f dt)) = 4 steps per cycle; cycle 1 discarded, then 2 blocks of 1 cycle (steps
// 5-8 and 9-12); three levels of dz = 1 above y0 = 0, in a box 10 wide.
Params protocol(const std::string &out)
{
  Params p;
  p.frequency = 0.5;
  p.dt = 0.5;
  p.cycles = 3;
  p.equilibrate = 1;
  p.blocks = 2;
  p.dz = 1.0;
  p.nlevels = 3;
  p.width = 10.0;
  p.out = out;
  return p;
}

// Three grains far apart in a box 10 wide, no base (valley line y0 = 0): only the measurement's
// view of the run matters here, the states are handed to it directly.
Simulation threeGrains()
{
  Scene scene;
  scene.box.length = 10.0;
  scene.box.yLow = -5.0;
  scene.box.yHigh = 50.0;
  for (int k = 0; k < 3; ++k)
    scene.grains.add(k + 1, Vector2d(1.0 + 3.0 * k, 1.5), Vector2d::Zero(), 0.0, 1.0, 1.0);
  ForceField ff;
  ff.gravity = 0.0;
  return Simulation(scene, ff, BaseMotion{0.0, 0.5, 4}, IntegratorSettings{0.5, 0.3, 0.5});
}

// The states at the end of steps 1-12. Levels are taken only from the states at the base
// minima that open the measured cycles, the ends of steps 4 and 8:
//   step 4: y = 0.5, 0.7, 1.5   -> grains 1, 2 in level 0, grain 3 in level 1
//   step 8: y = 1.2, 9.0, 0.2   -> grain 1 in level 1, grain 2 above the levels, grain 3 level 0
// at every other step all three sit in level 1 (a level taken at the wrong time shows). vx is 100
// in the discarded cycle (counting it shows).
struct State {
  double y[3];
  double vx[3];
};
const State states[12] = {
    {{1.5, 1.5, 1.5}, {100, 100, 100}},
    {{1.5, 1.5, 1.5}, {100, 100, 100}},
    {{1.5, 1.5, 1.5}, {100, 100, 100}},
    {{0.5, 0.7, 1.5}, {100, 100, 100}},
    // block 1: grain 1 sums 8, grain 2 12, grain 3 -4
    {{1.5, 1.5, 1.5}, {1, 3, -1}},
    {{1.5, 1.5, 1.5}, {2, 3, -1}},
    {{1.5, 1.5, 1.5}, {3, 3, -2}},
    {{1.2, 9.0, 0.2}, {2, 3, 0}},
    // block 2: grain 1 sums 4, grain 2 20, grain 3 8
    {{1.5, 1.5, 1.5}, {0, 5, 2}},
    {{1.5, 1.5, 1.5}, {1, 5, 2}},
    {{1.5, 1.5, 1.5}, {1, 5, 2}},
    {{1.5, 1.5, 1.5}, {2, 5, 2}},
};

void handOver(Measurement &measurement, Grains &grains, long step)
{
  const State &s = states[step - 1];
  for (int k = 0; k < 3; ++k) {
    grains.x[k].y() = s.y[k];
    grains.v[k].x() = s.vx[k];
  }
  measurement.endOfStep(step, grains);
}

Json readSummary(const std::string &dir)
{
  return Json::parse(std::ifstream(dir + "/summary.json"));
}

// The numbers of strata.dat's records, comments skipped.
std::vector<std::vector<double>> strataRows(const std::string &dir)
{
  std::ifstream in(dir + "/strata.dat");
  std::vector<std::vector<double>> rows;
  for (std::string line; std::getline(in, line);) {
    if (line.empty() || line[0] == '#') continue;
    std::istringstream fields(line);
    std::vector<double> row;
    for (double x; fields >> x;)
      row.push_back(x);
    rows.push_back(row);
  }
  return rows;
}

} // namespace

TEST(Measurement, BlocksOfAHandBuiltRun)
{
  const std::string dir = freshDirectory("blocks");
  const Params p = protocol(dir);
  ASSERT_EQ(p.stepsPerCycle(), 4);
  const Simulation sim = threeGrains();
  Grains grains = sim.grains();
  Measurement measurement(p);
  measurement.start(sim);
  EXPECT_EQ(readSummary(dir)["status"], "running");
  EXPECT_EQ(readSummary(dir)["blocks_done"], 0);

  for (long step = 1; step <= 8; ++step)
    handOver(measurement, grains, step);
  const Json afterOne = readSummary(dir);
  EXPECT_EQ(afterOne["blocks_done"], 1) << "a block's summary is written when it ends";
  EXPECT_EQ(afterOne["step"], 8);
  EXPECT_EQ(afterOne["status"], "running");

  for (long step = 9; step <= 12; ++step)
    handOver(measurement, grains, step);
  measurement.postRun(12);
  measurement.finish();

  // Block 1: level 0 holds grains 1 and 2 (sum 20 over 8 grain-steps), level 1 grain 3 (-4 over
  // 4), level 2 nobody; overall 16/12. Block 2: level 0 grain 3 (8/4), level 1 grain 1 (4/4),
  // grain 2 above (20 over 4 grain-steps); overall 32/12.
  const std::vector<std::vector<double>> rows = strataRows(dir);
  const std::vector<std::vector<double>> expectedRows = {
      {8, 3, 3},  {1, 0.5, 2, 2.5, 0.2}, {2, 1.5, 1, -1, 0.1}, {3, 2.5, 0, 0, 0},
      {12, 3, 2}, {1, 0.5, 1, 2, 0.1},   {2, 1.5, 1, 1, 0.1},  {3, 2.5, 0, 0, 0},
  };
  ASSERT_EQ(rows.size(), expectedRows.size());
  for (std::size_t r = 0; r < rows.size(); ++r) {
    ASSERT_EQ(rows[r].size(), expectedRows[r].size()) << "record line " << r;
    for (std::size_t c = 0; c < rows[r].size(); ++c)
      EXPECT_NEAR(rows[r][c], expectedRows[r][c], 1e-11) << "record line " << r << ", column " << c;
  }

  const Json summary = readSummary(dir);
  EXPECT_EQ(summary["status"], "finished");
  EXPECT_EQ(summary["finished"], true);
  EXPECT_EQ(summary["blocks_done"], 2);
  EXPECT_EQ(summary["steps_done"], 12);
  EXPECT_EQ(summary["steps_per_cycle"], 4);
  EXPECT_EQ(summary["grains"], 3);
  EXPECT_EQ(summary["first_step"], 0);
  EXPECT_EQ(summary["step"], 12);
  // the block values 4/3 and 8/3: mean 2, standard error |8/3 - 4/3| / 2
  const Json &overall = summary["overall"];
  ASSERT_EQ(overall["block_values"].size(), 2u);
  EXPECT_NEAR(overall["block_values"][0].get<double>(), 4.0 / 3.0, 1e-15);
  EXPECT_NEAR(overall["block_values"][1].get<double>(), 8.0 / 3.0, 1e-15);
  EXPECT_NEAR(overall["v"].get<double>(), 2.0, 1e-15);
  EXPECT_NEAR(overall["err"].get<double>(), 2.0 / 3.0, 1e-15);
  // level 0: v 2.5 and 2 (mean 2.25, error 0.25), Ncount 2 and 1; level 1: v -1 and 1 (mean
  // 0, error 1), Ncount 1 and 1; level 2 never occupied
  const Json &levels = summary["levels"];
  ASSERT_EQ(levels.size(), 3u);
  EXPECT_NEAR(levels[0]["v"].get<double>(), 2.25, 1e-15);
  EXPECT_NEAR(levels[0]["err"].get<double>(), 0.25, 1e-15);
  EXPECT_NEAR(levels[0]["count"].get<double>(), 1.5, 1e-15);
  EXPECT_NEAR(levels[0]["density"].get<double>(), 0.15, 1e-15);
  EXPECT_NEAR(levels[0]["z"].get<double>(), 0.5, 1e-15);
  EXPECT_EQ(levels[0]["blocks_used"], 2);
  EXPECT_NEAR(levels[1]["v"].get<double>(), 0.0, 1e-15);
  EXPECT_NEAR(levels[1]["err"].get<double>(), 1.0, 1e-15);
  EXPECT_NEAR(levels[1]["count"].get<double>(), 1.0, 1e-15);
  EXPECT_TRUE(levels[2]["v"].is_null()) << "a level never occupied has no velocity";
  EXPECT_TRUE(levels[2]["err"].is_null());
  EXPECT_EQ(levels[2]["blocks_used"], 0);
  EXPECT_EQ(summary["levels_used"], 2);
  EXPECT_NEAR(summary["above_fraction"].get<double>(), 4.0 / 24.0, 1e-15)
      << "grain 2's 4 grain-steps above the levels, of 24";
}

TEST(Measurement, AFirstCycleThatIsMeasuredTakesItsLevelsAtTheStart)
{
  const std::string dir = freshDirectory("no_equilibration");
  Params p = protocol(dir);
  p.cycles = 1;
  p.equilibrate = 0;
  p.blocks = 1;
  const Simulation sim = threeGrains(); // every grain at y = 1.5: level 1
  Grains grains = sim.grains();
  Measurement measurement(p);
  measurement.start(sim);
  for (long step = 1; step <= 4; ++step) {
    for (int k = 0; k < 3; ++k) {
      grains.x[k].y() = 0.5; // level 0 from step 1 on: too late to count
      grains.v[k].x() = step;
    }
    measurement.endOfStep(step, grains);
  }
  const std::vector<std::vector<double>> rows = strataRows(dir);
  ASSERT_EQ(rows.size(), 4u);
  EXPECT_NEAR(rows[1][2], 0.0, 1e-15) << "level 0 empty";
  EXPECT_NEAR(rows[2][2], 3.0, 1e-15) << "all three grains in level 1";
  EXPECT_NEAR(rows[2][3], 2.5, 1e-15) << "vx = 1, 2, 3, 4";
}

TEST(Measurement, AStoppedRunSaysSoWithItsTagAndKeepsItsBlocks)
{
  const std::string dir = freshDirectory("stopped");
  const Params p = protocol(dir);
  const Simulation sim = threeGrains();
  Grains grains = sim.grains();
  Measurement measurement(p);
  measurement.start(sim);
  for (long step = 1; step <= 10; ++step)
    handOver(measurement, grains, step);
  measurement.stopped(10, "step_limit", "grains 1 and 2 too fast");
  const Json summary = readSummary(dir);
  EXPECT_EQ(summary["status"], "stopped");
  EXPECT_EQ(summary["finished"], false);
  EXPECT_EQ(summary["stop"]["tag"], "step_limit");
  EXPECT_EQ(summary["stop"]["message"], "grains 1 and 2 too fast");
  EXPECT_EQ(summary["step"], 10);
  EXPECT_EQ(summary["blocks_done"], 1);
  EXPECT_NEAR(summary["overall"]["v"].get<double>(), 4.0 / 3.0, 1e-15);
  EXPECT_TRUE(summary["overall"]["err"].is_null()) << "one block gives no error estimate";
}

TEST(Measurement, AnEarlierRunsSummaryGoesAtOnceAndAPlainRunWritesNothing)
{
  const std::string dir = freshDirectory("earlier");
  std::filesystem::create_directories(dir);
  std::ofstream(dir + "/summary.json") << "{\"status\": \"finished\"}\n";
  const Params p = protocol(dir);
  Measurement measurement(p);
  EXPECT_FALSE(std::filesystem::exists(dir + "/summary.json")) << "removed before the run can fail";

  const std::string plainDir = freshDirectory("plain");
  Params plain = protocol(plainDir);
  plain.steps = 12; // --steps alone: a plain run, nothing measured
  const Simulation sim = threeGrains();
  Grains grains = sim.grains();
  Measurement none(plain);
  none.start(sim);
  for (long step = 1; step <= 12; ++step)
    handOver(none, grains, step);
  none.postRun(12);
  none.finish();
  EXPECT_FALSE(std::filesystem::exists(plainDir)) << "a plain run writes no measurement files";
}
