// What every fuzz target shares: the fuzzer's bytes as a file a reader can open (the readers
// take paths, as the CLI gives them), and the rule that only emdem::Error may escape a reader.
#pragma once
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

#include "emdem/core/error.hpp"

namespace emdem::fuzz {

// A file of this process (under /dev/shm when it exists: no disk traffic) holding the bytes,
// named with `extension` because some readers choose the format by it.
inline std::string as_file(const std::uint8_t* data, std::size_t size, const std::string& extension) {
  static const std::filesystem::path dir = [] {
    std::filesystem::path d = std::filesystem::exists("/dev/shm") ? "/dev/shm" : std::filesystem::temp_directory_path();
    d /= "emdem-fuzz-" + std::to_string(::getpid());
    std::filesystem::create_directories(d);
    return d;
  }();
  const std::string path = (dir / ("input" + extension)).string();
  std::ofstream(path, std::ios::binary | std::ios::trunc).write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
  return path;
}

// Runs one read: a refusal (emdem::Error, the one-line message the CLI prints) is a correct
// answer to bad bytes; any other exception, a crash, a hang or a sanitizer report is a finding.
template <class F>
int read_or_refuse(F&& read) {
  try {
    read();
  } catch (const emdem::Error&) {
  }
  return 0;
}

}  // namespace emdem::fuzz

// libFuzzer calls this once before the first input. A case (or a checkpoint's case) may ask
// for any amount of work within the machine's memory (a grain of millions of fragments is a
// valid input that takes minutes); a small memory budget keeps each input to the reading and
// checking, where the bugs are sought. The corpus replay (replay.cpp) calls it too.
extern "C" int LLVMFuzzerInitialize(int*, char***) {
  setenv("EMDEM_MEMORY_LIMIT", "16M", 1);
  return 0;
}
