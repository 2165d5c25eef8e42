// A barrier for the threads of one OpenMP team that spins instead of sleeping: libgomp's
// barrier makes a futex system call at every release, several times the cost of spinning at
// the thousands of barriers a second the stepper meets (bench/RESULTS.md).
// After a few thousand spins a waiting thread yields its core, so more threads than cores
// still make progress.
#pragma once
#include <atomic>
#include <thread>

namespace emdem {

class SpinBarrier {
 public:
  // Called by each of the n threads; returns when all n have called it.
  void wait(int n) {
    if (n <= 1) return;
    const unsigned g = gen_.load(std::memory_order_relaxed);
    if (count_.fetch_add(1, std::memory_order_acq_rel) == n - 1) {
      count_.store(0, std::memory_order_relaxed);
      gen_.store(g + 1, std::memory_order_release);
      return;
    }
    for (int spins = 0; gen_.load(std::memory_order_acquire) == g; ++spins) {
      if (spins < 4096)
        pause();
      else
        std::this_thread::yield();
    }
  }

 private:
  static void pause() {
#if defined(__x86_64__) || defined(__i386__)
    __builtin_ia32_pause();
#endif
  }
  alignas(64) std::atomic<int> count_{0};
  alignas(64) std::atomic<unsigned> gen_{0};
};

}  // namespace emdem
