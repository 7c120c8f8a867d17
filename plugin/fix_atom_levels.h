// SPDX-License-Identifier: GPL-2.0-or-later
// Copyright (C) 2026 the sawtooth authors; see LICENSE
/* The base of the fixes that give each atom a level for the current cycle (fix flow/strata's
   levels, fix flow/field's height bins): one double per atom (-1: none), so that it travels in
   LAMMPS's exchange buffers, kept through exchange, sorting and restart files. */

#ifndef SAWTOOTH_FIX_ATOM_LEVELS_H
#define SAWTOOTH_FIX_ATOM_LEVELS_H

#include "fix.h"

#include "atom.h"
#include "memory.h"

#include <string>

namespace LAMMPS_NS {

class FixAtomLevels : public Fix {
 public:
  FixAtomLevels(class LAMMPS *lmp, int narg, char **arg) : Fix(lmp, narg, arg) {}
  // The callbacks go only where keep_levels() added them: a fix whose constructor stopped
  // before is not in the fix list, and LAMMPS stops on a callback it cannot find.
  ~FixAtomLevels() override
  {
    if (kept) {
      atom->delete_callback(id, Atom::GROW);
      atom->delete_callback(id, Atom::RESTART);
    }
    memory->destroy(level);
  }

  void grow_arrays(int nmax) override
  {
    memory->grow(level, nmax, (std::string(style) + ":level").c_str());
  }
  void copy_arrays(int i, int j, int) override { level[j] = level[i]; }
  void set_arrays(int i) override { level[i] = -1.0; }
  int pack_exchange(int i, double *buf) override
  {
    buf[0] = level[i];
    return 1;
  }
  int unpack_exchange(int nlocal, double *buf) override
  {
    level[nlocal] = buf[0];
    return 1;
  }
  // A restart file holds, per atom, each fix's values after their count.
  int pack_restart(int i, double *buf) override
  {
    buf[0] = 2;
    buf[1] = level[i];
    return 2;
  }
  void unpack_restart(int nlocal, int nth) override
  {
    double **extra = atom->extra;
    int m = 0;
    for (int k = 0; k < nth; k++) m += (int) extra[nlocal][m];
    level[nlocal] = extra[nlocal][m + 1];
  }
  int size_restart(int) override { return 2; }
  int maxsize_restart() override { return 2; }

 protected:
  // the level of each local atom in the current cycle (-1: none)
  double *level = nullptr;

  // The levels kept from now on, none yet: called last in the constructor, once nothing there
  // can stop any more.
  void keep_levels()
  {
    restart_peratom = 1;
    grow_arrays(atom->nmax);
    atom->add_callback(Atom::GROW);
    atom->add_callback(Atom::RESTART);
    kept = true;
    for (int i = 0; i < atom->nlocal; i++) level[i] = -1.0;
  }
  double levels_memory() const { return (double) atom->nmax * sizeof(double); }

 private:
  bool kept = false;
};

}    // namespace LAMMPS_NS

#endif
