#pragma once
// Principal Component Analysis of the marker features: the first step of PFA (Cohen et al.
// 2002; Lu et al. 2007). Each face marker gives three features (x, y, z displacement).
#include <Eigen/Core>
#include <functional>
#include <vector>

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
// The same from frames stored row by row (the analysis's frame matrices). Up to
// pcaBlockFrames(features) frames, the same numbers as from a column-major copy; beyond, the
// covariance is summed over blocks of that many centred frames, so that PCA holds one block
// (64 MiB) besides the samples instead of two frames x features copies (1.6 GB each for a
// 1M-frame take of 66 face markers). blockFrames > 0 sets the block (tests).
PcaResult principalComponents(
    const Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>& samples,
    double variance, Eigen::Index blockFrames = 0);

// The same from frames that `copy(first, count, block)` writes, frames as rows, into a
// column-major block it sizes: frames first .. first + count - 1 of the `frames`. For frames
// that are not one matrix (the analysis's gap-filled samples, read in place from the
// stabilised takes); the same numbers as from a matrix of them.
using CopyFrames =
    std::function<void(Eigen::Index first, Eigen::Index count, Eigen::MatrixXd& block)>;
PcaResult principalComponentsOfFrames(Eigen::Index frames, Eigen::Index features, double variance,
                                      const CopyFrames& copy, Eigen::Index blockFrames = 0);

// Frames per block of the covariance: 2^23 values (64 MiB), at least 4096 frames.
Eigen::Index pcaBlockFrames(Eigen::Index features);

// The same from the singular value decomposition of the centred samples, never forming the
// features x features covariance: for more features than frames (a designed layout's thousand
// candidate sites on a few hundred simulated frames), where the covariance's eigen
// decomposition would cost features^3. The eigenvalues past the frames' rank are 0.
PcaResult principalComponentsOfFewFrames(const Eigen::MatrixXd& samples, double variance);

// The q of a spectrum (descending): exposed for tests.
int componentsForVariance(const Eigen::VectorXd& eigenvaluesDescending, double variance);

}  // namespace markerlab
