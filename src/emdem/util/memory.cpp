#include "emdem/util/memory.hpp"

#include <cstdlib>
#include <fstream>
#include <sstream>

#include <fmt/format.h>

#include "emdem/core/error.hpp"

namespace emdem {

std::uint64_t available_memory() {
  std::uint64_t avail = 0;
  std::ifstream mi("/proc/meminfo");
  std::string key;
  std::uint64_t kb = 0;
  std::string unit;
  while (mi >> key >> kb >> unit)
    if (key == "MemAvailable:") {
      avail = kb * 1024;
      break;
    }
  std::ifstream cg("/sys/fs/cgroup/memory.max");  // cgroup v2: a number, or "max"
  std::string limit;
  if (cg >> limit && limit != "max") {
    std::istringstream in(limit);
    std::uint64_t l = 0;
    if (in >> l && l > 0 && (avail == 0 || l < avail)) avail = l;
  }
  if (const char* env = std::getenv("EMDEM_MEMORY_LIMIT")) {  // e.g. "4G", "500M", a number of bytes
    char* end = nullptr;
    double l = std::strtod(env, &end);
    if (end && (*end == 'G' || *end == 'g')) l *= 1e9;
    if (end && (*end == 'M' || *end == 'm')) l *= 1e6;
    if (l >= 1 && l < 1.8e19 && (avail == 0 || l < static_cast<double>(avail))) avail = static_cast<std::uint64_t>(l);
  }
  return avail;
}

void check_memory(const std::string& where, const std::string& what, double bytes, const std::string& fix) {
  const std::uint64_t avail = available_memory();
  if (avail == 0 || !(bytes > static_cast<double>(avail))) return;
  throw Error(where, fmt::format("{} needs about {:.3g} GB, and this machine has {:.3g} GB free", what, bytes / 1e9,
                                 static_cast<double>(avail) / 1e9),
              fix);
}

}  // namespace emdem
