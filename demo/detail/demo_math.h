#pragma once
// Small functions that the head, its shapes, its motion and the performance share.
#include <Eigen/Core>
#include <algorithm>
#include <cmath>

namespace markerlab::demo {

inline double smoothstep(double t) {
  t = std::clamp(t, 0.0, 1.0);
  return t * t * (3.0 - 2.0 * t);
}

// Compact support instead of a Gaussian: exactly zero beyond the radius, so that whatever a
// shape does not reach (the skull, where the head markers sit) stays rigid to the last bit.
inline double falloff(double distanceSquared, double radius) {
  const double q = 1.0 - distanceSquared / (radius * radius);
  return q > 0.0 ? q * q * q : 0.0;
}

inline double bump(double a, double b) {
  return falloff(a * a + b * b, 1.0);
}

// The rotation by |r| radians about r (Rodrigues' formula).
inline Eigen::Matrix3d rotationFromVector(const Eigen::Vector3d& r) {
  const double angle = r.norm();
  Eigen::Matrix3d k;
  k << 0.0, -r.z(), r.y(), r.z(), 0.0, -r.x(), -r.y(), r.x(), 0.0;
  if (angle < 1e-12) return Eigen::Matrix3d::Identity() + k;
  k /= angle;
  return Eigen::Matrix3d::Identity() + std::sin(angle) * k + (1.0 - std::cos(angle)) * (k * k);
}

}  // namespace markerlab::demo
