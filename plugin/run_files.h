// SPDX-License-Identifier: GPL-2.0-or-later
// Copyright (C) 2026 the sawtooth authors; see LICENSE
/* The files of one run and its claim on its output directory (docs/fix_flow_strata.md): files
   written completely or not at all, JSON numbers that read back as the doubles they are, arrays
   in NumPy's .npy layout, the directory's lock, the removal of what an earlier run left there,
   the check that a restart file LAMMPS wrote is whole, and the signals that end a run from
   outside. No LAMMPS in here. */

#ifndef SAWTOOTH_RUN_FILES_H
#define SAWTOOTH_RUN_FILES_H

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <csignal>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <ctime>
#include <fcntl.h>
#include <filesystem>
#include <fnmatch.h>
#include <signal.h>
#include <string>
#include <sys/file.h>
#include <sys/stat.h>
#include <system_error>
#include <unistd.h>
#include <vector>

namespace Sawtooth {

// Keys stay in the order they are written.
using Json = nlohmann::ordered_json;

// "cannot WHAT 'PATH': the system's words", the message of an io_error
inline std::string io_failure(const std::string &what, const std::string &path, int error)
{
  return "cannot " + what + " '" + path + "': " + std::strerror(error);
}

// write(2) until everything is written; false (errno set) on the first failure
inline bool write_all(int fd, const char *data, size_t size)
{
  while (size > 0) {
    const ssize_t n = ::write(fd, data, size);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) {
      if (n == 0) errno = EIO;
      return false;
    }
    data += n;
    size -= (size_t) n;
  }
  return true;
}

// The file replaced by content, or left as it was: a temporary file in the same directory,
// written, synced and renamed. Returns "" or the io_error's message (the temporary removed).
inline std::string write_file_atomically(const std::string &path, const std::string &content)
{
  const std::string temporary = path + ".tmp" + std::to_string(getpid());
  const int fd = ::open(temporary.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) return io_failure("create", temporary, errno);
  std::string failure;
  if (!write_all(fd, content.data(), content.size()))
    failure = io_failure("write", path, errno);
  else if (::fsync(fd) != 0)
    failure = io_failure("sync", path, errno);
  if (::close(fd) != 0 && failure.empty()) failure = io_failure("write", path, errno);
  if (failure.empty() && std::rename(temporary.c_str(), path.c_str()) != 0)
    failure = io_failure("rename a temporary file to", path, errno);
  if (!failure.empty()) ::unlink(temporary.c_str());
  return failure;
}

// null for NaN or infinity; a whole number as the integer it is (90, not 90.0: as the deck's
// values read back, and as sawtooth-ref writes them); any other value in nlohmann's shortest form
// that reads back as the same double.
inline Json json_number(double x)
{
  constexpr double EXACT_INTEGERS = 9007199254740992.0;    // 2^53: every integer below is a double
  if (!std::isfinite(x)) return nullptr;
  const bool negative_zero = x == 0.0 && std::signbit(x);
  if (x == std::trunc(x) && std::fabs(x) < EXACT_INTEGERS && !negative_zero) return (int64_t) x;
  return x;
}

// count doubles in NumPy's .npy format version 1.0: dtype '<f8', C order, the shape as the text
// inside its tuple's parentheses, the header padded with spaces and a newline to a multiple of 64
// bytes.
inline std::string npy(const std::string &shape, const double *values, size_t count)
{
  std::string header = "{'descr': '<f8', 'fortran_order': False, 'shape': (" + shape + "), }";
  const size_t prefix = 10;    // magic (6), version (2), header length (2)
  header.append(63 - (prefix + header.size()) % 64, ' ');
  header += '\n';
  std::string out("\x93NUMPY\x01\x00", 8);
  out += (char) (header.size() & 0xff);
  out += (char) (header.size() >> 8);
  out += header;
  out.reserve(out.size() + 8 * count);
  for (size_t k = 0; k < count; k++) {
    uint64_t bits;
    std::memcpy(&bits, &values[k], sizeof bits);
    for (int b = 0; b < 8; b++) out += (char) ((bits >> (8 * b)) & 0xff);    // little-endian
  }
  return out;
}

// A matrix of doubles, rows x columns, row after row, as NumPy writes one: shape (rows, columns).
inline std::string npy_matrix(const std::vector<double> &values, size_t columns)
{
  const size_t rows = columns ? values.size() / columns : 0;
  return npy(std::to_string(rows) + ", " + std::to_string(columns), values.data(), rows * columns);
}

// The current time in UTC, ISO 8601 to the second: 2026-01-31T12:00:00Z
inline std::string utc_now()
{
  const std::time_t now = std::time(nullptr);
  std::tm utc{};
  gmtime_r(&now, &utc);
  char text[32];
  std::strftime(text, sizeof text, "%Y-%m-%dT%H:%M:%SZ", &utc);
  return text;
}

inline std::string host_name()
{
  char name[256] = "";
  if (gethostname(name, sizeof name - 1) != 0) return "unknown";
  return name;
}

// One run per output directory: an exclusive flock on DIR/.lock, held while the object lives
// (the system releases it when the process ends, however it ends). The holder writes "PID HOST"
// into the file, for the message a second run gives.
class DirectoryLock {
 public:
  DirectoryLock() = default;
  DirectoryLock(const DirectoryLock &) = delete;
  DirectoryLock &operator=(const DirectoryLock &) = delete;
  ~DirectoryLock()
  {
    if (fd >= 0) ::close(fd);
  }

  // "" when this process holds the lock now; busy: "another run (pid P on host H) is writing
  // into DIR"; otherwise the io_error's message.
  std::string acquire(const std::string &dir, bool &busy)
  {
    busy = false;
    const std::string path = (std::filesystem::path(dir) / ".lock").string();
    // no O_TRUNC: what the holder wrote stays for a second run to read
    const int f = ::open(path.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
    if (f < 0) return io_failure("create", path, errno);
    if (::flock(f, LOCK_EX | LOCK_NB) != 0) {
      const int error = errno;
      char text[320] = "";
      const ssize_t n = ::pread(f, text, sizeof text - 1, 0);
      ::close(f);
      if (error != EWOULDBLOCK) return io_failure("lock", path, error);
      char pid[64] = "unknown", host[256] = "unknown";
      if (n > 0) sscanf(text, "%63s %255s", pid, host);
      busy = true;
      return std::string("another run (pid ") + pid + " on host " + host + ") is writing into " +
          dir;
    }
    const std::string me = std::to_string(getpid()) + " " + host_name() + "\n";
    if (::ftruncate(f, 0) != 0 || ::pwrite(f, me.data(), me.size(), 0) != (ssize_t) me.size()) {
      const int error = errno;
      ::close(f);
      return io_failure("write", path, error);
    }
    fd = f;
    return "";
  }

 private:
  int fd = -1;
};

// Removes the files of dir whose names match one of the patterns (fnmatch: restart.*) and the
// files named in paths, never one of keep, and lists them in removed; returns "" or the
// io_error's message for a file that cannot be removed (those before it are gone).
inline std::string remove_files(const std::string &dir, const std::vector<std::string> &patterns,
                                const std::vector<std::string> &paths,
                                const std::vector<std::string> &keep,
                                std::vector<std::string> &removed)
{
  namespace fs = std::filesystem;
  std::error_code ec;
  const auto kept = [&](const fs::path &file) {
    for (const std::string &k : keep)
      if (!k.empty() && fs::equivalent(file, k, ec)) return true;
    return false;
  };
  std::vector<fs::path> candidates;
  for (const auto &entry : fs::directory_iterator(dir, ec)) {
    if (entry.is_directory(ec)) continue;
    const std::string name = entry.path().filename().string();
    for (const std::string &p : patterns)
      if (fnmatch(p.c_str(), name.c_str(), FNM_PERIOD) == 0) {
        candidates.push_back(entry.path());
        break;
      }
  }
  for (const std::string &p : paths)
    if (!p.empty() && fs::is_regular_file(p, ec)) candidates.emplace_back(p);
  std::sort(candidates.begin(), candidates.end());
  for (const fs::path &file : candidates) {
    if (kept(file) || !fs::exists(file, ec)) continue;
    if (::unlink(file.c_str()) != 0) return io_failure("remove", file.string(), errno);
    removed.push_back(file.string());
  }
  return "";
}

// A restart file LAMMPS wrote is whole when it ends with the magic string LAMMPS writes last
// (its final buffer can be lost on a full disk without a word) and holds, at the offset where
// it was written, the record this fix wrote into it. Returns "" or what is wrong.
inline std::string restart_file_whole(const std::string &path, long offset,
                                      const std::string &record)
{
  static const char MAGIC[] = "LammpS RestartT";    // with its NUL, as LAMMPS writes it
  FILE *fp = fopen(path.c_str(), "rb");
  if (!fp) return io_failure("read back", path, errno);
  std::string tail(sizeof MAGIC, '\0'), mine(record.size(), '\0');
  bool whole = fseek(fp, -(long) sizeof MAGIC, SEEK_END) == 0 &&
      fread(&tail[0], 1, tail.size(), fp) == tail.size() &&
      std::memcmp(tail.data(), MAGIC, sizeof MAGIC) == 0;
  whole = whole && fseek(fp, offset, SEEK_SET) == 0 &&
      fread(&mine[0], 1, mine.size(), fp) == mine.size() && mine == record;
  fclose(fp);
  return whole ? "" : "the restart file '" + path + "' is incomplete (the disk is full?)";
}

// The signals that end a run from outside (a Slurm time limit sends SIGTERM first): caught, the
// run stops at its next step boundary. SIGXFSZ is ignored meanwhile: past a file-size limit a
// write fails, an io_error, instead of the signal ending the run without a word.
class StopSignals {
 public:
  StopSignals()
  {
    caught() = 0;
    struct sigaction action {};
    action.sa_handler = &StopSignals::catch_signal;
    sigemptyset(&action.sa_mask);
    action.sa_flags = SA_RESTART;
    for (int k = 0; k < COUNT; k++) sigaction(NUMBERS[k], &action, &before[k]);
    struct sigaction ignore {};
    ignore.sa_handler = SIG_IGN;
    sigemptyset(&ignore.sa_mask);
    sigaction(SIGXFSZ, &ignore, &before[COUNT]);
  }
  StopSignals(const StopSignals &) = delete;
  StopSignals &operator=(const StopSignals &) = delete;
  // the handlers there were before
  ~StopSignals()
  {
    for (int k = 0; k < COUNT; k++) sigaction(NUMBERS[k], &before[k], nullptr);
    sigaction(SIGXFSZ, &before[COUNT], nullptr);
  }

  // the signal caught (0: none)
  static int signal() { return caught(); }
  static const char *name(int signal)
  {
    for (int k = 0; k < COUNT; k++)
      if (NUMBERS[k] == signal) return NAMES[k];
    return "a signal";
  }

 private:
  static constexpr int COUNT = 4;
  static constexpr int NUMBERS[COUNT] = {SIGTERM, SIGINT, SIGHUP, SIGUSR1};
  static constexpr const char *NAMES[COUNT] = {"SIGTERM", "SIGINT", "SIGHUP", "SIGUSR1"};
  struct sigaction before[COUNT + 1];

  static volatile std::sig_atomic_t &caught()
  {
    static volatile std::sig_atomic_t number = 0;
    return number;
  }
  // the first signal is kept; a second one too (mpirun forwards what the process group got)
  static void catch_signal(int signal)
  {
    if (caught() == 0) caught() = signal;
  }
};

}    // namespace Sawtooth

#endif
