#pragma once
// The machine a benchmark ran on, printed with every table of timings: figures from two
// machines (or two SIMD paths) are not comparable, and a table must say which it is.
#include <string>

namespace markerlab {

// The CPU's model name as /proc/cpuinfo gives it ("unknown CPU" where it says none).
std::string cpuModel();

// "cpu <model>, simd <path>, <n> threads of <m> hardware threads": `threads` as the options
// give it (<= 0: all hardware threads).
std::string describeMachine(int threads);

}  // namespace markerlab
