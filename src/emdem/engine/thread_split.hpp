// Contiguous ranges of [0, units) for each of nt threads, moved towards equal measured times:
// the cores of a shared machine differ in speed, and units (chunks, particles) in cost. Only
// which thread computes what depends on it, never a result.
#pragma once
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <vector>

namespace emdem {

class ThreadSplit {
 public:
  // Call before each parallel pass: equal ranges when `units` or `nt` changed, otherwise
  // every 16th call each boundary moves halfway to where the threads' measured speeds would
  // make them finish together.
  void prepare(std::size_t units, std::size_t nt) {
    if (at_.size() != nt + 1 || units_ != units) {
      units_ = units;
      at_.resize(nt + 1);
      for (std::size_t t = 0; t <= nt; ++t) at_[t] = units * t / nt;
      time_.assign(nt, 0.0);
      calls_ = 0;
      return;
    }
    if (++calls_ < 16) return;
    // speeds (units per second) in place of the times: no allocation on the stepping path
    double total = 0;
    for (std::size_t t = 0; t < nt; ++t) {
      time_[t] = (static_cast<double>(at_[t + 1] - at_[t]) + 0.5) / std::max(time_[t], 1e-9);
      total += time_[t];
    }
    // every thread keeps at least one unit when there are enough
    const std::size_t keep = units >= nt ? 1 : 0;
    double to = 0;
    for (std::size_t t = 1; t < nt; ++t) {
      to += static_cast<double>(units) * time_[t - 1] / total;
      const double moved = 0.5 * (static_cast<double>(at_[t]) + to);
      at_[t] = std::clamp<std::size_t>(static_cast<std::size_t>(std::lround(moved)), at_[t - 1] + keep,
                                       units - keep * (nt - t));
    }
    time_.assign(nt, 0.0);
    calls_ = 0;
  }
  std::size_t begin(std::size_t t) const { return at_[t]; }
  std::size_t end(std::size_t t) const { return at_[t + 1]; }
  void add(std::size_t t, double seconds) { time_[t] += seconds; }  // from thread t only

 private:
  std::vector<std::size_t> at_;
  std::vector<double> time_;
  std::size_t units_ = 0;
  int calls_ = 0;
};

}  // namespace emdem
