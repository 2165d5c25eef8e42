// Fuzz target: a checkpoint restored as `emdem run --restart` does (the case rebuilt from its
// stored text, then the state read into the world and a stepper, then checked).
#include <zlib.h>

#include <cstring>
#include <vector>

#include "emdem/engine/stepper.hpp"
#include "emdem/io/output.hpp"
#include "fuzz_input.hpp"

namespace {

// Input that does not end in a trailer gets one (mark, length, CRC-32 of what comes before),
// so that mutations reach the state checks behind the checksum; input that keeps a trailer
// mark is read as it is, so the trailer checks are fuzzed too.
std::vector<std::uint8_t> with_trailer(const std::uint8_t* data, std::size_t size) {
  static const char mark[8] = {'E', 'M', 'D', 'E', 'M', 'E', 'N', 'D'};
  std::vector<std::uint8_t> out(data, data + size);
  if (size >= 20 && std::memcmp(data + size - 20, mark, 8) == 0) return out;
  const std::uint64_t length = size;
  const std::uint32_t crc = static_cast<std::uint32_t>(crc32(crc32(0L, Z_NULL, 0), data, static_cast<uInt>(size)));
  out.insert(out.end(), mark, mark + 8);
  out.insert(out.end(), reinterpret_cast<const std::uint8_t*>(&length), reinterpret_cast<const std::uint8_t*>(&length) + 8);
  out.insert(out.end(), reinterpret_cast<const std::uint8_t*>(&crc), reinterpret_cast<const std::uint8_t*>(&crc) + 4);
  return out;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::vector<std::uint8_t> bytes = with_trailer(data, size);
  const std::string path = emdem::fuzz::as_file(bytes.data(), bytes.size(), ".bin");
  return emdem::fuzz::read_or_refuse([&] {
    emdem::Case c = emdem::read_checkpoint_case(path);
    emdem::Stepper s(c.world);
    emdem::read_checkpoint_state(path, c, s);
  });
}
