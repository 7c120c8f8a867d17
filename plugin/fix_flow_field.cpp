// SPDX-License-Identifier: GPL-2.0-or-later
// Copyright (C) 2026 the sawtooth authors; see LICENSE
/* fix flow/field: per-bin sums of (x mod tooth width, height, phase) over the measured cycles,
   in blocks reduced over the ranks at each block end; the per-block sums as a .npy array and the
   run's description and status as JSON beside it; with 'forces', the levels' horizontal
   impulses and momentum transfers per block in a second .npy; restart state (protocol
   checked). */

#include "fix_flow_field.h"

#include "fix_base_contact.h"
#include "group_end.h"
#include "run_files.h"
#include "strata_stats.h"
#include "style_args.h"

#include "atom.h"
#include "comm.h"
#include "domain.h"
#include "error.h"
#include "group.h"
#include "modify.h"
#include "update.h"

#include "fmt/format.h"

#include <cmath>
#include <cstring>

using namespace LAMMPS_NS;
using namespace FixConst;
using Sawtooth::Json;
using Sawtooth::json_number;

static const char *const CMD = "fix flow/field";
static const char *const USAGE =
    "fix ID group flow/field N y0 w nx dz nz nphase [origin step] [equilibrate M] [cycles C] "
    "[blocks B] [every n] [height cycle|moving] [amplitude A] [xorigin x0] [forces base-fix-ID] "
    "[file path.json]";
static const char *const QUANTITY_NAMES[FixFlowField::QUANTITIES] = {
    "count", "sum_vx", "sum_vy", "sum_m", "sum_mvx", "sum_mvy", "sum_mv2", "sum_mvxvy"};
static const char *const FORCE_NAMES[FixFlowField::FORCE_QUANTITIES] = {
    "impulse_x", "base_impulse_x", "transfer_x"};

FixFlowField::FixFlowField(LAMMPS *lmp, int narg, char **arg) :
    FixAtomLevels(lmp, narg, arg), origin(0), x0(0.0), amplitude(0.0), equilibrate(100),
    cycles(1000), blocks(10), every(10), moving(false), base_fix(nullptr), blocks_done(0),
    restored(false), ngrains(0), status(Status::RUNNING), file_started(false)
{
  if (narg < 10) error->all(FLERR, "Illegal {} command: expected {}", CMD, USAGE);
  using Sawtooth::integer_arg;
  using Sawtooth::real_arg;
  steps_per_cycle = integer_arg(error, CMD, "N (steps per base cycle)", arg[3], 1, 1000000000);
  y0 = real_arg(error, CMD, "y0", arg[4], {-Sawtooth::INF, Sawtooth::INF, true, true});
  tooth_width = real_arg(error, CMD, "w (tooth width)", arg[5], Sawtooth::positive());
  nx = integer_arg(error, CMD, "nx (bins across a tooth)", arg[6], 1, 10000);
  dz = real_arg(error, CMD, "dz (bin height)", arg[7], Sawtooth::positive());
  nz = integer_arg(error, CMD, "nz (height bins)", arg[8], 1, 10000);
  nphase = integer_arg(error, CMD, "nphase (phase bins)", arg[9], 1, 10000);

  bool amplitude_given = false;
  for (int iarg = 10; iarg < narg; iarg += 2) {
    const std::string key = arg[iarg];
    if (iarg + 1 >= narg) error->all(FLERR, "{}: keyword {} needs a value; {}", CMD, key, USAGE);
    const char *value = arg[iarg + 1];
    if (key == "origin")
      origin = integer_arg(error, CMD, "origin", value, 0, 1000000000000L);
    else if (key == "equilibrate")
      equilibrate = integer_arg(error, CMD, "equilibrate", value, 0, 100000000);
    else if (key == "cycles")
      cycles = integer_arg(error, CMD, "cycles", value, 1, 100000000);
    else if (key == "blocks")
      blocks = integer_arg(error, CMD, "blocks", value, 1, 100000);
    else if (key == "every")
      every = integer_arg(error, CMD, "every", value, 1, 1000000000);
    else if (key == "height") {
      if (strcmp(value, "cycle") && strcmp(value, "moving"))
        error->all(FLERR, "{}: height = {} is not allowed; it must be cycle or moving", CMD, value);
      moving = strcmp(value, "moving") == 0;
    } else if (key == "amplitude") {
      amplitude = real_arg(error, CMD, "amplitude", value, Sawtooth::non_negative());
      amplitude_given = true;
    } else if (key == "xorigin")
      x0 = real_arg(error, CMD, "xorigin", value, {-Sawtooth::INF, Sawtooth::INF, true, true});
    else if (key == "forces")
      base_id = value;
    else if (key == "file")
      file = value;
    else
      error->all(FLERR, "{}: unknown keyword {}; {}", CMD, key, USAGE);
  }
  if (steps_per_cycle % every)
    error->all(FLERR,
               "{}: every = {} does not divide N = {}: the sampled steps must fall on the same "
               "phases in every cycle",
               CMD, every, steps_per_cycle);
  if (nphase > steps_per_cycle / every)
    error->all(FLERR,
               "{}: nphase = {} must not exceed the {} steps sampled per cycle (N / every): a "
               "phase bin needs a step",
               CMD, nphase, steps_per_cycle / every);
  if (equilibrate >= cycles)
    error->all(FLERR, "{}: equilibrate = {} must be smaller than cycles = {}", CMD, equilibrate,
               cycles);
  if ((cycles - equilibrate) % blocks)
    error->all(FLERR,
               "{}: blocks = {} does not divide the {} measured cycles (cycles {} - "
               "equilibrate {}); choose blocks among the divisors",
               CMD, blocks, cycles - equilibrate, cycles, equilibrate);
  block_cycles = (cycles - equilibrate) / blocks;
  if (moving != amplitude_given)
    error->all(FLERR, "{}: {}", CMD,
               moving ? "height moving needs the base's amplitude (keyword amplitude A)"
                      : "amplitude is the moving base's: it needs height moving");
  if (!base_id.empty() && equilibrate == 0)
    error->all(FLERR,
               "{}: forces needs equilibrate >= 1: the measurement's first step, which counts "
               "half, must be the end of a step the fix sees",
               CMD);
  if (moving && !base_id.empty())
    error->all(FLERR,
               "{}: forces needs height cycle: a level's momentum balance needs its grains to "
               "stay in it through the cycle",
               CMD);
  const std::string suffix = ".json";
  if (file.size() <= suffix.size() ||
      file.compare(file.size() - suffix.size(), suffix.size(), suffix))
    error->all(FLERR,
               "{}: file = '{}' must be given and end in .json (the sums go beside it, in "
               "the same name ending in .npy)",
               CMD, file);

  // sampled steps of a cycle in each phase bin: a cycle's steps are 1..N after its base minimum,
  // step N being the next minimum (phase 0)
  phase_steps.assign(nphase, 0);
  for (bigint k = every; k <= steps_per_cycle; k += every)
    phase_steps[(k % steps_per_cycle) * nphase / steps_per_cycle]++;

  nevery = 1;
  restart_global = 1;
  acc.assign(acc_size(), 0.0);
  force_acc.assign(force_size(), 0.0);
  first_step = update->ntimestep;
  keep_levels();
  Sawtooth::add_stop_listener(&FixFlowField::on_stop, this);
}

FixFlowField::~FixFlowField()
{
  Sawtooth::remove_stop_listener(this);
}

int FixFlowField::setmask()
{
  return END_OF_STEP;
}

// Whichever ranks are told (one or all), the file is rank 0's to write.
void FixFlowField::on_stop(void *self, const std::string &message, bool /*collective*/)
{
  static_cast<FixFlowField *>(self)->stopped(message);
}

// The finished blocks live on rank 0: only there can the file say that the run stopped. A run
// command that ended 'incomplete' is no stop yet: a stop between run commands replaces it.
void FixFlowField::stopped(const std::string &message)
{
  if (status == Status::FINISHED || (status == Status::STOPPED && stop_tag != "incomplete")) return;
  status = Status::STOPPED;
  stop_tag = Sawtooth::stop_tag(message);
  stop_message = message;
  if (comm->me == 0 && file_started) write_files();
}

void FixFlowField::init()
{
  if (!base_id.empty()) {
    const int k = modify->find_fix(base_id.c_str());
    base_fix = k < 0 ? nullptr : dynamic_cast<FixBaseContact *>(modify->fix[k]);
    if (!base_fix)
      error->all(FLERR, "{}: forces = {} is not the ID of a fix base/contact", CMD, base_id);
    if (modify->find_fix(id) < k)
      error->all(FLERR,
                 "{}: fix {} must be defined after fix base/contact {}: the base's forces of a "
                 "step are read at its end",
                 CMD, id, base_id);
  }
  ngrains = group->count(igroup);
  if (ngrains == 0)
    error->all(FLERR, "{}: group {} has no atoms: the fix needs the grains", CMD,
               group->names[igroup]);
  if (!file_started) {
    if (blocks_done == blocks) status = Status::FINISHED;
    file_started = true;
    if (comm->me == 0) write_files();
  }
}

void FixFlowField::setup(int)
{
  const bigint since = update->ntimestep - origin;
  // without its sums from a restart file, a fix defined after the measurement began would give
  // a first block that lacks steps
  const bigint defined = first_step - origin;
  // the forces' first half step is the end of step origin + M N
  const bigint begun = equilibrate * steps_per_cycle - (base_id.empty() ? 0 : 1);
  if (!restored && defined > begun && defined < cycles * steps_per_cycle)
    error->all(FLERR,
               "{}: defined at step {}, after the measurement began (step {}), and not "
               "continued from a restart file of this fix: its block would lack steps",
               CMD, first_step, origin + equilibrate * steps_per_cycle);
  if (since >= 0 && since % steps_per_cycle == 0) assign_heights(false);
  if (status == Status::STOPPED && stop_tag == "incomplete") {
    status = Status::RUNNING;
    stop_tag.clear();
    stop_message.clear();
  }
  if (blocks_done == blocks) status = Status::FINISHED;
  if (comm->me == 0) write_files();
}

void FixFlowField::post_run()
{
  if (status != Status::RUNNING) return;
  status = Status::STOPPED;
  stop_tag = "incomplete";
  stop_message = fmt::format("the run command ended on step {} after {} of {} blocks",
                             update->ntimestep, blocks_done, blocks);
  if (comm->me == 0) write_files();
}

// 'height cycle': the height bin at the base minimum, kept for the cycle (the levels of fix
// flow/strata when dz and y0 are theirs). With transfer, the horizontal momentum of each grain
// that changes level leaves its old level and enters its new one (phase 0: at the minimum).
void FixFlowField::assign_heights(bool transfer)
{
  if (moving) return;
  double **x = atom->x;
  double **v = atom->v;
  const int *mask = atom->mask;
  const double *rmass = atom->rmass;
  const double *mass = atom->mass;
  const int *type = atom->type;
  double *moved = force_acc.data() + (size_t) 2 * nphase * (nz + 1);
  for (int i = 0; i < atom->nlocal; i++) {
    const int now = (mask[i] & groupbit) ? Sawtooth::level_of(x[i][1], y0, dz, nz) : -1;
    const int before = (int) level[i];
    if (transfer && now >= 0 && before >= 0 && now != before) {
      const double p = (rmass ? rmass[i] : mass[type[i]]) * v[i][0];
      moved[now] += p;
      moved[before] -= p;
    }
    level[i] = now;
  }
}

void FixFlowField::end_of_step()
{
  const bigint since = update->ntimestep - origin;
  if (since <= 0) return;
  const bigint cycle = (since - 1) / steps_per_cycle;
  const bool cycle_end = since % steps_per_cycle == 0;
  const bool measured = cycle >= equilibrate && cycle < cycles;
  if (measured) {
    if (since % every == 0) accumulate(since - cycle * steps_per_cycle);
    if (base_fix) accumulate_forces(since - cycle * steps_per_cycle, cycle_end ? 0.5 : 1.0);
  }
  // the transfers at the minimum that ends a block are that block's
  if (cycle_end) assign_heights(measured && base_fix);
  if (measured && cycle_end && (cycle + 1 - equilibrate) % block_cycles == 0) finish_block();
  // the minimum's other half step opens the next cycle, with its levels
  if (cycle_end && base_fix && cycle + 1 >= equilibrate && cycle + 1 < cycles)
    accumulate_forces(steps_per_cycle, 0.5);
}

// One step, k = 1..N steps after the cycle's base minimum: each level's impulse f_x dt of all
// forces on its grains (the force at the step's end; the contacts within a level cancel) and of
// the base's contacts; the level 'above' (nz) included, so that the levels hold every grain.
// The weight is the trapezoid rule's of velocity Verlet, v(n) = v(n-1) + dt (f(n-1) + f(n))/2m:
// a minimum's step counts half to the cycle it ends (old levels) and half to the one it opens,
// so that a level's impulses and transfers over a block are its momentum change exactly.
void FixFlowField::accumulate_forces(bigint k, double weight)
{
  const auto *on_grains = base_fix->horizontal_forces(update->ntimestep);
  if (!on_grains)
    error->one(FLERR, "{}: fix base/contact {} has no forces of step {}", CMD, base_id,
               update->ntimestep);
  double **f = atom->f;
  const int *mask = atom->mask;
  const int nlocal = Sawtooth::group_end(atom, igroup);
  const int phase = (int) ((k % steps_per_cycle) * nphase / steps_per_cycle);
  const int levels = nz + 1;
  double *all = force_acc.data() + (size_t) phase * levels;
  double *base = force_acc.data() + (size_t) (nphase + phase) * levels;
  const double dt = weight * update->dt;
  for (int i = 0; i < nlocal; i++)
    if ((mask[i] & groupbit) && level[i] >= 0) all[(int) level[i]] += dt * f[i][0];
  for (const auto &c : *on_grains)
    if ((mask[c.first] & groupbit) && level[c.first] >= 0)
      base[(int) level[c.first]] += dt * c.second;
}

// One step, k = 1..N steps after the cycle's base minimum.
void FixFlowField::accumulate(bigint k)
{
  double **x = atom->x;
  double **v = atom->v;
  const int *mask = atom->mask;
  const double *rmass = atom->rmass;
  const double *mass = atom->mass;
  const int *type = atom->type;
  const int nlocal = Sawtooth::group_end(atom, igroup);
  const bigint in_cycle = k % steps_per_cycle;
  const int phase = (int) (in_cycle * nphase / steps_per_cycle);
  // the valley line now: the base is at A (1 - cos 2 pi t/T) above its lowest position
  const double valley = y0 +
      (moving
           ? amplitude * (1.0 - std::cos(2.0 * M_PI * (double) in_cycle / (double) steps_per_cycle))
           : 0.0);
  double *sums = acc.data() + (size_t) QUANTITIES * phase * nz * nx;
  const double per_width = 1.0 / tooth_width;
  double above = 0.0, total = 0.0;
  for (int i = 0; i < nlocal; i++) {
    if (!(mask[i] & groupbit)) continue;
    total += 1.0;
    const int iz = moving ? Sawtooth::level_of(x[i][1], valley, dz, nz) : (int) level[i];
    if (iz < 0 || iz >= nz) {
      above += 1.0;
      continue;
    }
    const double u = (x[i][0] - x0) * per_width;
    int ix = (int) ((u - std::floor(u)) * nx);
    if (ix >= nx) ix = nx - 1;    // u - floor(u) rounds to 1 for u just below a whole number
    const double vx = v[i][0], vy = v[i][1];
    const double m = rmass ? rmass[i] : mass[type[i]];
    double *b = sums + (size_t) QUANTITIES * (iz * nx + ix);
    b[0] += 1.0;
    b[1] += vx;
    b[2] += vy;
    b[3] += m;
    b[4] += m * vx;
    b[5] += m * vy;
    b[6] += m * (vx * vx + vy * vy);
    b[7] += m * vx * vy;
  }
  acc[acc.size() - 2] += above;
  acc[acc.size() - 1] += total;
}

void FixFlowField::finish_block()
{
  std::vector<double> global(acc.size());
  MPI_Reduce(acc.data(), global.data(), (int) acc.size(), MPI_DOUBLE, MPI_SUM, 0, world);
  std::fill(acc.begin(), acc.end(), 0.0);
  std::vector<double> forces(force_acc.size());
  MPI_Reduce(force_acc.data(), forces.data(), (int) force_acc.size(), MPI_DOUBLE, MPI_SUM, 0,
             world);
  std::fill(force_acc.begin(), force_acc.end(), 0.0);
  blocks_done++;
  if (blocks_done == blocks) status = Status::FINISHED;
  if (comm->me != 0) return;
  block_sums.push_back(std::move(global));
  force_blocks.push_back(std::move(forces));
  write_files();
}

/* ---------------------------------------------------------------------- */

// A float64 array of the given shape, the values in C order; the shape's tuple written with a
// comma after every dimension.
static std::string npy(const std::vector<size_t> &shape, const std::vector<double> &values)
{
  std::string dims;
  for (size_t d : shape) dims += fmt::format("{}, ", d);
  return Sawtooth::npy(dims, values.data(), values.size());
}

// Rank 0: the file replaced by its new content, or the run stopped.
void FixFlowField::write_file(const std::string &path, const std::string &content) const
{
  const std::string failed = Sawtooth::write_file_atomically(path, content);
  if (!failed.empty()) error->one(FLERR, "{}: {}", CMD, failed);
}

// The bins' sums of the blocks, shape (block, quantity, phase, z, x): accumulated bin after bin,
// each bin's quantities together; written quantity after quantity.
static std::vector<double> by_quantity(const std::vector<std::vector<double>> &blocks,
                                       int quantities, size_t bins)
{
  std::vector<double> values;
  values.reserve(blocks.size() * quantities * bins);
  for (const auto &b : blocks)
    for (int q = 0; q < quantities; q++)
      for (size_t bin = 0; bin < bins; bin++) values.push_back(b[bin * quantities + q]);
  return values;
}

void FixFlowField::write_files() const
{
  static const char *const STATUS[] = {"running", "finished", "stopped"};
  const std::string stem = file.substr(0, file.size() - 5);
  const std::string data = stem + ".npy";
  const std::vector<size_t> shape = {block_sums.size(), (size_t) QUANTITIES, (size_t) nphase,
                                     (size_t) nz, (size_t) nx};
  write_file(data, npy(shape, by_quantity(block_sums, QUANTITIES, bins())));
  const std::string forces = stem + ".forces.npy";
  const std::vector<size_t> force_shape = {force_blocks.size(), (size_t) FORCE_QUANTITIES,
                                           (size_t) nphase, (size_t) nz + 1};
  std::vector<double> force_values;
  for (const auto &b : force_blocks) force_values.insert(force_values.end(), b.begin(), b.end());
  if (!base_id.empty()) write_file(forces, npy(force_shape, force_values));
  Json j;
  j["engine"] = "lammps";
  j["status"] = STATUS[(int) status];
  j["finished"] = status == Status::FINISHED;
  j["stop"] = status == Status::STOPPED ? Json{{"tag", stop_tag}, {"message", stop_message}}
                                        : Json(nullptr);
  j["step"] = update->ntimestep;
  j["steps_per_cycle"] = steps_per_cycle;
  j["dt_used"] = json_number(update->dt);
  j["origin"] = origin;
  j["grains"] = ngrains;
  j["box_length"] = json_number(domain->xprd);
  j["grid"] = {{"nx", nx},
               {"nz", nz},
               {"nphase", nphase},
               {"tooth_width", json_number(tooth_width)},
               {"xorigin", json_number(x0)},
               {"y0", json_number(y0)},
               {"dz", json_number(dz)},
               {"height", moving ? "moving" : "cycle"},
               {"amplitude", json_number(amplitude)}};
  j["every"] = every;
  j["phase_steps"] = phase_steps;
  j["equilibrate"] = equilibrate;
  j["cycles"] = cycles;
  j["blocks"] = blocks;
  j["block_cycles"] = block_cycles;
  j["blocks_done"] = block_sums.size();
  Json names = Json::array();
  for (const char *name : QUANTITY_NAMES) names.push_back(name);
  const size_t slash = data.find_last_of('/');
  j["data"] = {{"file", slash == std::string::npos ? data : data.substr(slash + 1)},
               {"shape", shape},
               {"axes", {"block", "quantity", "phase", "z", "x"}},
               {"quantities", names}};
  Json force_names = Json::array();
  for (const char *name : FORCE_NAMES) force_names.push_back(name);
  j["forces"] = base_id.empty()
      ? Json(nullptr)
      : Json{{"file", slash == std::string::npos ? forces : forces.substr(slash + 1)},
             {"fix", base_id},
             {"shape", force_shape},
             {"axes", {"block", "quantity", "phase", "level"}},
             {"quantities", force_names}};
  Json above = Json::array(), total = Json::array(), end_step = Json::array();
  for (size_t b = 0; b < block_sums.size(); b++) {
    above.push_back(json_number(block_sums[b][block_sums[b].size() - 2]));
    total.push_back(json_number(block_sums[b][block_sums[b].size() - 1]));
    end_step.push_back(origin + (equilibrate + (bigint) (b + 1) * block_cycles) * steps_per_cycle);
  }
  j["block_end_steps"] = end_step;
  j["above"] = above;
  j["total"] = total;
  const std::string text = j.dump(2, ' ', true, Json::error_handler_t::replace) + "\n";
  write_file(file, text);
}

/* ----------------------------------------------------------------------
   restart: format mark, protocol (checked on reading), blocks done, the partial block's sums
   (reduced), the finished blocks' sums
------------------------------------------------------------------------- */

static constexpr double RESTART_FORMAT = -2.0;

// What a continued run must keep, in restart order.
std::vector<std::pair<const char *, double>> FixFlowField::protocol() const
{
  return {{"N", (double) steps_per_cycle},
          {"origin", (double) origin},
          {"y0", y0},
          {"w", tooth_width},
          {"nx", (double) nx},
          {"dz", dz},
          {"nz", (double) nz},
          {"nphase", (double) nphase},
          {"height moving", moving ? 1.0 : 0.0},
          {"amplitude", amplitude},
          {"xorigin", x0},
          {"equilibrate", (double) equilibrate},
          {"cycles", (double) cycles},
          {"blocks", (double) blocks},
          {"every", (double) every},
          {"forces", base_id.empty() ? 0.0 : 1.0}};
}

void FixFlowField::write_restart(FILE *fp)
{
  std::vector<double> partial(acc.size());
  MPI_Reduce(acc.data(), partial.data(), (int) acc.size(), MPI_DOUBLE, MPI_SUM, 0, world);
  std::vector<double> force_partial(force_acc.size());
  MPI_Reduce(force_acc.data(), force_partial.data(), (int) force_acc.size(), MPI_DOUBLE, MPI_SUM, 0,
             world);
  if (comm->me != 0) return;
  std::vector<double> list = {RESTART_FORMAT};
  for (const auto &p : protocol()) list.push_back(p.second);
  list.push_back((double) block_sums.size());
  list.insert(list.end(), partial.begin(), partial.end());
  for (const auto &b : block_sums) list.insert(list.end(), b.begin(), b.end());
  list.insert(list.end(), force_partial.begin(), force_partial.end());
  for (const auto &b : force_blocks) list.insert(list.end(), b.begin(), b.end());
  const int size = (int) (list.size() * sizeof(double));
  fwrite(&size, sizeof(int), 1, fp);
  fwrite(list.data(), sizeof(double), list.size(), fp);
}

void FixFlowField::restart(char *buf)
{
  const double *list = (const double *) buf;
  int n = 0;
  const double format = list[n++];
  if (format != RESTART_FORMAT)
    error->all(FLERR,
               "{}: the restart file has fix flow/field data of format {}, but this version "
               "reads format {} only: start a new run",
               CMD, -format, -RESTART_FORMAT);
  for (const auto &p : protocol()) {
    const double then = list[n++];
    if (then != p.second)
      error->all(FLERR,
                 "{}: the restart file was written with {} = {}, but the fix now has {}; a "
                 "continued run must keep the field's grid and protocol",
                 CMD, p.first, then, p.second);
  }
  blocks_done = (int) list[n++];
  // the partial sums are counted once, on rank 0; the finished blocks are kept there
  for (size_t k = 0; k < acc.size(); k++) acc[k] = comm->me == 0 ? list[n + k] : 0.0;
  n += (int) acc.size();
  block_sums.clear();
  for (int b = 0; b < blocks_done && comm->me == 0; b++)
    block_sums.emplace_back(list + n + (size_t) b * acc.size(),
                            list + n + (size_t) (b + 1) * acc.size());
  n += blocks_done * (int) acc.size();
  const size_t nf = force_acc.size();
  for (size_t k = 0; k < nf; k++) force_acc[k] = comm->me == 0 ? list[n + k] : 0.0;
  n += (int) nf;
  force_blocks.clear();
  for (int b = 0; b < blocks_done && comm->me == 0; b++)
    force_blocks.emplace_back(list + n + b * nf, list + n + (b + 1) * nf);
  restored = true;
}

double FixFlowField::memory_usage()
{
  return levels_memory() +
      (double) (block_sums.size() + 1) * (acc.size() + force_acc.size()) * sizeof(double);
}
