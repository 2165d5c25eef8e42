#include "emdem/util/files.hpp"

#include <filesystem>

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <iterator>

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include "emdem/core/error.hpp"

namespace emdem {

void atomic_write(const std::string& path, const std::function<void(std::ostream&)>& fill) {
  const std::string tmp = path + ".tmp";
  bool written = false;
  {
    std::ofstream f(tmp, std::ios::binary | std::ios::trunc);
    if (!f) throw Error(path, "cannot write output file", "check that the output directory is writable");
    try {
      fill(f);
    } catch (...) {
      f.close();
      std::remove(tmp.c_str());
      throw;
    }
    f.flush();
    f.close();
    written = !f.fail();
  }
  if (!written) {  // a full disk (or a file size limit): the old file stays, the partial one goes
    std::remove(tmp.c_str());
    throw Error(path, "write failed; the previous version of the file is kept", "check free disk space");
  }
  if (std::rename(tmp.c_str(), path.c_str()) != 0) {
    const std::string why = std::strerror(errno);
    std::remove(tmp.c_str());
    throw Error(path, "cannot rename temporary file: " + why, "check permissions");
  }
}

void atomic_write(const std::string& path, const std::string& content) {
  atomic_write(path, [&](std::ostream& f) { f.write(content.data(), static_cast<std::streamsize>(content.size())); });
}

void atomic_link(const std::string& target, const std::string& path) {
  const std::string tmp = path + ".tmp";
  std::error_code ec;
  std::filesystem::remove(tmp, ec);
  std::filesystem::create_hard_link(target, tmp, ec);
  if (ec) std::filesystem::copy_file(target, tmp, std::filesystem::copy_options::overwrite_existing);
  std::filesystem::rename(tmp, path);
}

std::ifstream open_input(const std::string& path, const std::string& what, const std::string& fix,
                         std::ios::openmode mode) {
  std::error_code ec;
  if (std::filesystem::exists(path, ec) && !std::filesystem::is_regular_file(path, ec))
    throw Error(path, what + ": not a regular file (a folder, a pipe or a device)", fix);
  std::ifstream f(path, mode);
  if (!f) throw Error(path, what, fix);
  return f;
}

bool read_file(const std::string& path, std::string& out) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) return false;
  std::ifstream f(path, std::ios::binary | std::ios::ate);
  if (!f) return false;
  // one read of the whole file (a checkpoint is tens of MB; a character at a time is slow)
  const std::streamoff size = f.tellg();
  if (size < 0) return false;
  out.resize(static_cast<std::size_t>(size));
  f.seekg(0);
  if (size > 0 && !f.read(out.data(), size)) return false;
  return true;
}

void append_row(const std::string& path, const std::string& row) {
  const int fd = ::open(path.c_str(), O_WRONLY | O_APPEND);
  if (fd < 0) throw Error(path, "cannot append to the file", "check the output directory");
  const off_t before = ::lseek(fd, 0, SEEK_END);
  std::size_t done = 0;
  int err = 0;
  while (done < row.size()) {
    const ssize_t n = ::write(fd, row.data() + done, row.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) {
      err = n < 0 ? errno : ENOSPC;
      break;
    }
    done += static_cast<std::size_t>(n);
  }
  // a row is whole or absent: what a full disk let through is cut off again
  if (done < row.size() && before >= 0 && ::ftruncate(fd, before) != 0) err = errno;
  ::close(fd);
  if (done < row.size())
    throw Error(path, std::string("cannot append a row (") + std::strerror(err) + "); the rows before it are kept",
                "free disk space, then restart from the last checkpoint");
}

namespace {
std::string lock_path(const std::string& dir) { return (std::filesystem::path(dir) / ".emdem-lock").string(); }

// The process id written in an open lock file (0 when it holds none).
long pid_in(int fd) {
  char buf[32] = {};
  const ssize_t n = pread(fd, buf, sizeof buf - 1, 0);
  return n > 0 ? std::strtol(buf, nullptr, 10) : 0;
}
}  // namespace

FolderLock::FolderLock(const std::string& dir) {
  const std::string path = lock_path(dir);
  fd_ = open(path.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
  if (fd_ < 0) throw Error(path, std::string("cannot open the folder's lock file: ") + std::strerror(errno),
                           "check that the output directory is writable");
  if (flock(fd_, LOCK_EX | LOCK_NB) != 0) {
    const long pid = pid_in(fd_);
    close(fd_);
    fd_ = -1;
    const std::string who = pid > 0 ? " (pid " + std::to_string(pid) + ")" : "";
    throw Error(dir, "another emdem process" + who + " writes this folder",
                "wait for it to end, or give this run another folder (--out)");
  }
  const std::string pid = std::to_string(static_cast<long>(getpid())) + "\n";
  // the claim holds without the id written too; only a second process's message then lacks it
  [[maybe_unused]] const int cut = ftruncate(fd_, 0);
  [[maybe_unused]] const ssize_t put = pwrite(fd_, pid.data(), pid.size(), 0);
}

FolderLock::~FolderLock() {
  if (fd_ >= 0) close(fd_);  // closing the file drops the flock
}

long FolderLock::holder(const std::string& dir) {
  const int fd = open(lock_path(dir).c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) return 0;
  long pid = 0;
  if (flock(fd, LOCK_EX | LOCK_NB) != 0) pid = std::max(pid_in(fd), 1L);
  close(fd);  // drops the claim if this test took it
  return pid;
}

}  // namespace emdem
