// SPDX-License-Identifier: GPL-2.0-or-later
// Copyright (C) 2026 the sawtooth authors; see LICENSE
/* The paper whose model the sawtooth styles implement, for LAMMPS's citation reminder (log.cite):
   one text for every style, so that LAMMPS lists it once. */
#pragma once

namespace Sawtooth {
constexpr const char *CITATION =
    "pair gran/lj and fix flow/strata (sawtooth): doi:10.1103/PhysRevE.64.011304\n\n"
    "@Article{Levanon01,\n"
    " author = {M. Levanon and D. C. Rapaport},\n"
    " title = {Stratified horizontal flow in vertically vibrated granular layers},\n"
    " journal = {Phys.\\ Rev.\\ E},\n"
    " year = 2001,\n"
    " volume = 64,\n"
    " pages = {011304}\n"
    "}\n\n";
}
