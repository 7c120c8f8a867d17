// SPDX-License-Identifier: GPL-2.0-or-later
// Copyright (C) 2026 the sawtooth authors; see LICENSE
// Uniform bins (periodic in x, bounded in y) and the Verlet neighbour lists built from them.
#pragma once

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <vector>

namespace sawtooth_ref {

// Minimum-image separation in x for a periodic length L (|dx| is far below L in practice).
inline double minimumImage(double dx, double length)
{
  if (dx > 0.5 * length) return dx - length;
  if (dx < -0.5 * length) return dx + length;
  return dx;
}

class CellGrid {
public:
  // Bins points of the given diameters (offset by (0, -yShift)) into cells of side >= minCell
  // covering [ylo, yhi].
  void build(const std::vector<Eigen::Vector2d> &points, const std::vector<double> &diameters,
             double yShift, double xlo, double length, double ylo, double yhi, double minCell);

  // Calls visit(k0, k1) for the binned points [k0, k1) of the 3 x 3 cells around p (p in the
  // grid's frame), row by row, each row's columns from left to right. Cells of a row are
  // contiguous in the binned order, so away from the periodic seam a row is one range.
  template <class Visit> void forNeighbourRanges(const Eigen::Vector2d &p, Visit &&visit) const
  {
    const int cy = static_cast<int>(std::floor((p.y() - ylo_) / cellH_));
    if (cy < -1 || cy > ny_) return;
    const int cx = cellX(p.x());
    for (int yy = std::max(cy - 1, 0); yy <= std::min(cy + 1, ny_ - 1); ++yy)
      visitRow(yy * nx_, cx, visit);
  }

  // For every binned point ka, calls point(ka) and then range(k0, k1) for the binned points
  // [k0, k1) it meets, so that every pair of points in the same or adjacent cells is met once:
  // each cell meets itself, its right neighbour and the three cells of the row above, in that
  // order (a cell and its right neighbour are one range away from the seam).
  template <class Point, class Range> void forEachNearbyRange(Point &&point, Range &&range) const
  {
    const int *start = start_.data();
    for (int cy = 0; cy < ny_; ++cy) {
      for (int cx = 0; cx < nx_; ++cx) {
        const int c = cy * nx_ + cx;
        for (int ka = start[c]; ka < start[c + 1]; ++ka) {
          point(ka);
          if (cx < nx_ - 1) {
            range(ka + 1, start[c + 2]);
          } else {
            range(ka + 1, start[c + 1]);
            range(start[cy * nx_], start[cy * nx_ + 1]);
          }
          if (cy + 1 < ny_) visitRow((cy + 1) * nx_, cx, range);
        }
      }
    }
  }

  int points() const { return static_cast<int>(items_.size()); }
  int maxOccupancy() const { return maxOccupancy_; } // most points in one cell
  // The binned points, side by side: binned k is point items()[k], at (binnedX()[k],
  // binnedY()[k]) as given to build (not shifted), of diameter binnedD()[k]; each cell is a
  // contiguous range of k.
  const int *items() const { return items_.data(); }
  const double *binnedX() const { return binnedX_.data(); }
  const double *binnedY() const { return binnedY_.data(); }
  const double *binnedD() const { return binnedD_.data(); }

private:
  // Column of x, folded into [0, nx) (x may sit a little outside the box between wraps).
  int cellX(double x) const
  {
    const int cx = static_cast<int>(std::floor((x - xlo_) / cellW_)) % nx_;
    return cx < 0 ? cx + nx_ : cx;
  }

  // visit(k0, k1) for columns cx - 1, cx and cx + 1 (periodic) of the row starting at cell row.
  template <class Visit> void visitRow(int row, int cx, Visit &&visit) const
  {
    const int *start = start_.data();
    if (cx > 0 && cx < nx_ - 1) {
      visit(start[row + cx - 1], start[row + cx + 2]);
    } else {
      const int columns[3] = {cx == 0 ? nx_ - 1 : cx - 1, cx, cx == nx_ - 1 ? 0 : cx + 1};
      for (const int xx : columns)
        visit(start[row + xx], start[row + xx + 1]);
    }
  }

  double xlo_ = 0.0, ylo_ = 0.0, cellW_ = 1.0, cellH_ = 1.0;
  int nx_ = 0, ny_ = 0;
  int maxOccupancy_ = 0;
  std::vector<int> start_; // CSR over cells
  std::vector<int> items_;
  std::vector<double> binnedX_, binnedY_, binnedD_;
  std::vector<int> cellOf_;
  std::vector<int> cursor_;
};

// Candidate pairs (grain i, partner j) within cutoff + skin, as one flat array so that force
// loops run as a single long loop: pairs[0 .. count); entries past count are scratch space.
struct PairIndex {
  int i, j;
};
struct NeighbourList {
  std::vector<PairIndex> pairs;
  std::vector<double> cutoffSq; // 2^(1/3) sigma_ij^2 of each pair: the force loop's test
  std::vector<double> innerSq;  // (2^(1/6) sigma_ij + the inner shell)^2: grain-base list only
  std::size_t count = 0;
};

// The builds write a list and its inner list: the pairs of the list closer than 2^(1/6)
// sigma_ij + shell, in the same order (see Simulation::updateListsIfNeeded).

// Grain-grain pairs of the grains binned in grid, each once, within 2^(1/6) sigma_ij + skin.
void buildGrainPairs(const CellGrid &grid, double length, double skin, double shell,
                     NeighbourList &list, NeighbourList &inner);

// Grain-base pairs, with the base disks binned at rest in baseGrid (grain y shifted down by the
// base offset).
void buildGrainBasePairs(const CellGrid &baseGrid, const std::vector<Eigen::Vector2d> &x,
                         const std::vector<double> &diameter, double baseOffset, double length,
                         double skin, double shell, NeighbourList &list, NeighbourList &inner);

} // namespace sawtooth_ref
