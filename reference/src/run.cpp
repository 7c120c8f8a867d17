// SPDX-License-Identifier: GPL-2.0-or-later
// Copyright (C) 2026 the sawtooth authors; see LICENSE
// One command-line run: build or read the scene, integrate, measure per docs/model.md, write files.
#include "sawtooth_ref/run.h"

#include <chrono>
#include <cstdio>
#include <ctime>
#include <filesystem>
#include <memory>
#include <random>
#include <string>
#include <unistd.h>

#include "sawtooth_ref/data_file.h"
#include "sawtooth_ref/integrator.h"
#include "sawtooth_ref/output.h"
#include "sawtooth_ref/scene.h"
#include "sawtooth_ref/strata.h"

namespace sawtooth_ref {

namespace {

using Clock = std::chrono::steady_clock;

double secondsSince(Clock::time_point start)
{
  return std::chrono::duration<double>(Clock::now() - start).count();
}

// A run id that no other run shares: time, process, random bits.
std::string newRunId()
{
  std::random_device random;
  char text[40];
  std::snprintf(text, sizeof text, "%lx-%x-%08x", static_cast<unsigned long>(std::time(nullptr)),
                static_cast<unsigned>(getpid()), static_cast<unsigned>(random()));
  return text;
}

Scene initialScene(const Params &p)
{
  if (p.fromData.empty()) return buildScene(p);
  Scene scene = readDataFile(p.fromData);
  if (p.yTop) scene.box.yHigh = *p.yTop;
  return scene;
}

} // namespace

int runSimulation(const Params &p)
{
  const Clock::time_point start = Clock::now();
  const std::string summaryPath = (std::filesystem::path(p.out) / "summary.json").string();
  // an earlier run's summary in this place must not pass for this run's, even if this one
  // fails before it writes its own
  if (p.measuring()) std::filesystem::remove(summaryPath);
  const long N = p.stepsPerCycle();
  const double dt = p.dtUsed();

  ForceField forceField;
  forceField.law = ContactCoeffs{p.eps, p.gammaN, p.gammaS, p.mu};
  forceField.arms = p.arms;
  forceField.gravity = p.gravity;
  BaseMotion motion{p.amplitude, p.frequency, N};
  IntegratorSettings settings{dt, p.skin, p.overlapLimit, p.stepLimit};
  Simulation sim(initialScene(p), forceField, motion, settings);

  std::printf("sawtooth-ref: %zu grains, %zu base disks, box x [%g, %g) y [%g, %g]%s\n",
              sim.grains().size(), sim.base().size(), sim.box().xlo,
              sim.box().xlo + sim.box().length, sim.box().yLow, sim.box().yHigh,
              p.fromData.empty() ? "" : (" from " + p.fromData).c_str());
  std::printf("variant: %s\n", sim.variantName().c_str());
  std::printf(
      "steps per cycle N = round(1/(f dt)) = %ld for dt = %.17g; dt used = 1/(f N) = %.17g\n", N,
      p.dt, dt);
  std::fflush(stdout);

  sim.setup();

  std::unique_ptr<TrajectoryFile> trajectory;
  if (!p.trajectory.empty()) {
    trajectory = std::make_unique<TrajectoryFile>(p.trajectory);
    trajectory->write(sim);
  }
  if (!p.dumpForces.empty() && !p.steps) writeForceDump(p.dumpForces, sim);

  const bool measuring = p.measuring();
  const long firstMeasured = p.equilibrate * N; // measured steps: firstMeasured+1 .. lastMeasured
  const long lastMeasured = p.cycles * N;
  const long blockSteps = p.blockCycles() * N;
  FlowRecorder recorder(p.levelCount(), sim.valleyY(), p.dz, sim.box().length, p.strata);
  BlockSeries series;
  std::unique_ptr<StrataFile> strataFile;
  RunInfo info;
  info.params = &p;
  info.variant = sim.variantName();
  info.stepsPerCycle = N;
  info.dtUsed = dt;
  info.grains = sim.grains().size();
  info.baseDisks = sim.base().size();
  info.box = sim.box();
  info.valleyY = sim.valleyY();
  info.runId = newRunId();
  info.firstStep = sim.stepIndex();
  info.step = sim.stepIndex();
  if (measuring) {
    std::filesystem::create_directories(p.out);
    if (p.strata)
      strataFile =
          std::make_unique<StrataFile>((std::filesystem::path(p.out) / "strata.dat").string());
    writeSummary(summaryPath, info, series);
    std::printf("measuring: %ld cycles, first %ld discarded, %ld blocks of %ld cycles; ", p.cycles,
                p.equilibrate, p.blocks, p.blockCycles());
    if (p.strata)
      std::printf("%d levels of dz = %g above the valley line y0 = %g\n", p.levelCount(), p.dz,
                  sim.valleyY());
    else
      std::printf("overall flow only (--strata no)\n");
    std::fflush(stdout);
  }

  const long totalSteps = p.totalSteps();
  const Clock::time_point stepping = Clock::now();
  // a stopped run says so in its summary, with the tag of the stop
  const auto stopped = [&](const std::string &tag, const std::string &message) {
    info.status = "stopped";
    info.stopTag = tag;
    info.stopMessage = message;
    info.step = sim.stepIndex();
    info.wallTime = secondsSince(stepping);
    if (measuring) writeSummary(summaryPath, info, series);
  };
  try {
    for (long s = 1; s <= totalSteps; ++s) {
      const bool inMeasurement = measuring && s > firstMeasured && s <= lastMeasured;
      // Levels are assigned at the base minimum that opens each cycle, before its first step.
      if (inMeasurement && (s - 1) % N == 0) recorder.assignLevels(sim.grains().x);
      sim.step();
      if (inMeasurement) {
        recorder.accumulate(sim.grains().v);
        if ((s - firstMeasured) % blockSteps == 0) {
          BlockRecord block = recorder.closeBlock(s);
          if (strataFile) strataFile->write(block);
          const double blockValue = block.overall;
          series.add(std::move(block));
          info.stepsDone = s;
          info.step = sim.stepIndex();
          info.wallTime = secondsSince(stepping);
          writeSummary(summaryPath, info, series);
          std::fprintf(
              stderr,
              "[sawtooth-ref] block %d/%ld done at step %ld (cycle %ld): v = %.6g, %.0f steps/s\n",
              series.blocksDone(), p.blocks, s, s / N, blockValue, s / info.wallTime);
        }
      }
      if (trajectory && s % p.every == 0) trajectory->write(sim);
    }
  } catch (const InstabilityError &e) {
    stopped(e.tag(), e.what());
    throw;
  } catch (const std::exception &e) {
    stopped("error", e.what());
    throw;
  }
  info.stepsDone = totalSteps;
  info.step = sim.stepIndex();
  info.wallTime = secondsSince(stepping);
  info.status = "finished";
  if (p.image) writeSnapshot((std::filesystem::path(p.out) / "snapshot.dump").string(), sim);

  if (!p.dumpForces.empty() && p.steps) writeForceDump(p.dumpForces, sim);
  if (!p.writeData.empty()) writeDataFile(p.writeData, sim);

  const double stepRate = info.wallTime > 0.0 ? totalSteps / info.wallTime : 0.0;
  std::printf("ran %ld steps in %.3f s (%.3f s in all): %.0f steps/s, %.3g grain-steps/s; "
              "neighbour lists rebuilt %ld (grain-grain) and %ld (grain-base) times\n",
              totalSteps, info.wallTime, secondsSince(start), stepRate,
              stepRate * sim.grains().size(), sim.grainListBuilds(), sim.baseListBuilds());
  if (measuring) {
    writeSummary(summaryPath, info, series);
    const BlockStat overall = series.overall();
    std::printf("overall flow: v = %.6g +- %.2g (%d blocks of %ld cycles)\n", overall.mean,
                overall.err, series.blocksDone(), p.blockCycles());
    if (p.strata)
      std::printf("levels used: %d of %d; fraction of grain-steps above the top level: %.3g\n",
                  series.levelsUsed(), p.levelCount(), series.aboveFraction());
    std::printf("results in %s\n", p.out.c_str());
  }
  return 0;
}

} // namespace sawtooth_ref
