#include "core/evaluation/evaluation.h"

#include <Eigen/QR>
#include <cmath>
#include <limits>

#include "core/util/error.h"

namespace markerlab {

static double meanSquaredDifference(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b) {
  if (a.rows() != b.rows() || a.cols() != b.cols())
    throw Error("weights of different sizes compared");
  double sum = 0.0;
  long count = 0;
  for (int i = 0; i < a.rows(); ++i)
    for (int j = 0; j < a.cols(); ++j) {
      const double d = a(i, j) - b(i, j);
      if (std::isfinite(d)) sum += d * d, ++count;
    }
  return count ? sum / count : std::numeric_limits<double>::quiet_NaN();
}

double weightMse(const Eigen::MatrixXd& weights, const Eigen::MatrixXd& reference) {
  return meanSquaredDifference(weights, reference);
}

double weightRmse(const Eigen::MatrixXd& weights, const Eigen::MatrixXd& truth) {
  return std::sqrt(meanSquaredDifference(weights, truth));
}

double reconstructionErrorMm(const FrameMatrix& face, const std::vector<int>& selectedMarkers) {
  const int frames = static_cast<int>(face.rows());
  const int trainFrames = frames / 2;
  const int testFrames = frames - trainFrames;
  const int inputs = 1 + 3 * static_cast<int>(selectedMarkers.size());
  // Fewer training frames than inputs: the map is not determined, so neither is the error.
  if (trainFrames < inputs || testFrames < 1) return std::numeric_limits<double>::quiet_NaN();
  auto design = [&](int first, int count) {
    Eigen::MatrixXd x(count, inputs);
    x.col(0).setOnes();
    for (std::size_t s = 0; s < selectedMarkers.size(); ++s)
      x.middleCols(1 + 3 * static_cast<int>(s), 3) =
          face.block(first, 3 * selectedMarkers[s], count, 3);
    return x;
  };
  const Eigen::MatrixXd trainX = design(0, trainFrames);
  const Eigen::MatrixXd trainY = face.topRows(trainFrames);
  // Column-pivoting QR: exact for a well-posed fit and rank-revealing when a selected marker
  // barely moves (its columns are then nearly constant, i.e. collinear with the intercept).
  const Eigen::ColPivHouseholderQR<Eigen::MatrixXd> qr(trainX);
  const Eigen::MatrixXd map = qr.solve(trainY);
  const Eigen::MatrixXd predicted = design(trainFrames, testFrames) * map;
  const Eigen::MatrixXd residual = predicted - face.bottomRows(testFrames);
  const int markers = static_cast<int>(face.cols() / 3);
  return std::sqrt(residual.squaredNorm() / (static_cast<double>(testFrames) * markers));
}

std::string toString(BestSetRuleKind kind) {
  switch (kind) {
    case BestSetRuleKind::Rmse: return "rmse";
    case BestSetRuleKind::Knee: return "knee";
    case BestSetRuleKind::Threshold: return "threshold";
  }
  return "";
}

BestSetRuleKind parseBestSetRule(const std::string& text) {
  if (text == "rmse") return BestSetRuleKind::Rmse;
  if (text == "knee") return BestSetRuleKind::Knee;
  if (text == "threshold") return BestSetRuleKind::Threshold;
  throw InputError("unknown best-set rule '" + text + "' (expected rmse, knee or threshold)");
}

int chooseBestSet(const std::vector<CurvePoint>& curve, int completeCount, const BestSetRule& rule,
                  bool* thresholdMet) {
  if (thresholdMet) *thresholdMet = true;
  if (curve.empty()) return -1;
  std::vector<int> candidates;
  double largestError = 0.0;
  for (std::size_t i = 0; i < curve.size(); ++i)
    if (curve[i].markers < completeCount && std::isfinite(curve[i].error)) {
      candidates.push_back(static_cast<int>(i));
      largestError = std::max(largestError, curve[i].error);
    }
  if (candidates.empty()) return static_cast<int>(curve.size()) - 1;
  // Strict comparisons keep the earliest (lowest k) point on exact ties.
  auto better = [&](int a, int b, double scoreA, double scoreB) {
    if (scoreA != scoreB) return scoreA < scoreB;
    if (curve[a].markers != curve[b].markers) return curve[a].markers < curve[b].markers;
    return false;
  };
  int best = candidates.front();
  if (rule.kind == BestSetRuleKind::Knee) {
    auto score = [&](int i) {
      const double x = static_cast<double>(curve[i].markers) / completeCount;
      const double y = largestError > 0 ? rule.errorWeight * curve[i].error / largestError : 0.0;
      return x * x + y * y;
    };
    for (int i : candidates)
      if (better(i, best, score(i), score(best))) best = i;
    return best;
  }
  // Rmse compares the MSE with the square of its limit: the same order, no square roots.
  const double limit = rule.kind == BestSetRuleKind::Rmse ? rule.rmse * rule.rmse : rule.threshold;
  int underThreshold = -1;
  for (int i : candidates) {
    if (curve[i].error > limit) continue;
    if (underThreshold < 0 || curve[i].markers < curve[underThreshold].markers ||
        (curve[i].markers == curve[underThreshold].markers &&
         curve[i].error < curve[underThreshold].error))
      underThreshold = i;
  }
  if (underThreshold >= 0) return underThreshold;
  if (thresholdMet) *thresholdMet = false;
  for (int i : candidates)
    if (better(i, best, curve[i].error, curve[best].error)) best = i;
  return best;
}

}  // namespace markerlab
