// Fuzz target: a case file, read, validated and built into its world as `emdem check` does
// (files it names are looked up beside the shipped cases, so the seed corpus can use them).
#include <cstdlib>

#include "emdem/io/case.hpp"
#include "fuzz_input.hpp"

// A case may ask for any amount of work within the machine's memory (a Voro-Pack of millions
// of fragments is a valid input that takes minutes); a small memory budget keeps each input
// to the reading and checking, where the bugs are sought.
extern "C" int LLVMFuzzerInitialize(int*, char***) {
  setenv("EMDEM_MEMORY_LIMIT", "16M", 1);
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  return emdem::fuzz::read_or_refuse([&] { emdem::parse_case(text, EMDEM_SOURCE_DIR "/cases/fuzz.toml"); });
}
