#pragma once
// Runs body(i) for i in [begin, end) on up to `threads` threads. Each index is handled by
// exactly one call and results are written by index, so the outcome never depends on the
// thread count. threads <= 0 means all hardware threads.
#include <functional>

namespace markerlab {

int resolveThreadCount(int threads);

// The first exception thrown by any body is rethrown on the calling thread once all
// workers have stopped; remaining indices are skipped after it.
void parallelFor(int begin, int end, int threads, const std::function<void(int)>& body);

}  // namespace markerlab
