// SPDX-License-Identifier: GPL-2.0-or-later
// Copyright (C) 2026 the sawtooth authors; see LICENSE
/* fix flow/strata: level assignment at base minima, per-level accumulation, the per-cycle series,
   block statistics, output (global vector/array, ave/chunk-layout block file, series.npy, JSON
   summary with the run's status and process), restart state (with the run's parameters, checked
   when it continues or extends), and the run's contract: the output directory's lock, a clean
   start, the control file, signals, and files written completely or not at all. */

#include "fix_flow_strata.h"

#include "citation.h"
#include "fix_wall_cell.h"
#include "group_end.h"
#include "rank_gather.h"
#include "run_files.h"
#include "sawtooth_provenance.h"
#include "strata_stats.h"
#include "style_args.h"

#include "atom.h"
#include "citeme.h"
#include "comm.h"
#include "domain.h"
#include "error.h"
#include "group.h"
#include "input.h"
#include "modify.h"
#include "neighbor.h"
#include "output.h"
#include "timer.h"
#include "update.h"
#include "utils.h"
#include "variable.h"

#include "fmt/format.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <exception>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <limits>
#include <random>
#include <sstream>

using namespace LAMMPS_NS;
using namespace FixConst;
using Sawtooth::Json;
using Sawtooth::json_number;

static const char *const CMD = "fix flow/strata";
static const char *const USAGE =
    "fix ID group flow/strata N y0 dz nlevels [origin step] [equilibrate M] [cycles C] "
    "[blocks B] [strata yes|no] [directory path] [file path] [summary path] [series path] "
    "[control path] [resume path] [clean patterns] [heartbeat seconds] "
    "[meta key value ... | parameters name ...]";

static double seconds()
{
  using namespace std::chrono;
  return duration<double>(steady_clock::now().time_since_epoch()).count();
}

// the fixes alive in this process: an ERROR of LAMMPS itself ends the process through exit(),
// and at_exit() then lets their summaries say that the run was stopped
static std::vector<FixFlowStrata *> &live_fixes()
{
  static std::vector<FixFlowStrata *> fixes;
  return fixes;
}

FixFlowStrata::FixFlowStrata(LAMMPS *lmp, int narg, char **arg) :
    FixAtomLevels(lmp, narg, arg), origin(0), heartbeat(60.0), equilibrate(100), cycles(1000),
    blocks(10), strata(true), finished_sum(0.0), finished_count(0.0), finished_above(0.0),
    running_flow(0.0), ngrains(0), resumed(false), first_step(0), wall_done(0.0), run_start(0.0),
    last_summary(0.0), in_run(false), status(Status::RUNNING), summary_started(false),
    timeout_forced(false)
{
  if (lmp->citeme) lmp->citeme->add(Sawtooth::CITATION);
  if (narg < 7) error->all(FLERR, "Illegal {} command: expected {}", CMD, USAGE);
  read_arguments(narg, arg);

  vector_flag = 1;
  size_vector = 5;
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

  acc.assign(acc_size(), 0.0);
  block_acc.assign(acc_size(), 0.0);

  // A run id that no other run shares (time, process, random bits), the same on every rank.
  char text[40] = {0};
  if (comm->me == 0) {
    std::random_device random;
    snprintf(text, sizeof(text), "%lx-%x-%08x", (unsigned long) time(nullptr), (unsigned) getpid(),
             (unsigned) random());
  }
  MPI_Bcast(text, sizeof(text), MPI_CHAR, 0, world);
  run_id = text;
  host = Sawtooth::host_name();
  started = Sawtooth::utc_now();
  first_step = update->ntimestep;
  if (domain->dimension == 3) depths = count_depths();
  claim_directory();
  keep_levels();
  signals = std::make_unique<Sawtooth::StopSignals>();
  Sawtooth::add_stop_listener(&FixFlowStrata::on_stop, this);
  live_fixes().push_back(this);
  // registered after the list was made, so that it runs before the list is destroyed at exit
  static const bool exit_hook = atexit(&FixFlowStrata::at_exit) == 0;
  (void) exit_hook;
}

FixFlowStrata::~FixFlowStrata()
{
  auto &fixes = live_fixes();
  fixes.erase(std::remove(fixes.begin(), fixes.end(), this), fixes.end());
  Sawtooth::remove_stop_listener(this);
}

// An argument as given, or the value of deck variable NAME for v_NAME (so that a deck passes
// its variables without a $ substitution: LAMMPS echoes the command line once per substitution).
std::string FixFlowStrata::argument(const char *text) const
{
  if (strncmp(text, "v_", 2) != 0) return text;
  const char *value = input->variable->retrieve(text + 2);
  if (!value)
    error->all(FLERR, "{}: {} names variable {}, which is not defined", CMD, text, text + 2);
  return value;
}

void FixFlowStrata::read_arguments(int narg, char **arg)
{
  using Sawtooth::integer_arg;
  using Sawtooth::real_arg;
  const auto value = [&](int k) {
    return argument(arg[k]);
  };
  steps_per_cycle =
      integer_arg(error, CMD, "N (steps per base cycle)", value(3).c_str(), 1, 1000000000);
  y0 = real_arg(error, CMD, "y0", value(4).c_str(), {-Sawtooth::INF, Sawtooth::INF, true, true});
  dz = real_arg(error, CMD, "dz (level thickness)", value(5).c_str(), Sawtooth::positive());
  nlevels = integer_arg(error, CMD, "nlevels", value(6).c_str(), 1, 100000);

  const auto path_or_none = [](const std::string &v) {
    return v == "none" ? std::string() : v;
  };
  int iarg = 7;
  while (iarg < narg) {
    const std::string key = arg[iarg];
    if (key == "meta" || key == "parameters") {
      const bool pairs = key == "meta";
      if (pairs && (narg - iarg - 1) % 2)
        error->all(FLERR, "{}: meta needs key value pairs up to the end of the command", CMD);
      for (int k = iarg + 1; k < narg; k += pairs ? 2 : 1) {
        if (pairs) {
          meta.emplace_back(arg[k], value(k + 1));
          continue;
        }
        // a deck variable by name; an integer in its canonical form (the summary's number)
        const char *v = input->variable->retrieve(arg[k]);
        if (!v)
          error->all(FLERR, "{}: parameters names {}, which is not a defined variable", CMD,
                     arg[k]);
        long long n = 0;
        meta.emplace_back(arg[k], Sawtooth::decimal_integer(v, n) ? std::to_string(n) : v);
      }
      break;
    }
    if (iarg + 1 >= narg) error->all(FLERR, "{}: keyword {} needs a value; {}", CMD, key, USAGE);
    const std::string v = value(iarg + 1);
    if (key == "origin")
      origin = integer_arg(error, CMD, "origin", v.c_str(), 0, 1000000000000L);
    else if (key == "heartbeat")
      heartbeat = real_arg(error, CMD, "heartbeat (seconds)", v.c_str(), Sawtooth::positive());
    else if (key == "equilibrate")
      equilibrate = integer_arg(error, CMD, "equilibrate", v.c_str(), 0, 100000000);
    else if (key == "cycles")
      cycles = integer_arg(error, CMD, "cycles", v.c_str(), 1, 100000000);
    else if (key == "blocks")
      blocks = integer_arg(error, CMD, "blocks", v.c_str(), 1, 100000);
    else if (key == "strata") {
      if (v != "yes" && v != "no")
        error->all(FLERR, "{}: strata = {} is not allowed; it must be yes or no", CMD, v);
      strata = v == "yes";
    } else if (key == "directory")
      directory = path_or_none(v);
    else if (key == "file")
      block_file = path_or_none(v);
    else if (key == "summary")
      summary_file = path_or_none(v);
    else if (key == "series")
      series_file = path_or_none(v);
    else if (key == "control")
      control_file = path_or_none(v);
    else if (key == "resume")
      resume_file = path_or_none(v);
    else if (key == "clean") {
      clean_patterns.clear();
      std::stringstream words(v);
      for (std::string p; std::getline(words, p, ',');)
        if (!p.empty()) clean_patterns.push_back(p);
    } else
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
  if (!clean_patterns.empty() && directory.empty())
    error->all(FLERR,
               "{}: 'clean' removes an earlier run's files from the run's 'directory', "
               "which is not given",
               CMD);
  // the fix's own files go into the run's directory unless their path says otherwise
  for (std::string *f : {&block_file, &summary_file, &series_file})
    if (!directory.empty() && !f->empty() && std::filesystem::path(*f).is_relative())
      *f = (std::filesystem::path(directory) / *f).string();
}

// One run per output directory: a second one stops here, before it has touched anything.
void FixFlowStrata::claim_directory()
{
  if (directory.empty()) return;
  int state[2] = {0, 0};    // busy, failed
  std::string said;
  if (comm->me == 0) {
    std::error_code ec;
    std::filesystem::create_directories(directory, ec);
    lock = std::make_unique<Sawtooth::DirectoryLock>();
    bool busy = false;
    said = ec ? Sawtooth::io_failure("create the directory", directory, ec.value())
              : lock->acquire(directory, busy);
    state[0] = busy;
    state[1] = !said.empty() && !busy;
  }
  MPI_Bcast(state, 2, MPI_INT, 0, world);
  if (state[0]) error->all(FLERR, "[busy] {}: {}", CMD, said);
  if (state[1]) error->all(FLERR, "[io_error] {}: {}", CMD, said);
}

// A new run into a used directory starts clean: the files an earlier run left there that this
// one writes or that would look like its own go, and the log says which; never the control file
// or the restart file a resume reads. A resume keeps them where the directory's summary is that
// of the run it continues (its own directory).
void FixFlowStrata::start_clean()
{
  if (directory.empty()) return;
  int failed = 0;
  std::string said;
  if (comm->me == 0) {
    bool own = false;
    if (resumed && !summary_file.empty()) {
      std::ifstream in(summary_file);
      const Json earlier = Json::parse(in, nullptr, false);
      own = earlier.is_object() && earlier.value("run_id", std::string()) == resumed_from;
    }
    if (!own) {
      std::vector<std::string> patterns = clean_patterns;
      for (const std::string &f : {summary_file, block_file, series_file})
        if (!f.empty()) patterns.push_back(std::filesystem::path(f).filename().string() + ".tmp*");
      std::vector<std::string> removed;
      said = Sawtooth::remove_files(directory, patterns, {summary_file, block_file, series_file},
                                    {control_file, resume_file}, removed);
      failed = !said.empty();
      std::string list;
      for (const std::string &f : removed) list += (list.empty() ? "" : ", ") + f;
      if (!list.empty())
        utils::logmesg(lmp, "{}: a {} run into {}: removed what an earlier run left: {}\n", CMD,
                       resumed ? "resumed" : "new", directory, list);
    }
  }
  MPI_Bcast(&failed, 1, MPI_INT, 0, world);
  if (failed) error->all(FLERR, "[io_error] {}: {}", CMD, said);
}

// A run command that ends before the last block leaves a summary that says so; a later run
// command of the same deck continues (setup makes it running again).
void FixFlowStrata::post_run()
{
  wall_done += seconds() - run_start;
  in_run = false;
  if (timeout_forced) {
    timer->reset_timeout();
    timeout_forced = false;
  }
  check_restart_written();
  stop_on_io_failure(false);
  if (!summary_started) return;
  if (status == Status::RUNNING) {
    status = Status::STOPPED;
    stop_tag = "incomplete";
    stop_message = fmt::format("the run command ended on step {} after {} of {} blocks",
                               update->ntimestep, block_overall.size(), blocks);
  }
  write_files(false);
  stop_on_io_failure(false);
}

void FixFlowStrata::on_stop(void *self, const std::string &message, bool collective)
{
  static_cast<FixFlowStrata *>(self)->stopped(message, collective);
}

// The summary and series of a stopped run: written by rank 0 for a stop of every rank, else by
// the rank that stops it (the finished blocks and the series are the same on every rank). A
// file that fails now does not change the stop: the stop is what the run reports. A run command
// that ended 'incomplete' is no stop yet (the next run command goes on): a stop between run
// commands (a check_variable io_error) replaces it.
void FixFlowStrata::stopped(const std::string &message, bool collective)
{
  const std::string tag = Sawtooth::stop_tag(message);
  if ((status == Status::STOPPED && stop_tag != "incomplete") ||
      (status == Status::FINISHED && tag != "io_error"))
    return;
  status = Status::STOPPED;
  stop_tag = tag;
  stop_message = message;
  if (summary_started && (!collective || comm->me == 0)) {
    write_series();
    write_summary();
  }
}

// An ERROR of LAMMPS itself (one that the styles do not raise, such as a restart file it could
// not write) ends the process through exit(): a run still going says that it was stopped.
void FixFlowStrata::at_exit()
{
  for (FixFlowStrata *fix : live_fixes()) fix->process_ended();
}

void FixFlowStrata::process_ended()
{
  if (comm->me != 0 || !summary_started || status != Status::RUNNING) return;
  // a restart file LAMMPS had just written: a file that is not whole was what stopped it
  const std::string written = restart_written.path;
  const bool just_written = restart_written.pending;
  check_restart_written();
  status = Status::STOPPED;
  if (!io_failure.empty()) {
    stop_tag = "io_error";
    stop_message = fmt::format("[io_error] {}: {}", CMD, io_failure);
  } else {
    stop_tag = "error";
    stop_message = fmt::format("{}: the process ended on step {} during the run, stopped by an "
                               "ERROR of LAMMPS (its log has the message){}",
                               CMD, update->ntimestep,
                               just_written ? ", just after it wrote the restart file " + written
                                            : std::string());
  }
  write_series();
  write_summary();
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
  check_restart_written();
  stop_on_io_failure(false);
  if (summary_started) return;
  if (!resume_file.empty() && !resumed)
    error->all(FLERR,
               "{}: the restart file {} holds no fix flow/strata record (written by another "
               "deck, or by one with another fix ID than {}): there is no run of this deck to "
               "continue; start a new run",
               CMD, resume_file, id);
  start_clean();
  // the first summary replaces at once any earlier run's in this place, before the set-up
  // forces (where a stop can come already)
  if ((int) block_overall.size() == blocks) {
    status = Status::FINISHED;
    ended_by = "cycles";
  }
  summary_started = true;
  write_files(false);
  stop_on_io_failure(false);
}

void FixFlowStrata::setup(int)
{
  run_start = last_summary = seconds();
  in_run = true;
  order_valid = false;
  const bigint since = update->ntimestep - origin;
  if (since >= 0 && since % steps_per_cycle == 0) assign_levels();
  if (status == Status::STOPPED && stop_tag == "incomplete") {
    status = Status::RUNNING;
    stop_tag.clear();
    stop_message.clear();
  }
  // a run continued from the restart of its last block is finished without a step
  if ((int) block_overall.size() == blocks && status == Status::RUNNING) {
    status = Status::FINISHED;
    ended_by = "cycles";
  }
  if (comm->me == 0 && !summary_file.empty()) {
    const std::string failed = write_summary();
    if (io_failure.empty()) io_failure = failed;
  }
  stop_on_io_failure(false);
}

// The number of distinct depths (z) of the group's atoms on all ranks.
int FixFlowStrata::count_depths() const
{
  std::vector<double> mine;
  for (int i = 0; i < atom->nlocal; i++)
    if (atom->mask[i] & groupbit) mine.push_back(atom->x[i][2]);
  std::sort(mine.begin(), mine.end());
  mine.erase(std::unique(mine.begin(), mine.end()), mine.end());
  std::vector<double> all = Sawtooth::gather_on_all(mine, world);
  std::sort(all.begin(), all.end());
  return (int) (std::unique(all.begin(), all.end()) - all.begin());
}

void FixFlowStrata::assign_levels()
{
  if (!strata) return;
  double **x = atom->x;
  const int *mask = atom->mask;
  for (int i = 0; i < atom->nlocal; i++)
    level[i] = (mask[i] & groupbit) ? Sawtooth::level_of(x[i][1], y0, dz, nlevels) : -1;
  order_valid = false;
}

// Every step from the first base minimum on: the sums of the cycle (equilibration included, for
// the series); at a cycle end its row, and the block's. Then what ends a run from outside, at
// this step boundary: a file that could not be written, a signal. On more than one rank the
// ranks agree on those every AGREE_EVERY steps and at cycle ends (as LAMMPS's timer checks its
// timeout every 10 steps): a reduction at every step would cost several per cent of a step.
static constexpr bigint AGREE_EVERY = 10;

void FixFlowStrata::end_of_step()
{
  const bigint since = update->ntimestep - origin;
  bool cycle_end = false;
  if (since > 0) {
    const bigint cycle = (since - 1) / steps_per_cycle;
    if (cycle < cycles) {
      if (strata)
        accumulate<true>();
      else
        accumulate<false>();
    }
    cycle_end = since % steps_per_cycle == 0;
    if (cycle_end) {
      end_of_cycle(cycle);
      assign_levels();
    }
  }
  if (comm->me == 0 && restart_written.pending) check_restart_written();
  int flags[2] = {Sawtooth::StopSignals::signal(), comm->me == 0 && !io_failure.empty()};
  if (comm->nprocs > 1) {
    if (!cycle_end && update->ntimestep % AGREE_EVERY) return;
    MPI_Allreduce(MPI_IN_PLACE, flags, 2, MPI_INT, MPI_MAX, world);
  }
  if (flags[1]) stop_on_io_failure(true);
  if (flags[0]) stop_on_signal(flags[0]);
}

// Whether the order of the sums still holds: the same atoms in the same places (their levels go
// with them), seen in a loop over their IDs after LAMMPS reneighboured (without IDs it is made
// again then).
bool FixFlowStrata::order_holds()
{
  if (!order_valid || group->dynamic[igroup]) return false;
  if (order_build == neighbor->lastcall) return true;
  if (!atom->tag_enable) return false;
  const int n = Sawtooth::group_end(atom, igroup);
  if ((int) order_tags.size() != n || !std::equal(order_tags.begin(), order_tags.end(), atom->tag))
    return false;
  order_build = neighbor->lastcall;
  return true;
}

// The order of the sums, from the atoms' places and levels now.
void FixFlowStrata::order_sums(bool with_levels)
{
  const int *mask = atom->mask;
  const int n = Sawtooth::group_end(atom, igroup);
  members.clear();
  for (int i = 0; i < n; i++)
    if (mask[i] & groupbit) members.push_back(i);
  order_tags.assign(atom->tag, atom->tag + n);
  by_level.clear();
  level_runs.clear();
  nabove = 0;
  if (with_levels) {
    // a counting sort: ascending index within each level
    level_fill.assign(nlevels + 1, 0);
    for (const int i : members) {
      const int l = (int) level[i];
      if (l >= 0 && l < nlevels) level_fill[l + 1]++;
      nabove += l == nlevels;
    }
    for (int l = 0; l < nlevels; l++) {
      if (level_fill[l + 1] > 0)
        level_runs.push_back(LevelRun{l, level_fill[l] + level_fill[l + 1]});
      level_fill[l + 1] += level_fill[l];
    }
    by_level.resize(level_fill[nlevels]);
    for (const int i : members) {
      const int l = (int) level[i];
      if (l >= 0 && l < nlevels) by_level[level_fill[l]++] = i;
    }
  }
  order_build = neighbor->lastcall;
  order_valid = true;
}

// The step's sums, each one's additions in the order of a loop over the local atoms: the total in
// index order and each level's in index order within the level, side by side in one loop, so
// that their chains of dependent additions run at once and no level's sum waits on a store. The
// counts are whole numbers, added at once (exactly: far below 2^53). A velocity that is not
// finite makes its sum not finite (vy's sum is kept for that alone): then the atoms are looked
// at one by one. Without strata acc holds the two totals only.
template <bool STRATA> void FixFlowStrata::accumulate()
{
  if (!order_holds()) order_sums(STRATA);
  using Triple = double[3];    // contiguous per-atom array, indexed flat
  const Triple *v = (const Triple *) atom->v[0];
  const int *member = members.data(), *ranked = by_level.data();
  const int n = (int) members.size();
  double total = acc[0], total_y = 0.0;
  double *per_level = acc.data() + 2;
  int k = 0;
  if (STRATA)
    for (const LevelRun &run : level_runs) {
      double sum = per_level[2 * run.level];
      const int first = k;
      for (; k < run.end; k++) {
        const int i = member[k];
        total += v[i][0];
        total_y += v[i][1];
        sum += v[ranked[k]][0];
      }
      per_level[2 * run.level] = sum;
      per_level[2 * run.level + 1] += (double) (k - first);
    }
  for (; k < n; k++) {
    const int i = member[k];
    total += v[i][0];
    total_y += v[i][1];
  }
  if (!std::isfinite(total) || !std::isfinite(total_y))
    for (k = 0; k < n; k++) {
      const int i = member[k];
      if (!std::isfinite(v[i][0]) || !std::isfinite(v[i][1]))
        Sawtooth::stop_one(
            error, FLERR,
            fmt::format("[non_finite] {}: atom {} has velocity ({}, {}) on step {}: the run is "
                        "unstable (time step too large for these coefficients?)",
                        CMD, atom->tag[i], v[i][0], v[i][1], update->ntimestep));
    }
  acc[0] = total;
  acc[1] += (double) n;
  if (STRATA) acc[2 + 2 * nlevels] += (double) nabove;
}

// A cycle's sums over all ranks: its row of the series and, once measured, part of its block.
// LAMMPS notices lost atoms only at thermo output: never let a block be recorded without them.
void FixFlowStrata::end_of_cycle(bigint cycle)
{
  std::vector<double> row(acc.size());
  MPI_Allreduce(acc.data(), row.data(), (int) acc.size(), MPI_DOUBLE, MPI_SUM, world);
  std::fill(acc.begin(), acc.end(), 0.0);
  const bigint n = group->count(igroup);
  if (n != ngrains)
    Sawtooth::stop_all(error, FLERR,
                       fmt::format("[lost_grains] {}: {} of the {} grains of group {} were lost "
                                   "by step {} (they left the box: the run is unstable or the "
                                   "box too low)",
                                   CMD, ngrains - n, ngrains, group->names[igroup],
                                   update->ntimestep));
  if (cycle >= cycles) return;
  series.insert(series.end(), row.begin(), row.end());
  if (cycle >= equilibrate) {
    for (size_t k = 0; k < row.size(); k++) block_acc[k] += row[k];
    running_flow = (finished_sum + block_acc[0]) / (finished_count + block_acc[1]);
    if ((cycle + 1 - equilibrate) % block_cycles == 0) return finish_block();
  }
  if (comm->me != 0) return;
  std::string failed;
  if (cycle + 1 == equilibrate)
    failed = write_series();
  else if (seconds() - last_summary >= heartbeat && !summary_file.empty())
    failed = write_summary();
  if (io_failure.empty()) io_failure = failed;
}

void FixFlowStrata::finish_block()
{
  const std::vector<double> g = block_acc;
  std::fill(block_acc.begin(), block_acc.end(), 0.0);
  const double steps = (double) block_cycles * steps_per_cycle;
  if (!std::isfinite(g[0] / g[1]))
    Sawtooth::stop_all(error, FLERR,
                       fmt::format("[non_finite] {}: the flow of block {} is {}: the run is "
                                   "unstable",
                                   CMD, block_overall.size() + 1, g[0] / g[1]));
  block_overall.push_back(g[0] / g[1]);
  finished_sum += g[0];
  finished_count += g[1];
  if (strata) {
    std::vector<double> v(nlevels), ncount(nlevels);
    for (int l = 0; l < nlevels; l++) {
      const double count = g[3 + 2 * l];
      ncount[l] = count / steps;
      v[l] = count > 0.0 ? g[2 + 2 * l] / count : NAN;
    }
    finished_above += g[2 + 2 * nlevels];
    block_v.push_back(v);
    block_ncount.push_back(ncount);
  }
  if ((int) block_overall.size() == blocks) {
    status = Status::FINISHED;
    ended_by = "cycles";
  }
  if (control_says_stop()) {
    status = Status::FINISHED;
    ended_by = "control";
    // the run command ends before its next step, as fix halt ends it
    timer->force_timeout();
    timeout_forced = true;
  }
  write_files(true);
}

// The control file at a block end: 'stop' ends the run here as finished; nothing (or no file)
// lets it go on; anything else stops it with [control]. Read by rank 0, the verdict for all.
bool FixFlowStrata::control_says_stop()
{
  if (control_file.empty()) return false;
  int verdict = 0;    // 0 go on, 1 stop, 2 a bad file
  std::string said;
  if (comm->me == 0) {
    std::error_code ec;
    if (std::filesystem::exists(control_file, ec)) {
      std::ifstream in(control_file, std::ios::binary);
      if (in && !std::filesystem::is_directory(control_file, ec)) {
        std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
        const size_t end = text.find_last_not_of(" \t\r\n");
        text.erase(end == std::string::npos ? 0 : end + 1);
        if (text == "stop")
          verdict = 1;
        else if (!text.empty()) {
          std::string shown;
          for (size_t k = 0; k < text.size() && k < 80; k++) {
            const unsigned char c = text[k];
            shown += c >= 0x20 && c < 0x7f ? std::string(1, (char) c) : fmt::format("\\x{:02x}", c);
          }
          if (text.size() > 80) shown += "...";
          said = fmt::format("the control file '{}' holds '{}'; allowed: stop (the run ends at "
                             "this block end), or nothing",
                             control_file, shown);
          verdict = 2;
        }
      } else {
        said = fmt::format("cannot read the control file '{}'", control_file);
        verdict = 2;
      }
    }
  }
  MPI_Bcast(&verdict, 1, MPI_INT, 0, world);
  if (verdict == 2) Sawtooth::stop_all(error, FLERR, fmt::format("[control] {}: {}", CMD, said));
  return verdict == 1;
}

// A signal caught: the run stops at this step boundary with its summary and series, and a last
// restart file where the run writes restart files.
void FixFlowStrata::stop_on_signal(int signal)
{
  std::string note;
  if (output->restart_flag && output->last_restart != update->ntimestep) {
    // A restart file LAMMPS writes in a run comes at a step it reneighbours, the atoms inside
    // the periodic box; this step is any step, so the atoms are put back into the box first
    // (the same state, image flags counted) or a read_restart on other ranks loses those that
    // crossed a periodic boundary since the last reneighbouring. The run stops after this.
    domain->pbc();
    try {
      output->write_restart(update->ntimestep);
    } catch (const std::exception &e) {
      note = fmt::format("; the last restart file could not be written: {}", e.what());
    }
    if (comm->me == 0 && note.empty() && restart_written.pending) {
      const std::string path = restart_written.path;
      check_restart_written();
      note = io_failure.empty() ? "; last restart file: " + path : "; " + io_failure;
    }
  }
  Sawtooth::stop_all(error, FLERR,
                     fmt::format("[signal] {}: stopped by {} at step {}{}", CMD,
                                 Sawtooth::StopSignals::name(signal), update->ntimestep, note));
}

// Rank 0: the restart file LAMMPS wrote last, checked whole; a file that is not becomes the
// run's io_error.
void FixFlowStrata::check_restart_written()
{
  if (comm->me != 0 || !restart_written.pending) return;
  restart_written.pending = false;
  const std::string wrong = Sawtooth::restart_file_whole(
      restart_written.path, restart_written.offset, restart_written.bytes);
  if (io_failure.empty()) io_failure = wrong;
}

// Called by every rank: rank 0's io_error, if it has one, stops the run. agreed: every rank
// knows already whether it has (end_of_step's reduction); else rank 0 tells them.
void FixFlowStrata::stop_on_io_failure(bool agreed)
{
  int failed = comm->me == 0 && !io_failure.empty();
  if (!agreed) MPI_Bcast(&failed, 1, MPI_INT, 0, world);
  if (!failed) return;
  Sawtooth::stop_all(error, FLERR,
                     fmt::format("[io_error] {}: {}", CMD,
                                 comm->me == 0 ? io_failure : "a file of the run (rank 0)"));
}

/* ---------------------------------------------------------------------- */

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
    case 3:
      return running_flow;
    default:
      return status == Status::FINISHED ? 1.0 : 0.0;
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

/* ----------------------------------------------------------------------
   the files: rewritten whole (Sawtooth::write_file_atomically), by rank 0
------------------------------------------------------------------------- */

// Rank 0: the files of a block end (with_blocks) or of the run's state; the first failure
// becomes the run's io_error.
void FixFlowStrata::write_files(bool with_blocks)
{
  if (comm->me != 0) return;
  for (const std::string &failed :
       {with_blocks ? write_block_file() : std::string(), write_series(), write_summary()})
    if (io_failure.empty()) io_failure = failed;
}

std::string FixFlowStrata::write_block_file() const
{
  if (block_file.empty()) return "";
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
  return Sawtooth::write_file_atomically(block_file, t);
}

std::vector<std::string> FixFlowStrata::series_columns() const
{
  std::vector<std::string> columns = {"sum_vx", "count"};
  for (int l = 0; strata && l < nlevels; l++) {
    columns.push_back(fmt::format("sum_vx_{}", l));
    columns.push_back(fmt::format("count_{}", l));
  }
  if (strata) columns.emplace_back("count_above");
  return columns;
}

std::string FixFlowStrata::write_series() const
{
  if (series_file.empty()) return "";
  return Sawtooth::write_file_atomically(series_file, Sawtooth::npy_matrix(series, acc_size()));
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

// The 3D cell as sawtooth-ref's summary describes it (docs/fix_flow_strata.md): its kind (walls:
// a fix wall/cell bounds it; periodic: the box is periodic in z; slab: neither), the depth of
// walls or period (none for the slab, one diameter deep), the depths the grains were built at,
// the walls' friction; and the box, z as the cell's depth.
static void describe_cell(Json &j, Domain *domain, Modify *modify, int depths)
{
  FixWallCell *walls = nullptr;
  for (int k = 0; k < modify->nfix && !walls; k++)
    walls = dynamic_cast<FixWallCell *>(modify->fix[k]);
  const bool periodic = domain->zperiodic, deep = walls || periodic;
  const double zlo = walls ? walls->plane(0) : domain->boxlo[2];
  const double zhi = walls ? walls->plane(1) : domain->boxhi[2];
  const double gap = zhi - zlo;
  const auto deep_number = [&](double v) {
    return deep ? json_number(v) : Json(nullptr);
  };
  const auto wall_number = [&](double v) {
    return walls ? json_number(v) : Json(nullptr);
  };
  j["dimension"] = "3";
  j["box"] = {{"xlo", json_number(domain->boxlo[0])},
              {"xhi", json_number(domain->boxhi[0])},
              {"ylo", json_number(domain->boxlo[1])},
              {"yhi", json_number(domain->boxhi[1])},
              {"zlo", deep_number(zlo)},
              {"zhi", deep_number(zhi)}};
  const char *kind = walls ? "walls" : (periodic ? "periodic" : "slab");
  j["cell"] = {{"kind", kind},
               {"gap", deep_number(gap)},
               {"depths", depths},
               {"walls", walls != nullptr},
               {"periodic_z", periodic},
               {"mu_w", wall_number(walls ? walls->wall_mu() : 0.0)},
               {"gamma_s_w", wall_number(walls ? walls->wall_gamma_s() : 0.0)}};
}

// The summary, written by rank 0 (or by the rank that stops the run); "" or the io_error.
std::string FixFlowStrata::write_summary() const
{
  if (summary_file.empty()) return "";
  static const char *const STATUS[] = {"running", "finished", "stopped"};
  Json j;
  j["engine"] = "lammps";
  j["status"] = STATUS[(int) status];
  j["finished"] = status == Status::FINISHED;
  j["stop"] = status == Status::STOPPED ? Json{{"tag", stop_tag}, {"message", stop_message}}
                                        : Json(nullptr);
  j["ended_by"] = status == Status::FINISHED ? Json(ended_by) : Json(nullptr);
  j["run_id"] = run_id;
  j["resumed_from_run"] = resumed_from.empty() ? Json(nullptr) : Json(resumed_from);
  j["first_step"] = first_step;
  j["step"] = update->ntimestep;
  j["provenance"] = {{"version", SAWTOOTH_VERSION},
                     {"commit", SAWTOOTH_GIT_COMMIT},
                     {"dirty", SAWTOOTH_GIT_DIRTY != 0},
                     {"lammps_version", lmp->version},
                     {"host", host}};
  j["process"] = {{"host", host},
                  {"pid", (int64_t) getpid()},
                  {"started", started},
                  {"updated", Sawtooth::utc_now()}};
  Json &parameters = j["parameters"] = Json::object();
  for (const auto &m : meta) parameters[m.first] = meta_value(m.second);
  // the skin changes no physics (a continued run may use another), so it is no meta value
  if (!parameters.contains("skin")) parameters["skin"] = json_number(neighbor->skin);
  j["steps_per_cycle"] = steps_per_cycle;
  j["dt_used"] = json_number(update->dt);
  j["grains"] = ngrains;
  j["base_disks"] = atom->natoms - ngrains;
  if (domain->dimension == 3) describe_cell(j, domain, modify, depths);
  j["blocks_done"] = block_overall.size();
  j["blocks"] = blocks;
  j["block_cycles"] = block_cycles;
  j["equilibrate"] = equilibrate;
  j["cycles"] = cycles;
  j["cycles_done"] = series.size() / acc_size();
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
  const double wall_time = wall_done + (in_run ? seconds() - run_start : 0.0);
  const double step_rate = wall_time > 0.0 ? steps_done / wall_time : 0.0;
  j["steps_done"] = steps_done;
  j["wall_time"] = json_number(wall_time);
  j["steps_per_second"] = json_number(step_rate);
  j["grain_steps_per_second"] = json_number(step_rate * ngrains);
  if (series_file.empty())
    j["series"] = nullptr;
  else {
    const std::filesystem::path file(series_file), summary(summary_file);
    j["series"] = {
        {"file",
         file.parent_path() == summary.parent_path() ? file.filename().string() : series_file},
        {"columns", series_columns()},
        {"cycles", series.size() / acc_size()}};
  }

  // pure ASCII: every other character as \uXXXX (UTF-16 pairs above U+FFFF), bytes that are not
  // UTF-8 as U+FFFD, so that any meta value, path or host name gives valid JSON
  const std::string text = j.dump(2, ' ', true, Json::error_handler_t::replace) + "\n";
  last_summary = seconds();
  return Sawtooth::write_file_atomically(summary_file, text);
}

/* ----------------------------------------------------------------------
   restart: protocol and parameters (checked on reading), the run id, the series, the finished
   blocks and the sums of the partial block and cycle. Written and read in one order with one
   running index: the format mark, the protocol, the step, the depths, the totals, the sums, the series, the
   blocks, then the byte length of a text of NUL-separated words (run id, then meta key and value
   pairs) and the text.
------------------------------------------------------------------------- */

// Format 1 (before the run's parameters were recorded) started with N >= 1; a layout change
// takes the next negative number, so no file is ever read with another layout than its own.
static constexpr double RESTART_FORMAT = -4.0;

// The measurement protocol a continued run must keep (cycles and blocks: the block length), in
// restart order.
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
  list.push_back((double) update->ntimestep);
  list.push_back((double) depths);
  list.push_back((double) block_overall.size());
  list.push_back(finished_sum);
  list.push_back(finished_count);
  list.push_back(finished_above);
  list.push_back(running_flow);
  list.insert(list.end(), block_acc.begin(), block_acc.end());
  list.insert(list.end(), partial.begin(), partial.end());
  list.push_back((double) (series.size() / acc_size()));
  list.insert(list.end(), series.begin(), series.end());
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
  std::string bytes((const char *) &size, sizeof size);
  bytes.append((const char *) list.data(), list.size() * sizeof(double));
  bytes += text;
  // the record, where it goes: the file is checked whole once LAMMPS has closed it
  char link[64];
  snprintf(link, sizeof link, "/proc/self/fd/%d", fileno(fp));
  std::error_code ec;
  restart_written.path = std::filesystem::read_symlink(link, ec).string();
  restart_written.offset = ftell(fp);
  restart_written.bytes = bytes;
  restart_written.pending = !ec && restart_written.offset >= 0;
  fwrite(bytes.data(), 1, bytes.size(), fp);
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
  const int acc_then = acc_size(strata_then, levels_then);
  const bigint step_then = (bigint) list[n++];
  const int depths_then = (int) list[n++];
  const int done = (int) list[n++];
  const double sum = list[n++];
  const double count = list[n++];
  const double above = list[n++];
  const double flow = list[n++];
  const std::vector<double> block_sums(list + n, list + n + acc_then);
  n += acc_then;
  const std::vector<double> partial(list + n, list + n + acc_then);
  n += acc_then;
  const size_t rows = (size_t) list[n++];
  const std::vector<double> rows_then(list + n, list + n + rows * acc_then);
  n += (int) (rows * acc_then);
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
  check_restart_protocol(then, step_then);

  depths = depths_then;
  finished_sum = sum;
  finished_count = count;
  finished_above = above;
  running_flow = flow;
  block_acc = block_sums;
  // the partial cycle's sums are counted once, on rank 0
  for (int k = 0; k < acc_size(); k++) acc[k] = comm->me == 0 ? partial[k] : 0.0;
  series = rows_then;
  block_overall = overall;
  block_v = v;
  block_ncount = ncount;
  resumed = true;
}

// The protocol as the restart recorded it must be the one given now, but for its length: an
// extension (more cycles, the same equilibration and block length, so more blocks) keeps the
// finished blocks; a run never ends before what it continues has already run.
void FixFlowStrata::check_restart_protocol(const std::vector<double> &then, bigint step_then)
{
  const auto now = protocol();
  for (size_t k = 0; k < now.size(); k++) {
    const std::string name = now[k].first;
    if (name != "cycles" && name != "blocks" && then[k] != now[k].second)
      error->all(FLERR,
                 "{}: the restart file was written with {} = {}, but the fix now has {}; "
                 "a continued run must keep the measurement protocol",
                 CMD, name, then[k], now[k].second);
  }
  const bigint cycles_then = (bigint) then[5], blocks_then = (bigint) then[6];
  const bigint length_then = (cycles_then - equilibrate) / blocks_then;
  if (length_then != block_cycles) {
    const bigint measured = cycles - equilibrate;
    const std::string hint = measured % length_then
        ? fmt::format("cycles - equilibrate must be a multiple of {}", length_then)
        : fmt::format("cycles {} needs blocks {}", cycles, measured / length_then);
    error->all(FLERR,
               "{}: the restart file was written with blocks of {} cycles (cycles {}, "
               "equilibrate {}, blocks {}), but the fix now has blocks of {} (cycles {}, blocks "
               "{}); a continued run keeps the block length: {}",
               CMD, length_then, cycles_then, equilibrate, blocks_then, block_cycles, cycles,
               blocks, hint);
  }
  const bigint cycles_run = (step_then - origin + steps_per_cycle - 1) / steps_per_cycle;
  if (cycles < cycles_run)
    error->all(FLERR,
               "{}: the restart file holds a run that is {} cycles long already (step {}), "
               "longer than cycles = {}: a continued run may extend the run it continues "
               "(cycles {} or more), never shorten it",
               CMD, cycles_run, step_then, cycles, cycles_run);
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
// would carry the restart's atoms and pair coefficients under the new labels. cycles and blocks
// are the run's length, which an extension changes: the protocol's rule checks them.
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
  const auto length = [](const std::string &key) {
    return key == "cycles" || key == "blocks";
  };
  for (const auto &kv : recorded) {
    const std::string *mine = value_in(meta, kv.first);
    if (!mine)
      diffs += fmt::format("; {} = {} in the restart, not given now", kv.first, kv.second);
    else if (!length(kv.first) && !same_value(*mine, kv.second))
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

double FixFlowStrata::memory_usage()
{
  return levels_memory() + (double) series.capacity() * sizeof(double);
}
