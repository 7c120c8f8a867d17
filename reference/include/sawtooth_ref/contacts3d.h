// SPDX-License-Identifier: GPL-2.0-or-later
// Copyright (C) 2026 the sawtooth authors; see LICENSE
// The contacts of a 3D data file through the 3D law (contact3d.h): the kernel's check of the
// law in 3D against LAMMPS's (sawtooth-ref --dimension 3; its scene is 2D).
#pragma once

#include <array>
#include <string>
#include <vector>

#include "sawtooth_ref/contact.h"
#include "sawtooth_ref/data_file.h"
#include "sawtooth_ref/params.h"

namespace sawtooth_ref {

// Force (fx fy fz) and torque (tx ty tz) on each sphere, in the order of data.atoms: every pair
// within its cutoff but base-base, periodic in x (the box's xlo xhi), found by trying all pairs.
std::vector<std::array<double, 6>> contacts3d(const DataSpheres &data, const ContactCoeffs &law,
                                              ArmRule arms);

// --dimension 3: the forces and torques of --from_data's spheres into --dump_forces, one line
// per atom in id order: id fx fy fz tx ty tz.
int writeContacts3d(const Params &p);

} // namespace sawtooth_ref
