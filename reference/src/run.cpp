// SPDX-License-Identifier: GPL-2.0-or-later
// Copyright (C) 2026 the sawtooth authors; see LICENSE
// One command-line run: build or read the scene, integrate, measure per docs/model.md, write files.
#include "sawtooth_ref/run.h"

#include <chrono>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <signal.h>
#include <string>
#include <type_traits>
#include <vector>

#include "sawtooth_ref/cell3d.h"
#include "sawtooth_ref/data_file.h"
#include "sawtooth_ref/files.h"
#include "sawtooth_ref/integrator.h"
#include "sawtooth_ref/measurement.h"
#include "sawtooth_ref/output.h"
#include "sawtooth_ref/scene.h"
#include "sawtooth_ref/stop.h"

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

// The 3D cell: its scene built or read, its walls' law the grains' with mu_w and gamma_s,w.
CellSimulation cellSimulation(const Params &p)
{
  CellForceField forceField;
  forceField.law = ContactCoeffs{p.eps, p.gammaN, p.gammaS, p.mu};
  forceField.wallLaw = ContactCoeffs{p.eps, p.gammaN, p.wallGammaS(), p.wallMu()};
  forceField.arms = p.arms;
  forceField.gravity = p.gravity;
  CellScene scene = p.fromData.empty() ? buildCellScene(p) : readCellData(p.fromData, p);
  if (!p.fromData.empty() && p.yTop) scene.box.yHigh = *p.yTop;
  return CellSimulation(std::move(scene), forceField,
                        BaseMotion{p.amplitude, p.frequency, p.stepsPerCycle()},
                        IntegratorSettings{p.dtUsed(), p.skin, p.overlapLimit, p.stepLimit});
}

void printCell(const Params &, const Simulation &) {}

void printCell(const Params &p, const CellSimulation &sim)
{
  const CellGeometry &cell = sim.cell();
  std::printf("3D cell: %s", cell.name());
  if (cell.walls())
    std::printf(", walls at z = %g and %g (mu_w %g, gamma_s_w %g)", cell.zlo(), cell.zhi(),
                p.wallMu(), p.wallGammaS());
  if (cell.periodic()) std::printf(", periodic in z with period %g", cell.gap);
  if (cell.planar()) std::printf(": every grain at z = 0, moving in the plane only");
  std::printf("; the base's disks are rods along z\n");
}

template <class Sim> void printScene(const Params &p, const Sim &sim)
{
  std::printf("sawtooth-ref: %zu grains, %zu base %s, box x [%g, %g) y [%g, %g]%s\n",
              sim.grains().size(), sim.base().size(), p.dimension == 3 ? "rods" : "disks",
              sim.box().xlo, sim.box().xlo + sim.box().length, sim.box().yLow, sim.box().yHigh,
              p.fromData.empty() ? "" : (" from " + p.fromData).c_str());
  printCell(p, sim);
  std::printf("variant: %s\n", sim.variantName().c_str());
  std::printf(
      "steps per cycle N = round(1/(f dt)) = %ld for dt = %.17g; dt used = 1/(f N) = %.17g\n",
      p.stepsPerCycle(), p.dt, p.dtUsed());
  std::fflush(stdout);
}

// The signals that end a run from outside (a Slurm time limit sends SIGTERM first): caught, so
// that the run stops at the next step boundary with its summary and series written.
constexpr int stopSignalNumbers[] = {SIGTERM, SIGINT, SIGHUP, SIGUSR1};
constexpr const char *stopSignalNames[] = {"SIGTERM", "SIGINT", "SIGHUP", "SIGUSR1"};
constexpr int stopSignalCount = 4;

volatile std::sig_atomic_t caughtSignal = 0;

void catchSignal(int signal)
{
  if (caughtSignal != 0) { // a second one: no more waiting for the step to end
    std::signal(signal, SIG_DFL);
    std::raise(signal);
  }
  caughtSignal = signal;
}

// The handlers for the life of the run; the ones before are put back after it.
class StopSignals {
public:
  StopSignals()
  {
    caughtSignal = 0;
    struct sigaction action {};
    action.sa_handler = catchSignal;
    sigemptyset(&action.sa_mask);
    action.sa_flags = SA_RESTART;
    for (int k = 0; k < stopSignalCount; ++k)
      sigaction(stopSignalNumbers[k], &action, &before_[k]);
    // past a file-size limit (ulimit -f) a write then fails, an io_error, instead of the
    // signal killing the run without a word
    struct sigaction ignore {};
    ignore.sa_handler = SIG_IGN;
    sigemptyset(&ignore.sa_mask);
    sigaction(SIGXFSZ, &ignore, &before_[stopSignalCount]);
  }
  ~StopSignals()
  {
    for (int k = 0; k < stopSignalCount; ++k)
      sigaction(stopSignalNumbers[k], &before_[k], nullptr);
    sigaction(SIGXFSZ, &before_[stopSignalCount], nullptr);
  }
  StopSignals(const StopSignals &) = delete;
  StopSignals &operator=(const StopSignals &) = delete;

  int caught() const { return caughtSignal; }

private:
  struct sigaction before_[stopSignalCount + 1];
};

void stopOnSignal(const StopSignals &signals, long step)
{
  const int signal = signals.caught();
  if (signal == 0) return;
  const char *name = "a signal";
  for (int k = 0; k < stopSignalCount; ++k)
    if (stopSignalNumbers[k] == signal) name = stopSignalNames[k];
  throw RunStop("signal", std::string("stopped by ") + name + " at step " + std::to_string(step),
                signalStatusBase + signal);
}

// A new run into a used directory starts clean: before it writes anything, the files an earlier
// run left there that this one would write, or that would look like its own, are removed, and
// the log says which; never the control file or the data file the run starts from.
void startClean(const Params &p)
{
  const std::vector<std::string> earlierRun = {
      "summary.json",    "strata.dat",        "series.npy",       "snapshot.dump",
      "trajectory.dump", "restart.*",         "summary.json.tmp", "strata.dat.tmp",
      "series.npy.tmp",  "snapshot.dump.tmp", "field.json",       "field.npy",
      "field.json.tmp",  "field.npy.tmp",     "field.forces.npy", "field.forces.npy.tmp"};
  std::vector<std::string> keep = {p.fromData};
  if (p.controlled()) keep.push_back(p.control);
  const std::vector<std::string> removed =
      removeFiles(p.out, earlierRun, {p.trajectory, p.writeData, p.dumpForces}, keep);
  if (removed.empty()) return;
  std::string list;
  for (const std::string &file : removed)
    list += (list.empty() ? "" : ", ") + file;
  std::printf("sawtooth-ref: a new run into %s: removed what an earlier run left: %s\n",
              p.out.c_str(), list.c_str());
}

// The step's forces, for the field's balance (--field_forces yes).
StepForces stepForces(const Simulation &sim)
{
  const Simulation::BaseContactsX base = sim.baseContactsX();
  return {&sim.grainForces(), base.pair, base.fx, base.count};
}

template <class Sim> void printCost(const Sim &sim, long steps, double stepping, double inAll)
{
  const double stepRate = stepping > 0.0 ? steps / stepping : 0.0;
  std::printf("ran %ld steps in %.3f s (%.3f s in all): %.0f steps/s, %.3g grain-steps/s; "
              "neighbour lists rebuilt %ld (grain-grain) and %ld (grain-base) times\n",
              steps, stepping, inAll, stepRate, stepRate * sim.grains().size(),
              sim.grainListBuilds(), sim.baseListBuilds());
}

// The run of either scene: the 2D one, or the 3D cell (no field, snapshot or data file).
template <class Sim> int drive(const Params &p, Sim sim, Clock::time_point start)
{
  constexpr bool plane = std::is_same_v<Sim, Simulation>;
  const StopSignals signals;
  const DirectoryLock lock(p.out);
  startClean(p);
  printScene(p, sim);
  Measurement measurement(p);
  std::unique_ptr<TrajectoryFile> trajectory;
  const long steps = p.totalSteps();
  try {
    measurement.start(sim);
    sim.setup();
    if (!p.trajectory.empty()) {
      trajectory = std::make_unique<TrajectoryFile>(p.trajectory, p.dimension);
      trajectory->write(sim);
    }
    if (!p.dumpForces.empty() && !p.steps) writeForceDump(p.dumpForces, sim);
    for (long s = 1; s <= steps; ++s) {
      stopOnSignal(signals, sim.stepIndex());
      sim.step();
      bool controlStop;
      if constexpr (plane)
        controlStop = measurement.endOfStep(sim.stepIndex(), sim.grains(),
                                            p.fieldForces ? stepForces(sim) : StepForces{});
      else
        controlStop = measurement.endOfStep(sim.stepIndex(), sim.grains());
      if (trajectory && s % p.every == 0) trajectory->write(sim);
      if (controlStop) break;
    }
    if (trajectory) trajectory->close();
    if constexpr (plane)
      if (p.image) writeSnapshot((std::filesystem::path(p.out) / "snapshot.dump").string(), sim);
    if (!p.dumpForces.empty() && p.steps) writeForceDump(p.dumpForces, sim);
    if constexpr (plane)
      if (!p.writeData.empty()) writeDataFile(p.writeData, sim);
    measurement.postRun(sim.stepIndex());
    measurement.finish();
  } catch (const InstabilityError &e) {
    measurement.stopped(sim.stepIndex(), e.tag(), e.what());
    throw;
  } catch (const RunStop &e) {
    measurement.stopped(sim.stepIndex(), e.tag(), e.what());
    throw;
  } catch (const std::exception &e) {
    measurement.stopped(sim.stepIndex(), "error", e.what());
    throw;
  }
  printCost(sim, sim.stepIndex(), measurement.wallTime(),
            std::chrono::duration<double>(Clock::now() - start).count());
  return 0;
}

} // namespace

int runSimulation(const Params &p)
{
  const Clock::time_point start = Clock::now();
  // the scene first: every value is checked before a file is touched
  if (p.dimension == 3) return drive(p, cellSimulation(p), start);
  return drive(p, simulation(p), start);
}

} // namespace sawtooth_ref
