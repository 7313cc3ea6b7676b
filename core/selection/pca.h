#pragma once
// Principal Component Analysis of the marker features: the first step of PFA (Cohen et al.
// 2002; Lu et al. 2007). Each face marker gives three features (x, y, z displacement).
#include <Eigen/Core>

namespace markerlab {

struct PcaResult {
  Eigen::VectorXd eigenvalues;   // all of them, descending
  Eigen::MatrixXd components;    // features x q: the first q eigenvectors, one row per feature
  int q = 0;                     // the fewest components that explain >= the variance asked for
  double explainedVariance = 0;  // fraction explained by those q
};

// samples: frames x features (complete frames only). Centred on the feature means; the
// covariance's eigenvectors are sign-normalised (largest |entry| positive) so the result is
// the same whatever the eigen solver's internal choices.
PcaResult principalComponents(const Eigen::MatrixXd& samples, double variance);

// The same from the singular value decomposition of the centred samples, never forming the
// features x features covariance: for more features than frames (a designed layout's thousand
// candidate sites on a few hundred simulated frames), where the covariance's eigen
// decomposition would cost features^3. The eigenvalues past the frames' rank are 0.
PcaResult principalComponentsOfFewFrames(const Eigen::MatrixXd& samples, double variance);

// The q of a spectrum (descending): exposed for tests.
int componentsForVariance(const Eigen::VectorXd& eigenvaluesDescending, double variance);

}  // namespace markerlab
