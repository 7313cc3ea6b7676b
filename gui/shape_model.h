#pragma once
// What the per-expression bars show, from an analysis: the shape names and a set's shape_rmse
// under a legend label, and the PFA set of the same size to stand beside another selector's.
#include <QStringList>
#include <optional>

#include "core/study/analysis.h"
#include "gui/curve_model.h"
#include "gui/shape_chart.h"

namespace markerlab::gui {

// The basis' shape names (or those saved in results.json read back without a basis).
QStringList shapeNamesOf(const ActorAnalysis& a);

// "greedy, 24 markers", "PFA, 24 markers (k = 12)", "layout lab.layout.json, 40 markers".
QString setLabel(const QString& selector, int count, int k);

// The bars of the set a chart key names; nullopt when it has no per-shape errors.
std::optional<ShapeBars> barsOf(const ActorAnalysis& a, const QString& selector, int count,
                                int k = 0);

// For a set that is not PFA's: PFA's set with the same number of markers, if it has one.
std::optional<ShapeBars> pfaBarsBeside(const ActorAnalysis& a, const QString& selector, int count);

// The best set over all selectors (recommended, else PFA's best): its chart key.
struct SetKey {
  QString selector;
  int count = -1, k = 0;
};
std::optional<SetKey> bestSetOf(const ActorAnalysis& a);

}  // namespace markerlab::gui
