#pragma once
// Bit-for-bit equality of doubles and Eigen matrices of any scalar (NaN equal to the same NaN, 0
// and -0 told apart): what "results never change" means in the tests of an optimisation.
#include <cstring>

namespace markerlab::test {

inline bool sameBits(double a, double b) {
  return std::memcmp(&a, &b, sizeof a) == 0;
}

template <typename A, typename B>
bool sameBits(const A& a, const B& b) {
  return a.rows() == b.rows() && a.cols() == b.cols() &&
         std::memcmp(a.data(), b.data(), sizeof(*a.data()) * a.size()) == 0;
}

}  // namespace markerlab::test
