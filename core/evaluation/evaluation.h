#pragma once
// How good a marker set is: the MSE of the blendshape weights it yields against the weights of
// the complete set (the poster's Figure 2), or, for a plain capture without scans, how well it
// predicts all face markers (mm). And which set is best: low error with few markers.
#include <Eigen/Core>
#include <string>
#include <vector>

#include "core/capture/take.h"
#include "core/animation/weight_solver.h"

namespace markerlab {

// Mean over frames and shapes of (w_set - w_reference)^2. Rows of `reference` that are NaN
// (frames that could not be stabilised) are left out, and so is any NaN in `weights`.
double weightMse(const Eigen::MatrixXd& weights, const Eigen::MatrixXd& reference);

// Root mean square of the differences over the finite entries.
double weightRmse(const Eigen::MatrixXd& weights, const Eigen::MatrixXd& truth);

// Marker reconstruction error (mm): predicts every face marker from `selectedMarkers` by an
// affine least-squares map fitted on the first half of the frames and measured on the second
// half, as the RMS 3D distance over frames and all face markers (the selected ones are
// reproduced exactly, as in use). `face`: complete frames only, frames x 3 * faceMarkers, in
// time order. NaN when the first half has fewer frames than the map has inputs.
double reconstructionErrorMm(const FrameMatrix& face, const std::vector<int>& selectedMarkers);

enum class BestSetRuleKind { Rmse, Knee, Threshold };
std::string toString(BestSetRuleKind kind);
BestSetRuleKind parseBestSetRule(const std::string& text);  // throws InputError

struct BestSetRule {
  // Rmse (the tool's default, AnalysisParameters::toolDefaults): the fewest markers whose
  // weight RMSE against the complete set (held out where the analysis has folds) is at most
  // `rmse`, over every selector run; ties go to the lower error. A plain capture, whose error
  // is in mm, uses the knee instead.
  BestSetRuleKind kind = BestSetRuleKind::Knee;
  double rmse = 0.05;  // a twentieth of a full expression
  // Knee: the set closest to the ideal corner (no markers, no error) once marker counts are
  // divided by the complete set's count and errors by the largest error of the curve;
  // errorWeight > 1 favours low error, < 1 favours few markers.
  double errorWeight = 1.0;
  // Threshold: the fewest markers whose error is at most this (ties: lower error).
  double threshold = 0.0;
};

struct CurvePoint {
  int markers = 0;  // face markers in the set
  double error = 0.0;
};

// The curve's errors are MSEs (or mm) as the caller chose them: in-sample or held out.
// Index of the best point among those with fewer markers than `completeCount` (the complete
// set is trivially perfect); when there are none, the last point. `thresholdMet` tells whether
// a threshold rule found a set under its threshold (else the lowest-error set is returned).
int chooseBestSet(const std::vector<CurvePoint>& curve, int completeCount, const BestSetRule& rule,
                  bool* thresholdMet = nullptr);

}  // namespace markerlab
