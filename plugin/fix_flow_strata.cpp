// SPDX-License-Identifier: GPL-2.0-or-later
// Copyright (C) 2026 the sawtooth authors; see LICENSE
/* fix flow/strata: level assignment at base minima, per-level accumulation, block statistics,
   output (global vector/array, ave/chunk-layout block file, JSON summary with the run's status)
   and restart state (with the run's parameters, checked when it continues). */

#include "fix_flow_strata.h"

#include "citation.h"
#include "sawtooth_provenance.h"
#include "strata_stats.h"
#include "style_args.h"

#include "atom.h"
#include "citeme.h"
#include "comm.h"
#include "domain.h"
#include "error.h"
#include "group.h"
#include "memory.h"
#include "neighbor.h"
#include "update.h"

#include "fmt/format.h"

#include <nlohmann/json.hpp>

#include <cerrno>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <ctime>
#include <random>
#include <unistd.h>

using namespace LAMMPS_NS;
using namespace FixConst;
// Keys stay in the order they are written.
using Json = nlohmann::ordered_json;

static const char *const CMD = "fix flow/strata";
static const char *const USAGE =
    "fix ID group flow/strata N y0 dz nlevels [origin step] [equilibrate M] [cycles C] "
    "[blocks B] [strata yes|no] [file path] [summary path] [meta key value ...]";

FixFlowStrata::FixFlowStrata(LAMMPS *lmp, int narg, char **arg) :
    Fix(lmp, narg, arg), origin(0), equilibrate(100), cycles(1000), blocks(10), strata(true),
    level(nullptr), finished_sum(0.0), finished_count(0.0), finished_above(0.0), running_flow(0.0),
    ngrains(0), first_step(0), wall_done(0.0), run_start(0.0), in_run(false),
    status(Status::RUNNING), summary_started(false)
{
  if (lmp->citeme) lmp->citeme->add(Sawtooth::CITATION);
  if (narg < 7) error->all(FLERR, "Illegal {} command: expected {}", CMD, USAGE);
  using Sawtooth::integer_arg;
  using Sawtooth::real_arg;
  steps_per_cycle = integer_arg(error, CMD, "N (steps per base cycle)", arg[3], 1, 1000000000);
  y0 = real_arg(error, CMD, "y0", arg[4], {-Sawtooth::INF, Sawtooth::INF, true, true});
  dz = real_arg(error, CMD, "dz (level thickness)", arg[5], Sawtooth::positive());
  nlevels = integer_arg(error, CMD, "nlevels", arg[6], 1, 100000);

  int iarg = 7;
  while (iarg < narg) {
    const std::string key = arg[iarg];
    if (key == "meta") {
      if ((narg - iarg - 1) % 2)
        error->all(FLERR, "{}: meta needs key value pairs up to the end of the command", CMD);
      for (int k = iarg + 1; k < narg; k += 2) meta.emplace_back(arg[k], arg[k + 1]);
      break;
    }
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
    else if (key == "strata") {
      if (strcmp(value, "yes") && strcmp(value, "no"))
        error->all(FLERR, "{}: strata = {} is not allowed; it must be yes or no", CMD, value);
      strata = strcmp(value, "yes") == 0;
    } else if (key == "file")
      block_file = value;
    else if (key == "summary")
      summary_file = value;
    else
      error->all(FLERR, "{}: unknown keyword {}; {}", CMD, key, USAGE);
    iarg += 2;
  }
  if (equilibrate >= cycles)
    error->all(FLERR, "{}: equilibrate = {} must be smaller than cycles = {}", CMD, equilibrate,
               cycles);
  if ((cycles - equilibrate) % blocks)
    error->all(FLERR,
               "{}: blocks = {} does not divide the {} measured cycles (cycles {} - "
               "equilibrate {}); choose blocks among the divisors",
               CMD, blocks, cycles - equilibrate, cycles, equilibrate);
  block_cycles = (cycles - equilibrate) / blocks;
  if (!strata && !block_file.empty())
    error->all(FLERR, "{}: 'file' writes per-level records and needs 'strata yes'", CMD);

  vector_flag = 1;
  size_vector = 4;
  extvector = 0;
  if (strata) {
    array_flag = 1;
    size_array_rows = nlevels;
    size_array_cols = 6;
    extarray = 0;
  }
  global_freq = 1;
  nevery = 1;
  restart_global = 1;
  restart_peratom = 1;

  acc.assign(acc_size(), 0.0);
  grow_arrays(atom->nmax);
  atom->add_callback(Atom::GROW);
  atom->add_callback(Atom::RESTART);
  for (int i = 0; i < atom->nlocal; i++) level[i] = -1.0;

  // A run id that no other run shares (time, process, random bits), the same on every rank.
  char text[40] = {0};
  if (comm->me == 0) {
    std::random_device random;
    snprintf(text, sizeof(text), "%lx-%x-%08x", (unsigned long) time(nullptr), (unsigned) getpid(),
             (unsigned) random());
  }
  MPI_Bcast(text, sizeof(text), MPI_CHAR, 0, world);
  run_id = text;
  first_step = update->ntimestep;
  Sawtooth::add_stop_listener(&FixFlowStrata::on_stop, this);
}

FixFlowStrata::~FixFlowStrata()
{
  Sawtooth::remove_stop_listener(this);
  atom->delete_callback(id, Atom::GROW);
  atom->delete_callback(id, Atom::RESTART);
  memory->destroy(level);
}

// A run command that ends before the last block leaves a summary that says so; a later run
// command of the same deck continues (setup makes it running again).
void FixFlowStrata::post_run()
{
  wall_done += MPI_Wtime() - run_start;
  in_run = false;
  if (!summary_started || status != Status::RUNNING) return;
  status = Status::STOPPED;
  stop_tag = "incomplete";
  stop_message = fmt::format("the run command ended on step {} after {} of {} blocks",
                             update->ntimestep, block_overall.size(), blocks);
  if (comm->me == 0 && !summary_file.empty()) write_summary();
}

void FixFlowStrata::on_stop(void *self, const std::string &message)
{
  static_cast<FixFlowStrata *>(self)->stopped(message);
}

// Called on the rank that stops the run (every rank for a collective stop): the finished blocks
// are the same on every rank, so any of them can write the summary.
void FixFlowStrata::stopped(const std::string &message)
{
  if (status != Status::RUNNING) return;
  status = Status::STOPPED;
  stop_tag = Sawtooth::stop_tag(message);
  stop_message = message;
  if (!summary_file.empty() && summary_started) write_summary();
}

int FixFlowStrata::setmask()
{
  return END_OF_STEP;
}

void FixFlowStrata::init()
{
  ngrains = group->count(igroup);
  if (ngrains == 0)
    error->all(FLERR, "{}: group {} has no atoms: the fix needs the grains", CMD,
               group->names[igroup]);
  // the first summary replaces at once any earlier run's in this place, before the set-up
  // forces (where a stop can come already)
  if (!summary_started) {
    if ((int) block_overall.size() == blocks) status = Status::FINISHED;
    summary_started = true;
    if (comm->me == 0 && !summary_file.empty()) write_summary();
  }
}

void FixFlowStrata::setup(int)
{
  run_start = MPI_Wtime();
  in_run = true;
  const bigint since = update->ntimestep - origin;
  if (since >= 0 && since % steps_per_cycle == 0) assign_levels();
  if (status == Status::STOPPED && stop_tag == "incomplete") {
    status = Status::RUNNING;
    stop_tag.clear();
    stop_message.clear();
  }
  // a run continued from the restart of its last block is finished without a step
  if ((int) block_overall.size() == blocks) status = Status::FINISHED;
  if (comm->me == 0 && !summary_file.empty()) write_summary();
}

void FixFlowStrata::assign_levels()
{
  if (!strata) return;
  double **x = atom->x;
  const int *mask = atom->mask;
  for (int i = 0; i < atom->nlocal; i++)
    level[i] = (mask[i] & groupbit) ? Sawtooth::level_of(x[i][1], y0, dz, nlevels) : -1;
}

void FixFlowStrata::end_of_step()
{
  const bigint since = update->ntimestep - origin;
  if (since <= 0) return;
  const bigint cycle = (since - 1) / steps_per_cycle;
  const bool cycle_end = since % steps_per_cycle == 0;
  if (cycle_end) {
    // LAMMPS notices lost atoms only at thermo output: never let a block be recorded without them
    const bigint n = group->count(igroup);
    if (n != ngrains)
      Sawtooth::stop_all(error, FLERR,
                         fmt::format("[lost_grains] {}: {} of the {} grains of group {} were lost "
                                     "by step {} (they left the "
                                     "box: the run is unstable or the box too low)",
                                     CMD, ngrains - n, ngrains, group->names[igroup],
                                     update->ntimestep));
  }
  if (cycle >= equilibrate && cycle < cycles) {
    if (strata)
      accumulate<true>();
    else
      accumulate<false>();
    if (cycle_end) {
      double local[2] = {acc[acc_size() - 2], acc[acc_size() - 1]}, global[2];
      MPI_Allreduce(local, global, 2, MPI_DOUBLE, MPI_SUM, world);
      running_flow = (finished_sum + global[0]) / (finished_count + global[1]);
      if ((cycle + 1 - equilibrate) % block_cycles == 0) finish_block();
    }
  }
  if (cycle_end) assign_levels();
}

template <bool STRATA> void FixFlowStrata::accumulate()
{
  double **v = atom->v;
  const int *mask = atom->mask;
  // with 'atom_modify first' on the group its atoms come first (as LAMMPS's integrators use it)
  const int nlocal = igroup == atom->firstgroup ? atom->nfirst : atom->nlocal;
  double *sum_vx = acc.data();
  double *count = acc.data() + nlevels;
  // the sums over all grains in locals (the same additions in the same order), stored back
  // after the loop: through references into acc each one waited on the last store. Without
  // strata acc holds the two totals only.
  double above = STRATA ? acc[2 * nlevels] : 0.0;
  double total_sum = acc[acc_size() - 2];
  double total_count = acc[acc_size() - 1];
  for (int i = 0; i < nlocal; i++) {
    if (!(mask[i] & groupbit)) continue;
    const double vx = v[i][0];
    if (!std::isfinite(vx))
      Sawtooth::stop_one(
          error, FLERR,
          fmt::format(
              "[non_finite] {}: atom {} has velocity vx = {} on step {}: the run is unstable (time "
              "step too large for these coefficients?)",
              CMD, atom->tag[i], vx, update->ntimestep));
    total_sum += vx;
    total_count += 1.0;
    if (STRATA) {
      const int l = (int) level[i];
      if (l < 0) continue;
      if (l == nlevels) {
        above += 1.0;
      } else {
        sum_vx[l] += vx;
        count[l] += 1.0;
      }
    }
  }
  if (STRATA) acc[2 * nlevels] = above;
  acc[acc_size() - 2] = total_sum;
  acc[acc_size() - 1] = total_count;
}

/* ---------------------------------------------------------------------- */

void FixFlowStrata::finish_block()
{
  std::vector<double> g(acc.size());
  MPI_Allreduce(acc.data(), g.data(), (int) acc.size(), MPI_DOUBLE, MPI_SUM, world);
  const double steps = (double) block_cycles * steps_per_cycle;
  const double total_sum = g[acc_size() - 2], total_count = g[acc_size() - 1];
  if (!std::isfinite(total_sum / total_count))
    Sawtooth::stop_all(
        error, FLERR,
        fmt::format("[non_finite] {}: the flow of block {} is {}: the run is unstable", CMD,
                    block_overall.size() + 1, total_sum / total_count));
  block_overall.push_back(total_sum / total_count);
  finished_sum += total_sum;
  finished_count += total_count;
  if (strata) {
    std::vector<double> v(nlevels), ncount(nlevels);
    for (int l = 0; l < nlevels; l++) {
      const double count = g[nlevels + l];
      ncount[l] = count / steps;
      v[l] = count > 0.0 ? g[l] / count : NAN;
    }
    finished_above += g[2 * nlevels];
    block_v.push_back(v);
    block_ncount.push_back(ncount);
    if (comm->me == 0 && !block_file.empty()) write_block_file();
  }
  if ((int) block_overall.size() == blocks) status = Status::FINISHED;
  if (comm->me == 0 && !summary_file.empty()) write_summary();
  std::fill(acc.begin(), acc.end(), 0.0);
}

// Per-level statistics over the finished blocks in which the level held grains.
static Sawtooth::BlockStat level_stat(const std::vector<std::vector<double>> &block_v, int l)
{
  std::vector<double> values;
  for (const auto &b : block_v)
    if (!std::isnan(b[l])) values.push_back(b[l]);
  return Sawtooth::block_stat(values);
}

static double mean_ncount(const std::vector<std::vector<double>> &block_ncount, int l)
{
  double sum = 0.0;
  for (const auto &b : block_ncount) sum += b[l];
  return block_ncount.empty() ? 0.0 : sum / block_ncount.size();
}

// The y of level l's centre, and the number density of a level that holds count grains on
// average (per unit area of its slab of the box).
double FixFlowStrata::level_centre(int l) const
{
  return y0 + (l + 0.5) * dz;
}

double FixFlowStrata::density(double count) const
{
  return count / (domain->xprd * dz);
}

double FixFlowStrata::compute_vector(int i)
{
  const Sawtooth::BlockStat overall = Sawtooth::block_stat(block_overall);
  switch (i) {
    case 0:
      return overall.mean;
    case 1:
      return overall.err;
    case 2:
      return (double) block_overall.size();
    default:
      return running_flow;
  }
}

double FixFlowStrata::compute_array(int l, int j)
{
  switch (j) {
    case 0:
      return level_centre(l);
    case 1:
      return mean_ncount(block_ncount, l);
    case 2:
      return level_stat(block_v, l).mean;
    case 3:
      return level_stat(block_v, l).err;
    case 4:
      return density(mean_ncount(block_ncount, l));
    default:
      return level_stat(block_v, l).n;
  }
}

/* ---------------------------------------------------------------------- */

// Written whole to a temporary file, then renamed: a reader (or a resumed run) never sees a
// half-written file, and a run resumed from an older restart rewrites the blocks it redoes. The
// temporary name is the process's own: a stopping rank may write while rank 0 does.
static bool write_atomically(const std::string &path, const std::string &text)
{
  const std::string tmp = path + ".tmp" + std::to_string(getpid());
  FILE *fp = fopen(tmp.c_str(), "w");
  if (!fp) return false;
  const bool written = fputs(text.c_str(), fp) >= 0;
  return (fclose(fp) == 0) && written && rename(tmp.c_str(), path.c_str()) == 0;
}

void FixFlowStrata::write_block_file() const
{
  std::string t = fmt::format("# Chunk-averaged data for fix {} and group {}\n"
                              "# Timestep Number-of-chunks Total-count\n"
                              "# Chunk Coord1 Ncount vx density\n",
                              id, group->names[igroup]);
  for (size_t b = 0; b < block_v.size(); b++) {
    const bigint step = origin + (equilibrate + (bigint) (b + 1) * block_cycles) * steps_per_cycle;
    double total = 0.0;
    for (double n : block_ncount[b]) total += n;
    t += fmt::format("{} {} {:.10g}\n", step, nlevels, total);
    for (int l = 0; l < nlevels; l++)
      t += fmt::format("{} {:.10g} {:.10g} {:.12g} {:.10g}\n", l + 1, level_centre(l),
                       block_ncount[b][l], std::isnan(block_v[b][l]) ? 0.0 : block_v[b][l],
                       density(block_ncount[b][l]));
  }
  if (!write_atomically(block_file, t))
    error->one(FLERR, "{}: cannot write block file {}: {}", CMD, block_file, strerror(errno));
}

// null for NaN or infinity; a whole number as the integer it is (90, not 90.0: as the deck's
// values read back, and as sawtooth-ref writes them); any other value in nlohmann's shortest form
// that reads back as the same double.
static Json json_number(double x)
{
  constexpr double EXACT_INTEGERS = 9007199254740992.0;    // 2^53: every integer below is a double
  if (!std::isfinite(x)) return nullptr;
  const bool negative_zero = x == 0.0 && std::signbit(x);
  if (x == std::trunc(x) && std::fabs(x) < EXACT_INTEGERS && !negative_zero) return (int64_t) x;
  return x;
}

// A meta value that spells a finite JSON number (nothing around it) is written as that number,
// an integer as the integer and any other as the double it spells; everything else as a string.
static Json meta_value(const std::string &text)
{
  const Json number = Json::parse(text, nullptr, false);    // discarded if it is no JSON
  if (number.is_number() && text.find_first_of(" \t\n\r") == std::string::npos &&
      std::isfinite(number.get<double>()))
    return number;
  return text;
}

void FixFlowStrata::write_summary() const
{
  static const char *const STATUS[] = {"running", "finished", "stopped"};
  char host[256] = "";
  gethostname(host, sizeof host - 1);
  Json j;
  j["engine"] = "lammps";
  j["status"] = STATUS[(int) status];
  j["finished"] = status == Status::FINISHED;
  j["stop"] = status == Status::STOPPED ? Json{{"tag", stop_tag}, {"message", stop_message}}
                                        : Json(nullptr);
  j["run_id"] = run_id;
  j["resumed_from_run"] = resumed_from.empty() ? Json(nullptr) : Json(resumed_from);
  j["first_step"] = first_step;
  j["step"] = update->ntimestep;
  j["provenance"] = {{"version", SAWTOOTH_VERSION},
                     {"commit", SAWTOOTH_GIT_COMMIT},
                     {"dirty", SAWTOOTH_GIT_DIRTY != 0},
                     {"lammps_version", lmp->version},
                     {"host", host}};
  Json &parameters = j["parameters"] = Json::object();
  for (const auto &m : meta) parameters[m.first] = meta_value(m.second);
  // the skin changes no physics (a continued run may use another), so it is no meta value
  if (!parameters.contains("skin")) parameters["skin"] = json_number(neighbor->skin);
  j["steps_per_cycle"] = steps_per_cycle;
  j["dt_used"] = json_number(update->dt);
  j["grains"] = ngrains;
  j["base_disks"] = atom->natoms - ngrains;
  j["blocks_done"] = block_overall.size();
  j["blocks"] = blocks;
  j["block_cycles"] = block_cycles;
  j["equilibrate"] = equilibrate;
  j["cycles"] = cycles;
  const Sawtooth::BlockStat overall = Sawtooth::block_stat(block_overall);
  Json block_values = Json::array();
  for (double v : block_overall) block_values.push_back(json_number(v));
  j["overall"] = {{"v", json_number(overall.mean)},
                  {"err", json_number(overall.err)},
                  {"block_values", block_values}};
  Json levels = Json::array();
  int used = 0;
  for (int l = 0; strata && l < nlevels; l++) {
    const Sawtooth::BlockStat s = level_stat(block_v, l);
    const double n = mean_ncount(block_ncount, l);
    if (s.n > 0) used++;
    levels.push_back({{"level", l},
                      {"z", json_number(level_centre(l))},
                      {"count", json_number(n)},
                      {"density", json_number(density(n))},
                      {"v", s.n ? json_number(s.mean) : Json(nullptr)},
                      {"err", s.n ? json_number(s.err) : Json(nullptr)},
                      {"blocks_used", s.n}});
  }
  j["levels"] = levels;
  j["levels_used"] = used;
  j["above_fraction"] = json_number(finished_count > 0 ? finished_above / finished_count : 0.0);
  // the cost of this process's run commands, as sawtooth-ref reports it
  const bigint steps_done = update->ntimestep - first_step;
  const double wall_time = wall_done + (in_run ? MPI_Wtime() - run_start : 0.0);
  const double step_rate = wall_time > 0.0 ? steps_done / wall_time : 0.0;
  j["steps_done"] = steps_done;
  j["wall_time"] = json_number(wall_time);
  j["steps_per_second"] = json_number(step_rate);
  j["grain_steps_per_second"] = json_number(step_rate * ngrains);

  // pure ASCII: every other character as \uXXXX (UTF-16 pairs above U+FFFF), bytes that are not
  // UTF-8 as U+FFFD, so that any meta value, path or host name gives valid JSON
  const std::string text = j.dump(2, ' ', true, Json::error_handler_t::replace) + "\n";
  if (!write_atomically(summary_file, text))
    error->one(FLERR, "{}: cannot write summary {}: {}", CMD, summary_file, strerror(errno));
}

/* ----------------------------------------------------------------------
   restart: protocol and parameters (checked on reading), the run id, finished blocks and the
   partial block's sums. Written and read in one order with one running index: the format mark,
   the protocol, the totals, the partial sums, the blocks, then the byte length of a text of
   NUL-separated words (run id, then meta key and value pairs) and the text.
------------------------------------------------------------------------- */

// Format 1 (before the run's parameters were recorded) started with N >= 1; a layout change
// takes the next negative number, so no file is ever read with another layout than its own.
static constexpr double RESTART_FORMAT = -2.0;

// The measurement protocol a continued run must keep, in restart order.
std::vector<std::pair<const char *, double>> FixFlowStrata::protocol() const
{
  return {{"N", (double) steps_per_cycle},
          {"origin", (double) origin},
          {"nlevels", (double) nlevels},
          {"strata", strata ? 1.0 : 0.0},
          {"equilibrate", (double) equilibrate},
          {"cycles", (double) cycles},
          {"blocks", (double) blocks}};
}

void FixFlowStrata::write_restart(FILE *fp)
{
  std::vector<double> partial(acc.size());
  MPI_Allreduce(acc.data(), partial.data(), (int) acc.size(), MPI_DOUBLE, MPI_SUM, world);
  if (comm->me != 0) return;
  std::vector<double> list = {RESTART_FORMAT};
  for (const auto &p : protocol()) list.push_back(p.second);
  list.push_back((double) block_overall.size());
  list.push_back(finished_sum);
  list.push_back(finished_count);
  list.push_back(finished_above);
  list.push_back(running_flow);
  list.insert(list.end(), partial.begin(), partial.end());
  for (size_t b = 0; b < block_overall.size(); b++) {
    list.push_back(block_overall[b]);
    if (strata) {
      list.insert(list.end(), block_v[b].begin(), block_v[b].end());
      list.insert(list.end(), block_ncount[b].begin(), block_ncount[b].end());
    }
  }
  std::string text = run_id + '\0';
  for (const auto &m : meta) text += m.first + '\0' + m.second + '\0';
  list.push_back((double) text.size());
  // LAMMPS reads the size in bytes
  const int size = (int) (list.size() * sizeof(double) + text.size());
  fwrite(&size, sizeof(int), 1, fp);
  fwrite(list.data(), sizeof(double), list.size(), fp);
  fwrite(text.data(), 1, text.size(), fp);
}

// Everything is read in the layout the file records (its own nlevels, strata, blocks) and
// checked before any of it is kept: the parameters first, as they name what changed (f rather
// than the N it implies), then the protocol.
void FixFlowStrata::restart(char *buf)
{
  const double *list = (const double *) buf;
  int n = 0;
  const double format = list[n++];
  if (format >= 1.0)
    error->all(FLERR,
               "{}: the restart file was written by an older fix flow/strata that does not "
               "record the run's parameters: a continued run cannot be checked; start a new run",
               CMD);
  if (format != RESTART_FORMAT)
    error->all(FLERR,
               "{}: the restart file has fix flow/strata data of format {}, but this "
               "version (sawtooth " SAWTOOTH_VERSION ") reads format {} only: continue it with "
               "the version that wrote it, or start a new run",
               CMD, -format, -RESTART_FORMAT);
  const auto now = protocol();
  std::vector<double> then;
  for (size_t k = 0; k < now.size(); k++) then.push_back(list[n++]);
  const auto recorded = [&](const char *name) {
    for (size_t k = 0; k < now.size(); k++)
      if (strcmp(now[k].first, name) == 0) return then[k];
    return 0.0;
  };
  const int levels_then = (int) recorded("nlevels");
  const bool strata_then = recorded("strata") != 0.0;
  const int done = (int) list[n++];
  const double sum = list[n++];
  const double count = list[n++];
  const double above = list[n++];
  const double flow = list[n++];
  const int acc_then = acc_size(strata_then, levels_then);
  const std::vector<double> partial(list + n, list + n + acc_then);
  n += acc_then;
  std::vector<double> overall;
  std::vector<std::vector<double>> v, ncount;
  for (int b = 0; b < done; b++) {
    overall.push_back(list[n++]);
    if (strata_then) {
      v.emplace_back(list + n, list + n + levels_then);
      n += levels_then;
      ncount.emplace_back(list + n, list + n + levels_then);
      n += levels_then;
    }
  }
  const size_t text_size = (size_t) list[n++];
  check_restart_meta(std::string((const char *) (list + n), text_size));

  for (size_t k = 0; k < now.size(); k++)
    if (then[k] != now[k].second)
      error->all(FLERR,
                 "{}: the restart file was written with {} = {}, but the fix now has {}; "
                 "a continued run must keep the measurement protocol",
                 CMD, now[k].first, then[k], now[k].second);
  finished_sum = sum;
  finished_count = count;
  finished_above = above;
  running_flow = flow;
  // the partial sums are counted once, on rank 0
  for (int k = 0; k < acc_size(); k++) acc[k] = comm->me == 0 ? partial[k] : 0.0;
  block_overall = overall;
  block_v = v;
  block_ncount = ncount;
}

// Two meta values agree when they are the same text or the same number (0.5 and 0.50).
static bool same_value(const std::string &a, const std::string &b)
{
  if (a == b) return true;
  char *ea = nullptr, *eb = nullptr;
  const double x = strtod(a.c_str(), &ea), y = strtod(b.c_str(), &eb);
  return !a.empty() && !b.empty() && *ea == '\0' && *eb == '\0' && x == y;
}

// Every recorded parameter must have its recorded value: a continued run with other physics
// would carry the restart's atoms and pair coefficients under the new labels.
void FixFlowStrata::check_restart_meta(const std::string &blob)
{
  std::vector<std::string> words;
  for (size_t start = 0; start < blob.size();) {
    const size_t end = blob.find('\0', start);
    words.emplace_back(blob.substr(start, end - start));
    start = end == std::string::npos ? blob.size() : end + 1;
  }
  if (words.empty()) return;
  resumed_from = words[0];
  std::vector<std::pair<std::string, std::string>> recorded;
  for (size_t k = 1; k + 1 < words.size(); k += 2) recorded.emplace_back(words[k], words[k + 1]);
  std::string diffs;
  const auto value_in = [](const std::vector<std::pair<std::string, std::string>> &list,
                           const std::string &key) -> const std::string * {
    for (const auto &kv : list)
      if (kv.first == key) return &kv.second;
    return nullptr;
  };
  for (const auto &kv : recorded) {
    const std::string *mine = value_in(meta, kv.first);
    if (!mine)
      diffs += fmt::format("; {} = {} in the restart, not given now", kv.first, kv.second);
    else if (!same_value(*mine, kv.second))
      diffs += fmt::format("; {} = {} in the restart, {} now", kv.first, kv.second, *mine);
  }
  for (const auto &kv : meta)
    if (!value_in(recorded, kv.first))
      diffs += fmt::format("; {} = {} now, not recorded in the restart", kv.first, kv.second);
  if (!diffs.empty())
    error->all(FLERR,
               "{}: a continued run must be the same physics and scene as the run that "
               "wrote the restart file, but it differs{}. Continue with the values of the "
               "restart (see its summary.json), or start a new run",
               CMD, diffs);
}

/* ----------------------------------------------------------------------
   per-atom level: follows its atom through exchange, sorting and restart
------------------------------------------------------------------------- */

void FixFlowStrata::grow_arrays(int nmax)
{
  memory->grow(level, nmax, "flow/strata:level");
}

void FixFlowStrata::copy_arrays(int i, int j, int)
{
  level[j] = level[i];
}

void FixFlowStrata::set_arrays(int i)
{
  level[i] = -1.0;
}

int FixFlowStrata::pack_exchange(int i, double *buf)
{
  buf[0] = level[i];
  return 1;
}

int FixFlowStrata::unpack_exchange(int nlocal, double *buf)
{
  level[nlocal] = buf[0];
  return 1;
}

int FixFlowStrata::pack_restart(int i, double *buf)
{
  buf[0] = 2;
  buf[1] = level[i];
  return 2;
}

void FixFlowStrata::unpack_restart(int nlocal, int nth)
{
  double **extra = atom->extra;
  int m = 0;
  for (int k = 0; k < nth; k++) m += (int) extra[nlocal][m];
  level[nlocal] = extra[nlocal][m + 1];
}

double FixFlowStrata::memory_usage()
{
  return (double) atom->nmax * sizeof(double);
}
