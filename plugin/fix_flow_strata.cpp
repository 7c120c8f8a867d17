/* fix flow/strata: level assignment at base minima, per-level accumulation, block statistics,
   output (global vector/array, ave/chunk-layout block file, JSON summary) and restart state. */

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
#include "update.h"

#include "fmt/format.h"

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <unistd.h>

using namespace LAMMPS_NS;
using namespace FixConst;

static const char *const CMD = "fix flow/strata";
static const char *const USAGE =
    "fix ID group flow/strata N y0 dz nlevels [origin step] [equilibrate M] [cycles C] "
    "[blocks B] [strata yes|no] [file path] [summary path] [meta key value ...]";

FixFlowStrata::FixFlowStrata(LAMMPS *lmp, int narg, char **arg) :
    Fix(lmp, narg, arg), origin(0), equilibrate(100), cycles(1000), blocks(10), strata(true),
    level(nullptr), finished_sum(0.0), finished_count(0.0), finished_above(0.0),
    running_flow(0.0), ngrains(0)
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
    error->all(FLERR, "{}: blocks = {} does not divide the {} measured cycles (cycles {} - "
               "equilibrate {}); choose blocks among the divisors", CMD, blocks,
               cycles - equilibrate, cycles, equilibrate);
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
}

FixFlowStrata::~FixFlowStrata()
{
  atom->delete_callback(id, Atom::GROW);
  atom->delete_callback(id, Atom::RESTART);
  memory->destroy(level);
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
}

void FixFlowStrata::setup(int)
{
  const bigint since = update->ntimestep - origin;
  if (since >= 0 && since % steps_per_cycle == 0) assign_levels();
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
      error->all(FLERR, "{}: {} of the {} grains of group {} were lost by step {} (they left the "
                 "box: the run is unstable or the box too low)", CMD, ngrains - n, ngrains,
                 group->names[igroup], update->ntimestep);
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
  const int nlocal = atom->nlocal;
  double *sum_vx = acc.data();
  double *count = acc.data() + nlevels;
  double &above = acc[2 * nlevels];
  double &total_sum = acc[acc_size() - 2];
  double &total_count = acc[acc_size() - 1];
  for (int i = 0; i < nlocal; i++) {
    if (!(mask[i] & groupbit)) continue;
    const double vx = v[i][0];
    if (!std::isfinite(vx))
      Sawtooth::stop_one(error, FLERR, fmt::format(
          "{}: atom {} has velocity vx = {} on step {}: the run is unstable (time step too "
          "large for these coefficients?)", CMD, atom->tag[i], vx, update->ntimestep));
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
}

/* ---------------------------------------------------------------------- */

void FixFlowStrata::finish_block()
{
  std::vector<double> g(acc.size());
  MPI_Allreduce(acc.data(), g.data(), (int) acc.size(), MPI_DOUBLE, MPI_SUM, world);
  const double steps = (double) block_cycles * steps_per_cycle;
  const double total_sum = g[acc_size() - 2], total_count = g[acc_size() - 1];
  if (!std::isfinite(total_sum / total_count))
    error->all(FLERR, "{}: the flow of block {} is {}: the run is unstable", CMD,
               block_overall.size() + 1, total_sum / total_count);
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

double FixFlowStrata::compute_vector(int i)
{
  const Sawtooth::BlockStat overall = Sawtooth::block_stat(block_overall);
  switch (i) {
    case 0: return overall.mean;
    case 1: return overall.err;
    case 2: return (double) block_overall.size();
    default: return running_flow;
  }
}

double FixFlowStrata::compute_array(int l, int j)
{
  switch (j) {
    case 0: return y0 + (l + 0.5) * dz;
    case 1: return mean_ncount(block_ncount, l);
    case 2: return level_stat(block_v, l).mean;
    case 3: return level_stat(block_v, l).err;
    case 4: return mean_ncount(block_ncount, l) / (domain->xprd * dz);
    default: return level_stat(block_v, l).n;
  }
}

/* ---------------------------------------------------------------------- */

// Written whole to a temporary file, then renamed: a reader (or a resumed run) never sees a
// half-written file, and a run resumed from an older restart rewrites the blocks it redoes.
static bool write_atomically(const std::string &path, const std::string &text)
{
  const std::string tmp = path + ".tmp";
  FILE *fp = fopen(tmp.c_str(), "w");
  if (!fp) return false;
  const bool written = fputs(text.c_str(), fp) >= 0;
  return (fclose(fp) == 0) && written && rename(tmp.c_str(), path.c_str()) == 0;
}

void FixFlowStrata::write_block_file() const
{
  std::string t = fmt::format("# Chunk-averaged data for fix {} and group {}\n"
                              "# Timestep Number-of-chunks Total-count\n"
                              "# Chunk Coord1 Ncount vx density\n", id, group->names[igroup]);
  for (size_t b = 0; b < block_v.size(); b++) {
    const bigint step = origin + (equilibrate + (bigint) (b + 1) * block_cycles) * steps_per_cycle;
    double total = 0.0;
    for (double n : block_ncount[b]) total += n;
    t += fmt::format("{} {} {:.10g}\n", step, nlevels, total);
    for (int l = 0; l < nlevels; l++)
      t += fmt::format("{} {:.10g} {:.10g} {:.12g} {:.10g}\n", l + 1, y0 + (l + 0.5) * dz,
                       block_ncount[b][l], std::isnan(block_v[b][l]) ? 0.0 : block_v[b][l],
                       block_ncount[b][l] / (domain->xprd * dz));
  }
  if (!write_atomically(block_file, t))
    error->one(FLERR, "{}: cannot write block file {}: {}", CMD, block_file, strerror(errno));
}

static std::string json_number(double x)
{
  if (!std::isfinite(x)) return "null";
  char buf[40];
  snprintf(buf, sizeof(buf), "%.12g", x);
  return buf;
}

static std::string json_string(const std::string &s)
{
  std::string out = "\"";
  for (char c : s) {
    if (c == '"' || c == '\\') out += '\\';
    out += c;
  }
  return out + "\"";
}

// A meta value is a JSON number when it reads as one, else a string.
static std::string json_value(const std::string &s)
{
  char *end = nullptr;
  const double x = strtod(s.c_str(), &end);
  if (!s.empty() && end && *end == '\0' && std::isfinite(x)) return json_number(x);
  return json_string(s);
}

void FixFlowStrata::write_summary() const
{
  char host[256] = "";
  gethostname(host, sizeof host - 1);
  std::string j = "{\n  \"engine\": \"lammps\",\n  \"provenance\": {\"version\": \"" SAWTOOTH_VERSION
                  "\", \"commit\": \"" SAWTOOTH_GIT_COMMIT "\", \"dirty\": " +
                  std::string(SAWTOOTH_GIT_DIRTY ? "true" : "false") + ", \"lammps_version\": " +
                  json_string(lmp->version) + ", \"host\": " + json_string(host) +
                  "},\n  \"parameters\": {";
  for (size_t k = 0; k < meta.size(); k++)
    j += (k ? ", " : "") + json_string(meta[k].first) + ": " + json_value(meta[k].second);
  const Sawtooth::BlockStat overall = Sawtooth::block_stat(block_overall);
  j += "},\n  \"steps_per_cycle\": " + std::to_string(steps_per_cycle) +
       ",\n  \"dt_used\": " + json_number(update->dt) + ",\n  \"grains\": " +
       std::to_string(ngrains) + ",\n  \"blocks_done\": " + std::to_string(block_overall.size()) +
       ",\n  \"blocks\": " + std::to_string(blocks) + ",\n  \"block_cycles\": " +
       std::to_string(block_cycles) + ",\n  \"equilibrate\": " + std::to_string(equilibrate) +
       ",\n  \"cycles\": " + std::to_string(cycles) + ",\n  \"overall\": {\"v\": " +
       json_number(overall.mean) + ", \"err\": " + json_number(overall.err) +
       ", \"block_values\": [";
  for (size_t b = 0; b < block_overall.size(); b++)
    j += (b ? ", " : "") + json_number(block_overall[b]);
  j += "]},\n  \"levels\": [";
  int used = 0;
  if (strata) {
    for (int l = 0; l < nlevels; l++) {
      const Sawtooth::BlockStat s = level_stat(block_v, l);
      const double n = mean_ncount(block_ncount, l);
      if (s.n > 0) used++;
      j += std::string(l ? ",\n    " : "\n    ") + "{\"level\": " + std::to_string(l) +
           ", \"z\": " + json_number(y0 + (l + 0.5) * dz) + ", \"count\": " + json_number(n) +
           ", \"density\": " + json_number(n / (domain->xprd * dz)) +
           ", \"v\": " + (s.n ? json_number(s.mean) : "null") +
           ", \"err\": " + (s.n ? json_number(s.err) : "null") +
           ", \"blocks_used\": " + std::to_string(s.n) + "}";
    }
  }
  j += "],\n  \"levels_used\": " + std::to_string(used) + ",\n  \"above_fraction\": " +
       json_number(finished_count > 0 ? finished_above / finished_count : 0.0) + "\n}\n";

  if (!write_atomically(summary_file, j))
    error->one(FLERR, "{}: cannot write summary {}: {}", CMD, summary_file, strerror(errno));
}

/* ----------------------------------------------------------------------
   restart: parameters (checked on reading), finished blocks and the partial block's sums
------------------------------------------------------------------------- */

void FixFlowStrata::write_restart(FILE *fp)
{
  std::vector<double> g(acc.size());
  MPI_Allreduce(acc.data(), g.data(), (int) acc.size(), MPI_DOUBLE, MPI_SUM, world);
  if (comm->me != 0) return;
  std::vector<double> list = {(double) steps_per_cycle, (double) origin, (double) nlevels,
                              strata ? 1.0 : 0.0, (double) equilibrate, (double) cycles,
                              (double) blocks, (double) block_overall.size(), finished_sum,
                              finished_count, finished_above, running_flow};
  list.insert(list.end(), g.begin(), g.end());
  for (size_t b = 0; b < block_overall.size(); b++) {
    list.push_back(block_overall[b]);
    if (strata) {
      list.insert(list.end(), block_v[b].begin(), block_v[b].end());
      list.insert(list.end(), block_ncount[b].begin(), block_ncount[b].end());
    }
  }
  // LAMMPS reads the size in bytes
  const int size = (int) (list.size() * sizeof(double));
  fwrite(&size, sizeof(int), 1, fp);
  fwrite(list.data(), sizeof(double), list.size(), fp);
}

void FixFlowStrata::restart(char *buf)
{
  const double *list = (const double *) buf;
  const double now[7] = {(double) steps_per_cycle, (double) origin, (double) nlevels,
                         strata ? 1.0 : 0.0, (double) equilibrate, (double) cycles,
                         (double) blocks};
  const char *names[7] = {"N", "origin", "nlevels", "strata", "equilibrate", "cycles", "blocks"};
  for (int k = 0; k < 7; k++)
    if (list[k] != now[k])
      error->all(FLERR, "{}: the restart file was written with {} = {}, but the fix now has {}; "
                 "a continued run must keep the measurement protocol", CMD, names[k], list[k],
                 now[k]);
  const int done = (int) list[7];
  finished_sum = list[8];
  finished_count = list[9];
  finished_above = list[10];
  running_flow = list[11];
  int m = 12;
  for (int k = 0; k < acc_size(); k++) acc[k] = comm->me == 0 ? list[m + k] : 0.0;
  m += acc_size();
  block_overall.clear();
  block_v.clear();
  block_ncount.clear();
  for (int b = 0; b < done; b++) {
    block_overall.push_back(list[m++]);
    if (strata) {
      block_v.emplace_back(list + m, list + m + nlevels);
      m += nlevels;
      block_ncount.emplace_back(list + m, list + m + nlevels);
      m += nlevels;
    }
  }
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
