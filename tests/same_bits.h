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
  // An empty matrix may have no buffer, and memcmp must not be given a null pointer.
  return a.rows() == b.rows() && a.cols() == b.cols() &&
         (a.size() == 0 || std::memcmp(a.data(), b.data(), sizeof(*a.data()) * a.size()) == 0);
}

}  // namespace markerlab::test
