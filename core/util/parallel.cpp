#include "core/util/parallel.h"

#include <algorithm>
#include <atomic>
#include <exception>
#include <mutex>
#include <thread>
#include <vector>

namespace markerlab {

int resolveThreadCount(int threads) {
  if (threads > 0) return threads;
  return std::max(1, static_cast<int>(std::thread::hardware_concurrency()));
}

void parallelFor(int begin, int end, int threads, const std::function<void(int)>& body) {
  if (end <= begin) return;
  const int workers = std::min(resolveThreadCount(threads), end - begin);
  if (workers == 1) {
    for (int i = begin; i < end; ++i) body(i);
    return;
  }
  // Dynamic hand-out of indices: balances restarts of unequal cost; determinism comes from
  // writing results by index, not from the schedule.
  std::atomic<int> next{begin};
  std::atomic<bool> failed{false};
  // The exception of the lowest index wins, so the message does not depend on the schedule.
  std::exception_ptr error;
  int errorIndex = end;
  std::mutex errorMutex;
  auto work = [&] {
    for (;;) {
      if (failed.load(std::memory_order_relaxed)) return;
      const int i = next.fetch_add(1, std::memory_order_relaxed);
      if (i >= end) return;
      try {
        body(i);
      } catch (...) {
        std::lock_guard lock(errorMutex);
        if (i < errorIndex) error = std::current_exception(), errorIndex = i;
        failed.store(true, std::memory_order_relaxed);
      }
    }
  };
  std::vector<std::thread> pool;
  pool.reserve(workers - 1);
  try {
    for (int t = 1; t < workers; ++t) pool.emplace_back(work);
  } catch (...) {
    // No more threads to be had: the ones running and this one finish the work.
  }
  work();
  for (auto& t : pool) t.join();
  if (error) std::rethrow_exception(error);
}

}  // namespace markerlab
