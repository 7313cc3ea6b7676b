#include "curve_model.h"

#include <cmath>

namespace markerlab::gui {

ActorCurve curveFromAnalysis(const ActorAnalysis& a) {
  ActorCurve c;
  c.actor = QString::fromStdString(a.name);
  c.reconstruction = a.metric == ErrorMetric::ReconstructionMm;
  c.k.reserve(a.sweep.size());
  c.markers.reserve(a.sweep.size());
  c.error.reserve(a.sweep.size());
  for (const SweepPoint& p : a.sweep) {
    c.k.push_back(p.k);
    c.markers.push_back(static_cast<int>(p.faceMarkers.size()));
    c.error.push_back(p.error);
  }
  // An index outside the sweep would make the chart ring a point that does not exist.
  c.best = a.best >= 0 && a.best < c.size() ? a.best : -1;
  return c;
}

QString errorTitle(bool reconstruction) {
  return reconstruction ? QStringLiteral("Reconstruction error (mm)")
                        : QStringLiteral("Weight MSE");
}

QString describePoint(const ActorCurve& curve, int i) {
  if (i < 0 || i >= curve.size()) return {};
  const double e = i < static_cast<int>(curve.error.size()) ? curve.error[i] : std::nan("");
  const int m = i < static_cast<int>(curve.markers.size()) ? curve.markers[i] : 0;
  // %g with 4 digits: MSEs span decades, so a fixed number of decimals would hide small ones.
  const QString value =
      std::isfinite(e) ? QString::number(e, 'g', 4) : QStringLiteral("undetermined");
  QString text = QStringLiteral("%1\nk = %2, %3 markers\n%4 = %5")
                     .arg(curve.actor)
                     .arg(curve.k[i])
                     .arg(m)
                     .arg(errorTitle(curve.reconstruction), value);
  if (i == curve.best) text += QStringLiteral(" (best set)");
  return text;
}

}  // namespace markerlab::gui
