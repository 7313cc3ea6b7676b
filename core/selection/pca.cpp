#include "core/selection/pca.h"

#include <Eigen/Eigenvalues>
#include <Eigen/SVD>
#include <algorithm>

#include "core/util/error.h"

namespace markerlab {

int componentsForVariance(const Eigen::VectorXd& eigenvalues, double variance) {
  const double total = eigenvalues.cwiseMax(0.0).sum();
  if (!(total > 0.0)) return 1;
  double cumulative = 0.0;
  for (int i = 0; i < eigenvalues.size(); ++i) {
    cumulative += std::max(0.0, eigenvalues[i]);
    // A relative slack of 1e-12 keeps a spectrum that meets the threshold exactly from
    // needing one more component through round-off.
    if (cumulative >= variance * total * (1.0 - 1e-12)) return i + 1;
  }
  return static_cast<int>(eigenvalues.size());
}

namespace {

void checkPcaInput(Eigen::Index frames, double variance) {
  if (frames < 2) throw InputError("PCA needs at least 2 complete frames");
  if (!(variance > 0.0 && variance <= 1.0))
    throw InputError("variance must be in (0, 1], got " + std::to_string(variance));
}

PcaResult fromCovariance(const Eigen::MatrixXd& covariance, double variance);

// Largest |entry| positive: the same sign whatever the decomposition chose.
Eigen::VectorXd signNormalised(Eigen::VectorXd v) {
  Eigen::Index largest = 0;
  v.cwiseAbs().maxCoeff(&largest);
  if (v[largest] < 0) v = -v;
  return v;
}

double explained(const Eigen::VectorXd& eigenvalues, int q) {
  const double total = eigenvalues.cwiseMax(0.0).sum();
  return total > 0 ? eigenvalues.head(q).cwiseMax(0.0).sum() / total : 1.0;
}

}  // namespace

Eigen::Index pcaBlockFrames(Eigen::Index features) {
  return std::max<Eigen::Index>(4096,
                                (Eigen::Index{1} << 23) / std::max<Eigen::Index>(1, features));
}

PcaResult principalComponents(const Eigen::MatrixXd& samples, double variance) {
  checkPcaInput(samples.rows(), variance);
  const Eigen::MatrixXd centred = samples.rowwise() - samples.colwise().mean();
  return fromCovariance((centred.transpose() * centred) / static_cast<double>(samples.rows() - 1),
                        variance);
}

PcaResult principalComponentsOfFrames(Eigen::Index frames, Eigen::Index features, double variance,
                                      const CopyFrames& copy, Eigen::Index blockFrames) {
  checkPcaInput(frames, variance);
  const Eigen::Index block = blockFrames > 0 ? blockFrames : pcaBlockFrames(features);
  Eigen::MatrixXd part;
  if (frames <= block) {
    copy(0, frames, part);
    return principalComponents(part, variance);
  }
  Eigen::RowVectorXd sum = Eigen::RowVectorXd::Zero(features);
  for (Eigen::Index r = 0; r < frames; r += block) {
    copy(r, std::min(block, frames - r), part);
    sum += part.colwise().sum();
  }
  const Eigen::RowVectorXd mean = sum / static_cast<double>(frames);
  Eigen::MatrixXd covariance = Eigen::MatrixXd::Zero(features, features);
  for (Eigen::Index r = 0; r < frames; r += block) {
    copy(r, std::min(block, frames - r), part);
    part.rowwise() -= mean;
    covariance.noalias() += part.transpose() * part;
  }
  return fromCovariance(covariance / static_cast<double>(frames - 1), variance);
}

PcaResult principalComponents(
    const Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>& samples,
    double variance, Eigen::Index blockFrames) {
  const Eigen::Index features = samples.cols();
  return principalComponentsOfFrames(
      samples.rows(), features, variance,
      [&](Eigen::Index r, Eigen::Index n, Eigen::MatrixXd& part) {
        part = samples.middleRows(r, n);
      },
      blockFrames);
}

namespace {

PcaResult fromCovariance(const Eigen::MatrixXd& covariance, double variance) {
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eigen(covariance);
  if (eigen.info() != Eigen::Success) throw Error("PCA: eigen decomposition failed");
  const int n = static_cast<int>(covariance.rows());
  PcaResult out;
  out.eigenvalues = eigen.eigenvalues().reverse();
  out.q = componentsForVariance(out.eigenvalues, variance);
  out.components.resize(n, out.q);
  for (int j = 0; j < out.q; ++j)
    out.components.col(j) = signNormalised(eigen.eigenvectors().col(n - 1 - j));
  out.explainedVariance = explained(out.eigenvalues, out.q);
  return out;
}

}  // namespace

PcaResult principalComponentsOfFewFrames(const Eigen::MatrixXd& samples, double variance) {
  checkPcaInput(samples.rows(), variance);
  const Eigen::MatrixXd centred = samples.rowwise() - samples.colwise().mean();
  // centred = U S V^T: the covariance is V S^2 V^T / (frames - 1). Jacobi rather than
  // divide and conquer: as fast for a few hundred frames, and a sixth of BDCSVD's compile time
  // (60 s in Release, 180 s under the sanitizers, for this one file).
  const Eigen::JacobiSVD<Eigen::MatrixXd> svd(centred, Eigen::ComputeThinV);
  const Eigen::VectorXd s = svd.singularValues();  // descending
  PcaResult out;
  out.eigenvalues = Eigen::VectorXd::Zero(samples.cols());
  out.eigenvalues.head(s.size()) = s.array().square() / static_cast<double>(samples.rows() - 1);
  out.q = std::min(componentsForVariance(out.eigenvalues, variance), static_cast<int>(s.size()));
  out.components.resize(samples.cols(), out.q);
  for (int j = 0; j < out.q; ++j) out.components.col(j) = signNormalised(svd.matrixV().col(j));
  out.explainedVariance = explained(out.eigenvalues, out.q);
  return out;
}

}  // namespace markerlab
