// Fuzz target: a case file, read, validated and built into its world as `emdem check` does
// (files it names are looked up beside the shipped cases, so the seed corpus can use them).
#include "emdem/io/case.hpp"
#include "fuzz_input.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  return emdem::fuzz::read_or_refuse([&] { emdem::parse_case(text, EMDEM_SOURCE_DIR "/cases/fuzz.toml"); });
}
