// SPDX-License-Identifier: GPL-2.0-or-later
// Copyright (C) 2026 the sawtooth authors; see LICENSE
// sawtooth-ref-floor: what a step of the scene must cost on this processor at the least: the
// contact law on the contact set of a state, plus one velocity-Verlet update of each grain,
// timed with the fastest code for that fixed work; bench/kernel_floor.py sets it beside the
// engines' steps.
//
// Each state is a LAMMPS data file as sawtooth-ref --write_data writes it, the base disks where
// they are; the floor printed is the mean over the states given (states through a cycle: a
// run's steps see them all). The contact set is every pair closer than its interaction cutoff
// 2^(1/6) sigma_ij, found once, untimed, by testing all pairs. The timed work gets every input side
// by side in contiguous arrays, one array per quantity, contacts ordered by their first grain; its
// loops have no branches and are compiled for AVX-512, AVX2 or baseline x86-64 (the loader picks
// the widest this processor runs) with fused multiply-adds allowed: nothing here needs to be bit
// for bit the kernel's. Also timed, and printed beside the floor: the same law with its inputs
// gathered from the grains' arrays and its forces summed onto the grains, the work of any
// kernel that is given the contact list.
#include <algorithm>
#include <cstdio>
#include <ctime>
#include <exception>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "sawtooth_ref/cell_list.h"
#include "sawtooth_ref/contact.h"
#include "sawtooth_ref/data_file.h"
#include "sawtooth_ref/defaults.h"

#if defined(__x86_64__) && defined(__GNUC__) && !defined(__clang__) && defined(__gnu_linux__)
#define FLOOR_HOT __attribute__((target_clones("arch=x86-64-v4", "arch=x86-64-v3", "default")))
#else
#define FLOOR_HOT
#endif

namespace {

using namespace sawtooth_ref;
using Law = Variant<true, true, ArmRule::Contact>; // the paper's: damping, friction, contact arms

// One quantity per array (structure of arrays), so that every loop reads and writes contiguously.
struct ContactInputs {
  std::vector<double> rx, ry, vx, vy, wi, wj, di, dj;
};
struct ContactOutputs {
  std::vector<double> fx, fy, ti, tj;
};
struct GrainState {
  std::vector<double> x, y, vx, vy, w, d, fx, fy, t, kick, spin; // kick = dt/2m, spin = dt/2I
};
// The contact set: grain i with grain or base disk j, ordered by i.
struct ContactSet {
  std::vector<int> i, j;
};

double cpuSeconds()
{
  timespec t{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

FLOOR_HOT void evaluateLaw(const ContactInputs &in, ContactOutputs &out, const ContactCoeffs &law)
{
  const std::size_t n = in.rx.size();
  const double *rx = in.rx.data(), *ry = in.ry.data(), *vx = in.vx.data(), *vy = in.vy.data();
  const double *wi = in.wi.data(), *wj = in.wj.data(), *di = in.di.data(), *dj = in.dj.data();
  double *fx = out.fx.data(), *fy = out.fy.data(), *ti = out.ti.data(), *tj = out.tj.data();
#pragma GCC ivdep
  for (std::size_t c = 0; c < n; ++c)
    contactForce<Law>(rx[c], ry[c], vx[c], vy[c], wi[c], wj[c], di[c], dj[c], law, fx[c], fy[c],
                      ti[c], tj[c]);
}

// Velocity Verlet for each grain: half kick and drift, then (after the forces) the second half
// kick; gravity is in the force.
FLOOR_HOT void updateGrains(GrainState &g, double dt)
{
  const std::size_t n = g.x.size();
  double *x = g.x.data(), *y = g.y.data(), *vx = g.vx.data(), *vy = g.vy.data(), *w = g.w.data();
  const double *fx = g.fx.data(), *fy = g.fy.data(), *t = g.t.data();
  const double *kick = g.kick.data(), *spin = g.spin.data();
#pragma GCC ivdep
  for (std::size_t i = 0; i < n; ++i) {
    vx[i] += kick[i] * fx[i];
    vy[i] += kick[i] * fy[i];
    w[i] += spin[i] * t[i];
    x[i] += dt * vx[i];
    y[i] += dt * vy[i];
  }
#pragma GCC ivdep
  for (std::size_t i = 0; i < n; ++i) {
    vx[i] += kick[i] * fx[i];
    vy[i] += kick[i] * fy[i];
    w[i] += spin[i] * t[i];
  }
}

// The law with its inputs gathered by index and its forces summed onto the grains and base
// disks, in blocks of `block` contacts (in and out: scratch of that size) that stay in L1. Base
// disks sit after the grains in the arrays, at rest.
constexpr std::size_t block = 256;
FLOOR_HOT void gatherLawScatter(const ContactSet &set, GrainState &g, double length,
                                ContactInputs &in, ContactOutputs &out, const ContactCoeffs &law)
{
  const std::size_t n = set.i.size();
  const int *is = set.i.data(), *js = set.j.data();
  const double *x = g.x.data(), *y = g.y.data(), *vx = g.vx.data(), *vy = g.vy.data();
  const double *w = g.w.data(), *d = g.d.data();
  double *fx = g.fx.data(), *fy = g.fy.data(), *t = g.t.data();
  double *rx = in.rx.data(), *ry = in.ry.data(), *ux = in.vx.data(), *uy = in.vy.data();
  double *wi = in.wi.data(), *wj = in.wj.data(), *di = in.di.data(), *dj = in.dj.data();
  double *ox = out.fx.data(), *oy = out.fy.data(), *ti = out.ti.data(), *tj = out.tj.data();
  for (std::size_t start = 0; start < n; start += block) {
    const std::size_t m = std::min(block, n - start);
    const int *bi = is + start, *bj = js + start;
#pragma GCC ivdep
    for (std::size_t c = 0; c < m; ++c) {
      const int i = bi[c], j = bj[c];
      rx[c] = minimumImage(x[i] - x[j], length);
      ry[c] = y[i] - y[j];
      ux[c] = vx[i] - vx[j];
      uy[c] = vy[i] - vy[j];
      wi[c] = w[i];
      wj[c] = w[j];
      di[c] = d[i];
      dj[c] = d[j];
    }
#pragma GCC ivdep
    for (std::size_t c = 0; c < m; ++c)
      contactForce<Law>(rx[c], ry[c], ux[c], uy[c], wi[c], wj[c], di[c], dj[c], law, ox[c], oy[c],
                        ti[c], tj[c]);
    for (std::size_t c = 0; c < m; ++c) {
      const int i = bi[c], j = bj[c];
      fx[i] += ox[c];
      fy[i] += oy[c];
      t[i] += ti[c];
      fx[j] -= ox[c];
      fy[j] -= oy[c];
      t[j] += tj[c];
    }
  }
}

struct Timing {
  double median, min, max; // seconds per call, over rounds
};

// CPU time per call of work(), over rounds of enough calls to last about 2 ms each; restore()
// between rounds (untimed) puts back what the calls change.
template <class Work, class Restore> Timing timeIt(int rounds, Work &&work, Restore &&restore)
{
  double t0 = cpuSeconds();
  int calls = 0;
  while (cpuSeconds() - t0 < 2e-3 || calls < 1) {
    work();
    ++calls;
  }
  restore();
  std::vector<double> perCall;
  for (int r = 0; r < rounds; ++r) {
    t0 = cpuSeconds();
    for (int k = 0; k < calls; ++k)
      work();
    perCall.push_back((cpuSeconds() - t0) / calls);
    restore();
  }
  std::sort(perCall.begin(), perCall.end());
  return {perCall[perCall.size() / 2], perCall.front(), perCall.back()};
}

// The floor's parts at one state, seconds per step.
struct StateFloor {
  std::size_t grains = 0, baseDisks = 0, contacts = 0, baseContacts = 0;
  Timing law{}, update{}, gathered{};
};

StateFloor measure(const Scene &scene, int rounds)
{
  const Grains &grains = scene.grains;
  const BaseDisks &base = scene.base;
  const std::size_t n = grains.size(), nb = base.size();
  const double length = scene.box.length;
  const double dt = defaults::dt;
  const ContactCoeffs law;
  StateFloor result;
  result.grains = n;
  result.baseDisks = nb;

  // Grains first, then the base disks where the file has them; their velocity (the base's) only
  // changes the numbers, not the work, and is taken as zero.
  GrainState g;
  for (std::size_t k = 0; k < n + nb; ++k) {
    const bool isBase = k >= n;
    const Eigen::Vector2d p = isBase ? base.rest[k - n] : grains.x[k];
    g.x.push_back(p.x());
    g.y.push_back(p.y());
    g.vx.push_back(isBase ? 0.0 : grains.v[k].x());
    g.vy.push_back(isBase ? 0.0 : grains.v[k].y());
    g.w.push_back(isBase ? 0.0 : grains.omega[k]);
    g.d.push_back(isBase ? base.diameter[k - n] : grains.diameter[k]);
  }
  // Every pair within its cutoff; base disks never meet each other.
  ContactSet set;
  for (std::size_t i = 0; i < n; ++i) {
    for (std::size_t j = i + 1; j < n + nb; ++j) {
      const double dx = minimumImage(g.x[i] - g.x[j], length), dy = g.y[i] - g.y[j];
      const double sigma = 0.5 * (g.d[i] + g.d[j]);
      if (dx * dx + dy * dy < cutoffFactorSq * sigma * sigma) {
        set.i.push_back(static_cast<int>(i));
        set.j.push_back(static_cast<int>(j));
        result.baseContacts += j >= n;
      }
    }
  }
  const std::size_t contacts = set.i.size();
  result.contacts = contacts;
  ContactInputs in;
  for (std::size_t c = 0; c < contacts; ++c) {
    const int i = set.i[c], j = set.j[c];
    in.rx.push_back(minimumImage(g.x[i] - g.x[j], length));
    in.ry.push_back(g.y[i] - g.y[j]);
    in.vx.push_back(g.vx[i] - g.vx[j]);
    in.vy.push_back(g.vy[i] - g.vy[j]);
    in.wi.push_back(g.w[i]);
    in.wj.push_back(g.w[j]);
    in.di.push_back(g.d[i]);
    in.dj.push_back(g.d[j]);
  }
  ContactOutputs out;
  for (std::vector<double> *a : {&out.fx, &out.fy, &out.ti, &out.tj})
    a->assign(contacts, 0.0);
  ContactInputs blockIn;
  for (std::vector<double> *a : {&blockIn.rx, &blockIn.ry, &blockIn.vx, &blockIn.vy, &blockIn.wi,
                                 &blockIn.wj, &blockIn.di, &blockIn.dj})
    a->assign(block, 0.0);
  ContactOutputs blockOut;
  for (std::vector<double> *a : {&blockOut.fx, &blockOut.fy, &blockOut.ti, &blockOut.tj})
    a->assign(block, 0.0);

  // The update's forces are this state's (pair forces and gravity), so that its numbers stay
  // the scene's.
  const std::vector<double> zeros(n + nb, 0.0);
  g.fx = g.fy = g.t = zeros;
  gatherLawScatter(set, g, length, blockIn, blockOut, law);
  GrainState moving;
  for (std::size_t i = 0; i < n; ++i) {
    const double m = grains.mass[i], d = grains.diameter[i];
    moving.x.push_back(g.x[i]);
    moving.y.push_back(g.y[i]);
    moving.vx.push_back(g.vx[i]);
    moving.vy.push_back(g.vy[i]);
    moving.w.push_back(g.w[i]);
    moving.fx.push_back(g.fx[i]);
    moving.fy.push_back(g.fy[i] - m * defaults::gravity);
    moving.t.push_back(g.t[i]);
    moving.kick.push_back(0.5 * dt / m);
    moving.spin.push_back(0.5 * dt / (m * d * d / 8.0)); // uniform disk
  }
  const GrainState start = moving;

  result.law = timeIt(
      rounds, [&] { evaluateLaw(in, out, law); }, [] {});
  result.update = timeIt(
      rounds, [&] { updateGrains(moving, dt); }, [&] { moving = start; });
  result.gathered = timeIt(
      rounds, [&] { gatherLawScatter(set, g, length, blockIn, blockOut, law); },
      [&] { g.fx = g.fy = g.t = zeros; });
  return result;
}

nlohmann::json toJson(const Timing &t)
{
  return {{"median", t.median}, {"min", t.min}, {"max", t.max}};
}

void usage()
{
  std::fprintf(stderr, "usage: sawtooth-ref-floor DATA_FILE... [--rounds N (an integer in [1, "
                       "100000], default 30)] [--json]\n");
}

} // namespace

int main(int argc, char **argv)
{
  std::vector<std::string> paths;
  int rounds = 30;
  bool json = false;
  for (int a = 1; a < argc; ++a) {
    const std::string arg = argv[a];
    if (arg == "--json") {
      json = true;
    } else if (arg == "--rounds" && a + 1 < argc) {
      const std::string value = argv[++a];
      std::size_t used = 0;
      try {
        rounds = std::stoi(value, &used);
      } catch (const std::exception &) {
        used = 0;
      }
      if (used != value.size() || rounds < 1 || rounds > 100000) {
        std::fprintf(stderr, "sawtooth-ref-floor: --rounds %s: an integer in [1, 100000]\n",
                     value.c_str());
        return 2;
      }
    } else if (arg.rfind("--", 0) != 0) {
      paths.push_back(arg);
    } else {
      usage();
      return 2;
    }
  }
  if (paths.empty()) {
    usage();
    return 2;
  }

  std::vector<StateFloor> states;
  for (const std::string &path : paths) {
    try {
      states.push_back(measure(readDataFile(path), rounds));
    } catch (const std::exception &e) {
      std::fprintf(stderr, "sawtooth-ref-floor: error: %s\n", e.what());
      return 1;
    }
  }
  // The mean over the states: a run's steps see them all.
  double law = 0.0, update = 0.0, gathered = 0.0, contacts = 0.0;
  for (const StateFloor &s : states) {
    law += s.law.median / static_cast<double>(states.size());
    update += s.update.median / static_cast<double>(states.size());
    gathered += s.gathered.median / static_cast<double>(states.size());
    contacts += static_cast<double>(s.contacts) / static_cast<double>(states.size());
  }
  const double floorTime = law + update;
  const double grains = static_cast<double>(states.front().grains);

  if (json) {
    nlohmann::json report = {{"rounds", rounds},
                             {"law", law},
                             {"update", update},
                             {"floor", floorTime},
                             {"gathered", gathered},
                             {"contacts", contacts},
                             {"grains", states.front().grains},
                             {"states", nlohmann::json::array()}};
    for (std::size_t k = 0; k < states.size(); ++k) {
      const StateFloor &s = states[k];
      report["states"].push_back({{"data", paths[k]},
                                  {"grains", s.grains},
                                  {"base_disks", s.baseDisks},
                                  {"contacts", s.contacts},
                                  {"grain_base_contacts", s.baseContacts},
                                  {"law", toJson(s.law)},
                                  {"update", toJson(s.update)},
                                  {"gathered", toJson(s.gathered)}});
    }
    std::printf("%s\n", report.dump(1).c_str());
    return 0;
  }
  std::printf("CPU time per step in us, median [min, max] over %d rounds: the law on the "
              "contacts (contiguous inputs), the velocity-Verlet update of each grain, the law "
              "gathered and scattered by index\n",
              rounds);
  for (std::size_t k = 0; k < states.size(); ++k) {
    const StateFloor &s = states[k];
    std::printf("%s: %zu grains, %zu contacts (%zu grain-base)\n", paths[k].c_str(), s.grains,
                s.contacts, s.baseContacts);
    for (const auto &[what, t] : {std::pair<const char *, Timing>{"law", s.law},
                                  {"update", s.update},
                                  {"gathered", s.gathered}})
      std::printf("  %-9s %8.3f [%.3f, %.3f]\n", what, 1e6 * t.median, 1e6 * t.min, 1e6 * t.max);
  }
  std::printf("mean over %zu states: %.0f contacts; law %.3f us + update %.3f us = floor %.3f us "
              "per step (%.3g grain-steps/s); gathered and scattered %.3f us\n",
              states.size(), contacts, 1e6 * law, 1e6 * update, 1e6 * floorTime, grains / floorTime,
              1e6 * gathered);
  return 0;
}
