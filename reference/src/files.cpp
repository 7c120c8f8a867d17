// SPDX-License-Identifier: GPL-2.0-or-later
// Copyright (C) 2026 the sawtooth authors; see LICENSE
// The ground floor of the run's files: atomic replacement, files of whole records, the output
// directory's lock, with I/O errors that name the file.
#include "sawtooth_ref/files.h"

#include <algorithm>
#include <cerrno>
#include <cstdarg>
#include <cstdio>
#include <cstring>
#include <fcntl.h>
#include <filesystem>
#include <sstream>
#include <sys/file.h>
#include <system_error>
#include <unistd.h>

namespace sawtooth_ref {

namespace {

// write(2) until all is written; false (errno set) on the first failure.
bool writeAll(int fd, const char *data, std::size_t size)
{
  while (size > 0) {
    const ssize_t n = ::write(fd, data, size);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) {
      if (n == 0) errno = EIO;
      return false;
    }
    data += n;
    size -= static_cast<std::size_t>(n);
  }
  return true;
}

bool samePath(const std::string &a, const std::string &b)
{
  std::error_code ec;
  return std::filesystem::equivalent(a, b, ec);
}

bool matches(const std::string &file, const std::string &name)
{
  if (!name.empty() && name.back() == '*')
    return file.compare(0, name.size() - 1, name, 0, name.size() - 1) == 0;
  return file == name;
}

} // namespace

IoError::IoError(const std::string &what, const std::string &path, int error)
    : RunStop("io_error", "cannot " + what + " '" + path + "': " + std::strerror(error),
              fileErrorStatus)
{
}

void writeFileAtomically(const std::string &path, const std::string &content)
{
  const std::string temporary = path + ".tmp";
  const int fd = ::open(temporary.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) throw IoError("create", temporary, errno);
  const auto fail = [&](const char *what, bool open) {
    const int error = errno;
    if (open) ::close(fd);
    ::unlink(temporary.c_str());
    throw IoError(what, path, error);
  };
  if (!writeAll(fd, content.data(), content.size())) fail("write", true);
  if (::fsync(fd) != 0) fail("sync", true);
  if (::close(fd) != 0) fail("write", false);
  if (std::rename(temporary.c_str(), path.c_str()) != 0) fail("rename a temporary file to", false);
}

std::string formatText(const char *format, ...)
{
  char buffer[512];
  va_list args;
  va_start(args, format);
  std::vsnprintf(buffer, sizeof buffer, format, args);
  va_end(args);
  return buffer;
}

RecordFile::RecordFile(const std::string &path, const std::string &header)
    : fd_(::open(path.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644)), path_(path)
{
  if (fd_ < 0) throw IoError("create", path, errno);
  write(header);
}

RecordFile::~RecordFile()
{
  if (fd_ >= 0) ::close(fd_);
}

void RecordFile::write(const std::string &record)
{
  if (!writeAll(fd_, record.data(), record.size())) {
    const int error = errno;
    // back to the last whole record (shrinking a file works on a full disk too)
    if (::ftruncate(fd_, length_) == 0) ::lseek(fd_, length_, SEEK_SET);
    throw IoError("write", path_, error);
  }
  length_ += static_cast<long long>(record.size());
}

void RecordFile::close()
{
  const int fd = fd_;
  fd_ = -1;
  if (::fsync(fd) != 0) {
    const int error = errno;
    ::close(fd);
    throw IoError("sync", path_, error);
  }
  if (::close(fd) != 0) throw IoError("write", path_, errno);
}

std::string hostName()
{
  char name[256] = "";
  if (gethostname(name, sizeof name - 1) != 0) return "unknown";
  return name;
}

DirectoryLock::DirectoryLock(const std::string &dir)
{
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) throw IoError("create the directory", dir, ec.value());
  const std::string path = (std::filesystem::path(dir) / ".lock").string();
  // no O_TRUNC: what the holder wrote stays for a second run to read
  fd_ = ::open(path.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
  if (fd_ < 0) throw IoError("create", path, errno);
  if (::flock(fd_, LOCK_EX | LOCK_NB) != 0) {
    const int error = errno;
    char text[320] = "";
    const ssize_t n = ::pread(fd_, text, sizeof text - 1, 0);
    ::close(fd_);
    if (error != EWOULDBLOCK) throw IoError("lock", path, error);
    std::istringstream holder(std::string(text, n > 0 ? static_cast<std::size_t>(n) : 0));
    std::string pid = "unknown", host = "unknown";
    holder >> pid >> host;
    throw RunStop("busy",
                  "another run (pid " + pid + " on host " + host + ") is writing into " + dir,
                  busyStatus);
  }
  const std::string me = std::to_string(getpid()) + " " + hostName() + "\n";
  if (::ftruncate(fd_, 0) != 0 ||
      ::pwrite(fd_, me.data(), me.size(), 0) != static_cast<ssize_t>(me.size())) {
    const int error = errno;
    ::close(fd_);
    throw IoError("write", path, error);
  }
}

DirectoryLock::~DirectoryLock()
{
  ::close(fd_);
}

std::vector<std::string> removeFiles(const std::string &dir, const std::vector<std::string> &names,
                                     const std::vector<std::string> &paths,
                                     const std::vector<std::string> &keep)
{
  const auto kept = [&](const std::string &file) {
    return std::any_of(keep.begin(), keep.end(),
                       [&](const std::string &k) { return samePath(file, k); });
  };
  std::vector<std::string> candidates;
  std::error_code ec;
  for (const auto &entry : std::filesystem::directory_iterator(dir, ec)) {
    const std::string file = entry.path().filename().string();
    if (entry.is_directory(ec)) continue;
    if (std::any_of(names.begin(), names.end(),
                    [&](const std::string &name) { return matches(file, name); }))
      candidates.push_back(entry.path().string());
  }
  std::sort(candidates.begin(), candidates.end());
  for (const std::string &path : paths)
    if (!path.empty() && std::filesystem::is_regular_file(path, ec) &&
        std::none_of(candidates.begin(), candidates.end(),
                     [&](const std::string &c) { return samePath(c, path); }))
      candidates.push_back(path);
  std::vector<std::string> removed;
  for (const std::string &file : candidates) {
    if (kept(file)) continue;
    if (::unlink(file.c_str()) != 0) throw IoError("remove", file, errno);
    removed.push_back(file);
  }
  return removed;
}

} // namespace sawtooth_ref
