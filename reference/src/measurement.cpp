// SPDX-License-Identifier: GPL-2.0-or-later
// Copyright (C) 2026 the sawtooth authors; see LICENSE
// The flow measurement's life cycle (start, end of each step, a block's end, the run's end) and
// its two files, in the layouts of fix flow/strata and fix ave/chunk, so one analysis reads both.
#include "sawtooth_ref/measurement.h"

#include <cstdio>
#include <ctime>
#include <filesystem>
#include <random>
#include <unistd.h>
#include <vector>

#include "sawtooth_ref/json.h"
#include "sawtooth_provenance.h"

namespace sawtooth_ref {

namespace {

// A run id that no other run shares: time, process, random bits.
std::string newRunId()
{
  std::random_device random;
  char text[40];
  std::snprintf(text, sizeof text, "%lx-%x-%08x", static_cast<unsigned long>(std::time(nullptr)),
                static_cast<unsigned>(getpid()), static_cast<unsigned>(random()));
  return text;
}

Json numberList(const std::vector<double> &values)
{
  Json list = Json::array();
  for (const double x : values)
    list.push_back(jsonNumber(x));
  return list;
}

std::string inOut(const Params &p, const char *name)
{
  return (std::filesystem::path(p.out) / name).string();
}

} // namespace

Measurement::Measurement(const Params &params)
    : params_(params), measuring_(params.measuring()), summaryPath_(inOut(params, "summary.json")),
      stepsPerCycle_(params.stepsPerCycle()), firstMeasured_(params.equilibrate * stepsPerCycle_),
      lastMeasured_(params.cycles * stepsPerCycle_),
      blockSteps_(params.blockCycles() * stepsPerCycle_)
{
  if (measuring_) std::filesystem::remove(summaryPath_);
}

void Measurement::start(const Simulation &sim)
{
  const Params &p = params_;
  info_.variant = sim.variantName();
  info_.stepsPerCycle = stepsPerCycle_;
  info_.dtUsed = p.dtUsed();
  info_.grains = sim.grains().size();
  info_.baseDisks = sim.base().size();
  info_.box = sim.box();
  info_.valleyY = sim.valleyY();
  info_.runId = newRunId();
  info_.firstStep = sim.stepIndex();
  info_.step = sim.stepIndex();
  recorder_.emplace(p.levelCount(), sim.valleyY(), p.dz, sim.box().length, p.strata);
  if (measuring_) {
    std::filesystem::create_directories(p.out);
    if (p.strata)
      strataFile_.emplace(inOut(p, "strata.dat"),
                          "# Chunk-averaged data for fix strata and group grains\n"
                          "# Timestep Number-of-chunks Total-count\n"
                          "# Chunk Coord1 Ncount vx density\n");
    writeSummary();
    std::printf("measuring: %ld cycles, first %ld discarded, %ld blocks of %ld cycles; ", p.cycles,
                p.equilibrate, p.blocks, p.blockCycles());
    if (p.strata)
      std::printf("%d levels of dz = %g above the valley line y0 = %g\n", p.levelCount(), p.dz,
                  sim.valleyY());
    else
      std::printf("overall flow only (--strata no)\n");
    std::fflush(stdout);
    if (opensMeasuredCycle(0)) recorder_->assignLevels(sim.grains().x);
  }
  stepping_ = std::chrono::steady_clock::now();
}

bool Measurement::opensMeasuredCycle(long since) const
{
  return since % stepsPerCycle_ == 0 && since >= firstMeasured_ && since < lastMeasured_;
}

void Measurement::endOfStep(long step, const Grains &grains)
{
  if (!measuring_) return;
  const long since = step - info_.firstStep;
  if (since > firstMeasured_ && since <= lastMeasured_) {
    recorder_->accumulate(grains.v);
    if ((since - firstMeasured_) % blockSteps_ == 0) finishBlock(step);
  }
  if (opensMeasuredCycle(since)) recorder_->assignLevels(grains.x);
}

void Measurement::finishBlock(long step)
{
  const long since = step - info_.firstStep;
  BlockRecord block = recorder_->closeBlock(step);
  if (strataFile_) writeBlockRecord(block);
  const double blockValue = block.overall;
  series_.add(std::move(block));
  info_.stepsDone = since;
  info_.step = step;
  info_.wallTime = secondsStepping();
  writeSummary();
  std::fprintf(stderr,
               "[sawtooth-ref] block %d/%ld done at step %ld (cycle %ld): v = %.6g, %.0f steps/s\n",
               series_.blocksDone(), params_.blocks, step, since / stepsPerCycle_, blockValue,
               since / info_.wallTime);
}

void Measurement::stopped(long step, const std::string &tag, const std::string &message)
{
  info_.status = "stopped";
  info_.stopTag = tag;
  info_.stopMessage = message;
  info_.step = step;
  info_.wallTime = secondsStepping();
  if (measuring_) writeSummary();
}

void Measurement::postRun(long step)
{
  info_.stepsDone = step - info_.firstStep;
  info_.step = step;
  info_.wallTime = secondsStepping();
  info_.status = "finished";
}

void Measurement::finish()
{
  if (!measuring_) return;
  const Params &p = params_;
  writeSummary();
  const BlockStat overall = series_.overall();
  std::printf("overall flow: v = %.6g +- %.2g (%d blocks of %ld cycles)\n", overall.mean,
              overall.err, series_.blocksDone(), p.blockCycles());
  if (p.strata)
    std::printf("levels used: %d of %d; fraction of grain-steps above the top level: %.3g\n",
                series_.levelsUsed(), p.levelCount(), series_.aboveFraction());
  std::printf("results in %s\n", p.out.c_str());
}

double Measurement::secondsStepping() const
{
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - stepping_).count();
}

// One "fix ave/chunk" record per finished block.
void Measurement::writeBlockRecord(const BlockRecord &block)
{
  double total = 0.0;
  for (int l = 0; l < block.levels(); ++l)
    total += block.ncount(l);
  std::string text = formatText("%ld %d %.12g\n", block.endStep, block.levels(), total);
  for (int l = 0; l < block.levels(); ++l)
    text += formatText("%d %.12g %.12g %.12g %.12g\n", l + 1, (l + 0.5) * block.dz, block.ncount(l),
                       block.velocity(l).value_or(0.0), block.density(l));
  strataFile_->write(text);
}

// summary.json with fix flow/strata's keys (and the kernel's variant, box and valley_y),
// replaced atomically.
void Measurement::writeSummary() const
{
  const Params &p = params_;
  const RunInfo &info = info_;
  const BlockStat overall = series_.overall();
  Json levels = Json::array();
  for (const LevelSummary &s : series_.levels())
    levels.push_back({{"level", s.level},
                      {"z", jsonNumber(s.z)},
                      {"count", jsonNumber(s.count)},
                      {"density", jsonNumber(s.density)},
                      {"v", jsonNumber(s.v)},
                      {"err", jsonNumber(s.err)},
                      {"blocks_used", s.blocksUsed}});
  const double stepRate = info.wallTime > 0.0 ? info.stepsDone / info.wallTime : 0.0;
  char hostName[256] = "";
  gethostname(hostName, sizeof hostName - 1);

  Json json = Json::object();
  json["engine"] = "reference";
  json["status"] = info.status;
  json["finished"] = info.status == "finished";
  json["stop"] = info.status == "stopped"
                     ? Json{{"tag", info.stopTag}, {"message", info.stopMessage}}
                     : Json(nullptr);
  json["run_id"] = info.runId;
  json["resumed_from_run"] = nullptr; // the kernel has no restart files
  json["first_step"] = info.firstStep;
  json["step"] = info.step;
  json["provenance"] = {{"version", SAWTOOTH_VERSION},
                        {"commit", SAWTOOTH_GIT_COMMIT},
                        {"dirty", static_cast<bool>(SAWTOOTH_GIT_DIRTY)},
                        {"lammps_version", nullptr},
                        {"host", hostName}};
  json["parameters"] = parametersJson(p);
  json["variant"] = info.variant;
  json["steps_per_cycle"] = info.stepsPerCycle;
  json["dt_used"] = jsonNumber(info.dtUsed);
  json["grains"] = info.grains;
  json["base_disks"] = info.baseDisks;
  json["box"] = {{"xlo", jsonNumber(info.box.xlo)},
                 {"xhi", jsonNumber(info.box.xlo + info.box.length)},
                 {"ylo", jsonNumber(info.box.yLow)},
                 {"yhi", jsonNumber(info.box.yHigh)}};
  json["valley_y"] = jsonNumber(info.valleyY);
  json["blocks_done"] = series_.blocksDone();
  json["blocks"] = p.blocks;
  json["block_cycles"] = p.blockCycles();
  json["equilibrate"] = p.equilibrate;
  json["cycles"] = p.cycles;
  json["overall"] = {{"v", jsonNumber(overall.mean)},
                     {"err", jsonNumber(overall.err)},
                     {"block_values", numberList(series_.overallValues())}};
  json["levels"] = levels;
  json["levels_used"] = series_.levelsUsed();
  json["above_fraction"] = jsonNumber(series_.aboveFraction());
  json["steps_done"] = info.stepsDone;
  json["wall_time"] = jsonNumber(info.wallTime);
  json["steps_per_second"] = jsonNumber(stepRate);
  json["grain_steps_per_second"] = jsonNumber(stepRate * info.grains);
  writeFileAtomically(summaryPath_, jsonText(json, 2) + "\n");
}

} // namespace sawtooth_ref
