// SPDX-License-Identifier: GPL-2.0-or-later
// Copyright (C) 2026 the sawtooth authors; see LICENSE
// One command-line run: build or read the scene, integrate, measure per docs/model.md, write files.
#include "sawtooth_ref/run.h"

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>

#include "sawtooth_ref/data_file.h"
#include "sawtooth_ref/integrator.h"
#include "sawtooth_ref/measurement.h"
#include "sawtooth_ref/output.h"
#include "sawtooth_ref/scene.h"

namespace sawtooth_ref {

namespace {

using Clock = std::chrono::steady_clock;

Scene initialScene(const Params &p)
{
  if (p.fromData.empty()) return buildScene(p);
  Scene scene = readDataFile(p.fromData);
  if (p.yTop) scene.box.yHigh = *p.yTop;
  return scene;
}

Simulation simulation(const Params &p)
{
  ForceField forceField;
  forceField.law = ContactCoeffs{p.eps, p.gammaN, p.gammaS, p.mu};
  forceField.arms = p.arms;
  forceField.gravity = p.gravity;
  return Simulation(initialScene(p), forceField,
                    BaseMotion{p.amplitude, p.frequency, p.stepsPerCycle()},
                    IntegratorSettings{p.dtUsed(), p.skin, p.overlapLimit, p.stepLimit});
}

void printScene(const Params &p, const Simulation &sim)
{
  std::printf("sawtooth-ref: %zu grains, %zu base disks, box x [%g, %g) y [%g, %g]%s\n",
              sim.grains().size(), sim.base().size(), sim.box().xlo,
              sim.box().xlo + sim.box().length, sim.box().yLow, sim.box().yHigh,
              p.fromData.empty() ? "" : (" from " + p.fromData).c_str());
  std::printf("variant: %s\n", sim.variantName().c_str());
  std::printf(
      "steps per cycle N = round(1/(f dt)) = %ld for dt = %.17g; dt used = 1/(f N) = %.17g\n",
      p.stepsPerCycle(), p.dt, p.dtUsed());
  std::fflush(stdout);
}

void printCost(const Simulation &sim, long steps, double stepping, double inAll)
{
  const double stepRate = stepping > 0.0 ? steps / stepping : 0.0;
  std::printf("ran %ld steps in %.3f s (%.3f s in all): %.0f steps/s, %.3g grain-steps/s; "
              "neighbour lists rebuilt %ld (grain-grain) and %ld (grain-base) times\n",
              steps, stepping, inAll, stepRate, stepRate * sim.grains().size(),
              sim.grainListBuilds(), sim.baseListBuilds());
}

} // namespace

int runSimulation(const Params &p)
{
  const Clock::time_point start = Clock::now();
  Measurement measurement(p);
  Simulation sim = simulation(p);
  printScene(p, sim);
  sim.setup();
  std::unique_ptr<TrajectoryFile> trajectory;
  if (!p.trajectory.empty()) {
    trajectory = std::make_unique<TrajectoryFile>(p.trajectory);
    trajectory->write(sim);
  }
  if (!p.dumpForces.empty() && !p.steps) writeForceDump(p.dumpForces, sim);

  measurement.start(sim);
  const long steps = p.totalSteps();
  try {
    for (long s = 1; s <= steps; ++s) {
      sim.step();
      measurement.endOfStep(sim.stepIndex(), sim.grains());
      if (trajectory && s % p.every == 0) trajectory->write(sim);
    }
  } catch (const InstabilityError &e) {
    measurement.stopped(sim.stepIndex(), e.tag(), e.what());
    throw;
  } catch (const std::exception &e) {
    measurement.stopped(sim.stepIndex(), "error", e.what());
    throw;
  }
  measurement.postRun(sim.stepIndex());

  if (p.image) writeSnapshot((std::filesystem::path(p.out) / "snapshot.dump").string(), sim);
  if (!p.dumpForces.empty() && p.steps) writeForceDump(p.dumpForces, sim);
  if (!p.writeData.empty()) writeDataFile(p.writeData, sim);
  printCost(sim, steps, measurement.wallTime(),
            std::chrono::duration<double>(Clock::now() - start).count());
  measurement.finish();
  return 0;
}

} // namespace sawtooth_ref
