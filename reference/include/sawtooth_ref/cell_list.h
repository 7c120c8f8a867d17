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
  // Bins points (offset by (0, -yShift)) into cells of side >= minCell covering [ylo, yhi].
  void build(const std::vector<Eigen::Vector2d> &points, double yShift, double xlo, double length,
             double ylo, double yhi, double minCell);

  // Calls visit(index) for every point binned in the 3 x 3 cells around p (p in the grid's frame).
  // Cells of a row are contiguous in the binned order, so away from the periodic seam the
  // three cells of a row are one range.
  template <class Visit> void forNeighbourCells(const Eigen::Vector2d &p, Visit &&visit) const
  {
    const int cy = static_cast<int>(std::floor((p.y() - ylo_) / cellH_));
    if (cy < -1 || cy > ny_) return;
    const int cx = cellX(p.x());
    const int *start = start_.data();
    const int *items = items_.data();
    for (int yy = std::max(cy - 1, 0); yy <= std::min(cy + 1, ny_ - 1); ++yy) {
      const int row = yy * nx_;
      if (cx > 0 && cx < nx_ - 1) {
        for (int k = start[row + cx - 1]; k < start[row + cx + 2]; ++k)
          visit(items[k]);
      } else {
        const int columns[3] = {cx == 0 ? nx_ - 1 : cx - 1, cx, cx == nx_ - 1 ? 0 : cx + 1};
        for (const int xx : columns)
          for (int k = start[row + xx]; k < start[row + xx + 1]; ++k)
            visit(items[k]);
      }
    }
  }

  // Calls visit(a, b) once for every pair of binned points in the same or adjacent cells: each
  // cell meets itself, its right neighbour and the three cells of the row above.
  template <class Visit> void forEachNearbyPair(Visit &&visit) const
  {
    const int *start = start_.data();
    const int *items = items_.data();
    for (int cy = 0; cy < ny_; ++cy) {
      for (int cx = 0; cx < nx_; ++cx) {
        const int c = cy * nx_ + cx;
        const int right = cy * nx_ + (cx == nx_ - 1 ? 0 : cx + 1);
        for (int ka = start[c]; ka < start[c + 1]; ++ka) {
          const int a = items[ka];
          for (int kb = ka + 1; kb < start[c + 1]; ++kb)
            visit(a, items[kb]);
          for (int kb = start[right]; kb < start[right + 1]; ++kb)
            visit(a, items[kb]);
          if (cy + 1 == ny_) continue;
          const int above = (cy + 1) * nx_;
          if (cx > 0 && cx < nx_ - 1) {
            for (int kb = start[above + cx - 1]; kb < start[above + cx + 2]; ++kb)
              visit(a, items[kb]);
          } else {
            const int columns[3] = {cx == 0 ? nx_ - 1 : cx - 1, cx, cx == nx_ - 1 ? 0 : cx + 1};
            for (const int xx : columns)
              for (int kb = start[above + xx]; kb < start[above + xx + 1]; ++kb)
                visit(a, items[kb]);
          }
        }
      }
    }
  }

  int points() const { return static_cast<int>(items_.size()); }
  int maxOccupancy() const { return maxOccupancy_; } // most points in one cell

private:
  // Column of x, folded into [0, nx) (x may sit a little outside the box between wraps).
  int cellX(double x) const
  {
    const int cx = static_cast<int>(std::floor((x - xlo_) / cellW_)) % nx_;
    return cx < 0 ? cx + nx_ : cx;
  }

  double xlo_ = 0.0, ylo_ = 0.0, cellW_ = 1.0, cellH_ = 1.0;
  int nx_ = 0, ny_ = 0;
  int maxOccupancy_ = 0;
  std::vector<int> start_; // CSR over cells
  std::vector<int> items_;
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
  std::size_t count = 0;
};

// Grain-grain pairs, each once, within 2^(1/6) sigma_ij + skin.
void buildGrainPairs(const CellGrid &grid, const std::vector<Eigen::Vector2d> &x,
                     const std::vector<double> &diameter, double length, double skin,
                     NeighbourList &list);

// Grain-base pairs, in the base's rest frame (grain y shifted down by the base offset).
void buildGrainBasePairs(const CellGrid &baseGrid, const std::vector<Eigen::Vector2d> &x,
                         const std::vector<double> &diameter, double baseOffset,
                         const std::vector<Eigen::Vector2d> &baseRest,
                         const std::vector<double> &baseDiameter, double length, double skin,
                         NeighbourList &list);

} // namespace sawtooth_ref
