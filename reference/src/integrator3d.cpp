// SPDX-License-Identifier: GPL-2.0-or-later
// Copyright (C) 2026 the sawtooth authors; see LICENSE
// Velocity Verlet of the cell's spheres over the moving rods and between the walls.
#include "sawtooth_ref/cell3d.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

#include "sawtooth_ref/contact3d.h"
#include "sawtooth_ref/dispatch.h"

namespace sawtooth_ref {

namespace {

// The grain-rod list's skin as a fraction of the grain-grain one, as in the 2D scene: the
// rods are the 2D base's small, closely set disks.
constexpr double baseSkinFactor = 0.5;
// The grain-grain inner list's shell as a fraction of the skin, and what its test leaves of it
// against round-off, as in the 2D scene: the force passes test the inner list's pairs while no
// sphere has moved half that shell since the list was built (then the whole list's).
constexpr double innerFactor = 0.5;
// The same for the grain-rod list (relative to the rods' skin), as in the 2D scene.
constexpr double baseInnerFactor = 1.0 / 3.0;
constexpr double innerRoundOff = 1e-6;

double largest(const std::vector<double> &values)
{
  double m = 0.0;
  for (const double v : values)
    m = std::max(m, v);
  return m;
}

// The 3D law in full: with gamma_n = 0 the damping adds exactly 0, and with mu = 0 or
// gamma_s = 0 the tangential force is exactly 0, so one variant per arm rule serves every run.
template <ArmRule Arms> using Full3 = Variant<true, true, Arms>;

} // namespace

CellSimulation::CellSimulation(CellScene scene, const CellForceField &forceField,
                               const BaseMotion &motion, const IntegratorSettings &settings)
    : grains_(std::move(scene.grains)), base_(std::move(scene.base)), box_(scene.box),
      valleyY_(scene.valleyY), cell_(scene.cell), forceField_(forceField), motion_(motion),
      settings_(settings)
{
  const std::size_t n = grains_.size();
  halfDtOverMass_.resize(n);
  halfDtOverInertia_.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    halfDtOverMass_[i] = 0.5 * settings_.dt / grains_.mass[i];
    halfDtOverInertia_[i] = 0.5 * settings_.dt / grains_.inertia[i];
  }
  force_.assign(n, Eigen::Vector3d::Zero());
  torque_.assign(n, Eigen::Vector3d::Zero());
  if (forceField_.arms == ArmRule::Contact) {
    stepFunction_ = &CellSimulation::stepWith<ArmRule::Contact>;
    forceFunction_ = &CellSimulation::computeForces<ArmRule::Contact>;
  } else {
    stepFunction_ = &CellSimulation::stepWith<ArmRule::Radius>;
    forceFunction_ = &CellSimulation::computeForces<ArmRule::Radius>;
  }
  // every sphere with both walls, for ever: the walls do not move in z
  if (cell_.walls()) {
    wallCutoffSq_.resize(n);
    for (std::size_t i = 0; i < n; ++i)
      wallCutoffSq_[i] = cutoffFactorSq * 0.25 * std::pow(grains_.diameter[i], 2);
    walls_.reserve(2 * n);
  }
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

std::string CellSimulation::variantName() const
{
  std::ostringstream out;
  out << "3D cell (" << cell_.name() << ") of spheres, friction ("
      << (forceField_.arms == ArmRule::Contact ? "contact-point" : "radius")
      << " arms, rotation integrated) + normal damping, the full law in every run";
  if (cell_.planar()) out << "; motion in the plane only";
  return out.str();
}

Eigen::Vector2d CellSimulation::basePosition(std::size_t b) const
{
  return base_.rest[b] + Eigen::Vector2d(0.0, baseOffset_);
}

void CellSimulation::moveBaseTo(long step)
{
  baseOffset_ = motion_.offset(step);
  baseVelocity_ = motion_.velocity(step);
}

void CellSimulation::setup()
{
  moveBaseTo(step_);
  buildGrainList();
  buildBaseList();
  (this->*forceFunction_)();
}

void CellSimulation::step()
{
  (this->*stepFunction_)();
}

template <ArmRule Arms> SAWTOOTH_REF_HOT void CellSimulation::stepWith()
{
  const std::size_t n = grains_.size();
  const double dt = settings_.dt;
  const double xlo = box_.xlo, length = box_.length;
  Eigen::Vector3d *x = grains_.x.data(), *v = grains_.v.data(), *w = grains_.omega.data();
  const double *kick = halfDtOverMass_.data(), *spin = halfDtOverInertia_.data();
  const double huge = std::numeric_limits<double>::max();
  const double zlo = cell_.zlo(), zhi = cell_.zhi();
  int lost = 0, outside = 0;
  for (std::size_t i = 0; i < n; ++i) {
    v[i] += kick[i] * force_[i];
    w[i] += spin[i] * torque_[i];
    x[i] += dt * v[i];
    lost |= !(x[i].y() >= box_.yLow) | !(x[i].y() <= box_.yHigh) | !(std::abs(x[i].x()) <= huge);
    if (cell_.walls()) lost |= !(x[i].z() >= zlo) | !(x[i].z() <= zhi);
    outside |= !(x[i].x() >= xlo) | !(x[i].x() < xlo + length);
    if (cell_.periodic()) outside |= !(x[i].z() >= zlo) | !(x[i].z() < zhi);
  }
  if (lost) {
    stopIfNotFinite();
    std::size_t i = 0;
    while (i + 1 < n && x[i].y() >= box_.yLow && x[i].y() <= box_.yHigh &&
           (!cell_.walls() || (x[i].z() >= zlo && x[i].z() <= zhi)))
      ++i;
    std::ostringstream msg;
    msg.precision(10);
    msg << "step " << step_ + 1 << ": grain " << grains_.id[i] << " left the box: x = " << x[i].x()
        << ", y = " << x[i].y() << ", z = " << x[i].z() << " (allowed " << box_.yLow
        << " <= y <= " << box_.yHigh;
    if (cell_.walls()) msg << ", " << zlo << " <= z <= " << zhi << " between the walls";
    msg << "), v = " << v[i].x() << ", " << v[i].y() << ", " << v[i].z();
    throw InstabilityError("lost_grains", msg.str());
  }
  for (std::size_t i = 0; outside && i < n; ++i) {
    if (!(x[i].x() >= xlo && x[i].x() < xlo + length)) {
      const double shift = std::floor((x[i].x() - xlo) / length);
      x[i].x() -= shift * length;
      if (x[i].x() >= xlo + length) x[i].x() -= length;
      grains_.image[i] += static_cast<int>(shift);
    }
    if (cell_.periodic() && !(x[i].z() >= zlo && x[i].z() < zhi)) {
      x[i].z() -= cell_.gap * std::floor((x[i].z() - zlo) / cell_.gap);
      if (x[i].z() >= zhi) x[i].z() -= cell_.gap;
    }
  }

  ++step_;
  moveBaseTo(step_);
  updateListsIfNeeded();
  computeForces<Arms>();

  int finite = 1;
  for (std::size_t i = 0; i < n; ++i) {
    v[i] += kick[i] * force_[i];
    w[i] += spin[i] * torque_[i];
    finite &= std::abs(v[i].sum() + w[i].sum()) <= huge;
  }
  if (!finite) stopIfNotFinite();
}

namespace {

// What a sphere meets in a list, for CellSimulation::contactPass: where partner j is, the
// velocity of sphere i relative to it, its spin and diameter, and whether it takes the reaction.
// PeriodicZ: the minimum image in z too (a compile-time choice: the select loop stays straight).
template <bool PeriodicZ> struct SpherePartner {
  const Eigen::Vector3d *x, *v, *w;
  const double *d;
  double length, gap;
  static constexpr bool reacts = true;

  void separation(const Eigen::Vector3d &xi, int j, double r[3]) const
  {
    r[0] = minimumImage(xi.x() - x[j].x(), length);
    r[1] = xi.y() - x[j].y();
    r[2] = xi.z() - x[j].z();
    if constexpr (PeriodicZ) r[2] = minimumImage(r[2], gap);
  }
  void relativeVelocity(const Eigen::Vector3d &vi, int j, double out[3]) const
  {
    for (int k = 0; k < 3; ++k)
      out[k] = vi[k] - v[j][k];
  }
  double spin(int j, int k) const { return w[j][k]; }
  double diameter(int j) const { return d[j]; }
};

// A rod: its axis at rest + (0, shift) in the xy plane, moving with (0, velocity, 0), not
// spinning; the separation is in the plane.
struct RodPartner {
  const Eigen::Vector2d *rest;
  const double *d;
  double length, shift, velocity;
  static constexpr bool reacts = false;

  void separation(const Eigen::Vector3d &xi, int b, double r[3]) const
  {
    r[0] = minimumImage(xi.x() - rest[b].x(), length);
    r[1] = xi.y() - (rest[b].y() + shift);
    r[2] = 0.0;
  }
  void relativeVelocity(const Eigen::Vector3d &vi, int, double out[3]) const
  {
    out[0] = vi.x();
    out[1] = vi.y() - velocity;
    out[2] = vi.z();
  }
  double spin(int, int) const { return 0.0; }
  double diameter(int b) const { return d[b]; }
};

// The pairs of list within cutoff + skin in 3D, kept in place with their (cutoff + shell)^2,
// and those within that in inner, in the same order. Over raw pointers: through the vectors
// every store would reload every data pointer.
template <class Partner>
SAWTOOTH_REF_HOT void keepNearInDepth(Partner partner, const Eigen::Vector3d *x, double skin,
                                      double shell, NeighbourList &list, NeighbourList &inner)
{
  PairIndex *pairs = list.pairs.data(), *innerPairs = inner.pairs.data();
  double *cutoffSqs = list.cutoffSq.data(), *innerSqs = list.innerSq.data();
  double *innerCutoffSqs = inner.cutoffSq.data();
  const std::size_t count = list.count;
  std::size_t kept = 0, close = 0;
  for (std::size_t k = 0; k < count; ++k) {
    const PairIndex p = pairs[k];
    const double cutoffSq = cutoffSqs[k];
    const double cutoff = std::sqrt(cutoffSq);
    double r[3];
    partner.separation(x[p.i], p.j, r);
    const double rSq = r[0] * r[0] + r[1] * r[1] + r[2] * r[2];
    const double innerSq = (cutoff + shell) * (cutoff + shell);
    pairs[kept] = p;
    cutoffSqs[kept] = cutoffSq;
    innerSqs[kept] = innerSq;
    kept += rSq < (cutoff + skin) * (cutoff + skin);
    innerPairs[close] = p;
    innerCutoffSqs[close] = cutoffSq;
    close += rSq < innerSq;
  }
  list.count = kept;
  inner.count = close;
}

} // namespace

void CellSimulation::ContactBuffer::reserve(std::size_t count)
{
  if (pair.size() >= count) return;
  pair.resize(count);
  unstable.resize(count);
  for (int k = 0; k < 3; ++k)
    for (std::vector<double> *a : {&r[k], &v[k], &wi[k], &wj[k], &f[k], &ti[k], &tj[k]})
      a->resize(count);
  di.resize(count);
  dj.resize(count);
}

void CellSimulation::WallBuffer::reserve(std::size_t count)
{
  for (std::vector<int> *a : {&sphere, &side, &unstable})
    a->resize(count);
  for (std::vector<double> *a :
       {&dz, &v[0], &v[1], &v[2], &w[0], &w[1], &d, &f[0], &f[1], &f[2], &t[0], &t[1]})
    a->resize(count);
}

// The four passes of the 2D scene (integrator.cpp): select the listed pairs inside their
// cutoff, branch-free; gather their velocities, spins and diameters side by side; evaluate the
// law and the stability tests in a loop without branches; scatter forces and torques.
template <class V, class Partner>
SAWTOOTH_REF_HOT void CellSimulation::contactPass(const NeighbourList &list, Partner partner,
                                                  const ContactCoeffs &law)
{
  ContactBuffer &cb = contacts_;
  cb.reserve(list.count);
  const Spheres &g = grains_;
  std::size_t m = 0;
  for (std::size_t k = 0; k < list.count; ++k) {
    const PairIndex p = list.pairs[k];
    double r[3];
    partner.separation(g.x[p.i], p.j, r);
    cb.pair[m] = p;
    for (int c = 0; c < 3; ++c)
      cb.r[c][m] = r[c];
    m += r[0] * r[0] + r[1] * r[1] + r[2] * r[2] < list.cutoffSq[k];
  }
  for (std::size_t c = 0; c < m; ++c) {
    const int i = cb.pair[c].i, j = cb.pair[c].j;
    double v[3];
    partner.relativeVelocity(g.v[i], j, v);
    for (int k = 0; k < 3; ++k) {
      cb.v[k][c] = v[k];
      cb.wi[k][c] = g.omega[i][k];
      cb.wj[k][c] = partner.spin(j, k);
    }
    cb.di[c] = g.diameter[i];
    cb.dj[c] = partner.diameter(j);
  }
  const double overlapSq = settings_.overlapLimit * settings_.overlapLimit;
  const double stepSq = settings_.stepLimit > 0.0 ? std::pow(settings_.stepLimit / settings_.dt, 2)
                                                  : std::numeric_limits<double>::infinity();
  const double *rx = cb.r[0].data(), *ry = cb.r[1].data(), *rz = cb.r[2].data();
  const double *vx = cb.v[0].data(), *vy = cb.v[1].data(), *vz = cb.v[2].data();
  const double *wix = cb.wi[0].data(), *wiy = cb.wi[1].data(), *wiz = cb.wi[2].data();
  const double *wjx = cb.wj[0].data(), *wjy = cb.wj[1].data(), *wjz = cb.wj[2].data();
  const double *di = cb.di.data(), *dj = cb.dj.data();
  double *fx = cb.f[0].data(), *fy = cb.f[1].data(), *fz = cb.f[2].data();
  double *tix = cb.ti[0].data(), *tiy = cb.ti[1].data(), *tiz = cb.ti[2].data();
  double *tjx = cb.tj[0].data(), *tjy = cb.tj[1].data(), *tjz = cb.tj[2].data();
  int *unstable = cb.unstable.data();
  int any = 0;
#pragma GCC ivdep
  for (std::size_t c = 0; c < m; ++c) {
    const double r[3] = {rx[c], ry[c], rz[c]}, v[3] = {vx[c], vy[c], vz[c]};
    const double wi[3] = {wix[c], wiy[c], wiz[c]}, wj[3] = {wjx[c], wjy[c], wjz[c]};
    double f[3], ti[3], tj[3];
    contactForce3<V>(r, v, wi, wj, di[c], dj[c], law, f, ti, tj);
    fx[c] = f[0];
    fy[c] = f[1];
    fz[c] = f[2];
    tix[c] = ti[0];
    tiy[c] = ti[1];
    tiz[c] = ti[2];
    tjx[c] = tj[0];
    tjy[c] = tj[1];
    tjz[c] = tj[2];
    const double sigmaSq = 0.25 * (di[c] + dj[c]) * (di[c] + dj[c]);
    const double rSq = r[0] * r[0] + r[1] * r[1] + r[2] * r[2];
    const double vdot = v[0] * r[0] + v[1] * r[1] + v[2] * r[2];
    const int bad = (rSq < overlapSq * sigmaSq) | (vdot * vdot > stepSq * sigmaSq * rSq);
    unstable[c] = bad;
    any |= bad;
  }
  for (std::size_t c = 0; c < m; ++c) {
    const int i = cb.pair[c].i, j = cb.pair[c].j;
    force_[i] += Eigen::Vector3d(fx[c], fy[c], fz[c]);
    torque_[i] += Eigen::Vector3d(tix[c], tiy[c], tiz[c]);
    if constexpr (Partner::reacts) {
      force_[j] -= Eigen::Vector3d(fx[c], fy[c], fz[c]);
      torque_[j] += Eigen::Vector3d(tjx[c], tjy[c], tjz[c]);
    }
  }
  for (std::size_t c = 0; any && c < m; ++c) {
    if (!unstable[c]) continue;
    const int i = cb.pair[c].i, j = cb.pair[c].j;
    const double rSq = rx[c] * rx[c] + ry[c] * ry[c] + rz[c] * rz[c];
    const double vdot = vx[c] * rx[c] + vy[c] * ry[c] + vz[c] * rz[c];
    recordProblem(rSq < overlapSq * 0.25 * (di[c] + dj[c]) * (di[c] + dj[c]), rSq,
                  0.5 * (di[c] + dj[c]), vdot, g.id[i], Partner::reacts ? "grain" : "rod",
                  Partner::reacts ? g.id[j] : base_.id[j]);
  }
}

// contactPass over the pairs (sphere i, side) of every sphere with both walls, in that order,
// with contactForce3's operations for r = (0, 0, dz) and a partner of diameter 0 that does not
// spin, less those that only add, subtract or multiply by its zero components: the same forces
// and torques to the last bit (a sum may differ only in the sign of a zero), at a fraction of
// the cost. A sphere meets a wall closer than its cutoff 2^(1/6) d/2; the torque about z is 0.
template <class V> SAWTOOTH_REF_HOT void CellSimulation::wallPass()
{
  WallBuffer &wb = walls_;
  const std::size_t n = grains_.size();
  const Eigen::Vector3d *x = grains_.x.data(), *v = grains_.v.data(), *w = grains_.omega.data();
  const double *d = grains_.diameter.data(), *cutoffSq = wallCutoffSq_.data();
  const double wallZ[2] = {cell_.zlo(), cell_.zhi()};
  std::size_t m = 0;
  for (std::size_t i = 0; i < n; ++i)
    for (int side = 0; side < 2; ++side) {
      const double dz = x[i].z() - wallZ[side];
      wb.sphere[m] = static_cast<int>(i);
      wb.side[m] = side;
      wb.dz[m] = dz;
      m += dz * dz < cutoffSq[i];
    }
  const double velocity = baseVelocity_;
  for (std::size_t c = 0; c < m; ++c) {
    const int i = wb.sphere[c];
    wb.v[0][c] = v[i].x();
    wb.v[1][c] = v[i].y() - velocity;
    wb.v[2][c] = v[i].z();
    wb.w[0][c] = w[i].x(); // the spin about z does not move the contact point along the wall
    wb.w[1][c] = w[i].y();
    wb.d[c] = d[i];
  }
  const ContactCoeffs &law = forceField_.wallLaw;
  const double overlapSq = settings_.overlapLimit * settings_.overlapLimit;
  const double stepSq = settings_.stepLimit > 0.0 ? std::pow(settings_.stepLimit / settings_.dt, 2)
                                                  : std::numeric_limits<double>::infinity();
  const double *dzs = wb.dz.data(), *di = wb.d.data();
  const double *vx = wb.v[0].data(), *vy = wb.v[1].data(), *vz = wb.v[2].data();
  const double *wx = wb.w[0].data(), *wy = wb.w[1].data();
  double *fx = wb.f[0].data(), *fy = wb.f[1].data(), *fz = wb.f[2].data();
  double *tx = wb.t[0].data(), *ty = wb.t[1].data();
  int *unstable = wb.unstable.data();
  int any = 0;
#pragma GCC ivdep
  for (std::size_t c = 0; c < m; ++c) {
    const double dz = dzs[c];
    const double sigma = 0.5 * di[c];
    const double distance = std::sqrt(dz * dz);
    const double rInv = 1.0 / distance;
    const double nz = dz * rInv; // n = (0, 0, nz)
    double normalForce = ljForce(sigma * sigma, rInv, law.eps);
    if constexpr (V::damping) normalForce -= law.gammaN * (vz[c] * nz);
    double force[3] = {0.0, 0.0, normalForce * nz};
    double tau[2] = {0.0, 0.0};
    if constexpr (V::tangential) {
      double ai, aw;
      contactArms<V::arms>(distance, di[c], 0.0, ai, aw);
      // c = a_i w (a_w times the wall's zero spin adds nothing); u = v - c x n
      const double u[3] = {vx[c] - (ai * wy[c]) * nz, vy[c] + (ai * wx[c]) * nz, vz[c]};
      const double un = u[2] * nz;
      const double slip[3] = {u[0], u[1], u[2] - un * nz};
      const double speed = std::sqrt(slip[0] * slip[0] + slip[1] * slip[1] + slip[2] * slip[2]);
      const double magnitude = std::min(law.mu * std::abs(normalForce), law.gammaS * speed);
      const double scale = speed > 0.0 ? magnitude / speed : 0.0;
      const double ft[3] = {-scale * slip[0], -scale * slip[1], -scale * slip[2]};
      force[0] = ft[0];
      force[1] = ft[1];
      force[2] += ft[2];
      tau[0] = -ai * -(nz * ft[1]); // -a_i n x f_t
      tau[1] = -ai * (nz * ft[0]);
    }
    fx[c] = force[0];
    fy[c] = force[1];
    fz[c] = force[2];
    tx[c] = tau[0];
    ty[c] = tau[1];
    const double sigmaSq = 0.25 * di[c] * di[c];
    const double rSq = dz * dz;
    const double vdot = vz[c] * dz;
    const int bad = (rSq < overlapSq * sigmaSq) | (vdot * vdot > stepSq * sigmaSq * rSq);
    unstable[c] = bad;
    any |= bad;
  }
  for (std::size_t c = 0; c < m; ++c) {
    const int i = wb.sphere[c];
    force_[i] += Eigen::Vector3d(fx[c], fy[c], fz[c]);
    torque_[i].x() += tx[c];
    torque_[i].y() += ty[c];
  }
  for (std::size_t c = 0; any && c < m; ++c) {
    if (!unstable[c]) continue;
    const double dz = dzs[c];
    recordProblem(dz * dz < overlapSq * 0.25 * di[c] * di[c], dz * dz, 0.5 * di[c], vz[c] * dz,
                  grains_.id[wb.sphere[c]],
                  wb.side[c] == 0 ? "the wall at z = -gap/2" : "the wall at z = +gap/2", 0);
  }
}

// Pairs from the grain-grain list, rods from the grain-rod list, the walls for every sphere,
// then gravity, as LAMMPS adds it after the pair forces.
template <ArmRule Arms> SAWTOOTH_REF_HOT void CellSimulation::computeForces()
{
  using V = Full3<Arms>;
  const std::size_t n = grains_.size();
  std::fill(force_.begin(), force_.end(), Eigen::Vector3d::Zero());
  std::fill(torque_.begin(), torque_.end(), Eigen::Vector3d::Zero());
  problem_.tag.clear();
  const Spheres &g = grains_;
  const ContactCoeffs &law = forceField_.law;
  const NeighbourList &pairList = grainInner_;
  if (cell_.periodic())
    contactPass<V>(pairList,
                   SpherePartner<true>{g.x.data(), g.v.data(), g.omega.data(), g.diameter.data(),
                                       box_.length, cell_.gap},
                   law);
  else
    contactPass<V>(pairList,
                   SpherePartner<false>{g.x.data(), g.v.data(), g.omega.data(), g.diameter.data(),
                                        box_.length, cell_.gap},
                   law);
  contactPass<V>(
      baseInner_,
      RodPartner{base_.rest.data(), base_.diameter.data(), box_.length, baseOffset_, baseVelocity_},
      law);
  if (cell_.walls()) wallPass<V>();

  const double gravity = forceField_.gravity;
  for (std::size_t i = 0; i < n; ++i) {
    force_[i].y() -= g.mass[i] * gravity;
    if (cell_.planar()) { // no motion across the slab
      force_[i].z() = 0.0;
      torque_[i].x() = torque_[i].y() = 0.0;
    }
  }
  stopIfUnstable();
}

// The first unstable contact of a force evaluation, for the stop's message.
void CellSimulation::recordProblem(bool close, double rSq, double sigma, double normalSpeed, long a,
                                   const char *kind, long b)
{
  if (!problem_.tag.empty()) return;
  const std::string partner = b > 0 ? std::string(kind) + " " + std::to_string(b) : kind;
  std::ostringstream msg;
  msg.precision(10);
  const double r = std::sqrt(rSq);
  if (close) {
    msg << "step " << step_ << ": grain " << a << " and " << partner << " at r = " << r
        << " < overlap_limit * sigma_ij = " << settings_.overlapLimit << " * " << sigma
        << ": the time step no longer resolves the contact";
    problem_ = {"overlap_limit", msg.str()};
  } else {
    msg << "step " << step_ << ": grain " << a << " and " << partner
        << " approach or separate at normal speed " << std::fabs(normalSpeed) / r
        << ": one step (dt = " << settings_.dt << ") moves them by "
        << std::fabs(normalSpeed) / r * settings_.dt / sigma << " sigma_ij, more than step_limit "
        << settings_.stepLimit << "; the contact is not resolved: reduce dt";
    problem_ = {"step_limit", msg.str()};
  }
}

void CellSimulation::stopIfUnstable()
{
  if (problem_.tag.empty()) return;
  stopIfNotFinite();
  throw InstabilityError(problem_.tag, problem_.message);
}

void CellSimulation::stopIfNotFinite() const
{
  for (std::size_t i = 0; i < grains_.size(); ++i)
    if (!(grains_.x[i].allFinite() && grains_.v[i].allFinite() && grains_.omega[i].allFinite() &&
          force_[i].allFinite() && torque_[i].allFinite()))
      stopNonFinite(i);
}

void CellSimulation::stopNonFinite(std::size_t i) const
{
  const Spheres &g = grains_;
  std::ostringstream msg;
  msg.precision(10);
  msg << "step " << step_ << ": grain " << g.id[i]
      << " has a non-finite state: x = " << g.x[i].transpose() << ", v = " << g.v[i].transpose()
      << ", omega = " << g.omega[i].transpose() << ", f = " << force_[i].transpose();
  throw InstabilityError("non_finite", msg.str());
}

void CellSimulation::baseReactions(std::vector<Eigen::Vector3d> &force,
                                   std::vector<Eigen::Vector3d> &torque) const
{
  force.assign(base_.size(), Eigen::Vector3d::Zero());
  torque.assign(base_.size(), Eigen::Vector3d::Zero());
  const Spheres &g = grains_;
  const Eigen::Vector3d vBase(0.0, baseVelocity_, 0.0);
  for (std::size_t k = 0; k < basePairs_.count; ++k) {
    const PairIndex p = basePairs_.pairs[k];
    const double dx = minimumImage(g.x[p.i].x() - base_.rest[p.j].x(), box_.length);
    const double dy = g.x[p.i].y() - (base_.rest[p.j].y() + baseOffset_);
    const auto reaction = [&](auto variant) {
      using V = decltype(variant);
      const PairForce3 f = rodForce3<V>(dx, dy, g.v[p.i], vBase, g.omega[p.i], g.diameter[p.i],
                                        base_.diameter[p.j], forceField_.law);
      force[p.j] -= f.onI;
      torque[p.j] += f.torqueJ;
    };
    if (forceField_.arms == ArmRule::Contact)
      reaction(Full3<ArmRule::Contact>{});
    else
      reaction(Full3<ArmRule::Radius>{});
  }
}

void CellSimulation::projectGrains()
{
  xy_.resize(grains_.size());
  for (std::size_t i = 0; i < grains_.size(); ++i)
    xy_[i] = Eigen::Vector2d(grains_.x[i].x(), grains_.x[i].y());
}

// A rebuild when a sphere has moved half the skin (grain-grain) or the rods' skin relative to
// the rigid base (grain-rod; a sphere higher above the base than its reach may move by that
// excess instead), as in the 2D scene. Each list's inner list holds every contact until a
// sphere has moved half its shell (grain-grain: both spheres move) or its whole shell relative
// to the base (grain-rod: only the sphere moves) since it was filled; then it is refilled from
// its list.
SAWTOOTH_REF_HOT void CellSimulation::updateListsIfNeeded()
{
  const double length = box_.length, gap = cell_.gap;
  const bool periodic = cell_.periodic();
  const double halfSkinSq = 0.25 * settings_.skin * settings_.skin;
  const double halfShell = 0.5 * (innerFactor * settings_.skin - innerRoundOff);
  const double halfShellSq = halfShell * halfShell;
  const std::size_t n = grains_.size();
  const Eigen::Vector3d *x = grains_.x.data(), *x0 = xAtGrainBuild_.data();
  const Eigen::Vector3d *xi = xAtGrainInner_.data();
  int moved = 0, closed = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const double dx = minimumImage(x[i].x() - x0[i].x(), length);
    const double dy = x[i].y() - x0[i].y();
    double dz = x[i].z() - x0[i].z();
    if (periodic) dz = minimumImage(dz, gap);
    moved |= dx * dx + dy * dy + dz * dz > halfSkinSq;
    const double ex = minimumImage(x[i].x() - xi[i].x(), length);
    const double ey = x[i].y() - xi[i].y();
    double ez = x[i].z() - xi[i].z();
    if (periodic) ez = minimumImage(ez, gap);
    closed |= ex * ex + ey * ey + ez * ez >= halfShellSq;
  }
  if (moved)
    buildGrainList();
  else if (closed)
    refreshGrainInner();
  if (base_.size() == 0) return;
  const double baseMove = baseOffset_ - offsetAtBaseBuild_;
  const double innerMove = baseOffset_ - offsetAtBaseInner_;
  const double rodSkin = baseSkinFactor * settings_.skin;
  const double rodShell = baseInnerFactor * rodSkin - innerRoundOff;
  const double rodShellSq = rodShell * rodShell, rodSkinSq = rodSkin * rodSkin;
  const Eigen::Vector2d *xb = xyAtBaseBuild_.data(), *xbi = xyAtBaseInner_.data();
  const double *slackSq = baseSlackSq_.data();
  moved = closed = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const double dx = minimumImage(x[i].x() - xb[i].x(), length);
    const double dy = x[i].y() - xb[i].y() - baseMove;
    moved |= dx * dx + dy * dy > slackSq[i];
    const double ex = minimumImage(x[i].x() - xbi[i].x(), length);
    const double ey = x[i].y() - xbi[i].y() - innerMove;
    // a sphere above the base's reach (more slack than the skin) meets no rod before a rebuild
    closed |= (ex * ex + ey * ey >= rodShellSq) & (slackSq[i] <= rodSkinSq);
  }
  if (moved)
    buildBaseList();
  else if (closed)
    refreshBaseInner();
}

void CellSimulation::refreshGrainInner()
{
  const NeighbourList &list = grainPairs_;
  NeighbourList &inner = grainInner_;
  const auto refill = [&](auto s) {
    std::size_t m = 0;
    for (std::size_t k = 0; k < list.count; ++k) {
      const PairIndex p = list.pairs[k];
      double r[3];
      s.separation(grains_.x[p.i], p.j, r);
      inner.pairs[m] = p;
      inner.cutoffSq[m] = list.cutoffSq[k];
      m += r[0] * r[0] + r[1] * r[1] + r[2] * r[2] < list.innerSq[k];
    }
    inner.count = m;
  };
  const Eigen::Vector3d *x = grains_.x.data();
  if (cell_.periodic())
    refill(SpherePartner<true>{x, nullptr, nullptr, nullptr, box_.length, cell_.gap});
  else
    refill(SpherePartner<false>{x, nullptr, nullptr, nullptr, box_.length, cell_.gap});
  xAtGrainInner_ = grains_.x;
}

void CellSimulation::refreshBaseInner()
{
  const NeighbourList &list = basePairs_;
  NeighbourList &inner = baseInner_;
  const RodPartner rod{base_.rest.data(), nullptr, box_.length, baseOffset_, 0.0};
  std::size_t m = 0;
  for (std::size_t k = 0; k < list.count; ++k) {
    const PairIndex p = list.pairs[k];
    double r[3];
    rod.separation(grains_.x[p.i], p.j, r);
    inner.pairs[m] = p;
    inner.cutoffSq[m] = list.cutoffSq[k];
    m += r[0] * r[0] + r[1] * r[1] < list.innerSq[k];
  }
  inner.count = m;
  projectGrains();
  xyAtBaseInner_ = xy_;
  offsetAtBaseInner_ = baseOffset_;
}

void CellSimulation::buildGrainList()
{
  projectGrains();
  if (!xy_.empty()) {
    double ylo = xy_[0].y(), yhi = ylo;
    for (const Eigen::Vector2d &r : xy_) {
      ylo = std::min(ylo, r.y());
      yhi = std::max(yhi, r.y());
    }
    const double range = cutoffFactor() * largest(grains_.diameter) + settings_.skin;
    grainGrid_.build(xy_, grains_.diameter, 0.0, box_.xlo, box_.length, ylo, yhi, range);
  }
  buildGrainPairs(grainGrid_, box_.length, settings_.skin, 0.0, grainPairs_, grainInner_);
  // the pairs within their cutoff + skin in xy, less those that far apart in depth, with their
  // (cutoff + the inner shell)^2, and the inner list of those within it, in the same order
  const double skin = settings_.skin, shell = innerFactor * skin;
  NeighbourList &inner = grainInner_;
  if (inner.pairs.size() < grainPairs_.count) { // grown, never shrunk: no refill at each build
    inner.pairs.resize(grainPairs_.count);
    inner.cutoffSq.resize(grainPairs_.count);
  }
  if (cell_.periodic())
    keepNearInDepth(
        SpherePartner<true>{grains_.x.data(), nullptr, nullptr, nullptr, box_.length, cell_.gap},
        grains_.x.data(), skin, shell, grainPairs_, inner);
  else
    keepNearInDepth(
        SpherePartner<false>{grains_.x.data(), nullptr, nullptr, nullptr, box_.length, cell_.gap},
        grains_.x.data(), skin, shell, grainPairs_, inner);
  xAtGrainBuild_ = grains_.x;
  xAtGrainInner_ = grains_.x;
  ++grainListBuilds_;
}

void CellSimulation::buildBaseList()
{
  projectGrains();
  const double skin = baseSkinFactor * settings_.skin;
  if (base_.size() > 0)
    buildGrainBasePairs(baseGrid_, xy_, grains_.diameter, baseOffset_, box_.length, skin,
                        baseInnerFactor * skin, basePairs_, baseInner_);
  else
    basePairs_.count = baseInner_.count = 0;
  if (baseInner_.pairs.size() < basePairs_.count) { // room for a refill
    baseInner_.pairs.resize(basePairs_.count);
    baseInner_.cutoffSq.resize(basePairs_.count);
  }
  xyAtBaseBuild_ = xyAtBaseInner_ = xy_;
  offsetAtBaseBuild_ = offsetAtBaseInner_ = baseOffset_;
  const double reachTop =
      baseTop_ + cutoffFactor() * 0.5 * (largest(grains_.diameter) + largest(base_.diameter));
  baseSlackSq_.resize(grains_.size());
  for (std::size_t i = 0; i < grains_.size(); ++i) {
    const double slack = std::max(skin, xy_[i].y() - baseOffset_ - reachTop);
    baseSlackSq_[i] = slack * slack;
  }
  ++baseListBuilds_;
}

} // namespace sawtooth_ref
