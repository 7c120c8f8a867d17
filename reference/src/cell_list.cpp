// SPDX-License-Identifier: GPL-2.0-or-later
// Copyright (C) 2026 the sawtooth authors; see LICENSE
// Binning by counting sort and neighbour-list construction over the 3 x 3 cell stencil.
#include "sawtooth_ref/cell_list.h"

#include <stdexcept>
#include <string>

#include "sawtooth_ref/contact.h"

namespace sawtooth_ref {

void CellGrid::build(const std::vector<Eigen::Vector2d> &points, double yShift, double xlo,
                     double length, double ylo, double yhi, double minCell)
{
  xlo_ = xlo;
  ylo_ = ylo;
  nx_ = static_cast<int>(std::floor(length / minCell));
  // Fewer than 3 columns would make the x stencil visit one column twice.
  if (nx_ < 3)
    throw std::invalid_argument("box width " + std::to_string(length) +
                                " is below 3 interaction ranges (" + std::to_string(3 * minCell) +
                                "): too narrow for the cell list");
  cellW_ = length / nx_;
  const double extent = std::max(yhi - ylo, 0.0);
  const double rows = std::floor(extent / minCell);
  if (rows > 1e6)
    throw std::runtime_error("cell list: grains spread over y = " + std::to_string(ylo) + " .. " +
                             std::to_string(yhi));
  ny_ = std::max(1, static_cast<int>(rows));
  cellH_ = std::max(extent / ny_, minCell);

  const int cells = nx_ * ny_;
  start_.assign(cells + 1, 0);
  cellOf_.resize(points.size());
  for (std::size_t k = 0; k < points.size(); ++k) {
    const int cy = std::clamp(static_cast<int>(std::floor((points[k].y() - yShift - ylo) / cellH_)),
                              0, ny_ - 1);
    cellOf_[k] = cy * nx_ + cellX(points[k].x());
    ++start_[cellOf_[k] + 1];
  }
  maxOccupancy_ = 0;
  for (int c = 0; c < cells; ++c)
    maxOccupancy_ = std::max(maxOccupancy_, start_[c + 1]);
  for (int c = 0; c < cells; ++c)
    start_[c + 1] += start_[c];
  cursor_.assign(start_.begin(), start_.end() - 1);
  items_.resize(points.size());
  for (std::size_t k = 0; k < points.size(); ++k)
    items_[cursor_[cellOf_[k]]++] = static_cast<int>(k);
}

namespace {

// Room for `room` more entries after the first count.
void reserve(NeighbourList &list, std::size_t room)
{
  if (list.pairs.size() >= list.count + room) return;
  list.pairs.resize(2 * (list.count + room));
  list.cutoffSq.resize(list.pairs.size());
}

} // namespace

// Candidates are written unconditionally and kept by advancing the output only when they
// qualify: the tests are unpredictable, and branch-free appends are several times faster.
void buildGrainPairs(const CellGrid &grid, const std::vector<Eigen::Vector2d> &x,
                     const std::vector<double> &diameter, double length, double skin,
                     NeighbourList &list)
{
  const double cut = cutoffFactor();
  // Each point meets at most the points of 5 cells (own, right, three above).
  const std::size_t room = static_cast<std::size_t>(grid.points()) * 5 * grid.maxOccupancy();
  list.count = 0;
  reserve(list, room);
  PairIndex *pairs = list.pairs.data();
  double *cutoffSq = list.cutoffSq.data();
  std::size_t n = 0;
  const Eigen::Vector2d *xs = x.data();
  const double *ds = diameter.data();
  grid.forEachNearbyPair([&](int a, int b) {
    const double dx = minimumImage(xs[a].x() - xs[b].x(), length);
    const double dy = xs[a].y() - xs[b].y();
    const double range = cut * 0.5 * (ds[a] + ds[b]) + skin;
    const double sigma = 0.5 * (ds[a] + ds[b]);
    pairs[n] = {a, b};
    cutoffSq[n] = cutoffFactorSq * sigma * sigma;
    n += dx * dx + dy * dy < range * range;
  });
  list.count = n;
}

void buildGrainBasePairs(const CellGrid &baseGrid, const std::vector<Eigen::Vector2d> &x,
                         const std::vector<double> &diameter, double baseOffset,
                         const std::vector<Eigen::Vector2d> &baseRest,
                         const std::vector<double> &baseDiameter, double length, double skin,
                         NeighbourList &list)
{
  const double cut = cutoffFactor();
  const std::size_t room = 9 * static_cast<std::size_t>(baseGrid.maxOccupancy());
  list.count = 0;
  for (std::size_t i = 0; i < x.size(); ++i) {
    reserve(list, room);
    PairIndex *pairs = list.pairs.data();
    double *cutoffSq = list.cutoffSq.data();
    std::size_t n = list.count;
    const Eigen::Vector2d p(x[i].x(), x[i].y() - baseOffset);
    const double di = diameter[i];
    const int self = static_cast<int>(i);
    const Eigen::Vector2d *rest = baseRest.data();
    const double *ds = baseDiameter.data();
    baseGrid.forNeighbourCells(p, [&](int b) {
      const double dx = minimumImage(p.x() - rest[b].x(), length);
      const double dy = p.y() - rest[b].y();
      const double range = cut * 0.5 * (di + ds[b]) + skin;
      const double sigma = 0.5 * (di + ds[b]);
      pairs[n] = {self, b};
      cutoffSq[n] = cutoffFactorSq * sigma * sigma;
      n += dx * dx + dy * dy < range * range;
    });
    list.count = n;
  }
}

} // namespace sawtooth_ref
