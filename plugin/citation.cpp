// SPDX-License-Identifier: GPL-2.0-or-later
// Copyright (C) 2026 the sawtooth authors; see LICENSE
/* The citation text of citation.h, with the version of this build (CITATION.cff in the source
   says the same in the Citation File Format). */

#include "citation.h"

#include "sawtooth_provenance.h"

namespace Sawtooth {
const char *const CITATION =
    "sawtooth " SAWTOOTH_VERSION " (pair gran/lj, fix flow/strata) and the model it implements, "
    "Levanon and Rapaport, Phys. Rev. E 64, 011304 (2001): doi:10.1103/PhysRevE.64.011304\n\n"
    "@Misc{sawtooth,\n"
    " author = {{The sawtooth project}},\n"
    " title = {sawtooth: a {LAMMPS} laboratory for vibrated granular ratchets},\n"
    " note = {Version " SAWTOOTH_VERSION ", GPL-2.0-or-later},\n"
    " year = 2026\n"
    "}\n\n"
    "@Article{Levanon01,\n"
    " author = {M. Levanon and D. C. Rapaport},\n"
    " title = {Stratified horizontal flow in vertically vibrated granular layers},\n"
    " journal = {Phys.\\ Rev.\\ E},\n"
    " year = 2001,\n"
    " volume = 64,\n"
    " pages = {011304},\n"
    " doi = {10.1103/PhysRevE.64.011304}\n"
    "}\n\n";
}
