// Fuzz target: a LAMMPS data file (atom_style sphere).
#include "emdem/util/particle_files.hpp"
#include "fuzz_input.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string path = emdem::fuzz::as_file(data, size, ".data");
  return emdem::fuzz::read_or_refuse([&] { emdem::read_lammps_data(path); });
}
