// Memory checks before large work: an estimate of what a request needs against what the
// machine has free, so that an impossible insert or cluster fill is refused at once instead
// of growing until the allocation fails.
#pragma once
#include <cstdint>
#include <string>

namespace emdem {

// Bytes a run holds per particle at most (particle arrays, neighbour list, contact records),
// and per bonded fragment (the same plus its bonds): generous bounds of what the runs in
// bench/RESULTS.md measure, so that an estimate errs on the safe side.
constexpr double kBytesPerParticle = 1500, kBytesPerFragment = 2500;

// The memory the machine can give now (MemAvailable of /proc/meminfo, lowered to a cgroup's
// limit where one is set, and to the environment's EMDEM_MEMORY_LIMIT, e.g. "4G" or "500M", on
// a machine shared with other jobs), bytes; 0 when it cannot be read.
std::uint64_t available_memory();

// Throws an Error at `where` when `bytes` exceed the memory available: "`what` needs about X
// GB, this machine has Y GB free", with `fix`.
void check_memory(const std::string& where, const std::string& what, double bytes, const std::string& fix);

}  // namespace emdem
