// SPDX-License-Identifier: GPL-2.0-or-later
// Copyright (C) 2026 the sawtooth authors; see LICENSE
// The flow field's bins and sums (sawtooth_ref/flow_field.h).
#include "sawtooth_ref/flow_field.h"

#include <cmath>

#include "sawtooth_ref/scene.h"
#include "sawtooth_ref/series.h"
#include "sawtooth_ref/strata.h"

namespace sawtooth_ref {

FieldRecorder::FieldRecorder(const FieldGrid &grid)
    : grid_(grid), phaseSteps_(grid.nphase, 0), sums_(fieldQuantities * bins(), 0.0)
{
  // the sampled steps of a cycle, among 1..N after its base minimum; step N is the next
  // minimum, phase 0
  const long n = grid_.stepsPerCycle;
  for (long k = grid_.every; k <= n; k += grid_.every)
    ++phaseSteps_[static_cast<std::size_t>((k % n) * grid_.nphase / n)];
}

void FieldRecorder::assignHeights(const std::vector<Eigen::Vector2d> &x)
{
  zbin_.resize(x.size());
  for (std::size_t i = 0; i < x.size(); ++i)
    zbin_[i] = levelOf(x[i].y(), grid_.y0, grid_.dz, grid_.nz);
}

void FieldRecorder::accumulate(long inCycle, const Grains &grains)
{
  const FieldGrid &g = grid_;
  const int phase = static_cast<int>(inCycle * g.nphase / g.stepsPerCycle);
  const double pi = 3.14159265358979323846;
  const double base = g.moving
                          ? g.amplitude * (1.0 - std::cos(2.0 * pi * static_cast<double>(inCycle) /
                                                          static_cast<double>(g.stepsPerCycle)))
                          : 0.0;
  double *phaseSums =
      sums_.data() + static_cast<std::size_t>(fieldQuantities) * phase * g.nz * g.nx;
  const double perWidth = 1.0 / g.toothWidth;
  for (std::size_t i = 0; i < grains.size(); ++i) {
    const Eigen::Vector2d &x = grains.x[i];
    total_ += 1.0;
    const int iz = g.moving ? levelOf(x.y(), g.y0 + base, g.dz, g.nz) : zbin_[i];
    if (iz >= g.nz) {
      above_ += 1.0;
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
}

void FieldRecorder::closeBlock()
{
  blocks_.push_back(sums_);
  blockAbove_.push_back(above_);
  blockTotal_.push_back(total_);
  std::fill(sums_.begin(), sums_.end(), 0.0);
  above_ = total_ = 0.0;
}

// The sums are kept bin-major (quantity fastest) while accumulating; the file is
// quantity-major, as fix flow/field writes it.
std::string FieldRecorder::npy() const
{
  const std::size_t n = static_cast<std::size_t>(bins());
  std::vector<double> values;
  values.reserve(blocks_.size() * fieldQuantities * n);
  for (const std::vector<double> &block : blocks_)
    for (int q = 0; q < fieldQuantities; ++q)
      for (std::size_t bin = 0; bin < n; ++bin)
        values.push_back(block[bin * fieldQuantities + q]);
  return npyArray(values, {blocks_.size(), static_cast<std::size_t>(fieldQuantities),
                           static_cast<std::size_t>(grid_.nphase),
                           static_cast<std::size_t>(grid_.nz), static_cast<std::size_t>(grid_.nx)});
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
  json["data"] = {{"file", "field.npy"},
                  {"shape", {blocks_.size(), fieldQuantities, g.nphase, g.nz, g.nx}},
                  {"axes", {"block", "quantity", "phase", "z", "x"}},
                  {"quantities", names}};
  Json above = Json::array(), total = Json::array();
  for (std::size_t b = 0; b < blocks_.size(); ++b) {
    above.push_back(jsonNumber(blockAbove_[b]));
    total.push_back(jsonNumber(blockTotal_[b]));
  }
  json["above"] = above;
  json["total"] = total;
  return json;
}

} // namespace sawtooth_ref
