// SPDX-License-Identifier: GPL-2.0-or-later
// Copyright (C) 2026 the sawtooth authors; see LICENSE
/* Every rank's values, on every rank, in rank order: what a fix needs when each rank holds a
   part of something all must see whole (the base's disks, the depths of a cell's grains). */

#ifndef SAWTOOTH_RANK_GATHER_H
#define SAWTOOTH_RANK_GATHER_H

#include "mpi.h"

#include <vector>

namespace Sawtooth {

// The concatenation of mine over the ranks of world, rank 0's first.
inline std::vector<double> gather_on_all(const std::vector<double> &mine, MPI_Comm world)
{
  int n = (int) mine.size(), nprocs = 1;
  MPI_Comm_size(world, &nprocs);
  std::vector<int> counts(nprocs), offsets(nprocs, 0);
  MPI_Allgather(&n, 1, MPI_INT, counts.data(), 1, MPI_INT, world);
  for (int p = 1; p < nprocs; p++) offsets[p] = offsets[p - 1] + counts[p - 1];
  std::vector<double> all(offsets[nprocs - 1] + counts[nprocs - 1]);
  MPI_Allgatherv(mine.data(), n, MPI_DOUBLE, all.data(), counts.data(), offsets.data(), MPI_DOUBLE,
                 world);
  return all;
}

}    // namespace Sawtooth

#endif
