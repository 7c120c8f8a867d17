// SPDX-License-Identifier: GPL-2.0-or-later
// Copyright (C) 2026 the sawtooth authors; see LICENSE
// The initial state: grains, base disks and box, built from the parameters (or read from a file).
#pragma once

#include <Eigen/Core>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "sawtooth_ref/params.h"

namespace sawtooth_ref {

// Mobile grains (LAMMPS type 1), kept sorted by id.
struct Grains {
  std::vector<long> id;
  std::vector<Eigen::Vector2d> x; // wrapped into [xlo, xlo + L)
  std::vector<Eigen::Vector2d> v;
  std::vector<double> omega;
  std::vector<double> diameter;
  std::vector<double> mass;
  std::vector<int> image; // periodic images crossed in x

  std::size_t size() const { return id.size(); }
  void add(long atomId, const Eigen::Vector2d &position, const Eigen::Vector2d &velocity,
           double angularVelocity, double d, double m, int ix = 0);
};

// Base disks (LAMMPS type 2), kept sorted by id; their position is rest + (0, y_base(t)).
struct BaseDisks {
  std::vector<long> id;
  std::vector<Eigen::Vector2d> rest; // position at the base's lowest point
  std::vector<double> diameter;
  std::vector<double> mass; // only written to data files; base disks are not integrated

  std::size_t size() const { return id.size(); }
};

struct Box {
  double xlo = 0.0;
  double length = 90.0; // periodic in x
  double yLow = -5.0;   // a grain outside [yLow, yHigh] has escaped: error
  double yHigh = 94.0;
};

struct Scene {
  Grains grains;
  BaseDisks base;
  Box box;
  double valleyY = 0.0; // lowest base-disk centre at the base's lowest point: z = 0 of the levels
};

// Every atom as (id, is a base disk, index in its array), sorted by id: the order of the
// LAMMPS-style files.
struct AtomRef {
  long id;
  bool isBase;
  std::size_t index;
  bool operator<(const AtomRef &o) const { return id < o.id; }
};
std::vector<AtomRef> atomsInIdOrder(const Grains &grains, const BaseDisks &base);

// Base from --base/--mirror; grains on the h x width grid, first row at
// top of base + base_d/2 + dmax/2 + 0.01; diameters and velocity directions from mt19937_64(seed).
Scene buildScene(const Params &params);

// Uniform double in [0, 1) from 53 random bits: independent of the standard library's
// distributions.
double unitUniform(std::uint64_t bits);

} // namespace sawtooth_ref
