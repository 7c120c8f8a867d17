// SPDX-License-Identifier: GPL-2.0-or-later
// Copyright (C) 2026 the sawtooth authors; see LICENSE
// The measurement's protocol on a hand-built sequence of states: which steps count, when the
// levels are taken, what each block, each cycle of the series and the summary say, worked out
// by hand; the heartbeat and the control file.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <optional>
#include <sstream>
#include <string>
#include <unistd.h>
#include <utility>
#include <vector>

#include "sawtooth_ref/json.h"
#include "sawtooth_ref/measurement.h"

using namespace sawtooth_ref;
using Eigen::Vector2d;

namespace {

// An empty directory of its own for each test (in a run, the output directory's lock makes it).
std::string freshDirectory(const std::string &name)
{
  const std::filesystem::path dir =
      std::filesystem::path(::testing::TempDir()) / ("sawtooth_ref_measurement_" + name);
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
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

TEST(Measurement, APlainRunWritesNothing)
{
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
  EXPECT_TRUE(std::filesystem::is_empty(plainDir)) << "a plain run writes no measurement files";
}

namespace {

// series.npy read by the format's definition (NumPy's .npy version 1.0): the header's shape,
// then the little-endian doubles.
struct Npy {
  std::string header;
  std::size_t rows = 0, columns = 0;
  std::vector<double> values;
  double at(std::size_t row, std::size_t column) const { return values[row * columns + column]; }
};

Npy readNpy(const std::string &path)
{
  std::ifstream in(path, std::ios::binary);
  const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  Npy npy;
  EXPECT_EQ(bytes.substr(0, 8), std::string("\x93NUMPY\x01\x00", 8));
  const std::size_t length = static_cast<unsigned char>(bytes[8]) +
                             256 * static_cast<std::size_t>(static_cast<unsigned char>(bytes[9]));
  npy.header = bytes.substr(10, length);
  EXPECT_EQ((10 + length) % 64, 0u) << "the data start aligned";
  const std::size_t shape = npy.header.find("'shape': (");
  std::sscanf(npy.header.c_str() + shape, "'shape': (%zu, %zu)", &npy.rows, &npy.columns);
  for (std::size_t k = 10 + length; k + 8 <= bytes.size(); k += 8) {
    std::uint64_t bits = 0;
    for (int b = 7; b >= 0; --b)
      bits = (bits << 8) | static_cast<unsigned char>(bytes[k + b]);
    double x;
    std::memcpy(&x, &bits, sizeof x);
    npy.values.push_back(x);
  }
  EXPECT_EQ(npy.values.size(), npy.rows * npy.columns);
  return npy;
}

} // namespace

TEST(Measurement, TheSeriesHoldsEveryCycleFromStepZero)
{
  const std::string dir = freshDirectory("series");
  const Params p = protocol(dir);
  const Simulation sim = threeGrains();
  Grains grains = sim.grains();
  Measurement measurement(p);
  measurement.start(sim);
  EXPECT_EQ(readNpy(dir + "/series.npy").rows, 0u) << "written at the start, with no cycle";
  for (long step = 1; step <= 4; ++step)
    handOver(measurement, grains, step);
  EXPECT_EQ(readNpy(dir + "/series.npy").rows, 1u) << "written at the end of the equilibration";
  for (long step = 5; step <= 12; ++step)
    handOver(measurement, grains, step);
  measurement.postRun(12);
  measurement.finish();

  const Npy series = readNpy(dir + "/series.npy");
  EXPECT_NE(series.header.find("'descr': '<f8', 'fortran_order': False"), std::string::npos)
      << series.header;
  ASSERT_EQ(series.rows, 3u);
  // sum_vx, count, (sum_vx_l, count_l) for l = 0, 1, 2, count_above. Cycle 0 (steps 1-4)
  // counts with the levels of the initial state (all three grains at y = 1.5: level 1) and vx
  // = 100; cycles 1 and 2 are the blocks above, grain by grain.
  const std::vector<std::vector<double>> expected = {
      {1200, 12, 0, 0, 1200, 12, 0, 0, 0},
      {16, 12, 20, 8, -4, 4, 0, 0, 0},
      {32, 12, 8, 4, 4, 4, 0, 0, 4},
  };
  ASSERT_EQ(series.columns, expected[0].size());
  for (std::size_t r = 0; r < 3; ++r)
    for (std::size_t c = 0; c < series.columns; ++c)
      EXPECT_NEAR(series.at(r, c), expected[r][c], 1e-12) << "cycle " << r << ", column " << c;

  const Json summary = readSummary(dir);
  const std::vector<std::string> columns = {"sum_vx",   "count",    "sum_vx_0",
                                            "count_0",  "sum_vx_1", "count_1",
                                            "sum_vx_2", "count_2",  "count_above"};
  EXPECT_EQ(summary["series"]["file"], "series.npy");
  EXPECT_EQ(summary["series"]["columns"].get<std::vector<std::string>>(), columns);
  EXPECT_EQ(summary["series"]["cycles"], 3);
  EXPECT_EQ(summary["cycles_done"], 3);
  EXPECT_EQ(summary["cycles"], 3);
  EXPECT_EQ(summary["ended_by"], "cycles");
}

TEST(Measurement, WithoutLevelsTheSeriesHasTheOverallSumsOnly)
{
  const std::string dir = freshDirectory("series_no_levels");
  Params p = protocol(dir);
  p.strata = false;
  const Simulation sim = threeGrains();
  Grains grains = sim.grains();
  Measurement measurement(p);
  measurement.start(sim);
  for (long step = 1; step <= 12; ++step)
    handOver(measurement, grains, step);
  measurement.postRun(12);
  measurement.finish();
  const Npy series = readNpy(dir + "/series.npy");
  ASSERT_EQ(series.columns, 2u);
  ASSERT_EQ(series.rows, 3u);
  EXPECT_NEAR(series.at(1, 0), 16.0, 1e-12);
  EXPECT_NEAR(series.at(2, 0), 32.0, 1e-12);
  EXPECT_NEAR(series.at(2, 1), 12.0, 1e-12);
  EXPECT_FALSE(std::filesystem::exists(dir + "/strata.dat"));
}

TEST(Measurement, TheSummarySaysWhichProcessWritesItAndWhen)
{
  const std::string dir = freshDirectory("process");
  const Params p = protocol(dir);
  const Simulation sim = threeGrains();
  Measurement measurement(p);
  measurement.start(sim);
  const Json process = readSummary(dir)["process"];
  EXPECT_EQ(process["pid"], static_cast<long>(getpid()));
  char host[256] = "";
  gethostname(host, sizeof host - 1);
  EXPECT_EQ(process["host"], host);
  const std::string started = process["started"];
  // UTC ISO 8601 to the second, e.g. 2026-01-31T12:34:56Z
  ASSERT_EQ(started.size(), 20u) << started;
  EXPECT_EQ(started[4], '-');
  EXPECT_EQ(started[10], 'T');
  EXPECT_EQ(started[19], 'Z');
  EXPECT_GE(process["updated"].get<std::string>(), started) << "the same format sorts by time";
}

TEST(Measurement, AtACycleEndOnceTheHeartbeatIsDueTheSummaryIsRewrittenAndProgressReported)
{
  const Simulation sim = threeGrains();
  for (const bool due : {false, true}) {
    const std::string dir = freshDirectory(due ? "heartbeat_due" : "heartbeat_not_due");
    const Params p = protocol(dir);
    Grains grains = sim.grains();
    // a heartbeat of 0 s is always due; one of an hour never is in this test
    Measurement measurement(p, Measurement::Seconds(due ? 0.0 : 3600.0));
    measurement.start(sim);
    for (long step = 1; step <= 3; ++step)
      handOver(measurement, grains, step);
    EXPECT_EQ(readSummary(dir)["step"], 0) << "no summary within a cycle";
    ::testing::internal::CaptureStderr();
    handOver(measurement, grains, 4); // the end of cycle 0, no block's end
    const std::string progress = ::testing::internal::GetCapturedStderr();
    EXPECT_EQ(progress.find("[sawtooth-ref] step 4 of 12 (cycle 1 of 3): ") == 0, due)
        << "a progress line with the heartbeat, none without: '" << progress << "'";
    const Json summary = readSummary(dir);
    EXPECT_EQ(summary["step"], due ? 4 : 0);
    EXPECT_EQ(summary["steps_done"], due ? 4 : 0);
    EXPECT_EQ(summary["status"], "running");
    EXPECT_EQ(summary["blocks_done"], 0);
  }
}

namespace {

// The hand-built run with a control file holding `content` (none when nullopt): whether the
// run was told to stop at the end of its first block (step 8), and the summary then.
std::pair<bool, Json> runWithControl(const std::string &name, std::optional<std::string> content)
{
  const std::string dir = freshDirectory(name);
  Params p = protocol(dir);
  p.control = dir + "/control";
  if (content) std::ofstream(p.control) << *content;
  const Simulation sim = threeGrains();
  Grains grains = sim.grains();
  Measurement measurement(p);
  measurement.start(sim);
  for (long step = 1; step <= 7; ++step)
    handOver(measurement, grains, step);
  const State &s = states[7];
  for (int k = 0; k < 3; ++k) {
    grains.x[k].y() = s.y[k];
    grains.v[k].x() = s.vx[k];
  }
  const bool stop = measurement.endOfStep(8, grains);
  if (stop) {
    measurement.postRun(8);
    measurement.finish();
  }
  return {stop, readSummary(dir)};
}

} // namespace

TEST(Measurement, AControlFileSayingStopEndsTheRunAtTheBlockEndAsFinished)
{
  for (const char *word : {"stop", "stop\n", "stop  \n"}) {
    const auto [stop, summary] = runWithControl("control_stop", word);
    EXPECT_TRUE(stop) << "'" << word << "'";
    EXPECT_EQ(summary["status"], "finished");
    EXPECT_EQ(summary["ended_by"], "control");
    EXPECT_EQ(summary["cycles_done"], 2);
    EXPECT_EQ(summary["cycles"], 3) << "the planned length stays";
    EXPECT_EQ(summary["blocks_done"], 1);
  }
  for (const std::optional<std::string> &nothing :
       {std::optional<std::string>(), std::optional<std::string>(""),
        std::optional<std::string>("\n")}) {
    const auto [stop, summary] = runWithControl("control_nothing", nothing);
    EXPECT_FALSE(stop) << "no file, or an empty one: the run goes on";
    EXPECT_EQ(summary["status"], "running");
    EXPECT_TRUE(summary["ended_by"].is_null());
  }
}

TEST(Measurement, AControlFileHoldingAnythingElseIsAControlStopNamingFileAndContent)
{
  for (const std::string content : {"stop now", "STOP", " stop", "continue"}) {
    try {
      runWithControl("control_bad", content);
      ADD_FAILURE() << "no stop for '" << content << "'";
    } catch (const RunStop &e) {
      EXPECT_EQ(e.tag(), "control");
      const std::string message = e.what();
      EXPECT_NE(message.find("/control' holds '" + content + "'"), std::string::npos) << message;
    }
  }
}

TEST(Measurement, AStoppedRunHasNoEndingByCyclesAndCountsItsWholeCycles)
{
  const std::string dir = freshDirectory("stopped_cycles");
  const Params p = protocol(dir);
  const Simulation sim = threeGrains();
  Grains grains = sim.grains();
  Measurement measurement(p);
  measurement.start(sim);
  for (long step = 1; step <= 10; ++step)
    handOver(measurement, grains, step);
  measurement.stopped(10, "signal", "stopped by SIGTERM at step 10");
  const Json summary = readSummary(dir);
  EXPECT_EQ(summary["status"], "stopped");
  EXPECT_TRUE(summary["ended_by"].is_null());
  EXPECT_EQ(summary["cycles_done"], 2) << "steps 9 and 10 are half a cycle";
  EXPECT_EQ(summary["steps_done"], 10);
  EXPECT_EQ(readNpy(dir + "/series.npy").rows, 2u) << "the series is written at the stop";
}
