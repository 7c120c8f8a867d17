// SPDX-License-Identifier: GPL-2.0-or-later
// Copyright (C) 2026 the sawtooth authors; see LICENSE
// The flow measurement's life cycle (start, end of each step, a cycle's and a block's end, the
// run's end) and its files, in the layouts of fix flow/strata and fix ave/chunk, so one analysis
// reads both.
#include "sawtooth_ref/measurement.h"

#include <cmath>
#include <cstdio>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>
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

std::string utcNow()
{
  const std::time_t now = std::time(nullptr);
  std::tm utc{};
  gmtime_r(&now, &utc);
  char text[32];
  std::strftime(text, sizeof text, "%Y-%m-%dT%H:%M:%SZ", &utc);
  return text;
}

// The first `most` bytes of text, other bytes than printable ASCII as \xNN.
std::string printable(const std::string &text, std::size_t most)
{
  std::string out;
  for (std::size_t k = 0; k < text.size() && k < most; ++k) {
    const unsigned char c = static_cast<unsigned char>(text[k]);
    out += c >= 0x20 && c < 0x7f ? std::string(1, static_cast<char>(c)) : formatText("\\x%02x", c);
  }
  return text.size() > most ? out + "..." : out;
}

// A time left, in the unit that reads best.
std::string duration(double seconds)
{
  if (!std::isfinite(seconds)) return "an unknown time";
  if (seconds < 120.0) return formatText("about %.0f s", seconds);
  if (seconds < 7200.0) return formatText("about %.0f min", seconds / 60.0);
  return formatText("about %.1f h", seconds / 3600.0);
}

} // namespace

Measurement::Measurement(const Params &params, Seconds heartbeat)
    : params_(params), measuring_(params.measuring()), summaryPath_(inOut(params, "summary.json")),
      stepsPerCycle_(params.stepsPerCycle()), firstMeasured_(params.equilibrate * stepsPerCycle_),
      lastMeasured_(params.cycles * stepsPerCycle_),
      blockSteps_(params.blockCycles() * stepsPerCycle_),
      fieldBlockSteps_(params.fieldBlockCycles() * stepsPerCycle_),
      totalSteps_(params.totalSteps()), heartbeat_(heartbeat),
      cycles_(seriesColumns(params.levelCount(), params.strata))
{
}

template <class Sim> void Measurement::begin(const Sim &sim)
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
  info_.host = hostName();
  info_.pid = static_cast<long>(getpid());
  info_.started = utcNow();
  recorder_.emplace(p.levelCount(), sim.valleyY(), p.dz, sim.box().length, p.strata);
  stepping_ = std::chrono::steady_clock::now();
  lastBeat_ = stepping_;
}

void Measurement::startStrata()
{
  if (!params_.strata) return;
  strataText_ = "# Chunk-averaged data for fix strata and group grains\n"
                "# Timestep Number-of-chunks Total-count\n"
                "# Chunk Coord1 Ncount vx density\n";
  writeFileAtomically(inOut(params_, "strata.dat"), strataText_);
}

void Measurement::start(const Simulation &sim)
{
  const Params &p = params_;
  begin(sim);
  if (!measuring_) return;
  startStrata();
  if (p.field) {
    FieldGrid grid;
    grid.nx = p.fieldNx;
    grid.nz = p.fieldNz;
    grid.nphase = p.fieldNphase;
    grid.toothWidth = sim.box().length / p.teeth;
    grid.x0 = 0.0; // the base's valleys are at x = k w
    grid.y0 = sim.valleyY();
    grid.dz = p.dz;
    grid.moving = p.fieldMoving;
    grid.amplitude = p.fieldMoving ? p.amplitude : 0.0;
    grid.stepsPerCycle = stepsPerCycle_;
    grid.every = p.fieldEvery;
    grid.forces = p.fieldForces;
    field_.emplace(grid);
    field_->assignHeights(sim.grains());
    writeField(sim.stepIndex());
  }
  startFiles();
  recorder_->assignLevels(sim.grains().x);
}

void Measurement::start(const CellSimulation &sim)
{
  begin(sim);
  info_.cell = sim.cell();
  if (!measuring_) return;
  startStrata();
  startFiles();
  recorder_->assignLevels(sim.grains().x);
}

void Measurement::startFiles()
{
  const Params &p = params_;
  writeSeries();
  writeSummary();
  std::printf("measuring: %ld cycles, first %ld discarded, %ld blocks of %ld cycles; ", p.cycles,
              p.equilibrate, p.blocks, p.blockCycles());
  if (p.strata)
    std::printf("%d levels of dz = %g above the valley line y0 = %g\n", p.levelCount(), p.dz,
                info_.valleyY);
  else
    std::printf("overall flow only (--strata no)\n");
  if (p.controlled())
    std::printf("control file: %s, read at every block end ('stop' ends the run there)\n",
                p.control.c_str());
  std::fflush(stdout);
}

bool Measurement::opensCycle(long since) const
{
  return since % stepsPerCycle_ == 0 && since < lastMeasured_;
}

bool Measurement::endOfStep(long step, const Grains &grains, const StepForces &forces)
{
  const long since = step - info_.firstStep;
  if (measuring_ && since <= lastMeasured_) recorder_->accumulate(grains.v, since > firstMeasured_);
  if (field_) fieldEndOfStep(step, since, grains, forces);
  return closeStep(step, since, grains.x);
}

bool Measurement::endOfStep(long step, const Spheres &grains)
{
  const long since = step - info_.firstStep;
  if (measuring_ && since <= lastMeasured_) recorder_->accumulate(grains.v, since > firstMeasured_);
  return closeStep(step, since, grains.x);
}

template <class Point>
bool Measurement::closeStep(long step, long since, const std::vector<Point> &x)
{
  bool stop = false;
  if (since % stepsPerCycle_ == 0) stop = endOfCycle(step, since);
  if (measuring_ && opensCycle(since)) recorder_->assignLevels(x);
  return stop;
}

// The order at a base minimum: the step's sums with the old heights (its forces half), the new
// heights (and the momentum of the grains that change level, a measured cycle's last act), the
// block's end, then the minimum's other half of the forces for the cycle it opens.
void Measurement::fieldEndOfStep(long step, long since, const Grains &grains,
                                 const StepForces &forces)
{
  const bool measured = since > firstMeasured_ && since <= lastMeasured_;
  const bool minimum = since % stepsPerCycle_ == 0;
  const bool balance = params_.fieldForces;
  if (measured) {
    if (since % params_.fieldEvery == 0) field_->accumulate(since % stepsPerCycle_, grains);
    if (balance) field_->accumulateForces(since, (minimum ? 0.5 : 1.0) * info_.dtUsed, forces);
  }
  if (minimum && since <= lastMeasured_) field_->assignHeights(grains, measured && balance);
  if (measured && (since - firstMeasured_) % fieldBlockSteps_ == 0) {
    field_->closeBlock();
    writeField(step);
  }
  if (balance && minimum && since >= firstMeasured_ && since < lastMeasured_)
    field_->accumulateForces(since, 0.5 * info_.dtUsed, forces);
}

bool Measurement::endOfCycle(long step, long since)
{
  if (measuring_ && since <= lastMeasured_) {
    cycles_.add(recorder_->closeCycle());
    info_.cyclesDone = since / stepsPerCycle_;
    if (since > firstMeasured_ && (since - firstMeasured_) % blockSteps_ == 0)
      return finishBlock(step);
    if (since == firstMeasured_) writeSeries();
  }
  if (std::chrono::steady_clock::now() - lastBeat_ >= heartbeat_) beat(step);
  return false;
}

bool Measurement::finishBlock(long step)
{
  const long since = step - info_.firstStep;
  BlockRecord block = recorder_->closeBlock(step);
  if (params_.strata) writeBlockRecord(block);
  const double blockValue = block.overall;
  blocks_.add(std::move(block));
  info_.stepsDone = since;
  info_.step = step;
  info_.wallTime = secondsStepping();
  writeSeries();
  writeSummary();
  lastBeat_ = std::chrono::steady_clock::now();
  std::fprintf(stderr,
               "[sawtooth-ref] block %d/%ld done at step %ld (cycle %ld): v = %.6g, %.0f steps/s\n",
               blocks_.blocksDone(), params_.blocks, step, since / stepsPerCycle_, blockValue,
               since / info_.wallTime);
  controlStop_ = params_.controlled() && controlSaysStop();
  return controlStop_;
}

bool Measurement::controlSaysStop() const
{
  const std::string &path = params_.control;
  std::error_code missing;
  if (!std::filesystem::exists(path, missing)) return false;
  std::ifstream in(path, std::ios::binary);
  std::string text;
  if (in && !std::filesystem::is_directory(path, missing)) {
    std::ostringstream content;
    content << in.rdbuf();
    text = content.str();
  } else {
    throw RunStop("control", "cannot read the control file '" + path + "'", fileErrorStatus);
  }
  const std::size_t end = text.find_last_not_of(" \t\r\n");
  text.erase(end == std::string::npos ? 0 : end + 1);
  if (text.empty()) return false;
  if (text == "stop") return true;
  throw RunStop("control",
                "the control file '" + path + "' holds '" + printable(text, 80) +
                    "'; allowed: stop (the run ends at this block end), or nothing",
                fileErrorStatus);
}

void Measurement::beat(long step)
{
  const long since = step - info_.firstStep;
  lastBeat_ = std::chrono::steady_clock::now();
  info_.step = step;
  info_.stepsDone = since;
  info_.wallTime = secondsStepping();
  if (measuring_) writeSummary();
  const double rate = since / info_.wallTime;
  std::fprintf(stderr, "[sawtooth-ref] step %ld of %ld", since, totalSteps_);
  if (measuring_)
    std::fprintf(stderr, " (cycle %ld of %ld)", since / stepsPerCycle_, params_.cycles);
  std::fprintf(stderr, ": %.0f steps/s, %s left\n", rate,
               duration((totalSteps_ - since) / rate).c_str());
}

void Measurement::stopped(long step, const std::string &tag, const std::string &message)
{
  info_.status = "stopped";
  info_.stopTag = tag;
  info_.stopMessage = message;
  info_.step = step;
  info_.stepsDone = step - info_.firstStep;
  info_.wallTime = secondsStepping();
  if (!measuring_) return;
  // the stop is what the run reports; a file that fails now (the disk is full) is told besides
  const auto tell = [](const IoError &e) {
    std::fprintf(stderr, "sawtooth-ref: stopped, and then: %s\n", e.what());
  };
  try {
    writeSeries();
  } catch (const IoError &e) {
    tell(e);
  }
  try {
    writeSummary();
    if (field_) writeField(step);
  } catch (const IoError &e) {
    tell(e);
  }
}

void Measurement::postRun(long step)
{
  const long since = step - info_.firstStep;
  info_.stepsDone = since;
  info_.step = step;
  info_.wallTime = secondsStepping();
  info_.status = "finished";
  info_.endedBy = controlStop_ ? "control" : since < lastMeasured_ ? "steps" : "cycles";
}

void Measurement::finish()
{
  if (!measuring_) return;
  const Params &p = params_;
  writeSeries();
  writeSummary();
  if (field_) writeField(info_.step);
  const BlockStat overall = blocks_.overall();
  std::printf("overall flow: v = %.6g +- %.2g (%d blocks of %ld cycles)\n", overall.mean,
              overall.err, blocks_.blocksDone(), p.blockCycles());
  if (p.strata)
    std::printf("levels used: %d of %d; fraction of grain-steps above the top level: %.3g\n",
                blocks_.levelsUsed(), p.levelCount(), blocks_.aboveFraction());
  if (controlStop_)
    std::printf("ended by the control file %s after %ld of %ld cycles\n", p.control.c_str(),
                info_.cyclesDone, p.cycles);
  std::printf("results in %s\n", p.out.c_str());
}

double Measurement::secondsStepping() const
{
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - stepping_).count();
}

// One "fix ave/chunk" record per finished block; the file is replaced whole, so that a reader
// sees the blocks done, never a part of one.
void Measurement::writeBlockRecord(const BlockRecord &block)
{
  double total = 0.0;
  for (int l = 0; l < block.levels(); ++l)
    total += block.ncount(l);
  strataText_ += formatText("%ld %d %.12g\n", block.endStep, block.levels(), total);
  for (int l = 0; l < block.levels(); ++l)
    strataText_ += formatText("%d %.12g %.12g %.12g %.12g\n", l + 1, (l + 0.5) * block.dz,
                              block.ncount(l), block.velocity(l).value_or(0.0), block.density(l));
  writeFileAtomically(inOut(params_, "strata.dat"), strataText_);
}

void Measurement::writeSeries() const
{
  writeFileAtomically(inOut(params_, "series.npy"), cycles_.npy());
}

// summary.json with fix flow/strata's keys (and the kernel's variant, box and valley_y),
// replaced atomically.
void Measurement::writeSummary() const
{
  const Params &p = params_;
  const RunInfo &info = info_;
  const BlockStat overall = blocks_.overall();
  Json levels = Json::array();
  for (const LevelSummary &s : blocks_.levels())
    levels.push_back({{"level", s.level},
                      {"z", jsonNumber(s.z)},
                      {"count", jsonNumber(s.count)},
                      {"density", jsonNumber(s.density)},
                      {"v", jsonNumber(s.v)},
                      {"err", jsonNumber(s.err)},
                      {"blocks_used", s.blocksUsed}});
  const double stepRate = info.wallTime > 0.0 ? info.stepsDone / info.wallTime : 0.0;
  Json json = Json::object();
  json["engine"] = "reference";
  json["status"] = info.status;
  json["finished"] = info.status == "finished";
  json["stop"] = info.status == "stopped"
                     ? Json{{"tag", info.stopTag}, {"message", info.stopMessage}}
                     : Json(nullptr);
  json["ended_by"] = info.status == "finished" ? Json(info.endedBy) : Json(nullptr);
  json["run_id"] = info.runId;
  json["resumed_from_run"] = nullptr; // the kernel has no restart files
  json["first_step"] = info.firstStep;
  json["step"] = info.step;
  json["provenance"] = {{"version", SAWTOOTH_VERSION},
                        {"commit", SAWTOOTH_GIT_COMMIT},
                        {"dirty", static_cast<bool>(SAWTOOTH_GIT_DIRTY)},
                        {"lammps_version", nullptr},
                        {"host", info.host}};
  json["process"] = {
      {"host", info.host}, {"pid", info.pid}, {"started", info.started}, {"updated", utcNow()}};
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
  if (info.cell) {
    const CellGeometry &cell = *info.cell;
    const bool deep = !cell.planar();
    json["dimension"] = "3";
    json["box"]["zlo"] = deep ? jsonNumber(cell.zlo()) : Json(nullptr);
    json["box"]["zhi"] = deep ? jsonNumber(cell.zhi()) : Json(nullptr);
    json["cell"] = {{"kind", cell.name()},
                    {"gap", deep ? jsonNumber(cell.gap) : Json(nullptr)},
                    {"depths", cell.depths},
                    {"walls", cell.walls()},
                    {"periodic_z", cell.periodic()},
                    {"mu_w", cell.walls() ? jsonNumber(p.wallMu()) : Json(nullptr)},
                    {"gamma_s_w", cell.walls() ? jsonNumber(p.wallGammaS()) : Json(nullptr)}};
  }
  json["blocks_done"] = blocks_.blocksDone();
  json["blocks"] = p.blocks;
  json["block_cycles"] = p.blockCycles();
  json["equilibrate"] = p.equilibrate;
  json["cycles"] = p.cycles;
  json["cycles_done"] = info.cyclesDone;
  json["overall"] = {{"v", jsonNumber(overall.mean)},
                     {"err", jsonNumber(overall.err)},
                     {"block_values", numberList(blocks_.overallValues())}};
  json["levels"] = levels;
  json["levels_used"] = blocks_.levelsUsed();
  json["above_fraction"] = jsonNumber(blocks_.aboveFraction());
  json["series"] = {
      {"file", "series.npy"}, {"columns", cycles_.columns()}, {"cycles", cycles_.cycles()}};
  json["steps_done"] = info.stepsDone;
  json["wall_time"] = jsonNumber(info.wallTime);
  json["steps_per_second"] = jsonNumber(stepRate);
  json["grain_steps_per_second"] = jsonNumber(stepRate * info.grains);
  writeFileAtomically(summaryPath_, jsonText(json, 2) + "\n");
}

// field.json with fix flow/field's keys, and the sums in field.npy (and field.forces.npy)
// beside it.
void Measurement::writeField(long step) const
{
  const Params &p = params_;
  const RunInfo &info = info_;
  writeFileAtomically(inOut(p, "field.npy"), field_->npy());
  if (p.fieldForces) writeFileAtomically(inOut(p, "field.forces.npy"), field_->forcesNpy());
  const Json described = field_->describe();
  Json json = Json::object();
  json["engine"] = "reference";
  json["status"] = info.status;
  json["finished"] = info.status == "finished";
  json["stop"] = info.status == "stopped"
                     ? Json{{"tag", info.stopTag}, {"message", info.stopMessage}}
                     : Json(nullptr);
  json["step"] = step;
  json["steps_per_cycle"] = info.stepsPerCycle;
  json["dt_used"] = jsonNumber(info.dtUsed);
  json["origin"] = info.firstStep;
  json["grains"] = info.grains;
  json["box_length"] = jsonNumber(info.box.length);
  json["grid"] = described["grid"];
  json["every"] = described["every"];
  json["phase_steps"] = described["phase_steps"];
  json["equilibrate"] = p.equilibrate;
  json["cycles"] = p.cycles;
  json["blocks"] = p.fieldBlockCount();
  json["block_cycles"] = p.fieldBlockCycles();
  json["blocks_done"] = field_->blocksDone();
  json["data"] = described["data"];
  json["forces"] = described["forces"];
  Json ends = Json::array();
  for (long b = 1; b <= field_->blocksDone(); ++b)
    ends.push_back(info.firstStep + (p.equilibrate + b * p.fieldBlockCycles()) * stepsPerCycle_);
  json["block_end_steps"] = ends;
  json["above"] = described["above"];
  json["total"] = described["total"];
  writeFileAtomically(inOut(p, "field.json"), jsonText(json, 2) + "\n");
}

} // namespace sawtooth_ref
