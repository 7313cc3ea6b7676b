#pragma once
// What the curve chart shows for one actor, as plain data: no widgets, so that it can be
// built by hand in tests, from an analysis, or from a results.json read back. Every selector's
// sets (by the name it has in ActorAnalysis::selections, so that a new selector appears
// without more work), the random band, and the compared layouts.
#include <QString>
#include <limits>
#include <optional>
#include <vector>

#include "core/study/analysis.h"

namespace markerlab::gui {

// The selector name under which the PFA sweep is drawn, and the prefix of a compared layout's
// selector name ("compared:" + its file as given): one key names any set on the chart.
inline const QString kPfa = QStringLiteral("pfa");
inline const QString kComparedPrefix = QStringLiteral("compared:");
// The set chosen by hand (gui/layout_edit_panel): not in the analysis, the window's own.
inline const QString kEdited = QStringLiteral("edited");

struct ChartPoint {
  int count = 0;  // face markers
  int k = 0;      // PFA's k; 0 for other selectors
  double error = std::numeric_limits<double>::quiet_NaN();         // every frame
  double errorHeldout = std::numeric_limits<double>::quiet_NaN();  // NaN: not measured
};

struct SelectorCurve {
  QString selector;  // "pfa", "greedy", "consensus", ... or kComparedPrefix + layout
  std::vector<ChartPoint> points;
  bool compared() const { return selector.startsWith(kComparedPrefix); }
  QString label() const;  // "PFA", "greedy", or a compared layout's file name
};

struct BandPoint {
  int count = 0;
  double p10 = 0.0, median = 0.0, p90 = 0.0;
};

struct ActorCurve {
  QString actor;
  bool reconstruction = false;  // plain capture: errors in mm, else weight MSE
  std::vector<SelectorCurve> selectors;  // PFA first when there is one
  std::vector<BandPoint> band;           // ascending count
  // The best set over all selectors ("" for none) and its marker count (and k for PFA).
  QString bestSelector;
  int bestCount = -1, bestK = 0;

  const SelectorCurve* selector(const QString& name) const;
  bool isBest(const QString& selector, const ChartPoint& p) const;
};

// PFA from the sweep (every k, held-out errors from selections.pfa where that k's set is
// listed), the other selectors from `selections`, the band, the compared layouts, and the best
// set (`recommended`, else PFA's best of the sweep).
ActorCurve curveFromAnalysis(const ActorAnalysis& a);

// The error a point shows: held out or over every frame.
double shownError(const ChartPoint& p, bool heldOut);

// The text the chart shows when the pointer rests on a point, e.g.
// "Ada, greedy\n24 markers\nWeight MSE, held out = 0.00123 (best set)".
QString describePoint(const ActorCurve& curve, const SelectorCurve& selector, const ChartPoint& p,
                      bool heldOut);
// The band at one count, e.g. "Ada, random layouts\n24 markers, 100 draws: ...".
QString describeBand(const ActorCurve& curve, const BandPoint& b);

// The y-axis title of a metric, with "(held out)" when the held-out errors are shown.
QString errorTitle(bool reconstruction, bool heldOut = false);

// The set a chart key names in an analysis (nullptr: none). PFA's sets are the sweep's, found
// by k when k > 0 (a SelectedSet built from the sweep point), else by count.
struct ResolvedSet {
  std::vector<int> faceMarkers;
  std::vector<double> shapeRmse;  // empty when not measured
  int k = 0;
};
std::optional<ResolvedSet> resolveSet(const ActorAnalysis& a, const QString& selector, int count,
                                      int k = 0);

}  // namespace markerlab::gui
