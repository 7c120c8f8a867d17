// SPDX-License-Identifier: GPL-2.0-or-later
// Copyright (C) 2026 the sawtooth authors; see LICENSE
// The cell's initial state: the 2D scene's base as rods, spheres on its grid times the depths,
// or the same read from a data file.
#include "sawtooth_ref/cell3d.h"

#include <cmath>
#include <random>
#include <sstream>
#include <stdexcept>

#include "sawtooth_ref/data_file.h"

namespace sawtooth_ref {

namespace {
constexpr double pi = 3.14159265358979323846;
} // namespace

void Spheres::add(long atomId, const Eigen::Vector3d &position, const Eigen::Vector3d &velocity,
                  const Eigen::Vector3d &spin, double d, double m, double momentOfInertia, int ix)
{
  id.push_back(atomId);
  x.push_back(position);
  v.push_back(velocity);
  omega.push_back(spin);
  diameter.push_back(d);
  mass.push_back(m);
  inertia.push_back(momentOfInertia);
  image.push_back(ix);
}

const char *CellGeometry::name() const
{
  return kind == CellKind::Walls ? "walls" : kind == CellKind::Periodic ? "periodic" : "slab";
}

namespace {

CellGeometry geometry(const Params &p)
{
  return CellGeometry{p.cell, p.gap, p.depths()};
}

// A disk of the 2D scene as a sphere of the slab: in the plane, spinning about z, with the
// disk's mass and inertia m d^2/8.
void addDisk(Spheres &spheres, long id, const Eigen::Vector2d &x, const Eigen::Vector2d &v,
             double omega, double d, double m, int image)
{
  spheres.add(id, Eigen::Vector3d(x.x(), x.y(), 0.0), Eigen::Vector3d(v.x(), v.y(), 0.0),
              Eigen::Vector3d(0.0, 0.0, omega), d, m, m * d * d / 8.0, image);
}

} // namespace

CellScene buildCellScene(const Params &p)
{
  Scene plane = buildScene(p);
  CellScene scene;
  scene.cell = geometry(p);
  scene.box = plane.box;
  scene.valleyY = plane.valleyY;
  const Grains &g = plane.grains;
  if (scene.cell.planar()) {
    for (std::size_t i = 0; i < g.size(); ++i)
      addDisk(scene.grains, g.id[i], g.x[i], g.v[i], g.omega[i], g.diameter[i], g.mass[i],
              g.image[i]);
  } else {
    // the 2D grid's sites (row by row, x increasing) times the depths; new draws for the
    // spheres, a diameter and then a direction in space for each
    std::mt19937_64 rng(p.seed);
    const int depths = scene.cell.depths;
    const double gap = scene.cell.gap;
    for (std::size_t site = 0; site < g.size(); ++site) {
      for (int k = 0; k < depths; ++k) {
        const double d = p.dmin + (p.dmax - p.dmin) * unitUniform(rng());
        const double cosTheta = 2.0 * unitUniform(rng()) - 1.0;
        const double phi = 2.0 * pi * unitUniform(rng());
        const double sinTheta = std::sqrt(std::max(0.0, 1.0 - cosTheta * cosTheta));
        const Eigen::Vector3d direction(sinTheta * std::cos(phi), sinTheta * std::sin(phi),
                                        cosTheta);
        const double z = -0.5 * gap + (k + 0.5) * gap / depths;
        const double m = d * d * d;
        scene.grains.add(static_cast<long>(scene.grains.size()) + 1,
                         Eigen::Vector3d(g.x[site].x(), g.x[site].y(), z), direction,
                         Eigen::Vector3d::Zero(), d, m, m * d * d / 10.0);
      }
    }
  }
  scene.base = std::move(plane.base);
  for (std::size_t b = 0; b < scene.base.size(); ++b)
    scene.base.id[b] = static_cast<long>(scene.grains.size() + 1 + b);
  return scene;
}

CellScene readCellData(const std::string &path, const Params &p)
{
  const DataSpheres data = readDataSpheres(path);
  Scene plane = planeScene(data, path);
  CellScene scene;
  scene.cell = geometry(p);
  scene.box = plane.box;
  scene.valleyY = plane.valleyY;
  scene.base = std::move(plane.base);
  const CellGeometry &cell = scene.cell;
  std::size_t i = 0; // the grains of plane, in the same id order: x wrapped, with its image
  for (const DataSphere &a : data.atoms) {
    if (a.type != 1) continue;
    const Grains &g = plane.grains;
    std::ostringstream msg;
    msg << path << ": atom " << a.id << " ";
    if (cell.planar()) {
      if (a.x.z() != 0.0 || a.v.z() != 0.0 || a.omega.x() != 0.0 || a.omega.y() != 0.0) {
        msg << "is not in the slab's plane (z = " << a.x.z() << ", vz = " << a.v.z() << ", spin "
            << a.omega.x() << " " << a.omega.y() << " " << a.omega.z()
            << "); --cell slab needs z = 0, vz = 0 and spins about z";
        throw std::runtime_error(msg.str());
      }
      addDisk(scene.grains, a.id, g.x[i], g.v[i], g.omega[i], g.diameter[i], g.mass[i], g.image[i]);
    } else {
      double z = a.x.z();
      if (cell.walls() && !(z >= cell.zlo() && z <= cell.zhi())) {
        msg << "at z = " << z << " is outside the walls at z = " << cell.zlo() << " and "
            << cell.zhi() << " (--gap " << cell.gap << ")";
        throw std::runtime_error(msg.str());
      }
      if (cell.periodic()) z -= cell.gap * std::floor((z - cell.zlo()) / cell.gap);
      if (cell.periodic() && z >= cell.zhi()) z -= cell.gap; // round-off at the upper edge
      const double m = a.mass;
      scene.grains.add(a.id, Eigen::Vector3d(g.x[i].x(), a.x.y(), z), a.v, a.omega, a.diameter, m,
                       m * a.diameter * a.diameter / 10.0, g.image[i]);
    }
    ++i;
  }
  return scene;
}

} // namespace sawtooth_ref
