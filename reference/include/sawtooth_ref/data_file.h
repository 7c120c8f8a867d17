// SPDX-License-Identifier: GPL-2.0-or-later
// Copyright (C) 2026 the sawtooth authors; see LICENSE
// LAMMPS data files (atom_style sphere; type 1 grains, type 2 base disks), read and written.
#pragma once

#include <string>

#include "sawtooth_ref/integrator.h"
#include "sawtooth_ref/scene.h"

namespace sawtooth_ref {

// Base disks are taken where they are (the base at its lowest point, t = 0); masses come from
// the LAMMPS 3D convention m = (4 pi/3)(d/2)^3 density.  Throws std::runtime_error with the
// file name and line on anything it does not understand.
Scene readDataFile(const std::string &path);

// The current state, so that LAMMPS can read_data it: box, Atoms # sphere, Velocities.
void writeDataFile(const std::string &path, const Simulation &sim);

// LAMMPS' density for a sphere of diameter d and mass m, and back.
double sphereDensity(double mass, double diameter);
double sphereMass(double density, double diameter);

} // namespace sawtooth_ref
