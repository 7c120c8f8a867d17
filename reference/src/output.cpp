// SPDX-License-Identifier: GPL-2.0-or-later
// Copyright (C) 2026 the sawtooth authors; see LICENSE
// The run's files, in layouts the LAMMPS side also writes, so one analysis reads both.
#include "sawtooth_ref/output.h"

#include <algorithm>
#include <cerrno>
#include <cstdarg>
#include <cstdio>
#include <cstring>
#include <stdexcept>
#include <tuple>
#include <unistd.h>
#include <vector>

#include "sawtooth_ref/json.h"
#include "sawtooth_provenance.h"

namespace sawtooth_ref {

namespace {

[[noreturn]] void ioFailure(const std::string &what, const std::string &path)
{
  throw std::runtime_error("cannot " + what + " '" + path + "': " + std::strerror(errno));
}

std::FILE *openFile(const std::string &path, const char *mode)
{
  std::FILE *file = std::fopen(path.c_str(), mode);
  if (!file) ioFailure("open", path);
  return file;
}

void writeAndFlush(std::FILE *file, const std::string &text, const std::string &path)
{
  if (std::fwrite(text.data(), 1, text.size(), file) != text.size() || std::fflush(file) != 0)
    ioFailure("write", path);
}

std::string format(const char *fmt, ...) __attribute__((format(printf, 1, 2)));
std::string format(const char *fmt, ...)
{
  char buffer[512];
  va_list args;
  va_start(args, fmt);
  std::vsnprintf(buffer, sizeof buffer, fmt, args);
  va_end(args);
  return buffer;
}

Json numberList(const std::vector<double> &values)
{
  Json list = Json::array();
  for (const double x : values)
    list.push_back(jsonNumber(x));
  return list;
}

} // namespace

void writeFileAtomically(const std::string &path, const std::string &content)
{
  const std::string temporary = path + ".tmp";
  std::FILE *file = openFile(temporary, "w");
  const bool written = std::fwrite(content.data(), 1, content.size(), file) == content.size();
  if (std::fclose(file) != 0 || !written) ioFailure("write", temporary);
  if (std::rename(temporary.c_str(), path.c_str()) != 0) ioFailure("rename to", path);
}

StrataFile::StrataFile(const std::string &path) : file_(openFile(path, "w")), path_(path)
{
  writeAndFlush(file_,
                "# Chunk-averaged data for fix strata and group grains\n"
                "# Timestep Number-of-chunks Total-count\n"
                "# Chunk Coord1 Ncount vx density\n",
                path_);
}

StrataFile::~StrataFile()
{
  std::fclose(file_);
}

void StrataFile::write(const BlockRecord &block)
{
  double total = 0.0;
  for (int l = 0; l < block.levels(); ++l)
    total += block.ncount(l);
  std::string text = format("%ld %d %.12g\n", block.endStep, block.levels(), total);
  for (int l = 0; l < block.levels(); ++l)
    text += format("%d %.12g %.12g %.12g %.12g\n", l + 1, (l + 0.5) * block.dz, block.ncount(l),
                   block.velocity(l).value_or(0.0), block.density(l));
  writeAndFlush(file_, text, path_);
}

void writeSummary(const std::string &path, const RunInfo &info, const BlockSeries &series)
{
  const Params &p = *info.params;
  const BlockStat overall = series.overall();
  Json levels = Json::array();
  for (const LevelSummary &s : series.levels())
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
  json["blocks_done"] = series.blocksDone();
  json["blocks"] = p.blocks;
  json["block_cycles"] = p.blockCycles();
  json["equilibrate"] = p.equilibrate;
  json["cycles"] = p.cycles;
  json["overall"] = {{"v", jsonNumber(overall.mean)},
                     {"err", jsonNumber(overall.err)},
                     {"block_values", numberList(series.overallValues())}};
  json["levels"] = levels;
  json["levels_used"] = series.levelsUsed();
  json["above_fraction"] = jsonNumber(series.aboveFraction());
  json["steps_done"] = info.stepsDone;
  json["wall_time"] = jsonNumber(info.wallTime);
  json["steps_per_second"] = jsonNumber(stepRate);
  json["grain_steps_per_second"] = jsonNumber(stepRate * info.grains);
  writeFileAtomically(path, jsonText(json, 2) + "\n");
}

std::vector<AtomRef> atomsInIdOrder(const Simulation &sim)
{
  std::vector<AtomRef> order;
  for (std::size_t i = 0; i < sim.grains().size(); ++i)
    order.push_back({sim.grains().id[i], false, i});
  for (std::size_t b = 0; b < sim.base().size(); ++b)
    order.push_back({sim.base().id[b], true, b});
  std::sort(order.begin(), order.end());
  return order;
}

void writeSnapshot(const std::string &path, const Simulation &sim)
{
  const std::vector<AtomRef> order = atomsInIdOrder(sim);
  const Box &box = sim.box();
  std::string text =
      format("ITEM: TIMESTEP\n%ld\nITEM: NUMBER OF ATOMS\n%zu\n"
             "ITEM: BOX BOUNDS pp ff pp\n%.17g %.17g\n%.17g %.17g\n-0.5 0.5\n"
             "ITEM: ATOMS id type x y radius vx vy omegaz\n",
             sim.stepIndex(), order.size(), box.xlo, box.xlo + box.length, box.yLow, box.yHigh);
  const Grains &g = sim.grains();
  for (const auto &[id, isBase, k] : order) {
    if (isBase) {
      const Eigen::Vector2d x = sim.basePosition(k);
      text += format("%ld 2 %.17g %.17g %.17g 0 %.17g 0\n", id, x.x(), x.y(),
                     0.5 * sim.base().diameter[k], sim.baseVelocity());
    } else {
      text += format("%ld 1 %.17g %.17g %.17g %.17g %.17g %.17g\n", id, g.x[k].x(), g.x[k].y(),
                     0.5 * g.diameter[k], g.v[k].x(), g.v[k].y(), g.omega[k]);
    }
  }
  writeFileAtomically(path, text);
}

void writeForceDump(const std::string &path, const Simulation &sim)
{
  const Grains &grains = sim.grains();
  const std::vector<AtomRef> order = atomsInIdOrder(sim);

  std::string text =
      format("# id fx fy tz x y vx vy omega  (step %ld, time %.17g; grains: pair + gravity, "
             "base disks: pair reaction only)\n",
             sim.stepIndex(), sim.time());
  for (const auto &[id, isBase, k] : order) {
    if (isBase) {
      const Eigen::Vector2d x = sim.basePosition(k);
      text += format("%ld %.17g %.17g %.17g %.17g %.17g %.17g %.17g %.17g\n", id,
                     sim.baseForces()[k].x(), sim.baseForces()[k].y(), sim.baseTorques()[k], x.x(),
                     x.y(), 0.0, sim.baseVelocity(), 0.0);
    } else {
      text += format("%ld %.17g %.17g %.17g %.17g %.17g %.17g %.17g %.17g\n", id,
                     sim.grainForces()[k].x(), sim.grainForces()[k].y(), sim.grainTorques()[k],
                     grains.x[k].x(), grains.x[k].y(), grains.v[k].x(), grains.v[k].y(),
                     grains.omega[k]);
    }
  }
  writeFileAtomically(path, text);
}

TrajectoryFile::TrajectoryFile(const std::string &path) : file_(openFile(path, "w")), path_(path)
{
  writeAndFlush(
      file_,
      "# step id x y vx vy omega  (x wrapped into the box, as LAMMPS' x; compare modulo L)\n",
      path_);
}

TrajectoryFile::~TrajectoryFile()
{
  std::fclose(file_);
}

void TrajectoryFile::write(const Simulation &sim)
{
  const Grains &grains = sim.grains();
  std::string text;
  for (std::size_t i = 0; i < grains.size(); ++i)
    text +=
        format("%ld %ld %.17g %.17g %.17g %.17g %.17g\n", sim.stepIndex(), grains.id[i],
               grains.x[i].x(), grains.x[i].y(), grains.v[i].x(), grains.v[i].y(), grains.omega[i]);
  writeAndFlush(file_, text, path_);
}

} // namespace sawtooth_ref
