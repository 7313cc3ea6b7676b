#include "curve_model.h"

#include <QFileInfo>
#include <cmath>

namespace markerlab::gui {

namespace {

double nan() {
  return std::numeric_limits<double>::quiet_NaN();
}

ChartPoint pointOf(const SelectedSet& s) {
  ChartPoint p;
  p.count = static_cast<int>(s.faceMarkers.size());
  p.k = s.k;
  p.error = s.error;
  p.errorHeldout = s.errorHeldout.value_or(nan());
  return p;
}

// %g with 4 digits: errors span decades, so a fixed number of decimals would hide small ones.
QString number(double v) {
  return std::isfinite(v) ? QString::number(v, 'g', 4) : QStringLiteral("undetermined");
}

}  // namespace

QString SelectorCurve::label() const {
  if (compared()) return QFileInfo(selector.mid(kComparedPrefix.size())).fileName();
  return selector == kPfa ? QStringLiteral("PFA") : selector;
}

const SelectorCurve* ActorCurve::selector(const QString& name) const {
  for (const SelectorCurve& s : selectors)
    if (s.selector == name) return &s;
  return nullptr;
}

bool ActorCurve::isBest(const QString& selector, const ChartPoint& p) const {
  return selector == bestSelector && p.count == bestCount && (selector != kPfa || p.k == bestK);
}

ActorCurve curveFromAnalysis(const ActorAnalysis& a) {
  ActorCurve c;
  c.actor = QString::fromStdString(a.name);
  c.reconstruction = a.metric == ErrorMetric::ReconstructionMm;
  const std::vector<SelectedSet>* pfa = a.selection("pfa");
  if (!a.sweep.empty()) {
    SelectorCurve s{kPfa, {}};
    for (const SweepPoint& p : a.sweep) {
      ChartPoint point;
      point.k = p.k;
      point.count = static_cast<int>(p.faceMarkers.size());
      point.error = p.error;
      // selections.pfa lists each distinct set at its first k, with that k's folds.
      if (pfa)
        for (const SelectedSet& set : *pfa)
          if (set.k == p.k) point.errorHeldout = set.errorHeldout.value_or(nan());
      s.points.push_back(point);
    }
    c.selectors.push_back(std::move(s));
  }
  for (const auto& [name, sets] : a.selections) {
    if (name == "pfa") continue;  // drawn from the sweep above
    SelectorCurve s{QString::fromStdString(name), {}};
    for (const SelectedSet& set : sets) s.points.push_back(pointOf(set));
    c.selectors.push_back(std::move(s));
  }
  for (const ComparedLayout& l : a.compared)
    c.selectors.push_back({kComparedPrefix + QString::fromStdString(l.source), {pointOf(l.set)}});
  for (const RandomBandPoint& b : a.randomBand) c.band.push_back({b.count, b.p10, b.median, b.p90});
  if (a.recommended) {
    c.bestSelector = QString::fromStdString(a.recommended->selector);
    c.bestCount = static_cast<int>(a.recommended->set.faceMarkers.size());
    c.bestK = a.recommended->set.k;
    // PFA's recommended set is listed at its first k; the sweep's best is where the rule put it.
    if (c.bestSelector == kPfa && a.best >= 0 && a.best < static_cast<int>(a.sweep.size()) &&
        a.sweep[a.best].faceMarkers == a.recommended->set.faceMarkers)
      c.bestK = a.sweep[a.best].k;
  } else if (a.best >= 0 && a.best < static_cast<int>(a.sweep.size())) {
    c.bestSelector = kPfa;
    c.bestCount = static_cast<int>(a.sweep[a.best].faceMarkers.size());
    c.bestK = a.sweep[a.best].k;
  }
  return c;
}

double shownError(const ChartPoint& p, bool heldOut) {
  return heldOut ? p.errorHeldout : p.error;
}

QString errorTitle(bool reconstruction, bool heldOut) {
  QString t = reconstruction ? QStringLiteral("Reconstruction error (mm)")
                             : QStringLiteral("Weight MSE");
  return heldOut ? t + QStringLiteral(", held out") : t;
}

QString describePoint(const ActorCurve& curve, const SelectorCurve& selector, const ChartPoint& p,
                      bool heldOut) {
  QString text = QStringLiteral("%1, %2\n").arg(curve.actor, selector.compared()
                                                                 ? "layout " + selector.label()
                                                                 : selector.label());
  text += selector.selector == kPfa ? QStringLiteral("k = %1, %2 markers").arg(p.k).arg(p.count)
                                    : QStringLiteral("%1 markers").arg(p.count);
  text += QStringLiteral("\n%1 = %2").arg(errorTitle(curve.reconstruction, heldOut),
                                          number(shownError(p, heldOut)));
  // The other measure too: the gap between them is how much choosing on the data flattered it.
  const double other = shownError(p, !heldOut);
  if (std::isfinite(other))
    text += QStringLiteral("\n(%1: %2)").arg(heldOut ? "every frame" : "held out", number(other));
  if (curve.isBest(selector.selector, p)) text += QStringLiteral("\nbest set");
  return text;
}

QString describeBand(const ActorCurve& curve, const BandPoint& b) {
  return QStringLiteral("%1, random layouts\n%2 markers\n%3: median %4, 10-90 %: %5-%6")
      .arg(curve.actor)
      .arg(b.count)
      .arg(errorTitle(curve.reconstruction), number(b.median), number(b.p10), number(b.p90));
}

std::optional<ResolvedSet> resolveSet(const ActorAnalysis& a, const QString& selector, int count,
                                      int k) {
  auto fromSet = [](const SelectedSet& s) {
    return ResolvedSet{s.faceMarkers, s.shapeRmse, s.k};
  };
  if (selector.startsWith(kComparedPrefix)) {
    const std::string source = selector.mid(kComparedPrefix.size()).toStdString();
    for (const ComparedLayout& l : a.compared)
      if (l.source == source) return fromSet(l.set);
    return std::nullopt;
  }
  if (selector == kPfa) {
    const SweepPoint* point = nullptr;
    for (const SweepPoint& p : a.sweep)
      if (k > 0 ? p.k == k : static_cast<int>(p.faceMarkers.size()) == count) {
        point = &p;
        break;
      }
    if (!point) return std::nullopt;
    ResolvedSet out{point->faceMarkers, {}, point->k};
    // The same set at a later k has the same per-shape errors (they are over every frame).
    if (const auto* pfa = a.selection("pfa"))
      for (const SelectedSet& s : *pfa)
        if (s.faceMarkers == point->faceMarkers) out.shapeRmse = s.shapeRmse;
    return out;
  }
  if (const auto* sets = a.selection(selector.toStdString()))
    for (const SelectedSet& s : *sets)
      if (static_cast<int>(s.faceMarkers.size()) == count) return fromSet(s);
  return std::nullopt;
}

}  // namespace markerlab::gui
