// SPDX-License-Identifier: GPL-2.0-or-later
// Copyright (C) 2026 the sawtooth authors; see LICENSE
// The flow field's bins and sums (sawtooth_ref/flow_field.h).
#include "sawtooth_ref/flow_field.h"

#include <cmath>
#include <stdexcept>

#include "sawtooth_ref/scene.h"
#include "sawtooth_ref/series.h"
#include "sawtooth_ref/strata.h"

namespace sawtooth_ref {

FieldRecorder::FieldRecorder(const FieldGrid &grid)
    : grid_(grid), phaseSteps_(grid.nphase, 0), sums_(fieldQuantities * bins(), 0.0),
      forceSums_(grid.forces ? forceQuantities * grid.nphase * (grid.nz + 1) : 0, 0.0)
{
  // the sampled steps of a cycle, among 1..N after its base minimum; step N is the next
  // minimum, phase 0
  const long n = grid_.stepsPerCycle;
  for (long k = grid_.every; k <= n; k += grid_.every)
    ++phaseSteps_[static_cast<std::size_t>((k % n) * grid_.nphase / n)];
}

void FieldRecorder::assignHeights(const Grains &grains, bool transfer)
{
  flushForces(); // the pending impulses are the old levels'
  const bool first = zbin_.size() != grains.size();
  zbin_.resize(grains.size());
  double *moved = forceSums_.data() + forceIndex(2, 0, 0);
  for (std::size_t i = 0; i < grains.size(); ++i) {
    const int level = levelOf(grains.x[i].y(), grid_.y0, grid_.dz, grid_.nz);
    if (transfer && !first && level != zbin_[i]) {
      const double p = grains.mass[i] * grains.v[i].x();
      moved[level] += p;
      moved[zbin_[i]] -= p;
    }
    zbin_[i] = level;
  }
}

// Each grain's impulses are summed apart while the phase bin lasts (a contiguous pass that
// vectorises), and go to its level when the bin ends, the levels change or the block closes:
// one scatter per grain and phase bin instead of one per grain and step.
void FieldRecorder::accumulateForces(long inCycle, double weight, const StepForces &forces)
{
  if (!forces.total) throw std::logic_error("the field's balance needs the step's forces");
  const int phase = phaseOf(inCycle);
  if (phase != pendingPhase_) flushForces();
  pendingPhase_ = phase;
  const std::size_t n = zbin_.size();
  grainImpulse_.resize(n, 0.0);
  grainBaseImpulse_.resize(n, 0.0);
  const double *f = forces.total->data()->data(); // f[2 i]: grain i's fx
  double *all = grainImpulse_.data();
  for (std::size_t i = 0; i < n; ++i)
    all[i] += weight * f[2 * i];
  double *base = grainBaseImpulse_.data();
  for (std::size_t c = 0; c < forces.baseContacts; ++c)
    base[forces.basePair[c].i] += weight * forces.baseFx[c];
}

void FieldRecorder::flushForces()
{
  if (pendingPhase_ < 0) return;
  double *all = forceSums_.data() + forceIndex(0, pendingPhase_, 0);
  double *base = forceSums_.data() + forceIndex(1, pendingPhase_, 0);
  for (std::size_t i = 0; i < zbin_.size(); ++i) {
    all[zbin_[i]] += grainImpulse_[i];
    base[zbin_[i]] += grainBaseImpulse_[i];
  }
  std::fill(grainImpulse_.begin(), grainImpulse_.end(), 0.0);
  std::fill(grainBaseImpulse_.begin(), grainBaseImpulse_.end(), 0.0);
  pendingPhase_ = -1;
}

void FieldRecorder::accumulate(long inCycle, const Grains &grains)
{
  const FieldGrid &g = grid_;
  const int phase = phaseOf(inCycle);
  const double pi = 3.14159265358979323846;
  const double base = g.moving
                          ? g.amplitude * (1.0 - std::cos(2.0 * pi * static_cast<double>(inCycle) /
                                                          static_cast<double>(g.stepsPerCycle)))
                          : 0.0;
  double *phaseSums =
      sums_.data() + static_cast<std::size_t>(fieldQuantities) * phase * g.nz * g.nx;
  const double perWidth = 1.0 / g.toothWidth;
  // a local tally: the stores into the bins could alias a member, which would then be
  // reloaded every grain
  double above = 0.0;
  for (std::size_t i = 0; i < grains.size(); ++i) {
    const Eigen::Vector2d &x = grains.x[i];
    const int iz = g.moving ? levelOf(x.y(), g.y0 + base, g.dz, g.nz) : zbin_[i];
    if (iz >= g.nz) {
      above += 1.0;
      continue;
    }
    const double u = (x.x() - g.x0) * perWidth;
    const int ix = std::min(static_cast<int>((u - std::floor(u)) * g.nx), g.nx - 1);
    const Eigen::Vector2d &v = grains.v[i];
    const double m = grains.mass[i];
    double *b = phaseSums + static_cast<std::size_t>(fieldQuantities) * (iz * g.nx + ix);
    b[0] += 1.0;
    b[1] += v.x();
    b[2] += v.y();
    b[3] += m;
    b[4] += m * v.x();
    b[5] += m * v.y();
    b[6] += m * v.squaredNorm();
    b[7] += m * v.x() * v.y();
  }
  above_ += above;
  total_ += static_cast<double>(grains.size());
}

void FieldRecorder::closeBlock()
{
  flushForces();
  // the file's layout, quantity-major, kept for the writes to come
  const std::size_t n = static_cast<std::size_t>(bins());
  for (int q = 0; q < fieldQuantities; ++q)
    for (std::size_t bin = 0; bin < n; ++bin)
      fileValues_.push_back(sums_[bin * fieldQuantities + q]);
  ++blocksDone_;
  blockAbove_.push_back(above_);
  blockTotal_.push_back(total_);
  forceValues_.insert(forceValues_.end(), forceSums_.begin(), forceSums_.end());
  std::fill(forceSums_.begin(), forceSums_.end(), 0.0);
  std::fill(sums_.begin(), sums_.end(), 0.0);
  above_ = total_ = 0.0;
}

// The sums are kept bin-major (quantity fastest) while accumulating; the file is
// quantity-major, as fix flow/field writes it (closeBlock turns each block over once).
std::string FieldRecorder::npy() const
{
  const std::size_t blocks = static_cast<std::size_t>(blocksDone_);
  return npyArray(fileValues_,
                  {blocks, static_cast<std::size_t>(fieldQuantities),
                   static_cast<std::size_t>(grid_.nphase), static_cast<std::size_t>(grid_.nz),
                   static_cast<std::size_t>(grid_.nx)});
}

std::string FieldRecorder::forcesNpy() const
{
  return npyArray(forceValues_,
                  {static_cast<std::size_t>(blocksDone_), static_cast<std::size_t>(forceQuantities),
                   static_cast<std::size_t>(grid_.nphase), static_cast<std::size_t>(grid_.nz + 1)});
}

Json FieldRecorder::describe() const
{
  const FieldGrid &g = grid_;
  Json names = Json::array();
  for (const char *name : fieldQuantityNames)
    names.push_back(name);
  Json json = Json::object();
  json["grid"] = {{"nx", g.nx},
                  {"nz", g.nz},
                  {"nphase", g.nphase},
                  {"tooth_width", jsonNumber(g.toothWidth)},
                  {"xorigin", jsonNumber(g.x0)},
                  {"y0", jsonNumber(g.y0)},
                  {"dz", jsonNumber(g.dz)},
                  {"height", g.moving ? "moving" : "cycle"},
                  {"amplitude", jsonNumber(g.amplitude)}};
  json["every"] = g.every;
  json["phase_steps"] = phaseSteps_;
  json["data"] = {
      {"file", "field.npy"},
      {"shape", {static_cast<std::size_t>(blocksDone_), fieldQuantities, g.nphase, g.nz, g.nx}},
      {"axes", {"block", "quantity", "phase", "z", "x"}},
      {"quantities", names}};
  if (g.forces) {
    Json forceNames = Json::array();
    for (const char *name : forceQuantityNames)
      forceNames.push_back(name);
    // the kernel's base is no fix: "fix" is null
    json["forces"] = {
        {"file", "field.forces.npy"},
        {"fix", Json(nullptr)},
        {"shape", {static_cast<std::size_t>(blocksDone_), forceQuantities, g.nphase, g.nz + 1}},
        {"axes", {"block", "quantity", "phase", "level"}},
        {"quantities", forceNames}};
  } else {
    json["forces"] = Json(nullptr);
  }
  Json above = Json::array(), total = Json::array();
  for (std::size_t b = 0; b < static_cast<std::size_t>(blocksDone_); ++b) {
    above.push_back(jsonNumber(blockAbove_[b]));
    total.push_back(jsonNumber(blockTotal_[b]));
  }
  json["above"] = above;
  json["total"] = total;
  return json;
}

} // namespace sawtooth_ref
