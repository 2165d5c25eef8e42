#include "emdem/util/files.hpp"

#include <filesystem>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <iterator>

#include <fcntl.h>
#include <unistd.h>

#include "emdem/core/error.hpp"

namespace emdem {

void atomic_write(const std::string& path, const std::function<void(std::ostream&)>& fill) {
  const std::string tmp = path + ".tmp";
  {
    std::ofstream f(tmp, std::ios::binary | std::ios::trunc);
    if (!f) throw Error(path, "cannot write output file", "check that the output directory is writable");
    fill(f);
    f.flush();
    if (!f) throw Error(path, "write failed", "check free disk space");
  }
  if (std::rename(tmp.c_str(), path.c_str()) != 0)
    throw Error(path, std::string("cannot rename temporary file: ") + std::strerror(errno), "check permissions");
}

void atomic_write(const std::string& path, const std::string& content) {
  atomic_write(path, [&](std::ostream& f) { f.write(content.data(), static_cast<std::streamsize>(content.size())); });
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
  std::ifstream f(path, std::ios::binary);
  if (!f) return false;
  out.assign(std::istreambuf_iterator<char>(f), std::istreambuf_iterator<char>());
  return true;
}

void append_row(const std::string& path, const std::string& row) {
  const int fd = ::open(path.c_str(), O_WRONLY | O_APPEND);
  if (fd < 0) throw Error(path, "cannot append to the file", "check the output directory");
  const ssize_t n = ::write(fd, row.data(), row.size());
  ::close(fd);
  if (n != static_cast<ssize_t>(row.size())) throw Error(path, "short write", "check free disk space");
}

}  // namespace emdem
