#include "curve_chart.h"

#include <QChartView>
#include <QCursor>
#include <QLegend>
#include <QLegendMarker>
#include <QLineF>
#include <QLineSeries>
#include <QLogValueAxis>
#include <QPen>
#include <QScatterSeries>
#include <QToolTip>
#include <QVBoxLayout>
#include <QValueAxis>
#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

#include "chart_export.h"

namespace markerlab::gui {
namespace {

// Okabe & Ito's colour-blind-safe palette without its black, which the best rings use;
// yellow last because it is the weakest on white paper.
constexpr std::array<QRgb, 7> kPalette = {0x0072B2, 0xD55E00, 0x009E73, 0xE69F00,
                                          0xCC79A7, 0x56B4E9, 0xF0E442};
// A second cue besides colour, for greyscale prints and more actors than colours.
constexpr std::array<QScatterSeries::MarkerShape, 5> kShapes = {
    QScatterSeries::MarkerShapeCircle, QScatterSeries::MarkerShapeRectangle,
    QScatterSeries::MarkerShapeTriangle, QScatterSeries::MarkerShapeRotatedRectangle,
    QScatterSeries::MarkerShapePentagon};

constexpr double kPointSize = 8.0;
constexpr double kBestRingSize = 17.0;
constexpr double kSelectionRingSize = 25.0;
// How far (px) from a point a click on its line still selects it.
constexpr double kPickRadiusPx = 12.0;

double nan() {
  return std::numeric_limits<double>::quiet_NaN();
}

void hideLegendMarker(QChart* chart, QAbstractSeries* series) {
  for (QLegendMarker* m : chart->legend()->markers(series)) m->setVisible(false);
}

QScatterSeries* makeRing(double size, const QPen& pen) {
  auto* ring = new QScatterSeries;
  ring->setMarkerShape(QScatterSeries::MarkerShapeCircle);
  ring->setMarkerSize(size);
  ring->setBrush(Qt::NoBrush);  // hollow: the actor's point stays visible inside
  ring->setPen(pen);
  return ring;
}

// A tick step of 1, 2 or 5 times a power of ten that gives at most ~8 intervals.
double niceStep(double span) {
  if (!(span > 0)) return 1.0;
  const double raw = span / 8.0;
  const double decade = std::pow(10.0, std::floor(std::log10(raw)));
  for (double f : {1.0, 2.0, 5.0, 10.0})
    if (f * decade >= raw) return std::max(1.0, f * decade);  // x values are integers
  return std::max(1.0, 10.0 * decade);
}

}  // namespace

CurveChart::CurveChart(QWidget* parent) : QWidget(parent) {
  chart_ = new QChart;
  // Animations would move points after setCurve returns, which breaks picking and exports.
  chart_->setAnimationOptions(QChart::NoAnimation);
  chart_->setBackgroundRoundness(0);
  chart_->setMargins(QMargins(4, 4, 4, 4));
  chart_->legend()->setAlignment(Qt::AlignTop);
  chart_->legend()->setMarkerShape(QLegend::MarkerShapeFromSeries);

  auto* x = new QValueAxis;
  x->setLabelFormat(QStringLiteral("%d"));
  x->setTickType(QValueAxis::TicksDynamic);
  x->setTickAnchor(0.0);
  chart_->addAxis(x, Qt::AlignBottom);
  x_ = x;
  for (int side = 0; side < 2; ++side) {
    auto* linear = new QValueAxis;
    linear->setLabelFormat(QStringLiteral("%g"));
    auto* log = new QLogValueAxis;
    log->setBase(10.0);
    log->setLabelFormat(QStringLiteral("%g"));
    log->setMinorTickCount(8);
    y_[side][0] = linear;
    y_[side][1] = log;
    for (QAbstractAxis* axis : y_[side]) {
      chart_->addAxis(axis, side == 0 ? Qt::AlignLeft : Qt::AlignRight);
      axis->setVisible(false);
    }
  }

  selectionRing_ = makeRing(kSelectionRingSize, QPen(QColor(0x44, 0x44, 0x44), 1.5, Qt::DashLine));
  selectionRing_->setName(QStringLiteral("Selected"));
  // An interactive highlight, not part of a figure for a paper.
  selectionRing_->setProperty(kExportHiddenProperty, true);
  chart_->addSeries(selectionRing_);
  selectionRing_->attachAxis(x_);
  hideLegendMarker(chart_, selectionRing_);
  connect(selectionRing_, &QXYSeries::clicked, this, [this](const QPointF&) {
    if (selectedK_ >= 0) emit pointClicked(selectedActor_, selectedK_);
  });

  view_ = new QChartView(chart_, this);  // the view owns the chart
  view_->setRenderHint(QPainter::Antialiasing);
  auto* layout = new QVBoxLayout(this);
  layout->setContentsMargins(0, 0, 0, 0);
  layout->addWidget(view_);
  refresh();
}

int CurveChart::indexOf(const QString& actor) const {
  for (std::size_t i = 0; i < curves_.size(); ++i)
    if (curves_[i].actor == actor) return static_cast<int>(i);
  return -1;
}

CurveChart::Shown CurveChart::makeSeries(int slot) {
  const QColor colour(kPalette[slot % kPalette.size()]);
  Shown s;
  auto* line = new QLineSeries;
  QPen pen(colour, 2.0);
  // Past the palette's end the colours repeat: the second round is dashed.
  if (slot >= static_cast<int>(kPalette.size())) pen.setStyle(Qt::DashLine);
  line->setPen(pen);
  auto* points = new QScatterSeries;
  points->setMarkerShape(kShapes[slot % kShapes.size()]);
  points->setMarkerSize(kPointSize);
  points->setColor(colour);
  points->setBorderColor(colour);
  auto* ring = makeRing(kBestRingSize, QPen(Qt::black, 2.0));
  ring->setName(QStringLiteral("Best set"));
  s.line = line;
  s.points = points;
  s.ring = ring;
  // Added after the selection ring, so drawn over it: harmless, the ring is hollow and larger.
  for (QAbstractSeries* series :
       {static_cast<QAbstractSeries*>(line), static_cast<QAbstractSeries*>(points),
        static_cast<QAbstractSeries*>(ring)}) {
    chart_->addSeries(series);
    series->attachAxis(x_);
  }
  hideLegendMarker(chart_, line);  // the points' marker names the actor, in colour and shape

  // Handlers find the actor by series, not by index: indices shift when a curve is removed.
  auto actorOf = [this](const QAbstractSeries* series) {
    for (std::size_t a = 0; a < shown_.size(); ++a)
      if (shown_[a].line == series || shown_[a].points == series || shown_[a].ring == series)
        return static_cast<int>(a);
    return -1;
  };
  for (QXYSeries* series : {static_cast<QXYSeries*>(line), static_cast<QXYSeries*>(points),
                            static_cast<QXYSeries*>(ring)}) {
    connect(series, &QXYSeries::clicked, this,
            [this, series, actorOf](const QPointF& p) { onClicked(actorOf(series), p); });
    if (series != line)
      connect(series, &QXYSeries::hovered, this,
              [this, series, actorOf](const QPointF& p, bool on) {
                onHovered(actorOf(series), p, on);
              });
  }
  return s;
}

void CurveChart::dropSeries(const Shown& s) {
  for (QAbstractSeries* series :
       {static_cast<QAbstractSeries*>(s.line), static_cast<QAbstractSeries*>(s.points),
        static_cast<QAbstractSeries*>(s.ring)}) {
    chart_->removeSeries(series);
    series->disconnect(this);
    // Later: this may run inside the series' own clicked signal (a slot of pointClicked).
    series->deleteLater();
  }
}

void CurveChart::setCurve(const ActorCurve& curve) {
  const int a = indexOf(curve.actor);
  if (a >= 0) {
    curves_[a] = curve;
  } else {
    curves_.push_back(curve);
    colourSlot_.push_back(nextColourSlot_);
    shown_.push_back(makeSeries(nextColourSlot_++));
  }
  refresh();
}

void CurveChart::removeCurve(const QString& actor) {
  const int a = indexOf(actor);
  if (a < 0) return;
  dropSeries(shown_[a]);
  curves_.erase(curves_.begin() + a);
  colourSlot_.erase(colourSlot_.begin() + a);
  shown_.erase(shown_.begin() + a);
  refresh();
}

void CurveChart::clear() {
  for (const Shown& s : shown_) dropSeries(s);
  shown_.clear();
  curves_.clear();
  colourSlot_.clear();
  nextColourSlot_ = 0;
  selectedActor_.clear();
  selectedK_ = -1;
  refresh();
}

void CurveChart::setXAxis(XAxis axis) {
  if (axis == xAxis_) return;
  xAxis_ = axis;
  refresh();
}

void CurveChart::setLogarithmic(bool log) {
  if (log == log_) return;
  log_ = log;
  refresh();
}

void CurveChart::setSelected(const QString& actor, int k) {
  selectedActor_ = actor;
  selectedK_ = k;
  updateSelectionRing();
}

bool CurveChart::plottable(const ActorCurve& c, int i) const {
  if (i < 0 || i >= c.size() || i >= static_cast<int>(c.error.size())) return false;
  if (xAxis_ == XAxis::Markers && i >= static_cast<int>(c.markers.size())) return false;
  const double e = c.error[i];
  return std::isfinite(e) && (!log_ || e > 0.0);
}

double CurveChart::xOf(const ActorCurve& c, int i) const {
  return xAxis_ == XAxis::Markers ? c.markers[i] : c.k[i];
}

int CurveChart::seriesCount() const {
  return static_cast<int>(curves_.size());
}

int CurveChart::pointCount(const QString& actor) const {
  const int a = indexOf(actor);
  return a < 0 ? 0 : static_cast<int>(shown_[a].plotted.size());
}

QPointF CurveChart::pointValue(const QString& actor, int i) const {
  const int a = indexOf(actor);
  if (a < 0 || !plottable(curves_[a], i)) return {nan(), nan()};
  return {xOf(curves_[a], i), curves_[a].error[i]};
}

QPointF CurveChart::bestPoint(const QString& actor) const {
  const int a = indexOf(actor);
  return a < 0 ? QPointF(nan(), nan()) : pointValue(actor, curves_[a].best);
}

QAbstractAxis* CurveChart::yAxisOf(const ActorCurve& c) const {
  return y_[mixed_ && c.reconstruction ? 1 : 0][log_ ? 1 : 0];
}

void CurveChart::attachY(QAbstractSeries* s, QAbstractAxis* y) {
  bool attached = false;
  for (QAbstractAxis* axis : s->attachedAxes())
    if (axis->orientation() == Qt::Vertical) {
      if (axis == y)
        attached = true;
      else
        s->detachAxis(axis);
    }
  if (!attached) s->attachAxis(y);
}

void CurveChart::refresh() {
  QToolTip::hideText();
  bool anyMse = false, anyMm = false;
  for (const ActorCurve& c : curves_) (c.reconstruction ? anyMm : anyMse) = true;
  mixed_ = anyMse && anyMm;

  // Ranges over what is plotted, per side.
  double xMin = std::numeric_limits<double>::infinity(), xMax = -xMin;
  double yMin[2] = {xMin, xMin}, yMax[2] = {xMax, xMax};
  for (const ActorCurve& c : curves_) {
    const int side = mixed_ && c.reconstruction ? 1 : 0;
    for (int i = 0; i < c.size(); ++i)
      if (plottable(c, i)) {
        xMin = std::min(xMin, xOf(c, i));
        xMax = std::max(xMax, xOf(c, i));
        yMin[side] = std::min(yMin[side], c.error[i]);
        yMax[side] = std::max(yMax[side], c.error[i]);
      }
  }

  auto* x = static_cast<QValueAxis*>(x_);
  x->setTitleText(xAxis_ == XAxis::Markers ? QStringLiteral("Number of face markers")
                                           : QStringLiteral("k (features kept by PFA)"));
  if (xMin > xMax) xMin = 0, xMax = 10;
  // One unit of room each side, so that the rings at the ends are not cut off.
  x->setRange(xMin - 1, xMax + 1);
  x->setTickInterval(niceStep(xMax - xMin + 2));

  for (int side = 0; side < 2; ++side) {
    const bool used = side == 0 || mixed_;
    const QString title = errorTitle(side == 1 || (!anyMse && anyMm));
    for (int log = 0; log < 2; ++log) {
      y_[side][log]->setVisible(used && log == static_cast<int>(log_));
      y_[side][log]->setTitleText(title);
    }
    const bool any = yMin[side] <= yMax[side];
    auto* la = static_cast<QLogValueAxis*>(y_[side][1]);
    double lo = 1.0, hi = 10.0;
    if (any && log_) {  // whole decades: a log axis reads best from one to the next
      lo = std::pow(10.0, std::floor(std::log10(yMin[side])));
      hi = std::pow(10.0, std::ceil(std::log10(yMax[side])));
      if (hi <= lo) hi = lo * 10.0;
    }
    la->setRange(lo, hi);
    auto* va = static_cast<QValueAxis*>(y_[side][0]);
    lo = 0.0, hi = 1.0;
    if (any && !log_) {
      lo = std::min(0.0, yMin[side]);  // errors start at 0: the complete set
      hi = yMax[side] > lo ? yMax[side] * 1.05 : lo + 1.0;
    }
    va->setRange(lo, hi);
    va->applyNiceNumbers();
  }

  bool bestLegendShown = false;
  for (std::size_t a = 0; a < curves_.size(); ++a) {
    const ActorCurve& c = curves_[a];
    Shown& s = shown_[a];
    QAbstractAxis* y = yAxisOf(c);
    s.plotted.clear();
    for (int i = 0; i < c.size(); ++i)
      if (plottable(c, i)) s.plotted.push_back(i);
    QList<QPointF> points;
    for (int i : s.plotted) points.append(QPointF(xOf(c, i), c.error[i]));
    s.points->replace(points);
    // The line runs left to right: in marker count the sweep's order can step back, and a line
    // that doubles back reads as two curves.
    std::stable_sort(points.begin(), points.end(),
                     [](const QPointF& p, const QPointF& q) { return p.x() < q.x(); });
    s.line->replace(points);
    QList<QPointF> best;
    if (plottable(c, c.best)) best.append(QPointF(xOf(c, c.best), c.error[c.best]));
    s.ring->replace(best);
    s.points->setName(mixed_ && c.reconstruction ? c.actor + QStringLiteral(" (mm, right axis)")
                                                 : c.actor);
    for (QAbstractSeries* series :
         {static_cast<QAbstractSeries*>(s.line), static_cast<QAbstractSeries*>(s.points),
          static_cast<QAbstractSeries*>(s.ring)})
      attachY(series, y);
    // One "Best set" legend entry for all actors.
    const bool legend = !bestLegendShown && !best.isEmpty();
    for (QLegendMarker* m : chart_->legend()->markers(s.ring)) m->setVisible(legend);
    bestLegendShown = bestLegendShown || legend;
  }
  updateSelectionRing();
}

void CurveChart::updateSelectionRing() {
  const int a = indexOf(selectedActor_);
  // The ring must share the selected actor's error axis, which differs when metrics mix.
  attachY(selectionRing_, a >= 0 ? yAxisOf(curves_[a]) : y_[0][log_ ? 1 : 0]);
  QList<QPointF> ring;
  if (a >= 0) {
    const ActorCurve& c = curves_[a];
    for (int i = 0; i < c.size(); ++i)
      if (c.k[i] == selectedK_ && plottable(c, i)) {
        ring.append(QPointF(xOf(c, i), c.error[i]));
        break;
      }
  }
  selectionRing_->replace(ring);
}

int CurveChart::nearestPoint(int a, const QPointF& value) const {
  if (a < 0 || a >= static_cast<int>(curves_.size())) return -1;
  const ActorCurve& c = curves_[a];
  const Shown& s = shown_[a];
  // A click on a marker reports that marker's exact value.
  for (int i : s.plotted)
    if (xOf(c, i) == value.x() && c.error[i] == value.y()) return i;
  // A click on the line reports where the pointer was: take the nearest point on screen.
  const QPointF at = chart_->mapToPosition(value, s.points);
  int nearest = -1;
  double best = kPickRadiusPx;
  for (int i : s.plotted) {
    const QPointF p = chart_->mapToPosition(QPointF(xOf(c, i), c.error[i]), s.points);
    const double d = QLineF(at, p).length();
    if (d <= best) best = d, nearest = i;
  }
  return nearest;
}

void CurveChart::onClicked(int a, const QPointF& value) {
  if (a < 0) return;
  const int i = nearestPoint(a, value);
  if (i < 0) return;
  const QString actor = curves_[a].actor;  // copies: a slot may call setCurve or clear
  const int k = curves_[a].k[i];
  setSelected(actor, k);
  emit pointClicked(actor, k);
}

void CurveChart::onHovered(int a, const QPointF& value, bool state) {
  const int i = state ? nearestPoint(a, value) : -1;
  if (i < 0) {
    QToolTip::hideText();
    return;
  }
  QToolTip::showText(QCursor::pos(), describePoint(curves_[a], i), view_);
}

}  // namespace markerlab::gui
