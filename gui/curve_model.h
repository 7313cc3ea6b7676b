#pragma once
// What the curve chart shows for one actor, as plain data: no widgets, so that it can be
// built by hand in tests, from an analysis, or from a results.json read back.
#include <QString>
#include <vector>

#include "core/study/analysis.h"

namespace markerlab::gui {

struct ActorCurve {
  QString actor;
  bool reconstruction =
      false;  // plain capture: error is reconstruction error in mm, else weight MSE
  std::vector<int> k, markers;  // per sweep point
  std::vector<double> error;    // NaN allowed (undetermined): skipped in the plot
  int best = -1;                // index into the vectors, -1 for none

  int size() const { return static_cast<int>(k.size()); }
};

ActorCurve curveFromAnalysis(const ActorAnalysis& a);

// The text the chart shows when the pointer rests on point i, e.g.
// "Ada\nk = 7, 24 markers\nWeight MSE = 0.00123 (best set)".
QString describePoint(const ActorCurve& curve, int i);

// The y-axis title of a metric.
QString errorTitle(bool reconstruction);

}  // namespace markerlab::gui
