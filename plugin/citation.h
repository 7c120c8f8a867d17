// SPDX-License-Identifier: GPL-2.0-or-later
// Copyright (C) 2026 the sawtooth authors; see LICENSE
/* What a run with the sawtooth styles cites through LAMMPS's citation reminder: the software (its
   version) and the paper whose model it implements, one text for every style, so that LAMMPS
   lists it once (on the screen its first line; the BibTeX in the log, or in the file of -cite). */
#pragma once

namespace Sawtooth {
extern const char *const CITATION;
}
