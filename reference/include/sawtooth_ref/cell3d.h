// SPDX-License-Identifier: GPL-2.0-or-later
// Copyright (C) 2026 the sawtooth authors; see LICENSE
// The quasi-2D cell of spheres (docs/model.md "The cell in 3D"): its scene (spheres between two
// walls or periodic in depth, or the z-locked slab, on the base's rods) and its velocity-Verlet
// integration, the 2D scene's step written for spheres.
#pragma once

#include <Eigen/Core>
#include <cstddef>
#include <string>
#include <vector>

#include "sawtooth_ref/cell_list.h"
#include "sawtooth_ref/contact.h"
#include "sawtooth_ref/integrator.h"
#include "sawtooth_ref/sawtooth_base.h"
#include "sawtooth_ref/scene.h"

namespace sawtooth_ref {

// Mobile spheres (LAMMPS type 1), kept sorted by id.
struct Spheres {
  std::vector<long> id;
  std::vector<Eigen::Vector3d> x; // x wrapped into [xlo, xlo + L), z into the cell
  std::vector<Eigen::Vector3d> v;
  std::vector<Eigen::Vector3d> omega;
  std::vector<double> diameter;
  std::vector<double> mass;
  std::vector<double> inertia;
  std::vector<int> image; // periodic images crossed in x

  std::size_t size() const { return id.size(); }
  void add(long atomId, const Eigen::Vector3d &position, const Eigen::Vector3d &velocity,
           const Eigen::Vector3d &spin, double d, double m, double momentOfInertia, int ix = 0);
};

// The cell's depth: walls at z = -gap/2 and +gap/2, a period gap in z, or the slab at z = 0.
struct CellGeometry {
  CellKind kind = CellKind::Walls;
  double gap = 1.05;
  int depths = 1; // of the initial grid

  bool walls() const { return kind == CellKind::Walls; }
  bool periodic() const { return kind == CellKind::Periodic; }
  bool planar() const { return kind == CellKind::Slab; }
  double zlo() const { return -0.5 * gap; }
  double zhi() const { return 0.5 * gap; }
  const char *name() const;
};

// The base's rods are the 2D base's disks (at rest, in the xy plane), spanning the depth.
struct CellScene {
  Spheres grains;
  BaseDisks base;
  Box box;
  double valleyY = 0.0;
  CellGeometry cell;
};

// The cell of the parameters: the 2D scene's base as rods and its grid times p.depths() depths
// at z_k = -gap/2 + (k + 1/2) gap/depths, ids row by row, then column, then depth; for each
// sphere the diameter, then a uniformly random direction of its unit speed, from
// mt19937_64(seed). The slab: the 2D scene's grains (same diameters and velocities) at z = 0,
// disk mass and inertia.
CellScene buildCellScene(const Params &p);

// The cell from a data file (type 1 spheres with the file's masses, type 2 rods at the base's
// lowest point): with walls every sphere must lie between them, periodic z is wrapped into the
// cell, the slab needs every sphere in the plane (z = 0, v_z = 0, spin along z).
CellScene readCellData(const std::string &path, const Params &p);

struct CellForceField {
  ContactCoeffs law;     // grain-grain and grain-rod
  ContactCoeffs wallLaw; // the grains' eps and gamma_n, the walls' mu_w and gamma_s,w
  ArmRule arms = ArmRule::Contact;
  double gravity = defaults::gravity;
};

class CellSimulation {
public:
  CellSimulation(CellScene scene, const CellForceField &forceField, const BaseMotion &motion,
                 const IntegratorSettings &settings);

  // Forces from the initial state, base at t = 0.
  void setup();
  // One step n -> n+1: half kick, drift, base to t_{n+1}, forces with the half-step velocities,
  // half kick (LAMMPS's fix nve/sphere with the base moved as in the 2D scene).
  void step();

  long stepIndex() const { return step_; }
  double time() const { return static_cast<double>(step_) * settings_.dt; }
  const Spheres &grains() const { return grains_; }
  const BaseDisks &base() const { return base_; }
  const Box &box() const { return box_; }
  const CellGeometry &cell() const { return cell_; }
  double valleyY() const { return valleyY_; }
  double baseOffset() const { return baseOffset_; }
  double baseVelocity() const { return baseVelocity_; }
  Eigen::Vector2d basePosition(std::size_t b) const;

  // Total force (pairs, rods, walls, gravity) and torque on each sphere from the latest force
  // evaluation.
  const std::vector<Eigen::Vector3d> &grainForces() const { return force_; }
  const std::vector<Eigen::Vector3d> &grainTorques() const { return torque_; }
  // The rods' reactions to the spheres at the latest force evaluation (recomputed when asked
  // for: nothing in a step needs them), force and torque per rod.
  void baseReactions(std::vector<Eigen::Vector3d> &force,
                     std::vector<Eigen::Vector3d> &torque) const;

  const CellForceField &forceField() const { return forceField_; }
  const IntegratorSettings &settings() const { return settings_; }
  std::string variantName() const;
  long grainListBuilds() const { return grainListBuilds_; }
  long baseListBuilds() const { return baseListBuilds_; }

private:
  template <ArmRule Arms> void computeForces();
  // The pairs of a list in contact: selected, gathered, evaluated (a loop that vectorises) and
  // scattered, as the 2D scene's passes; Partner says what the spheres meet (a sphere or a rod).
  template <class V, class Partner>
  void contactPass(const NeighbourList &list, Partner partner, const ContactCoeffs &law);
  // The walls' contacts: each sphere against both walls, selected, evaluated (the law with a
  // partner of diameter 0 at the foot of the perpendicular, written for that geometry: the same
  // operations as contactPass's, less those on its zero components) and added to the sphere.
  template <class V> void wallPass();
  template <ArmRule Arms> void stepWith();
  void moveBaseTo(long step);
  void updateListsIfNeeded();
  void buildGrainList();
  void buildBaseList();
  // The inner lists refilled from their lists with the current positions, in the same order.
  void refreshGrainInner();
  void refreshBaseInner();
  void projectGrains();
  // A contact closer than overlap_limit sigma or moving more than step_limit sigma in one step
  // (b: the partner's id, or 0 for a wall, which kind names).
  void recordProblem(bool close, double rSq, double sigma, double normalSpeed, long a,
                     const char *kind, long b);
  void stopIfUnstable();
  [[noreturn]] void stopNonFinite(std::size_t i) const;
  void stopIfNotFinite() const;

  Spheres grains_;
  BaseDisks base_;
  Box box_;
  double valleyY_;
  CellGeometry cell_;
  CellForceField forceField_;
  BaseMotion motion_;
  IntegratorSettings settings_;

  long step_ = 0;
  double baseOffset_ = 0.0;
  double baseVelocity_ = 0.0;

  std::vector<double> halfDtOverMass_, halfDtOverInertia_;
  std::vector<Eigen::Vector3d> force_, torque_;

  // Neighbours: the 2D kernel's cell lists over the spheres' xy projections (every depth in a
  // bin), the grain-grain pairs then kept within cutoff + skin in 3D (rebuilt when a sphere has
  // moved half the skin in 3D); a rod is met in the plane, so depth never asks for a rebuild of
  // the grain-rod list. Each list's inner list is refilled from it when a sphere has closed its
  // shell since the last fill, so the force passes always test the inner lists.
  std::vector<Eigen::Vector2d> xy_;
  CellGrid grainGrid_, baseGrid_;
  NeighbourList grainPairs_, grainInner_, basePairs_, baseInner_;
  std::vector<double> wallCutoffSq_; // 2^(1/3) (d/2)^2 of each sphere, with walls
  std::vector<Eigen::Vector3d> xAtGrainBuild_, xAtGrainInner_;
  std::vector<Eigen::Vector2d> xyAtBaseBuild_, xyAtBaseInner_;
  double offsetAtBaseBuild_ = 0.0, offsetAtBaseInner_ = 0.0;
  double baseTop_ = 0.0;
  std::vector<double> baseSlackSq_;
  long grainListBuilds_ = 0;
  long baseListBuilds_ = 0;

  // Scratch for the contacts of one pass, one array per component.
  struct ContactBuffer {
    std::vector<PairIndex> pair;
    std::vector<double> r[3], v[3], wi[3], wj[3], di, dj; // inputs
    std::vector<double> f[3], ti[3], tj[3];               // force on i, torques on i and j
    std::vector<int> unstable;                            // close or fast: a stop
    void reserve(std::size_t count);
  } contacts_;
  // Scratch for the walls' contacts: the sphere, the side (0: z = -gap/2), its distance to
  // that wall in z, then the sphere's velocity relative to the wall, spin about x and y and
  // diameter.
  struct WallBuffer {
    std::vector<int> sphere, side;
    std::vector<double> dz, v[3], w[2], d;
    std::vector<double> f[3], t[2]; // the torque about z is 0
    std::vector<int> unstable;
    void reserve(std::size_t count);
  } walls_;

  // The first unstable contact of the evaluation (tag empty: none).
  struct Problem {
    std::string tag, message;
  } problem_;
  void (CellSimulation::*stepFunction_)() = nullptr;
  void (CellSimulation::*forceFunction_)() = nullptr;
};

} // namespace sawtooth_ref
