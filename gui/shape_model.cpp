#include "shape_model.h"

namespace markerlab::gui {

QStringList shapeNamesOf(const ActorAnalysis& a) {
  QStringList out;
  const std::vector<std::string>& names = a.basis ? a.basis->shapeNames : a.savedShapeNames;
  for (const std::string& n : names) out << QString::fromStdString(n);
  return out;
}

QString setLabel(const QString& selector, int count, int k) {
  if (selector == kEdited) return QStringLiteral("edited: %1 markers").arg(count);
  SelectorCurve s{selector, {}};
  QString label = (s.compared() ? QStringLiteral("layout ") : QString()) + s.label() +
                  QStringLiteral(", %1 markers").arg(count);
  if (selector == kPfa && k > 0) label += QStringLiteral(" (k = %1)").arg(k);
  return label;
}

std::optional<ShapeBars> barsOf(const ActorAnalysis& a, const QString& selector, int count,
                                int k) {
  const std::optional<ResolvedSet> set = resolveSet(a, selector, count, k);
  if (!set || set->shapeRmse.empty()) return std::nullopt;
  return ShapeBars{setLabel(selector, static_cast<int>(set->faceMarkers.size()), set->k),
                   set->shapeRmse};
}

std::optional<ShapeBars> pfaBarsBeside(const ActorAnalysis& a, const QString& selector,
                                       int count) {
  if (selector == kPfa) return std::nullopt;
  return barsOf(a, kPfa, count);
}

std::optional<SetKey> bestSetOf(const ActorAnalysis& a) {
  const ActorCurve c = curveFromAnalysis(a);
  if (c.bestSelector.isEmpty()) return std::nullopt;
  return SetKey{c.bestSelector, c.bestCount, c.bestK};
}

}  // namespace markerlab::gui
