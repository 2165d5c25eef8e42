// Fuzz target: an STL file (ASCII or binary), and the closedness check a grain template makes.
#include "emdem/geometry/stl.hpp"
#include "fuzz_input.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string path = emdem::fuzz::as_file(data, size, ".stl");
  return emdem::fuzz::read_or_refuse([&] {
    emdem::Mesh m = emdem::read_stl(path);
    emdem::Vec3 lo, hi;
    m.bounds(lo, hi);
    m.require_closed(path);
  });
}
