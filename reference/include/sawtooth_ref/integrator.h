// SPDX-License-Identifier: GPL-2.0-or-later
// Copyright (C) 2026 the sawtooth authors; see LICENSE
// Velocity-Verlet integration of grains over the moving base, step for step as LAMMPS does it.
#pragma once

#include <Eigen/Core>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "sawtooth_ref/cell_list.h"
#include "sawtooth_ref/contact.h"
#include "sawtooth_ref/sawtooth_base.h"
#include "sawtooth_ref/scene.h"

namespace sawtooth_ref {

// The run has left the physics: NaN, grains passing through each other, an unresolved contact,
// grains lost. The tag says which, in the words LAMMPS's styles use: non_finite, overlap_limit,
// step_limit, lost_grains.
class InstabilityError : public std::runtime_error {
public:
  InstabilityError(std::string tag, const std::string &message)
      : std::runtime_error(message), tag_(std::move(tag))
  {
  }
  const std::string &tag() const { return tag_; }

private:
  std::string tag_;
};

struct ForceField {
  ContactCoeffs law;
  ArmRule arms = ArmRule::Contact;
  double gravity = defaults::gravity;
};

struct IntegratorSettings {
  double dt = defaults::dt;
  double skin = defaults::skin;
  double overlapLimit = defaults::overlapLimit; // r < overlapLimit sigma_ij is an error
  double stepLimit = defaults::stepLimit; // |v_n| dt > stepLimit sigma_ij in contact: an error
};

class Simulation {
public:
  Simulation(Scene scene, const ForceField &forceField, const BaseMotion &motion,
             const IntegratorSettings &settings);

  // Forces from the initial state, base at t = 0 (offset 0, velocity 0).
  void setup();
  // One step n -> n+1: half kick, drift, base to t_{n+1}, forces, half kick.
  void step();

  long stepIndex() const { return step_; }
  double time() const { return static_cast<double>(step_) * settings_.dt; }
  const Grains &grains() const { return grains_; }
  const BaseDisks &base() const { return base_; }
  const Box &box() const { return box_; }
  double valleyY() const { return valleyY_; }
  double baseOffset() const { return baseOffset_; }
  double baseVelocity() const { return baseVelocity_; }
  Eigen::Vector2d basePosition(std::size_t b) const;

  // Total force (pair + gravity) and torque on grains from the latest force evaluation; on
  // base disks the pair reactions only (summed when asked for: nothing in a step needs them).
  const std::vector<Eigen::Vector2d> &grainForces() const { return force_; }
  const std::vector<double> &grainTorques() const { return torque_; }
  const std::vector<Eigen::Vector2d> &baseForces() const;
  const std::vector<double> &baseTorques() const;
  // The grain-base contacts of the latest force evaluation: of each, the grain (pair[c].i) and
  // the horizontal force on it (fx[c]), c < count.
  struct BaseContactsX {
    const PairIndex *pair;
    const double *fx;
    std::size_t count;
  };
  BaseContactsX baseContactsX() const
  {
    return {contacts_.pair.data(), contacts_.fx.data(), baseContacts_};
  }

  const ForceField &forceField() const { return forceField_; }
  const IntegratorSettings &settings() const { return settings_; }
  // Which compile-time variant runs, e.g. "friction (contact arms) + normal damping".
  std::string variantName() const { return variantName_; }
  bool rotates() const { return rotates_; }

  // The neighbour lists (grain-grain; grain-base with the base disks' indices) and how often
  // each was built.
  const NeighbourList &grainPairs() const { return grainPairs_; }
  const NeighbourList &basePairs() const { return basePairs_; }
  long grainListBuilds() const { return grainListBuilds_; }
  long baseListBuilds() const { return baseListBuilds_; }

private:
  template <class V> void useVariant();
  template <class V> void stepWith();
  template <class V> void computeForces();
  // The four passes of computeForces over one list; Partner says what the grains meet in it.
  // Returns the number of contacts, left in contacts_.
  template <class V, class Partner>
  std::size_t contactPass(const NeighbourList &list, Partner partner, bool &tooClose,
                          bool &tooFast);
  // Forces of the first count contacts of contacts_; sets the flags if one is too close or too
  // fast.
  template <class V> void evaluateContacts(std::size_t count, bool &tooClose, bool &tooFast);
  void sumBaseReactions() const;
  void refreshBaseInner();
  void moveBaseTo(long step);
  void updateListsIfNeeded();
  void buildGrainList();
  void buildBaseList();
  void reserveContacts(const NeighbourList &list);

  Grains grains_;
  BaseDisks base_;
  Box box_;
  double valleyY_;
  ForceField forceField_;
  BaseMotion motion_;
  IntegratorSettings settings_;

  long step_ = 0;
  double baseOffset_ = 0.0;
  double baseVelocity_ = 0.0;

  std::vector<double> halfDtOverMass_;
  std::vector<double> halfDtOverInertia_;
  std::vector<Eigen::Vector2d> force_;
  std::vector<double> torque_;
  std::vector<Eigen::Vector2d> forceOdd_; // the odd contacts' sums, see computeForces
  std::vector<double> torqueOdd_;
  // The base disks' reactions, summed from the grain-base pass's contacts (left in contacts_)
  // when first asked for after a force evaluation.
  mutable std::vector<Eigen::Vector2d> baseForce_;
  mutable std::vector<double> baseTorque_;
  mutable bool baseReactionsSummed_ = false;
  std::size_t baseContacts_ = 0;

  CellGrid grainGrid_;
  CellGrid baseGrid_;
  NeighbourList grainPairs_;
  NeighbourList basePairs_;
  std::vector<Eigen::Vector2d> xAtGrainBuild_;
  std::vector<Eigen::Vector2d> xAtBaseBuild_;
  double offsetAtBaseBuild_ = 0.0;
  // The inner lists, which the force passes run over while they hold every contact (see
  // updateListsIfNeeded); where the grains with grain-base pairs (baseListed_) were when the
  // grain-base one was last refreshed.
  NeighbourList grainInner_;
  NeighbourList baseInner_;
  bool grainInnerValid_ = false;
  std::vector<int> baseListed_;
  std::vector<Eigen::Vector2d> xAtBaseInner_; // by the grains' place in baseListed_
  double offsetAtBaseInner_ = 0.0;
  double baseTop_ = 0.0;            // highest base-disk centre at rest
  std::vector<double> baseSlackSq_; // squared displacement each grain may make, see buildBaseList
  // Scratch for the pairs in contact during one force evaluation, one array per quantity.
  struct ContactBuffer {
    std::vector<PairIndex> pair;
    std::vector<double> rx, ry, vx, vy, wi, wj, di, dj; // inputs
    std::vector<double> fx, fy, ti, tj;                 // force on i, torques on i and j
  } contacts_;
  long grainListBuilds_ = 0;
  long baseListBuilds_ = 0;

  bool rotates_ = true;
  std::string variantName_;
  void (Simulation::*stepFunction_)() = nullptr;
  void (Simulation::*forceFunction_)() = nullptr;
};

} // namespace sawtooth_ref
