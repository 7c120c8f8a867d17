// SPDX-License-Identifier: GPL-2.0-or-later
// Copyright (C) 2026 the sawtooth authors; see LICENSE
/* The pair style's own half neighbour list on one rank (docs/performance.md, "The LAMMPS path"):
   the pairs within their type pair's neighbour cutoff, from cells of the atoms' own bounding
   box, with branch-free appends. Plain arrays in, plain arrays out: no LAMMPS class is read. */

#ifndef SAWTOOTH_PAIR_LIST_H
#define SAWTOOTH_PAIR_LIST_H

#include <vector>

namespace Sawtooth {

// The rank's atoms as a build reads them: locals first, then ghosts.
struct ListAtoms {
  const double (*x)[3];
  const double *radius;
  const int *type;
  const int *mask;
  int centers;    // the locals [0, centers) own the pairs (all locals, or the first group's)
  int nlocal;     // ghosts are [nlocal, nall)
  int nall;
  int groupbit;    // a ghost is listed only if its mask has this bit (0: every ghost)
};

// The reach of each type pair, squared (LAMMPS's neighbour cutoff: contact range of the type's
// largest radii + skin), 0 for a type pair that does not interact: reach_sq[ti * stride + tj].
struct ListRule {
  const double *reach_sq;
  int stride;
};

class PairList {
 public:
  // Every pair closer than its type pair's reach, once on this rank: a pair of locals always, a local and
  // a ghost only if the ghost lies above the local (larger y, or equal y and larger x). That is
  // LAMMPS's rule for half lists with newton on: a pair seen on two ranks, or twice on one rank
  // through periodic images, is kept by exactly one of them. Returns -1, or the index of an atom
  // whose position is not finite (the list is then empty).
  int build(const ListAtoms &atoms, const ListRule &rule);

  int inum() const { return (int) ilist_.size(); }
  const int *ilist() const { return ilist_.data(); }
  const int *numneigh() const { return numneigh_.data(); }
  int *const *firstneigh() const { return firstneigh_.data(); }
  int pairs() const { return (int) neigh_.size(); }
  // the largest radius of each type over the atoms listed by the last build (0: none)
  const std::vector<double> &max_radius() const { return max_radius_; }
  double memory_usage() const;

 private:
  // the listed atoms by cell: positions, types and atom indices; cell_start is the CSR
  std::vector<double> bx_, by_;
  std::vector<int> bt_, bi_, cell_of_, cell_start_, cursor_, members_;
  // pairs as found (owner, partner), then by owner
  std::vector<int> owner_, partner_;
  std::vector<int> ilist_, numneigh_, neigh_;
  std::vector<int *> firstneigh_;
  std::vector<double> max_radius_;
};

}    // namespace Sawtooth

#endif
