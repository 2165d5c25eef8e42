// Fuzz target: a particle CSV file (x, y, z, radius[, material]) in mm.
#include "emdem/util/particle_files.hpp"
#include "fuzz_input.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string path = emdem::fuzz::as_file(data, size, ".csv");
  return emdem::fuzz::read_or_refuse([&] { emdem::read_particle_csv(path, 1e-3); });
}
