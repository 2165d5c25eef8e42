// Fuzz target: a fragment size distribution CSV, and the expected sphere count a pack
// checks against the machine's memory before it draws anything.
#include "emdem/pack/psd.hpp"
#include "fuzz_input.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string path = emdem::fuzz::as_file(data, size, ".csv");
  return emdem::fuzz::read_or_refuse([&] {
    const emdem::Psd psd = emdem::read_psd_csv(path);
    emdem::expected_count(psd, 1e-9);
  });
}
