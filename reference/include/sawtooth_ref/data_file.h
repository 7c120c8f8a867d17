// SPDX-License-Identifier: GPL-2.0-or-later
// Copyright (C) 2026 the sawtooth authors; see LICENSE
// LAMMPS data files (atom_style sphere; type 1 grains, type 2 base disks), read and written.
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

#include "sawtooth_ref/integrator.h"
#include "sawtooth_ref/scene.h"

namespace sawtooth_ref {

// One atom of a data file as written: position, velocity and angular velocity as 3-vectors,
// mass from the LAMMPS 3D convention m = (4 pi/3)(d/2)^3 density.
struct DataSphere {
  long id = 0;
  int type = 1; // 1 grain, 2 base disk
  double diameter = 0.0, mass = 0.0;
  Eigen::Vector3d x = Eigen::Vector3d::Zero(), v = Eigen::Vector3d::Zero();
  Eigen::Vector3d omega = Eigen::Vector3d::Zero();
  int ix = 0; // image count along x
};

struct DataSpheres {
  double xlo, xhi, ylo, yhi, zlo, zhi;
  std::vector<DataSphere> atoms; // in id order
};

// The box and the atoms of a data file (atom_style sphere, types 1 and 2). Throws
// std::runtime_error with the file name and line on anything it does not understand.
DataSpheres readDataSpheres(const std::string &path);

// The 2D scene of a data file (z and the in-plane components of omega are not read).
// Base disks are taken where they are (the base at its lowest point, t = 0); masses come from
// the LAMMPS 3D convention m = (4 pi/3)(d/2)^3 density.  Throws std::runtime_error with the
// file name and line on anything it does not understand.
Scene readDataFile(const std::string &path);
// The same from the atoms of a data file already read from path (named in errors).
Scene planeScene(const DataSpheres &data, const std::string &path);

// The current state, so that LAMMPS can read_data it: box, Atoms # sphere, Velocities.
void writeDataFile(const std::string &path, const Simulation &sim);

// LAMMPS' density for a sphere of diameter d and mass m, and back.
double sphereDensity(double mass, double diameter);
double sphereMass(double density, double diameter);

} // namespace sawtooth_ref
