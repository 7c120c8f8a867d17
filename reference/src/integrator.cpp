// SPDX-License-Identifier: GPL-2.0-or-later
// Copyright (C) 2026 the sawtooth authors; see LICENSE
// Velocity Verlet over the moving base, with the force law specialised once per run.
#include "sawtooth_ref/integrator.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "sawtooth_ref/diagnostics.h"
#include "sawtooth_ref/dispatch.h"

namespace sawtooth_ref {

namespace {

std::string describeVariant(bool tangential, bool damping, ArmRule arms)
{
  std::string name = tangential
                         ? std::string("friction (") +
                               (arms == ArmRule::Contact ? "contact-point" : "radius") +
                               " arms, rotation integrated)"
                         : std::string("no tangential force (gamma_s or mu is 0: no rotation)");
  name += damping ? " + normal damping" : " + no normal damping";
  return name;
}

// The grain-base list's skin, as a fraction of the grain-grain one: a grain near the base lists
// many of the small, closely set base disks (at h = 10 about 6 for each one it touches), so a
// thinner shell drops more candidates from every step's select pass than the extra rebuilds
// cost (measured: 1.09x at h = 4, 1.02-1.04x at h = 8-32).
constexpr double baseSkinFactor = 0.5;

// The inner lists' shells, as fractions of each list's skin: see updateListsIfNeeded.
constexpr double grainInnerFactor = 0.5;
constexpr double baseInnerFactor = 1.0 / 3.0;
// What the inner tests leave of a shell, against round-off in the distances they compare.
constexpr double innerRoundOff = 1e-6;

double largest(const std::vector<double> &values)
{
  double m = 0.0;
  for (const double v : values)
    m = std::max(m, v);
  return m;
}

// The grains' state and force sums as raw pointers (see contactPass), for one contact pass.
struct GrainArrays {
  const Eigen::Vector2d *x, *v;
  const double *omega, *d;
  Eigen::Vector2d *force, *forceOdd; // the sums of the even and the odd contacts
  double *torque, *torqueOdd;

  // One contact's share: force f and torque t on grain i, into the sums of parity `odd`.
  template <bool Tangential> void add(bool odd, int i, const Eigen::Vector2d &f, double t) const
  {
    (odd ? forceOdd : force)[i] += f;
    if constexpr (Tangential) (odd ? torqueOdd : torque)[i] += t;
  }
};

// The partners a grain meets in the two lists, for Simulation::contactPass. Each says where
// partner j is, the velocity of grain i relative to it, its spin and diameter, and takes its
// share of a contact: the reaction -f and the torque t on it.

// Another grain: found in the grains' own arrays, its share going into its sums.
struct GrainPartner {
  static double xOf(const GrainArrays &g, int j) { return g.x[j].x(); }
  static double yOf(const GrainArrays &g, int j) { return g.x[j].y(); }
  static double relativeVx(const GrainArrays &g, int i, int j) { return g.v[i].x() - g.v[j].x(); }
  static double relativeVy(const GrainArrays &g, int i, int j) { return g.v[i].y() - g.v[j].y(); }
  static double spin(const GrainArrays &g, int j) { return g.omega[j]; }
  static double diameter(const GrainArrays &g, int j) { return g.d[j]; }
  template <bool Tangential>
  static void react(const GrainArrays &g, bool odd, int j, const Eigen::Vector2d &f, double t)
  {
    g.add<Tangential>(odd, j, -f, t);
  }
};

// A base disk: at rest + (0, shift), moving with (0, velocity), not spinning. Its reaction is
// summed only when asked for (Simulation::baseForces).
struct BaseDiskPartner {
  const Eigen::Vector2d *rest;
  const double *d;
  double shift, velocity;

  double xOf(const GrainArrays &, int b) const { return rest[b].x(); }
  double yOf(const GrainArrays &, int b) const { return rest[b].y() + shift; }
  double relativeVx(const GrainArrays &g, int i, int) const { return g.v[i].x(); }
  double relativeVy(const GrainArrays &g, int i, int) const { return g.v[i].y() - velocity; }
  double spin(const GrainArrays &, int) const { return 0.0; }
  double diameter(const GrainArrays &, int b) const { return d[b]; }
  template <bool Tangential>
  void react(const GrainArrays &, bool, int, const Eigen::Vector2d &, double) const
  {
  }
};

} // namespace

Simulation::Simulation(Scene scene, const ForceField &forceField, const BaseMotion &motion,
                       const IntegratorSettings &settings)
    : grains_(std::move(scene.grains)), base_(std::move(scene.base)), box_(scene.box),
      valleyY_(scene.valleyY), forceField_(forceField), motion_(motion), settings_(settings)
{
  const std::size_t n = grains_.size();
  halfDtOverMass_.resize(n);
  halfDtOverInertia_.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    const double m = grains_.mass[i];
    const double d = grains_.diameter[i];
    halfDtOverMass_[i] = 0.5 * settings_.dt / m;
    halfDtOverInertia_[i] = 0.5 * settings_.dt / (m * d * d / 8.0); // uniform disk
  }
  force_.assign(n, Eigen::Vector2d::Zero());
  torque_.assign(n, 0.0);
  forceOdd_.assign(n, Eigen::Vector2d::Zero());
  torqueOdd_.assign(n, 0.0);
  baseForce_.assign(base_.size(), Eigen::Vector2d::Zero());
  baseTorque_.assign(base_.size(), 0.0);

  const ContactCoeffs &law = forceField_.law;
  const bool damping = law.gammaN > 0.0;
  const bool tangential = law.gammaS > 0.0 && law.mu > 0.0;
  const bool contactArms = forceField_.arms == ArmRule::Contact;
  if (damping && tangential && contactArms) useVariant<Variant<true, true, ArmRule::Contact>>();
  if (damping && tangential && !contactArms) useVariant<Variant<true, true, ArmRule::Radius>>();
  if (!damping && tangential && contactArms) useVariant<Variant<false, true, ArmRule::Contact>>();
  if (!damping && tangential && !contactArms) useVariant<Variant<false, true, ArmRule::Radius>>();
  if (damping && !tangential) useVariant<Variant<true, false, ArmRule::Contact>>();
  if (!damping && !tangential) useVariant<Variant<false, false, ArmRule::Contact>>();
  rotates_ = tangential;
  variantName_ = describeVariant(tangential, damping, forceField_.arms);

  if (base_.size() > 0) {
    double ylo = base_.rest[0].y(), yhi = ylo;
    for (const Eigen::Vector2d &r : base_.rest) {
      ylo = std::min(ylo, r.y());
      yhi = std::max(yhi, r.y());
    }
    const double range =
        cutoffFactor() * 0.5 * (largest(grains_.diameter) + largest(base_.diameter)) +
        baseSkinFactor * settings_.skin;
    baseGrid_.build(base_.rest, base_.diameter, 0.0, box_.xlo, box_.length, ylo, yhi, range);
    baseTop_ = yhi;
  }
}

template <class V> void Simulation::useVariant()
{
  stepFunction_ = &Simulation::stepWith<V>;
  forceFunction_ = &Simulation::computeForces<V>;
}

Eigen::Vector2d Simulation::basePosition(std::size_t b) const
{
  return base_.rest[b] + Eigen::Vector2d(0.0, baseOffset_);
}

void Simulation::moveBaseTo(long step)
{
  baseOffset_ = motion_.offset(step);
  baseVelocity_ = motion_.velocity(step);
}

void Simulation::setup()
{
  moveBaseTo(step_);
  buildGrainList();
  buildBaseList();
  (this->*forceFunction_)();
}

void Simulation::step()
{
  (this->*stepFunction_)();
}

template <class V> SAWTOOTH_REF_HOT void Simulation::stepWith()
{
  const std::size_t n = grains_.size();
  const double dt = settings_.dt;
  const double xlo = box_.xlo, xhi = box_.xlo + box_.length;
  // Raw pointers, for the same aliasing reason as in computeForces, and to the components: GCC
  // vectorises the loops over plain doubles, not over Eigen's 2-vectors.
  double *x = grains_.x.data()->data(); // x[2 i], x[2 i + 1]: grain i's x and y
  double *v = grains_.v.data()->data();
  double *omega = grains_.omega.data();
  int *image = grains_.image.data();
  const double *force = force_.data()->data();
  const double *torque = torque_.data();
  const double *kick = halfDtOverMass_.data();
  const double *spin = halfDtOverInertia_.data();
  const double ylo = box_.yLow, yhi = box_.yHigh;
  const double huge = std::numeric_limits<double>::max();

  // Kick, drift and the box test in one loop without branches; the wrap after it, since a grain
  // crosses the seam once in thousands of steps (and wrapping moves no grain in y).
  int lost = 0, outside = 0; // int, not bool: GCC vectorises an | reduction over int only
  // x, v, omega, force, torque, kick and spin are distinct arrays
#pragma GCC ivdep
  for (std::size_t i = 0; i < n; ++i) {
    v[2 * i] += kick[i] * force[2 * i];
    v[2 * i + 1] += kick[i] * force[2 * i + 1];
    if constexpr (V::tangential) omega[i] += spin[i] * torque[i];
    x[2 * i] += dt * v[2 * i];
    x[2 * i + 1] += dt * v[2 * i + 1];
    lost |= !(x[2 * i + 1] >= ylo) | !(x[2 * i + 1] <= yhi) | !(std::abs(x[2 * i]) <= huge);
    outside |= !(x[2 * i] >= xlo) | !(x[2 * i] < xhi);
  }
  if (lost) reportLostGrain(*this, step_ + 1);
  for (std::size_t i = 0; outside && i < n; ++i) {
    if (!(x[2 * i] >= xlo && x[2 * i] < xhi)) {
      // any number of box lengths: an unstable step can carry a grain further than one
      const double shift = std::floor((x[2 * i] - xlo) / box_.length);
      x[2 * i] -= shift * box_.length;
      if (x[2 * i] >= xhi) x[2 * i] -= box_.length; // round-off at the upper edge
      image[i] += static_cast<int>(shift);
    }
  }

  ++step_;
  moveBaseTo(step_);
  updateListsIfNeeded();
  computeForces<V>();

  // A sum is finite only if its terms are; NaN fails every comparison.
  int finite = 1;
#pragma GCC ivdep
  for (std::size_t i = 0; i < n; ++i) {
    v[2 * i] += kick[i] * force[2 * i];
    v[2 * i + 1] += kick[i] * force[2 * i + 1];
    if constexpr (V::tangential) omega[i] += spin[i] * torque[i];
    finite &= std::abs(v[2 * i] + v[2 * i + 1] + omega[i]) <= huge;
  }
  if (!finite) reportNonFinite(*this);
}

// Forces in four passes over flat arrays, because the contact arithmetic is what costs:
//  1. select: the listed pairs inside their cutoff (stored with the list), branch-free (the test
//     is unpredictable), with the separation each test computed (the gather need not fetch the
//     positions again);
//  2. gather: their relative velocity, spins and diameters, side by side;
//  3. evaluate: the pair law and the overlap and step-limit tests on those arrays, a loop
//     without branches that vectorises;
//  4. scatter: forces and torques back onto the grains (and the base disks' reactions).
// The four run once over the grain-grain list and once over the grain-base list (contactPass).
// The scatter sends the even and the odd contacts to two separate sums per grain, added at the
// end: the list holds each grain's pairs one after another, and with one sum every addition to
// a grain waited for the store of the previous one.
template <class V> SAWTOOTH_REF_HOT void Simulation::computeForces()
{
  // The odd sums are zero here: the last evaluation cleared them as it added them in.
  std::fill(force_.begin(), force_.end(), Eigen::Vector2d::Zero());
  if constexpr (V::tangential) std::fill(torque_.begin(), torque_.end(), 0.0);
  bool tooClose = false, tooFast = false;
  contactPass<V>(grainInnerValid_ ? grainInner_ : grainPairs_, GrainPartner{}, tooClose, tooFast);
  baseContacts_ = contactPass<V>(
      baseInner_,
      BaseDiskPartner{base_.rest.data(), base_.diameter.data(), baseOffset_, baseVelocity_},
      tooClose, tooFast);
  baseReactionsSummed_ = false;

  // The two sums, then gravity after the pair forces, as LAMMPS adds it (fix gravity,
  // post_force).
  // Over plain doubles, so that it vectorises (see stepWith).
  const double g = forceField_.gravity;
  const double *mass = grains_.mass.data();
  double *f = force_.data()->data();
  double *fOdd = forceOdd_.data()->data();
  double *torque = torque_.data();
  double *torqueOdd = torqueOdd_.data();
  const std::size_t n = grains_.size();
#pragma GCC ivdep
  for (std::size_t i = 0; i < n; ++i) {
    f[2 * i] += fOdd[2 * i];
    f[2 * i + 1] += fOdd[2 * i + 1];
    f[2 * i + 1] -= mass[i] * g;
    fOdd[2 * i] = fOdd[2 * i + 1] = 0.0;
    if constexpr (V::tangential) {
      torque[i] += torqueOdd[i];
      torqueOdd[i] = 0.0;
    }
  }

  if (tooClose) reportOverlap(*this);
  if (tooFast) reportStepLimit(*this);
}

template <class V, class Partner>
SAWTOOTH_REF_HOT std::size_t Simulation::contactPass(const NeighbourList &list, Partner partner,
                                                     bool &tooClose, bool &tooFast)
{
  const double length = box_.length;
  // Raw pointers in locals: Eigen's vector stores may alias anything, so through the
  // std::vector members every store would force a reload of every data pointer and bound.
  const GrainArrays g{grains_.x.data(),        grains_.v.data(), grains_.omega.data(),
                      grains_.diameter.data(), force_.data(),    forceOdd_.data(),
                      torque_.data(),          torqueOdd_.data()};
  ContactBuffer &cb = contacts_;

  std::size_t m = 0;
  const double *cutoffSq = list.cutoffSq.data();
  for (std::size_t k = 0; k < list.count; ++k) {
    const PairIndex p = list.pairs[k];
    const double dx = minimumImage(g.x[p.i].x() - partner.xOf(g, p.j), length);
    const double dy = g.x[p.i].y() - partner.yOf(g, p.j);
    cb.pair[m] = p;
    cb.rx[m] = dx;
    cb.ry[m] = dy;
    m += dx * dx + dy * dy < cutoffSq[k];
  }
  for (std::size_t c = 0; c < m; ++c) {
    const int i = cb.pair[c].i, j = cb.pair[c].j;
    cb.vx[c] = partner.relativeVx(g, i, j);
    cb.vy[c] = partner.relativeVy(g, i, j);
    cb.wi[c] = g.omega[i];
    cb.wj[c] = partner.spin(g, j);
    cb.di[c] = g.d[i];
    cb.dj[c] = partner.diameter(g, j);
  }
  evaluateContacts<V>(m, tooClose, tooFast);
  for (std::size_t c = 0; c < m; ++c) {
    const int i = cb.pair[c].i, j = cb.pair[c].j;
    const Eigen::Vector2d f(cb.fx[c], cb.fy[c]);
    const bool odd = c & 1;
    g.add<V::tangential>(odd, i, f, cb.ti[c]);
    partner.template react<V::tangential>(g, odd, j, f, cb.tj[c]);
  }
  return m;
}

const std::vector<Eigen::Vector2d> &Simulation::baseForces() const
{
  sumBaseReactions();
  return baseForce_;
}

const std::vector<double> &Simulation::baseTorques() const
{
  sumBaseReactions();
  return baseTorque_;
}

// The reactions -f and the torques on the base disks of the grain-base contacts, in the order of
// the pass that computed them.
void Simulation::sumBaseReactions() const
{
  if (baseReactionsSummed_) return;
  std::fill(baseForce_.begin(), baseForce_.end(), Eigen::Vector2d::Zero());
  std::fill(baseTorque_.begin(), baseTorque_.end(), 0.0);
  const ContactBuffer &cb = contacts_;
  for (std::size_t c = 0; c < baseContacts_; ++c) {
    const int b = cb.pair[c].j;
    baseForce_[b] -= Eigen::Vector2d(cb.fx[c], cb.fy[c]);
    if (rotates_) baseTorque_[b] += cb.tj[c];
  }
  baseReactionsSummed_ = true;
}

template <class V>
SAWTOOTH_REF_HOT void Simulation::evaluateContacts(std::size_t count, bool &tooClose, bool &tooFast)
{
  const ContactCoeffs law = forceField_.law;
  const double overlapSq = settings_.overlapLimit * settings_.overlapLimit;
  // |v_n| dt > stepLimit sigma  <=>  (v_ij . r_ij)^2 > (stepLimit/dt)^2 sigma^2 r^2
  const double stepSq = settings_.stepLimit > 0.0 ? std::pow(settings_.stepLimit / settings_.dt, 2)
                                                  : std::numeric_limits<double>::infinity();
  ContactBuffer &cb = contacts_;
  const double *rx = cb.rx.data(), *ry = cb.ry.data(), *vx = cb.vx.data(), *vy = cb.vy.data();
  const double *wi = cb.wi.data(), *wj = cb.wj.data(), *di = cb.di.data(), *dj = cb.dj.data();
  double *fx = cb.fx.data(), *fy = cb.fy.data(), *ti = cb.ti.data(), *tj = cb.tj.data();
  int close = 0, fast = 0; // int, not bool: GCC vectorises an | reduction over int only
  // The twelve arrays are distinct; saying so lets GCC vectorise (too many to check at run time).
#pragma GCC ivdep
  for (std::size_t c = 0; c < count; ++c) {
    const double sigmaSq = 0.25 * (di[c] + dj[c]) * (di[c] + dj[c]);
    const double rsq = rx[c] * rx[c] + ry[c] * ry[c];
    const double vdot = vx[c] * rx[c] + vy[c] * ry[c];
    close |= rsq < overlapSq * sigmaSq;
    fast |= vdot * vdot > stepSq * sigmaSq * rsq;
    contactForce<V>(rx[c], ry[c], vx[c], vy[c], wi[c], wj[c], di[c], dj[c], law, fx[c], fy[c],
                    ti[c], tj[c]);
  }
  tooClose |= close != 0;
  tooFast |= fast != 0;
}

// Each list comes with an inner one: its pairs closer than 2^(1/6) sigma_ij + the inner shell
// when last built or refreshed, in the same order. While no pair of the list outside the inner
// one can have closed that shell, both give the same contacts in the same order, and the force
// passes test only the inner one's pairs. The grain-grain inner list serves from each build
// until a grain has moved half its shell; the grain-base one is refreshed from its list when a
// grain with grain-base pairs has moved the shell relative to the base. At the default skin
// the force passes then test 85-86 % of the grain-grain pairs and 49-58 % of the grain-base
// ones (h = 4-16).
SAWTOOTH_REF_HOT void Simulation::updateListsIfNeeded()
{
  // A grain-grain pair can close by the sum of both displacements (<= skin when each is <=
  // skin/2); a grain-base pair only by the grain's displacement relative to the rigid base
  // (allowed: its slack, see buildBaseList). Each test runs over all grains without an early
  // exit: a loop without branches vectorises, and a rebuild is due in one step of several.
  const double length = box_.length;
  const double halfSkinSq = 0.25 * settings_.skin * settings_.skin;
  const double halfShell = 0.5 * (grainInnerFactor * settings_.skin - innerRoundOff);
  const double halfShellSq = halfShell * halfShell;
  const std::size_t n = grains_.size();
  const double *x = grains_.x.data()->data(); // plain doubles: see stepWith
  const double *x0 = xAtGrainBuild_.data()->data();
  int moved = 0, closed = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const double dx = minimumImage(x[2 * i] - x0[2 * i], length);
    const double dy = x[2 * i + 1] - x0[2 * i + 1];
    const double dsq = dx * dx + dy * dy;
    moved |= dsq > halfSkinSq;
    closed |= dsq >= halfShellSq;
  }
  if (moved)
    buildGrainList();
  else if (closed)
    grainInnerValid_ = false;
  if (base_.size() == 0) return;
  const double baseMove = baseOffset_ - offsetAtBaseBuild_;
  const double *slackSq = baseSlackSq_.data();
  const double *xb = xAtBaseBuild_.data()->data();
  moved = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const double dx = minimumImage(x[2 * i] - xb[2 * i], length);
    const double dy = x[2 * i + 1] - xb[2 * i + 1] - baseMove;
    moved |= dx * dx + dy * dy > slackSq[i];
  }
  if (moved) {
    buildBaseList();
    return;
  }
  const double innerMove = baseOffset_ - offsetAtBaseInner_;
  const double shell = baseInnerFactor * baseSkinFactor * settings_.skin - innerRoundOff;
  const double shellSq = shell * shell;
  const double *xi = xAtBaseInner_.data()->data();
  closed = 0;
  for (std::size_t k = 0; k < baseListed_.size(); ++k) {
    const int i = baseListed_[k];
    const double ex = minimumImage(x[2 * i] - xi[2 * k], length);
    const double ey = x[2 * i + 1] - xi[2 * k + 1] - innerMove;
    closed |= ex * ex + ey * ey >= shellSq;
  }
  if (closed) refreshBaseInner();
}

// The pairs of the grain-base list closer than their innerSq now, in its order.
void Simulation::refreshBaseInner()
{
  const double length = box_.length, shift = baseOffset_;
  const NeighbourList &list = basePairs_;
  NeighbourList &inner = baseInner_;
  const Eigen::Vector2d *x = grains_.x.data(), *rest = base_.rest.data();
  if (inner.pairs.size() < list.count) { // every pair is written, the inner ones kept
    inner.pairs.resize(list.count);
    inner.cutoffSq.resize(list.count);
  }
  PairIndex *pairs = inner.pairs.data();
  double *cutoffSq = inner.cutoffSq.data();
  std::size_t m = 0;
  for (std::size_t k = 0; k < list.count; ++k) {
    const PairIndex p = list.pairs[k];
    const double dx = minimumImage(x[p.i].x() - rest[p.j].x(), length);
    const double dy = x[p.i].y() - (rest[p.j].y() + shift);
    pairs[m] = p;
    cutoffSq[m] = list.cutoffSq[k];
    m += dx * dx + dy * dy < list.innerSq[k];
  }
  inner.count = m;
  for (std::size_t k = 0; k < baseListed_.size(); ++k)
    xAtBaseInner_[k] = grains_.x[baseListed_[k]];
  offsetAtBaseInner_ = baseOffset_;
}

void Simulation::buildGrainList()
{
  const std::size_t n = grains_.size();
  if (n > 0) {
    double ylo = grains_.x[0].y(), yhi = ylo;
    for (const Eigen::Vector2d &r : grains_.x) {
      ylo = std::min(ylo, r.y());
      yhi = std::max(yhi, r.y());
    }
    const double range = cutoffFactor() * largest(grains_.diameter) + settings_.skin;
    grainGrid_.build(grains_.x, grains_.diameter, 0.0, box_.xlo, box_.length, ylo, yhi, range);
  }
  buildGrainPairs(grainGrid_, box_.length, settings_.skin, grainInnerFactor * settings_.skin,
                  grainPairs_, grainInner_);
  grainInnerValid_ = true;
  xAtGrainBuild_ = grains_.x;
  ++grainListBuilds_;
  reserveContacts(grainPairs_);
}

void Simulation::buildBaseList()
{
  const double skin = baseSkinFactor * settings_.skin;
  if (base_.size() > 0) {
    buildGrainBasePairs(baseGrid_, grains_.x, grains_.diameter, baseOffset_, box_.length, skin,
                        baseInnerFactor * skin, basePairs_, baseInner_);
  } else {
    basePairs_.count = baseInner_.count = 0;
  }
  xAtBaseBuild_ = grains_.x;
  offsetAtBaseBuild_ = baseOffset_;
  // How far each grain may move relative to the base before the list can miss a pair: the skin,
  // or, for a grain higher above the base than its reach, the height it would have to fall to
  // touch any base disk (the grains in the gas above the bed move fast but are far from it).
  const double reachTop =
      baseTop_ + cutoffFactor() * 0.5 * (largest(grains_.diameter) + largest(base_.diameter));
  baseSlackSq_.resize(grains_.size());
  for (std::size_t i = 0; i < grains_.size(); ++i) {
    const double slack = std::max(skin, grains_.x[i].y() - baseOffset_ - reachTop);
    baseSlackSq_[i] = slack * slack;
  }
  // The grains with grain-base pairs (the list holds each grain's pairs one after another).
  baseListed_.clear();
  xAtBaseInner_.clear();
  for (std::size_t k = 0; k < basePairs_.count; ++k) {
    const int i = basePairs_.pairs[k].i;
    if (baseListed_.empty() || baseListed_.back() != i) {
      baseListed_.push_back(i);
      xAtBaseInner_.push_back(grains_.x[i]);
    }
  }
  offsetAtBaseInner_ = baseOffset_;
  ++baseListBuilds_;
  reserveContacts(basePairs_);
}

void Simulation::reserveContacts(const NeighbourList &list)
{
  ContactBuffer &cb = contacts_;
  if (cb.pair.size() >= list.count) return;
  cb.pair.resize(list.count);
  for (std::vector<double> *a : {&cb.rx, &cb.ry, &cb.vx, &cb.vy, &cb.wi, &cb.wj, &cb.di, &cb.dj,
                                 &cb.fx, &cb.fy, &cb.ti, &cb.tj})
    a->resize(list.count);
}

} // namespace sawtooth_ref
