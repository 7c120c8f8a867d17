// SPDX-License-Identifier: GPL-2.0-or-later
// Copyright (C) 2026 the sawtooth authors; see LICENSE
/* Where a fix's loop over its group's local atoms may stop: with 'atom_modify first' on the
   group its atoms come first (LAMMPS's own integrators stop there too). */

#ifndef SAWTOOTH_GROUP_END_H
#define SAWTOOTH_GROUP_END_H

#include "atom.h"

namespace Sawtooth {

// One past the last local atom of group igroup.
inline int group_end(const LAMMPS_NS::Atom *atom, int igroup)
{
  return igroup == atom->firstgroup ? atom->nfirst : atom->nlocal;
}

}    // namespace Sawtooth

#endif
